//! The parameter controls: a slider, a typed-value box and a unit for every parameter, a
//! tooltip with its meaning and MODEL.md symbol, the model switches and the run settings.
//!
//! Values are shown in display units (µm, ζ, ε, …) and sent to the app as `KEY=VALUE`
//! assignments in SI units, where [`crate::scenario::Scenario::with_assignments`] checks them,
//! so a bad typed value becomes a message naming the field and the allowed range.

use std::collections::HashMap;

use egui::{ComboBox, RichText, Slider, SliderClamping, TextEdit, Ui};

use crate::analysis::Strobe;
use crate::model::{Coefficients, CouplingForm, Geometry, Supports};
use crate::scenario::{Integrator, KEYS, PRESETS, Scenario, key_spec};

use super::shared::{Command, Snapshot};

/// How a control's display value maps onto its scenario key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Conversion {
    /// SI value = display value / factor.
    Factor(f64),
    /// Display ζ; SI c = ζ · 2 sqrt(k_m m_e) (MODEL.md §3).
    DampingRatio,
    /// Display ε; SI k_a = ε · k_m.
    StiffnessRatio,
}

/// One slider control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Scenario key.
    pub key: &'static str,
    /// Label (with the MODEL.md symbol); also the accessible name of the slider and box.
    pub label: &'static str,
    /// Display unit ("" for none).
    pub unit: &'static str,
    /// Display value ↔ SI value.
    pub conversion: Conversion,
    /// Slider range in display units (the typed box accepts the key's whole range).
    pub range: (f64, f64),
    /// Logarithmic slider (for values that span decades).
    pub logarithmic: bool,
    /// Whole numbers only.
    pub integer: bool,
}

const fn field(
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    conversion: Conversion,
    range: (f64, f64),
    logarithmic: bool,
) -> Field {
    Field {
        key,
        label,
        unit,
        conversion,
        range,
        logarithmic,
        integer: false,
    }
}

const fn integer(key: &'static str, label: &'static str, range: (f64, f64)) -> Field {
    Field {
        key,
        label,
        unit: "",
        conversion: Conversion::Factor(1.0),
        range,
        logarithmic: true,
        integer: true,
    }
}

use Conversion::{DampingRatio, Factor, StiffnessRatio};

/// The main sliders.
pub const MAIN: &[Field] = &[
    field("speed", "Speed Ω", "", Factor(1.0), (0.01, 3.0), true),
    field(
        "backlash",
        "Backlash b",
        "µm",
        Factor(1e6),
        (0.0, 200.0),
        false,
    ),
    field(
        "mesh_damping",
        "Damping ζ",
        "",
        DampingRatio,
        (1e-4, 0.2),
        true,
    ),
    field(
        "stiffness_amplitude",
        "Stiffness amplitude ε",
        "",
        StiffnessRatio,
        (0.0, 0.5),
        false,
    ),
];

/// The advanced sliders (pair 1 and shafts).
pub const ADVANCED: &[Field] = &[
    field(
        "transmission_error",
        "Transmission error e",
        "µm",
        Factor(1e6),
        (0.0, 100.0),
        false,
    ),
    field(
        "input_torque",
        "Input torque T_in",
        "N m",
        Factor(1.0),
        (1.0, 10_000.0),
        true,
    ),
    field(
        "support_stiffness",
        "Support stiffness k_s",
        "N/m",
        Factor(1.0),
        (1e6, 1e11),
        true,
    ),
];

/// The typed α.
pub const ALPHA: Field = field(
    "alpha",
    "Coupling ratio α",
    "",
    Factor(1.0),
    (-2.0, 2.0),
    false,
);

/// Terms of the α series.
pub const SERIES_TERMS: Field = integer("series_terms", "Series terms R", (1.0, 100.0));

/// Pair 2's own mesh values.
pub const PAIR2: &[Field] = &[
    field(
        "pair2_mesh_stiffness",
        "Pair 2 stiffness k_m2",
        "N/m",
        Factor(1.0),
        (1e7, 1e10),
        true,
    ),
    field(
        "pair2_stiffness_amplitude",
        "Pair 2 amplitude k_a2",
        "N/m",
        Factor(1.0),
        (0.0, 2e8),
        false,
    ),
    field(
        "pair2_mesh_damping",
        "Pair 2 damping c2",
        "N s/m",
        Factor(1.0),
        (0.0, 2000.0),
        false,
    ),
    field(
        "pair2_backlash",
        "Pair 2 backlash b2",
        "µm",
        Factor(1e6),
        (0.0, 200.0),
        false,
    ),
    field(
        "pair2_transmission_error",
        "Pair 2 error e2",
        "µm",
        Factor(1e6),
        (0.0, 100.0),
        false,
    ),
];

/// Run settings with sliders.
pub const RUN: &[Field] = &[
    integer("steps_per_period", "Steps per period", (16.0, 4096.0)),
    integer("transient_periods", "Transient periods", (0.0, 5000.0)),
];

/// Every slider control, for tests and the teaching panel.
#[must_use]
pub fn all_fields() -> Vec<Field> {
    MAIN.iter()
        .chain(ADVANCED)
        .chain([&ALPHA, &SERIES_TERMS])
        .chain(PAIR2)
        .chain(RUN)
        .copied()
        .collect()
}

/// c_crit = 2 sqrt(k_m m_e), N s/m: the damping of ζ = 1.
fn critical_damping(s: &Scenario) -> f64 {
    2.0 * (s.params.mesh_stiffness * Geometry::new(&s.params).reference_mass).sqrt()
}

impl Field {
    /// The control's value in display units.
    #[must_use]
    pub fn display_value(&self, s: &Scenario, c: &Coefficients) -> f64 {
        let p = &s.params;
        let si = match self.key {
            "speed" => c.speed,
            "backlash" => p.backlash,
            "mesh_damping" => p.mesh_damping,
            "stiffness_amplitude" => p.stiffness_amplitude,
            "transmission_error" => p.transmission_error,
            "input_torque" => p.input_torque,
            "support_stiffness" => p.support_stiffness,
            "alpha" => p.alpha.unwrap_or(c.alpha),
            "series_terms" => f64::from(p.series_terms),
            "pair2_mesh_stiffness" => p.pair2_mesh_stiffness.unwrap_or(p.mesh_stiffness),
            "pair2_stiffness_amplitude" => {
                p.pair2_stiffness_amplitude.unwrap_or(p.stiffness_amplitude)
            }
            "pair2_mesh_damping" => p.pair2_mesh_damping.unwrap_or(p.mesh_damping),
            "pair2_backlash" => p.pair2_backlash.unwrap_or(p.backlash),
            "pair2_transmission_error" => {
                p.pair2_transmission_error.unwrap_or(p.transmission_error)
            }
            "steps_per_period" => f64::from(s.run.steps_per_period),
            "transient_periods" => f64::from(s.run.transient_periods),
            _ => f64::NAN,
        };
        match self.conversion {
            Factor(f) => si * f,
            DampingRatio => si / critical_damping(s),
            StiffnessRatio => si / p.mesh_stiffness,
        }
    }

    /// The `KEY=VALUE` assignment of a display value.
    #[must_use]
    pub fn assignment(&self, display: f64, s: &Scenario) -> String {
        let si = match self.conversion {
            Factor(f) => display / f,
            DampingRatio => display * critical_damping(s),
            StiffnessRatio => display * s.params.mesh_stiffness,
        };
        if self.integer {
            format!("{}={}", self.key, si.round() as i64)
        } else {
            format!("{}={si:e}", self.key)
        }
    }

    /// Tooltip: meaning, MODEL.md symbol, SI unit and allowed range.
    #[must_use]
    pub fn tooltip(&self) -> String {
        let Some(spec) = key_spec(self.key) else {
            return self.label.to_string();
        };
        let range = match spec.kind {
            crate::scenario::Kind::Number(r) | crate::scenario::Kind::Integer(r) => {
                format!("allowed {r} {}", spec.unit)
            }
            _ => String::new(),
        };
        let extra = match self.conversion {
            DampingRatio => "\nShown as ζ = c / (2 sqrt(k_m m_e)); c in N s/m beside it.",
            StiffnessRatio => "\nShown as ε = k_a / k_m.",
            Factor(_) => "",
        };
        format!(
            "{}\nScenario key `{}`; {range}{extra}\nType a value in the box and press Enter.",
            spec.doc, self.key
        )
    }
}

/// Format a display value for the typed box.
#[must_use]
pub fn format_value(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.5}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.4e}")
    }
}

/// The controls panel.
#[derive(Default)]
pub struct Controls {
    /// Text of each typed-value box, kept while it is being edited.
    typed: HashMap<&'static str, String>,
    /// Pair 2's own values shown.
    pair2_open: bool,
    /// Selected preset in the picker.
    preset_choice: Option<String>,
}

impl Controls {
    /// Draws the controls; returns the change.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let s = snap.scenario;
        let c = Coefficients::new(&s.params);
        let mut command = Command::Nothing;

        ui.heading("Presets");
        command.keep(self.preset_picker(ui, snap));
        ui.horizontal(|ui| {
            if ui
                .button("Save preset…")
                .on_hover_text("Save the current parameters as a preset file (.toml)")
                .clicked()
            {
                command = Command::SavePresetFile;
            }
            if ui
                .button("Open preset…")
                .on_hover_text("Load a preset file (.toml)")
                .clicked()
            {
                command = Command::OpenPresetFile;
            }
        });
        ui.separator();

        ui.heading("Model");
        let mut coupled = s.params.coupled;
        if ui
            .checkbox(&mut coupled, "Coupled")
            .on_hover_text(
                "Coupled AMT model (both pairs, MODEL.md §4) or pair 1 alone (uncoupled, eq. 2)",
            )
            .changed()
        {
            command = Command::Assign {
                field: "Coupled".into(),
                assignments: vec![format!("coupled={coupled}")],
            };
        }
        let mut overlay = snap.overlay;
        if ui
            .checkbox(&mut overlay, "Overlay coupled + uncoupled")
            .on_hover_text("Run the coupled and the uncoupled model side by side on the same axes")
            .changed()
        {
            command = Command::Overlay(overlay);
        }
        for f in MAIN {
            command.keep(self.slider_row(ui, f, s, &c));
            if f.key == "speed" {
                speed_details(ui, s, &c);
            }
            if f.key == "mesh_damping" {
                ui.label(
                    RichText::new(format!("   c = {:.4} N s/m", s.params.mesh_damping)).small(),
                );
            }
        }
        ui.separator();
        egui::CollapsingHeader::new("Advanced")
            .default_open(false)
            .show(ui, |ui| {
                command.keep(self.advanced(ui, snap, &c));
            });
        command
    }

    fn preset_picker(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let mut command = Command::Nothing;
        let current = self
            .preset_choice
            .clone()
            .or_else(|| snap.preset.map(str::to_string))
            .unwrap_or_else(|| "custom".to_string());
        ComboBox::from_label("Preset")
            .selected_text(current)
            .width(170.0)
            .show_ui(ui, |ui| {
                for (name, _) in PRESETS {
                    if ui
                        .selectable_label(snap.preset == Some(*name), *name)
                        .clicked()
                    {
                        self.preset_choice = Some((*name).to_string());
                        command = Command::LoadPreset((*name).to_string());
                    }
                }
            });
        ui.horizontal(|ui| {
            for name in ["paper-fig3", "paper-fig4"] {
                if ui
                    .button(name)
                    .on_hover_text(format!("Load the preset {name} (the paper's figure)"))
                    .clicked()
                {
                    self.preset_choice = Some(name.to_string());
                    command = Command::LoadPreset(name.to_string());
                }
            }
        });
        command
    }

    fn advanced(&mut self, ui: &mut Ui, snap: &Snapshot<'_>, c: &Coefficients) -> Command {
        let s = snap.scenario;
        let mut command = Command::Nothing;
        for f in ADVANCED {
            command.keep(self.slider_row(ui, f, s, c));
        }
        let mut supports = s.params.supports;
        ComboBox::from_label("Supports")
            .selected_text(match supports {
                Supports::Elastic => "elastic",
                Supports::Rigid => "rigid",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut supports, Supports::Elastic, "elastic");
                ui.selectable_value(&mut supports, Supports::Rigid, "rigid");
            })
            .response
            .on_hover_text(key_doc("supports"));
        if supports != s.params.supports {
            let word = if supports == Supports::Rigid {
                "rigid"
            } else {
                "elastic"
            };
            command = Command::Assign {
                field: "Supports".into(),
                assignments: vec![format!("supports=\"{word}\"")],
            };
        }
        let mut form = s.params.coupling_form;
        ComboBox::from_label("Coupling form")
            .selected_text(match form {
                CouplingForm::Lagrange => "Lagrange",
                CouplingForm::Paper => "paper eq. 11",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut form, CouplingForm::Lagrange, "Lagrange");
                ui.selectable_value(&mut form, CouplingForm::Paper, "paper eq. 11");
            })
            .response
            .on_hover_text(key_doc("coupling_form"));
        if form != s.params.coupling_form {
            let word = if form == CouplingForm::Paper {
                "paper"
            } else {
                "lagrange"
            };
            command = Command::Assign {
                field: "Coupling form".into(),
                assignments: vec![format!("coupling_form=\"{word}\"")],
            };
        }

        ui.separator();
        let mut typed_alpha = s.params.alpha.is_some();
        if ui
            .checkbox(&mut typed_alpha, "Type α (instead of the shaft series)")
            .on_hover_text(
                "α: shaft coupling ratio y2 = α y1 (MODEL.md §5). Off: from the mode-superposition series with R terms.",
            )
            .changed()
        {
            let mut next = s.clone();
            next.params.alpha = typed_alpha.then_some(c.alpha);
            command = Command::Replace(Box::new(next));
        }
        if typed_alpha {
            command.keep(self.slider_row(ui, &ALPHA, s, c));
        } else {
            command.keep(self.slider_row(ui, &SERIES_TERMS, s, c));
            ui.label(RichText::new(format!("   α = {:.4} (series)", c.alpha)).small());
        }

        ui.separator();
        let has_own = s.params.pair2_mesh_stiffness.is_some()
            || s.params.pair2_stiffness_amplitude.is_some()
            || s.params.pair2_mesh_damping.is_some()
            || s.params.pair2_backlash.is_some()
            || s.params.pair2_transmission_error.is_some();
        let mut own = has_own || self.pair2_open;
        if ui
            .checkbox(&mut own, "Pair 2's own mesh values")
            .on_hover_text("Give the idle pair 2 its own k_m, k_a, c, b, e (default: pair 1's)")
            .changed()
        {
            self.pair2_open = own;
            if !own && has_own {
                let mut next = s.clone();
                let p = &mut next.params;
                p.pair2_mesh_stiffness = None;
                p.pair2_stiffness_amplitude = None;
                p.pair2_mesh_damping = None;
                p.pair2_backlash = None;
                p.pair2_transmission_error = None;
                command = Command::Replace(Box::new(next));
            }
        }
        if own {
            for f in PAIR2 {
                command.keep(self.slider_row(ui, f, s, c));
            }
        }

        ui.separator();
        ui.strong("Integration");
        let mut integrator = s.run.integrator;
        ComboBox::from_label("Integrator")
            .selected_text(match integrator {
                Integrator::Rk4 => "RK4 (fixed step)",
                Integrator::Dopri5 => "DOPRI5 (adaptive)",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut integrator, Integrator::Rk4, "RK4 (fixed step)");
                ui.selectable_value(&mut integrator, Integrator::Dopri5, "DOPRI5 (adaptive)");
            })
            .response
            .on_hover_text(key_doc("integrator"));
        if integrator != s.run.integrator {
            let word = if integrator == Integrator::Dopri5 {
                "dopri5"
            } else {
                "rk4"
            };
            command = Command::Assign {
                field: "Integrator".into(),
                assignments: vec![format!("integrator=\"{word}\"")],
            };
        }
        for f in RUN {
            command.keep(self.slider_row(ui, f, s, c));
        }
        let mut strobe = s.run.strobe;
        ComboBox::from_label("Strobe")
            .selected_text(match strobe {
                Strobe::Mesh => "mesh period",
                Strobe::Common => "common period",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut strobe, Strobe::Mesh, "mesh period");
                ui.selectable_value(&mut strobe, Strobe::Common, "common period");
            })
            .response
            .on_hover_text(key_doc("strobe"));
        if strobe != s.run.strobe {
            let word = if strobe == Strobe::Mesh {
                "mesh"
            } else {
                "common"
            };
            command = Command::Assign {
                field: "Strobe".into(),
                assignments: vec![format!("strobe=\"{word}\"")],
            };
        }
        let observables = snap
            .runs
            .first()
            .map(|r| r.info.observables.clone())
            .unwrap_or_default();
        let mut observable = s.run.observable.clone();
        ComboBox::from_label("Observable")
            .selected_text(observable.clone())
            .show_ui(ui, |ui| {
                for o in &observables {
                    ui.selectable_value(&mut observable, o.key.clone(), o.key.as_str());
                }
            })
            .response
            .on_hover_text(key_doc("observable"));
        if observable != s.run.observable {
            command = Command::Assign {
                field: "Observable".into(),
                assignments: vec![format!("observable=\"{observable}\"")],
            };
        }

        ui.separator();
        ui.strong("Worker");
        let mut unlimited = snap.pace.is_none();
        let mut pace = snap.pace.unwrap_or(crate::worker::DEFAULT_PACE);
        ui.horizontal(|ui| {
            let label = ui.label("Pace");
            let slider = ui
                .add_enabled(
                    !unlimited,
                    Slider::new(&mut pace, 10.0..=100_000.0)
                        .logarithmic(true)
                        .suffix(" periods/s"),
                )
                .labelled_by(label.id)
                .on_hover_text("Wall-clock pace of the live run, in mesh periods per second");
            if slider.changed() {
                command = Command::Pace(Some(pace));
            }
        });
        if ui.checkbox(&mut unlimited, "As fast as possible").changed() {
            command = Command::Pace((!unlimited).then_some(pace));
        }
        let mut continue_on_change = snap.continue_on_change;
        if ui
            .checkbox(&mut continue_on_change, "Changes continue from the current state")
            .on_hover_text(
                "On: a parameter change continues from where the gears are now (shows jumps and hysteresis). Off: every change restarts from the static equilibrium.",
            )
            .changed()
        {
            command = Command::ContinueOnChange(continue_on_change);
        }
        command
    }

    /// One control: label, slider, typed box, unit; with the tooltip on each.
    fn slider_row(&mut self, ui: &mut Ui, f: &Field, s: &Scenario, c: &Coefficients) -> Command {
        let mut command = Command::Nothing;
        let value = f.display_value(s, c);
        let tooltip = f.tooltip();
        let box_id = ui.make_persistent_id(("typed", f.key));
        ui.horizontal(|ui| {
            let label = ui.label(f.label).on_hover_text(&tooltip);
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.add_sized(
                    [36.0, 18.0],
                    egui::Label::new(RichText::new(f.unit).small()),
                );
                let text = self
                    .typed
                    .entry(f.key)
                    .or_insert_with(|| format_value(value));
                let editing = ui.memory(|m| m.has_focus(box_id));
                if !editing {
                    *text = format_value(value);
                }
                let response = ui
                    .add(TextEdit::singleline(text).id(box_id).desired_width(72.0))
                    .labelled_by(label.id)
                    .on_hover_text(&tooltip);
                if response.lost_focus() && *text != format_value(value) {
                    command = typed_command(f, text, s);
                }
                let mut slider_value = if value.is_finite() { value } else { f.range.0 };
                let mut slider = Slider::new(&mut slider_value, f.range.0..=f.range.1)
                    .show_value(false)
                    .clamping(SliderClamping::Never)
                    .logarithmic(f.logarithmic);
                if f.integer {
                    slider = slider.integer();
                }
                let available = (ui.available_width() - 4.0).max(60.0);
                ui.spacing_mut().slider_width = available;
                let response = ui.add(slider).labelled_by(label.id).on_hover_text(&tooltip);
                if response.changed() && slider_value != value {
                    command = Command::Assign {
                        field: f.label.to_string(),
                        assignments: vec![f.assignment(slider_value, s)],
                    };
                }
            });
        });
        command
    }
}

/// The command of a typed value: an assignment, or a message naming the field and range.
fn typed_command(f: &Field, text: &str, s: &Scenario) -> Command {
    let trimmed = text.trim();
    let assignment = match trimmed.parse::<f64>() {
        Ok(v) => f.assignment(v, s),
        // Not a number: pass the text on so the scenario check names the field and range.
        Err(_) => format!("{}={trimmed}", f.key),
    };
    Command::Assign {
        field: f.label.to_string(),
        assignments: vec![assignment],
    }
}

fn key_doc(key: &str) -> String {
    key_spec(key).map_or_else(String::new, |s| s.doc.to_string())
}

/// Ω's equivalents: input and output rpm, mesh frequency in Hz, the paper's ω (MODEL.md §6).
fn speed_details(ui: &mut Ui, s: &Scenario, c: &Coefficients) {
    let omega_mesh = c.speed * c.omega_n; // rad/s, ω_h1 = z1g ω_out = z1p ω_in
    let rpm = 60.0 / std::f64::consts::TAU;
    let input = omega_mesh / f64::from(s.params.teeth_1p) * rpm;
    let output_rad = omega_mesh / f64::from(s.params.teeth_1g);
    let hz = omega_mesh / std::f64::consts::TAU;
    ui.label(
        RichText::new(format!(
            "   in {input:.0} rpm · out {:.0} rpm · mesh {hz:.0} Hz · paper ω = {:.3}",
            output_rad * rpm,
            output_rad / 100.0
        ))
        .small(),
    )
    .on_hover_text(
        "Ω = ω_h1/ω_n; ω_h1 = z1p ω_in = z1g ω_out; the paper's ω = ω_out / 100 rad/s (MODEL.md §6)",
    );
}

/// Every key the controls edit (for the teaching panel's list).
#[must_use]
pub fn documented_keys() -> Vec<&'static crate::scenario::KeySpec> {
    let fields = all_fields();
    KEYS.iter()
        .filter(|k| {
            fields.iter().any(|f| f.key == k.key)
                || [
                    "coupled",
                    "supports",
                    "coupling_form",
                    "integrator",
                    "strobe",
                    "observable",
                ]
                .contains(&k.key)
        })
        .collect()
}
