//! Bifurcation diagram over Ω, computed in the background with a progress bar; a click on the
//! diagram jumps the live run to that speed.

use egui::Ui;
use egui_plot::{PlotPoint, VLine};

use crate::export;
use crate::model::observables::Dimension;
use crate::scenario::Key;
use crate::schema::{Choice, Value};
use crate::sweep::{Direction, Start, SweepSpec};
use crate::ui::raster::{RasterTextures, Style};
use crate::ui::shared::{Command, Snapshot, axis_label, run_color, value_unit};

use super::{CsvFile, Panel, PanelId};

/// What the next sweep computes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct SweepSettings {
    /// First Ω.
    pub from: f64,
    /// Last Ω.
    pub to: f64,
    /// Number of values.
    pub steps: usize,
    /// Transient mesh periods per value.
    pub transient: u32,
    /// Recorded mesh periods per value.
    pub record: u32,
    /// Direction.
    pub direction: Direction,
    /// Continuation or equilibrium start.
    pub start: Start,
}

impl SweepSettings {
    /// The sweep of Ω these settings describe.
    #[must_use]
    pub fn spec(&self) -> Option<SweepSpec> {
        Some(SweepSpec {
            key: Key::named("speed").ok()?,
            from: self.from,
            to: self.to,
            steps: self.steps,
            direction: self.direction,
            start: self.start,
        })
    }
}

impl Default for SweepSettings {
    fn default() -> Self {
        Self {
            from: 0.2,
            to: 1.6,
            steps: 120,
            transient: 200,
            record: 64,
            direction: Direction::Up,
            start: Start::Continuation,
        }
    }
}

/// The bifurcation panel.
pub struct Bifurcation {
    /// What the next sweep computes.
    pub settings: SweepSettings,
    points: Vec<Vec<PlotPoint>>,
    /// Number of points of the last drawing, to rebuild only on change.
    built_from: (usize, usize),
    textures: RasterTextures,
}

impl Bifurcation {
    /// The panel, with `settings` for its next sweep.
    #[must_use]
    pub fn new(settings: SweepSettings) -> Self {
        Self {
            settings,
            points: Vec::new(),
            built_from: (0, 0),
            textures: RasterTextures::default(),
        }
    }
}

impl Panel for Bifurcation {
    fn id(&self) -> PanelId {
        PanelId::Bifurcation
    }

    fn title(&self) -> &'static str {
        "Bifurcation diagram"
    }

    /// The last finished sweep (the engine's sweep CSV).
    fn csv(&self, snap: &Snapshot<'_>) -> Vec<CsvFile> {
        let sweep = snap.sweep;
        let Some(first) = snap.runs.first().filter(|_| !sweep.points.is_empty()) else {
            return Vec::new();
        };
        let Some(key) = sweep.key else {
            return Vec::new();
        };
        let info = &first.info;
        let scales = info.scales();
        let Some(index) = info.observable_index(&sweep.observable) else {
            return Vec::new();
        };
        let unit = value_unit(&scales, info.observables[index].quantity, snap.units);
        let length = scales.unit(Dimension::Length, snap.units);
        vec![(
            String::new(),
            export::sweep_csv(key.name(), &sweep.observable, &sweep.points, unit, length),
        )]
    }

    fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Self {
            settings,
            points,
            built_from,
            textures,
        } = self;
        let mut command = Command::Nothing;
        ui.horizontal_wrapped(|ui| {
            let label = ui.label("Ω from");
            ui.add(
                egui::DragValue::new(&mut settings.from)
                    .range(0.001..=50.0)
                    .speed(0.01),
            )
            .labelled_by(label.id);
            let label = ui.label("to");
            ui.add(egui::DragValue::new(&mut settings.to).range(0.001..=50.0).speed(0.01))
                .labelled_by(label.id);
            let label = ui.label("values");
            ui.add(egui::DragValue::new(&mut settings.steps).range(2..=2000))
                .labelled_by(label.id);
            let label = ui.label("transient");
            ui.add(egui::DragValue::new(&mut settings.transient).range(0..=100_000))
                .labelled_by(label.id)
                .on_hover_text("Mesh periods discarded at each value");
            let label = ui.label("record");
            ui.add(egui::DragValue::new(&mut settings.record).range(1..=100_000))
                .labelled_by(label.id)
                .on_hover_text("Mesh periods recorded at each value");
            egui::ComboBox::from_label("sweep")
                .selected_text(settings.direction.label())
                .show_ui(ui, |ui| {
                    for direction in Direction::VARIANTS {
                        ui.selectable_value(&mut settings.direction, *direction, direction.label());
                    }
                });
            let mut continuation = settings.start == Start::Continuation;
            if ui
                .checkbox(&mut continuation, "continuation")
                .on_hover_text(
                    "Each value starts from the previous one's end state (shows jumps and hysteresis); off: each from the equilibrium, in parallel",
                )
                .changed()
            {
                settings.start = if continuation {
                    Start::Continuation
                } else {
                    Start::Equilibrium
                };
            }
            if snap.sweep.running {
                if ui.button("Cancel").clicked() {
                    command = Command::CancelSweep;
                }
            } else if ui
                .button("Compute")
                .on_hover_text("Compute the bifurcation diagram in the background")
                .clicked()
                && let Some(spec) = settings.spec()
            {
                command = Command::ComputeSweep(spec);
            }
        });
        if snap.sweep.running {
            ui.add(
                egui::ProgressBar::new(snap.sweep.fraction as f32)
                    .show_percentage()
                    .desired_height(12.0),
            );
        }
        if let Some(error) = &snap.sweep.error {
            ui.colored_label(ui.visuals().error_fg_color, error);
        }
        let observable = if snap.sweep.observable.is_empty() {
            &snap.scenario.run.observable
        } else {
            &snap.sweep.observable
        };
        let (factor, unit) = snap
            .runs
            .first()
            .and_then(|r| {
                r.info.observable_index(observable).map(|i| {
                    value_unit(&r.info.scales(), r.info.observables[i].quantity, snap.units)
                })
            })
            .unwrap_or((1.0, "b_c"));
        let key = (snap.sweep.points.len(), snap.sweep.points.as_ptr() as usize);
        if *built_from != key {
            *built_from = key;
            points.clear();
            for downward in [false, true] {
                points.push(
                    snap.sweep
                        .points
                        .iter()
                        .filter(|p| p.downward == downward)
                        .flat_map(|p| {
                            p.poincare
                                .iter()
                                .map(move |v| PlotPoint::new(p.value, v * factor))
                        })
                        .collect(),
                );
            }
        }
        let speed = snap.runs.first().map(|r| r.info.coefficients.speed);
        let radius = 1.0 * snap.line_scale;
        let points = &*points;
        let response = crate::ui::shared::labelled_plot(
            "bifurcation",
            "Ω = ω_h1 / ω_n",
            format!("{} at strobes", axis_label(observable, unit)),
        )
        // Before the first sweep the axis shows the range it will cover.
        .include_x(settings.from)
        .include_x(settings.to)
        .show(ui, |plot_ui| {
            let series = points
                .iter()
                .zip(["sweep up", "sweep down"])
                .enumerate()
                .filter(|(_, (series, _))| !series.is_empty())
                .map(|(k, (series, name))| (name.to_string(), run_color(k), series.as_slice()));
            textures.show(plot_ui, series, Style::Markers(radius));
            if let Some(speed) = speed {
                plot_ui.vline(
                    VLine::new("live Ω", speed)
                        .color(egui::Color32::RED)
                        .width(1.0),
                );
            }
            if plot_ui.response().clicked() {
                plot_ui.pointer_coordinate()
            } else {
                None
            }
        });
        if let Some(point) = response.inner
            && point.x > 0.0
            && let Ok(speed) = Key::named("speed")
        {
            command = Command::Set {
                label: "Speed Ω",
                changes: vec![(speed, Value::Real(point.x))],
            };
        }
        response
            .response
            .on_hover_text("Click to run the live view at that speed");
        command
    }
}
