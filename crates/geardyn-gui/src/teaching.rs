//! The teaching panel: the model's equations (docs/model.md §3) and what each parameter in
//! the controls means (from the schema).

use egui::{RichText, Ui};

use geardyn::scenario::Key;

/// The equations, as docs/model.md §3 writes them.
pub const EQUATIONS: &str = "\
Backlash   f_b(x) = x − b  (x > b),  0  (|x| ≤ b),  x + b  (x < −b)
Excitation k_i(τ) = 1 + ε cos(Ω_i τ),   e_i(τ) = ẽ sin(Ω_i τ)
Mesh force F_i = k_i(τ) f_b(δ_i) + 2ζ δ_i'

Uncoupled (eq. 2), 3 DOF:
  δ1 = z1 + y1p − y1g − e1(τ)
  M1 y1p'' + k̃_s y1p + F1 = 0
  M2 y1g'' + k̃_s y1g − F1 = 0
  z1'' = F̃ − F1

Coupled (Lagrange form), 4 DOF:
  δ2 = z2 + α (y1p − y1g) − e2(τ),   Ω_2 = ρΩ = (7/8) Ω
  M1 y1p'' + k̃_s y1p + F1 + α F2 = 0
  M2 y1g'' + k̃_s y1g − F1 − α F2 = 0
  M_z [z1'', z2'']^T = [F̃ − F1, −F2]^T

Dimensionless: τ = ω_n t, lengths in b_c, forces in k_m b_c,
ω_n = sqrt(k_m / m_e), Ω = ω_h1 / ω_n (pair 1's mesh frequency).";

/// The teaching panel.
#[derive(Default)]
pub struct Teaching;

impl Teaching {
    /// Draws the panel's contents.
    pub fn ui(&mut self, ui: &mut Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.set_max_width(ui.available_width());
            ui.heading("The model");
            ui.label(
                "Two gear pairs on two shafts. Pair 1 (1p–1g) carries the load; pair 2 (2p–2g) idles \
                 in mesh. Shaft bending (α) and the output shaft couple them. The teeth separate \
                 when the deflection δ is inside the backlash b: that non-smooth force is what \
                 makes the response jump, double its period and turn chaotic.",
            );
            ui.add_space(6.0);
            egui::ScrollArea::horizontal()
                .id_salt("equations")
                .show(ui, |ui| ui.add(egui::Label::new(RichText::new(EQUATIONS).monospace()).extend()));
            ui.add_space(6.0);
            ui.heading("Parameters");
            // A key to a paragraph (the name, its key and unit, then what it means, wrapped to
            // the panel), not a grid whose widest cell would set the panel's width.
            for (key, control) in Key::all().filter_map(|k| k.control().map(|c| (k, c))) {
                ui.horizontal_wrapped(|ui| {
                    ui.strong(control.label);
                    ui.label(RichText::new(key.name()).monospace());
                    if !key.unit().is_empty() {
                        ui.label(format!("[{}]", key.unit()));
                    }
                });
                ui.label(key.doc());
                ui.add_space(2.0);
            }
            ui.add_space(6.0);
            ui.heading("Reading the panels");
            ui.label(
                "Poincaré map: one point per strobe period. One point: period-1. n points: \
                 period-n. A closed curve: quasi-periodic. A cloud with structure: chaos \
                 (λ > 0 in the status strip).",
            );
            ui.add_space(6.0);
            ui.heading("Periodic orbits and their stability");
            ui.label(
                "A periodic orbit comes back to the same Poincaré point every n excitation \
                 periods. Its Floquet multipliers μ say what becomes of a small disturbance \
                 after one return: it is multiplied by μ. All |μ| < 1: the orbit is stable, the \
                 motion settles on it; one |μ| > 1: it is unstable, the motion leaves it.",
            );
            ui.label(
                "As the speed changes, a multiplier can leave the unit circle. Through +1 the \
                 branch of orbits folds back (a fold): a sweep jumps to another branch there and \
                 jumps back at another fold, so up and down sweeps differ (hysteresis). Through \
                 −1 the period doubles: the Poincaré map shows 2 points, then 4, … on the way to \
                 chaos. A complex pair through the circle starts a quasi-periodic motion \
                 (Neimark–Sacker). Grazing: the teeth start or stop touching.",
            );
            ui.label(
                "The bifurcation panel's frequency-response view (Continue orbits) draws the \
                 branches: stable solid, unstable dashed, the special points marked; click a \
                 branch to run from that orbit.",
            );
        });
    }
}
