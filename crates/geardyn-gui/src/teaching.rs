//! The teaching panel: the running model's equations (docs/model.md §3), the other models'
//! folded away, and what each parameter in the controls means (from the schema).

use egui::{RichText, Ui};

use geardyn::model::{CouplingForm, ModelKind, Supports};
use geardyn::scenario::Key;

/// The equations every model shares, as docs/model.md §3 writes them (M2–M4).
pub const SHARED: &str = "\
Backlash   f_b(x) = x − b  (x > b),  0  (|x| ≤ b),  x + b  (x < −b)
Excitation k_i(τ) = 1 + ε cos(Ω_i τ),   e_i(τ) = ẽ sin(Ω_i τ)
Mesh force F_i = k_i(τ) f_b(δ_i) + 2ζ δ_i'";

/// How the equations are made dimensionless (docs/model.md §2).
pub const SCALES: &str = "\
Dimensionless: τ = ω_n t, lengths in b_c, forces in k_m b_c,
ω_n = sqrt(k_m / m_e), Ω = ω_h1 / ω_n (pair 1's mesh frequency).";

/// One model's equations of motion, as docs/model.md §3 writes them (M5–M7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelEquations {
    /// What the model is, with its degrees of freedom and its label in docs/model.md.
    pub title: &'static str,
    /// Its equations, a line each.
    pub rows: &'static str,
}

/// Every model's shape, in the order docs/model.md §3 gives them (an uncoupled one's form is
/// Lagrange: the engine ignores it).
pub const MODELS: [ModelKind; 6] = [
    model(false, CouplingForm::Lagrange, Supports::Elastic),
    model(false, CouplingForm::Lagrange, Supports::Rigid),
    model(true, CouplingForm::Lagrange, Supports::Elastic),
    model(true, CouplingForm::Lagrange, Supports::Rigid),
    model(true, CouplingForm::Paper, Supports::Elastic),
    model(true, CouplingForm::Paper, Supports::Rigid),
];

const fn model(coupled: bool, form: CouplingForm, supports: Supports) -> ModelKind {
    ModelKind {
        coupled,
        form,
        supports,
    }
}

/// The equations of `kind` (an uncoupled model's form is ignored, as the engine ignores it).
#[must_use]
pub fn equations_of(kind: ModelKind) -> ModelEquations {
    let (title, rows) = match (kind.coupled, kind.form, kind.supports) {
        (false, _, Supports::Elastic) => (
            "Uncoupled (eq. 2), elastic supports, 3 DOF (M5):",
            "  δ1 = z1 + y1p − y1g − e1(τ)
  M1 y1p'' + k̃_s y1p + F1 = 0
  M2 y1g'' + k̃_s y1g − F1 = 0
  z1'' = F̃ − F1",
        ),
        (false, _, Supports::Rigid) => (
            "Rigid single pair, 1 DOF (M5, y1p = y1g = 0):",
            "  δ1 = z1 − e1(τ)
  z1'' = F̃ − F1",
        ),
        (true, CouplingForm::Lagrange, Supports::Elastic) => (
            "Coupled (Lagrange form), elastic supports, 4 DOF (M6):",
            "  δ1 = z1 + y1p − y1g − e1(τ)
  δ2 = z2 + α (y1p − y1g) − e2(τ),   Ω_2 = ρΩ
  M1 y1p'' + k̃_s y1p + F1 + α F2 = 0
  M2 y1g'' + k̃_s y1g − F1 − α F2 = 0
  M_z [z1'', z2'']^T = [F̃ − F1, −F2]^T",
        ),
        (true, CouplingForm::Lagrange, Supports::Rigid) => (
            "Coupled (Lagrange form), rigid supports, 2 DOF (M6, y1p = y1g = 0):",
            "  δ1 = z1 − e1(τ),   δ2 = z2 − e2(τ),   Ω_2 = ρΩ
  M_z [z1'', z2'']^T = [F̃ − F1, −F2]^T",
        ),
        (true, CouplingForm::Paper, Supports::Elastic) => (
            "Coupled (paper eq. 11), elastic supports, 4 DOF (M7):",
            "  δ1 = z1 + y1p − y1g − e1(τ)
  δ2 = z2 + α (y1p − y1g) − e1(τ)
  M1 y1p'' + k̃_s y1p + F1 = 0
  M2 y1g'' + k̃_s y1g − F1 = 0
  a_p = (F̃ − F1) / m_a,   a_g = (F1 − F̃) / m_b
  z1'' = a_p − a_g,   z2'' = −F2 / m_c − β a_g",
        ),
        (true, CouplingForm::Paper, Supports::Rigid) => (
            "Coupled (paper eq. 11), rigid supports, 2 DOF (M7, y1p = y1g = 0):",
            "  δ1 = z1 − e1(τ),   δ2 = z2 − e1(τ)
  a_p = (F̃ − F1) / m_a,   a_g = (F1 − F̃) / m_b
  z1'' = a_p − a_g,   z2'' = −F2 / m_c − β a_g",
        ),
    };
    ModelEquations { title, rows }
}

/// The distinct shapes of `kinds`, in [`MODELS`] order (an uncoupled model's form ignored).
fn distinct(kinds: impl IntoIterator<Item = ModelKind>) -> Vec<ModelKind> {
    let shown: Vec<ModelEquations> = kinds.into_iter().map(equations_of).collect();
    MODELS
        .into_iter()
        .filter(|&m| shown.contains(&equations_of(m)))
        .collect()
}

/// Indent of an equation's continuation lines, in characters beyond its own.
const CONTINUATION_INDENT: usize = 4;

/// `text`, a label per row, each row no wider than the panel: a row that does not fit is
/// broken between its clauses (at two spaces or a comma), and a clause that does not fit alone
/// before an operator (=, +, −), the rest indented beneath it.
fn equations(ui: &mut Ui, text: &str) {
    let font = egui::TextStyle::Monospace.resolve(ui.style());
    let width = ui.available_width();
    let painter = ui.painter().clone();
    let fits = |text: &str| {
        painter
            .layout_no_wrap(text.to_string(), font.clone(), egui::Color32::WHITE)
            .size()
            .x
            <= width
    };
    let rows: Vec<String> = text.lines().flat_map(|line| fit_rows(line, fits)).collect();
    ui.scope(|ui| {
        ui.spacing_mut().item_spacing.y = 0.0;
        for row in rows {
            ui.add(egui::Label::new(RichText::new(row).monospace()).extend());
        }
    });
}

/// A model's title and equations.
fn model_equations(ui: &mut Ui, kind: ModelKind) {
    let equations_of = equations_of(kind);
    ui.label(RichText::new(equations_of.title).strong());
    equations(ui, equations_of.rows);
}

/// Where a row may break, most preferred first: between clauses (after two spaces or a
/// comma), before an operator, before a parenthesis, between words. A separator marked `true`
/// starts the piece after the break.
const BREAKS: [(&str, bool); 7] = [
    ("  ", false),
    (", ", false),
    (" = ", true),
    (" + ", true),
    (" − ", true),
    (" (", true),
    (" ", false),
];

/// `line` as rows that each `fits`: whole where it fits; else cut at the most preferred
/// `BREAKS` that make each piece fit and packed greedily, rows after the first indented by
/// `CONTINUATION_INDENT` beyond the line's own indent. A word that fits nowhere still gets a
/// row of its own.
#[must_use]
pub fn fit_rows(line: &str, fits: impl Fn(&str) -> bool) -> Vec<String> {
    if fits(line) {
        return vec![line.to_string()];
    }
    let indent = line.len() - line.trim_start().len();
    let continuation = " ".repeat(indent + CONTINUATION_INDENT);
    let pieces = pieces(line, &BREAKS, &|p: &str| {
        fits(&format!("{continuation}{}", p.trim_start()))
    });
    let mut rows: Vec<String> = Vec::new();
    for piece in pieces {
        match rows.last_mut() {
            Some(row) if fits(&format!("{row}{piece}")) => row.push_str(&piece),
            Some(_) => rows.push(format!("{continuation}{}", piece.trim_start())),
            None => rows.push(piece),
        }
    }
    rows
}

/// `text` cut at the first of `breaks` and each piece that does not `fit` cut again at the
/// next.
fn pieces(text: &str, breaks: &[(&str, bool)], fits: &dyn Fn(&str) -> bool) -> Vec<String> {
    match breaks.split_first() {
        Some(((separator, before), rest)) if !fits(text) => split_keeping(text, separator, *before)
            .iter()
            .flat_map(|p| pieces(p, rest, fits))
            .collect(),
        _ => vec![text.to_string()],
    }
}

/// `text` cut at each `separator`, which stays with the piece before it, or with the piece
/// after it (`before`: the cut is before the separator).
fn split_keeping(text: &str, separator: &str, before: bool) -> Vec<String> {
    let mut pieces = Vec::new();
    let mut start = 0;
    for (at, _) in text.match_indices(separator) {
        let cut = if before { at } else { at + separator.len() };
        if cut > start {
            pieces.push(text[start..cut].to_string());
            start = cut;
        }
    }
    pieces.push(text[start..].to_string());
    pieces.retain(|p| !p.is_empty());
    pieces
}

/// The teaching panel.
#[derive(Default)]
pub struct Teaching;

impl Teaching {
    /// Draws the panel's contents: the equations of the `running` models (the live runs'), the
    /// other models' folded away beneath them.
    pub fn ui(&mut self, ui: &mut Ui, running: impl IntoIterator<Item = ModelKind>) {
        let running = distinct(running);
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.set_max_width(ui.available_width());
            ui.heading("The model");
            ui.label(
                "Two gear pairs on two shafts. Pair 1 (1p–1g) carries the load; pair 2 (2p–2g) idles \
                 in mesh. Shaft bending (α) and the output shaft couple them. The teeth separate \
                 when the deflection δ is inside the backlash b: that non-smooth force is what \
                 makes the response jump, double its period and turn chaotic. Below: the \
                 equations of the model that runs; the others are folded away beneath them.",
            );
            ui.add_space(6.0);
            equations(ui, SHARED);
            ui.add_space(4.0);
            for &kind in &running {
                model_equations(ui, kind);
                ui.add_space(4.0);
            }
            equations(ui, SCALES);
            egui::CollapsingHeader::new("The other models")
                .id_salt("teaching-other-models")
                .show(ui, |ui| {
                    for kind in MODELS.into_iter().filter(|k| !running.contains(k)) {
                        model_equations(ui, kind);
                        ui.add_space(4.0);
                    }
                });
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A character-count width, for the tests.
    fn narrower_than(chars: usize) -> impl Fn(&str) -> bool {
        move |t: &str| t.chars().count() <= chars
    }

    #[test]
    fn a_row_that_fits_stays_whole_and_one_that_does_not_breaks_between_clauses() {
        let line = "Backlash   f_b(x) = x − b  (x > b),  0  (|x| ≤ b),  x + b  (x < −b)";
        assert_eq!(fit_rows(line, narrower_than(80)), [line]);
        let rows = fit_rows(line, narrower_than(40));
        assert!(rows.len() > 1, "{rows:?}");
        assert!(rows.iter().all(|r| r.chars().count() <= 40), "{rows:?}");
        assert!(
            rows[1].starts_with("    ") && !rows[1].starts_with("     "),
            "{rows:?}"
        );
        // Nothing lost or added but the breaks' indents.
        let joined: String = rows
            .iter()
            .map(|r| r.trim_start())
            .collect::<Vec<_>>()
            .join("");
        assert_eq!(joined.replace(' ', ""), line.replace(' ', ""));
    }

    #[test]
    fn a_clause_too_wide_alone_breaks_before_its_operators() {
        let line = "  M_z [z1'', z2'']^T = [F̃ − F1, −F2]^T";
        let rows = fit_rows(line, narrower_than(24));
        assert_eq!(rows, ["  M_z [z1'', z2'']^T", "      = [F̃ − F1, −F2]^T"]);
    }

    #[test]
    fn every_equation_row_fits_a_narrow_panel() {
        let models = MODELS.map(|m| equations_of(m).rows).join("\n");
        for line in [SHARED, SCALES, &models].iter().flat_map(|t| t.lines()) {
            for row in fit_rows(line, narrower_than(38)) {
                assert!(row.chars().count() <= 38, "{row:?}");
            }
        }
    }
}
