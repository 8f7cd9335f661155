//! Bifurcation diagram over Ω, computed in the background with a progress bar; a click on the
//! diagram jumps the live run to that speed.

use egui::Ui;
use egui_plot::{PlotPoint, VLine};

use crate::sweep::{Direction, Start, SweepSpec};

use super::raster::{RasterTextures, Style};
use super::shared::{Command, PanelId, Snapshot, axis_label, panel_header, run_color, value_unit};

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
#[derive(Default)]
pub struct Bifurcation {
    /// What the next sweep computes.
    pub settings: SweepSettings,
    points: Vec<Vec<PlotPoint>>,
    /// Number of points of the last drawing, to rebuild only on change.
    built_from: (usize, usize),
    textures: RasterTextures,
}

impl Bifurcation {
    /// Draws the panel.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Self {
            settings,
            points,
            built_from,
            textures,
        } = self;
        let mut command = panel_header(ui, "Bifurcation diagram", PanelId::Bifurcation);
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
                .selected_text(match settings.direction {
                    Direction::Up => "up",
                    Direction::Down => "down",
                    Direction::Both => "up and down",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut settings.direction, Direction::Up, "up");
                    ui.selectable_value(&mut settings.direction, Direction::Down, "down");
                    ui.selectable_value(&mut settings.direction, Direction::Both, "up and down");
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
            {
                command = Command::ComputeSweep(SweepSpec {
                    key: "speed".into(),
                    from: settings.from,
                    to: settings.to,
                    steps: settings.steps,
                    direction: settings.direction,
                    start: settings.start,
                });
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
        let response = super::shared::labelled_plot(
            "bifurcation",
            "Ω = ω_h1 / ω_n",
            format!("{} at strobes", axis_label(observable, unit)),
        )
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
        {
            command = Command::JumpToSpeed(point.x);
        }
        response
            .response
            .on_hover_text("Click to run the live view at that speed");
        command
    }
}
