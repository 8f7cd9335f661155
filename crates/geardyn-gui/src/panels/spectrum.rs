//! Amplitude spectrum (FFT) of the analysed observable over the newest samples, with the mesh
//! frequencies marked.

use egui::Ui;
use egui_plot::{PlotPoint, VLine};
use serde::{Deserialize, Serialize};

use crate::command::{Command, Commands};
use crate::plot::{Survey, axis_label, value_unit};
use crate::views::Snapshot;
use geardyn::analysis::{ROUND_OFF_FLOOR, Spectrum, Window};
use geardyn::export;

use super::{FigureView, Panel, PanelId, RunTable, figure, per_run_tables};
use geardyn_figure::kinds::{Kind, Plot};

/// The legend entries of the mesh frequencies' lines.
const MESH_1: &str = "Ω (mesh 1)";
const MESH_2: &str = "ρΩ (mesh 2)";

/// Samples the live spectrum uses (the newest, a power of two).
pub const SPECTRUM_SAMPLES: usize = 1 << 14;

/// What the spectrum panel shows (kept between launches).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct View {
    /// Logarithmic amplitude axis (log10).
    pub log_amplitude: bool,
    /// Highest frequency shown, in mesh orders of pair 1.
    pub max_order: f64,
}

impl Default for View {
    fn default() -> Self {
        Self {
            log_amplitude: true,
            max_order: 4.0,
        }
    }
}

/// The spectrum panel.
pub struct SpectrumPanel {
    /// What it shows.
    pub view: View,
    lines: Vec<Vec<PlotPoint>>,
}

impl SpectrumPanel {
    /// The panel showing `view`.
    #[must_use]
    pub fn new(view: View) -> Self {
        Self {
            view,
            lines: Vec::new(),
        }
    }
}

impl Panel for SpectrumPanel {
    fn id(&self) -> PanelId {
        PanelId::Spectrum
    }

    fn plot_id(&self) -> egui::Id {
        plot_id()
    }

    /// The amplitude on a log axis where the panel shows log10 of it.
    fn figure(&self, snap: &Snapshot<'_>, view: &FigureView) -> Option<geardyn_figure::Figure> {
        let log = self.view.log_amplitude;
        let plot = Plot {
            log_y: Some(log),
            y_range: view.y.map(|(a, b)| {
                if log {
                    (10_f64.powf(a), 10_f64.powf(b))
                } else {
                    (a, b)
                }
            }),
            ..view.plot(Kind::Spectrum)
        };
        figure::run_panel(plot, self.tables(snap), snap, view, "spectrum")
    }

    /// The live spectrum of the observable (the engine's `spectrum.csv` of each run).
    fn tables(&self, snap: &Snapshot<'_>) -> Vec<RunTable> {
        per_run_tables(snap, |k| {
            let (run, spectrum) = (&snap.runs[k], snap.spectra.get(k)?);
            let observable = run.info.observable_index(snap.scenario.run.observable)?;
            let columns = run.info.columns(snap.units);
            let speed = run.info.coefficients.speed;
            (!spectrum.frequency.is_empty())
                .then(|| export::spectrum(&columns, observable, spectrum, speed))
        })
    }

    fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Commands {
        Commands::from(self.body(ui, snap))
    }
}

impl SpectrumPanel {
    /// The body's one command.
    fn body(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Self {
            view: View {
                log_amplitude,
                max_order,
            },
            lines,
        } = self;
        let command = Command::Nothing;
        ui.horizontal(|ui| {
            ui.checkbox(log_amplitude, "log")
                .on_hover_text("log10 of the amplitude");
            ui.add(
                egui::Slider::new(max_order, 0.5..=32.0)
                    .logarithmic(true)
                    .text("× Ω max"),
            )
            .on_hover_text("Highest frequency shown, in multiples of pair 1's mesh frequency Ω");
        });
        let Some(first) = snap.runs.first() else {
            return command;
        };
        let key = snap.scenario.run.observable;
        let scales = first.info.scales();
        let speed = first.info.coefficients.speed;
        let (frequency_factor, frequency_label) = match snap.units {
            geardyn::model::UnitSystem::Dimensionless => (1.0, "ω / ω_n".to_string()),
            geardyn::model::UnitSystem::Physical => {
                (scales.omega_n / std::f64::consts::TAU, "f [Hz]".to_string())
            }
        };
        let unit = first
            .info
            .observable_index(key)
            .map(|i| value_unit(&scales, first.info.observables[i].quantity, snap.units).1)
            .unwrap_or("-");
        if let Some(spectrum) = snap.spectra.first().filter(|s| s.frequency.len() > 1) {
            let (line, in_full) = describe(spectrum, frequency_factor, snap.units, *log_amplitude);
            ui.add(egui::Label::new(line).truncate())
                .on_hover_text(format!(
                    "{in_full}.\n\nA periodic response is transformed over whole periods with no \
                 window, so each line is one bin wide; anything else over the record with the \
                 scenario's window (the `window` key) against leakage."
                ));
        }
        lines.clear();
        let limit = *max_order * speed;
        for (run, spectrum) in snap.runs.iter().zip(snap.spectra) {
            let factor = run.info.observable_index(key).map_or(1.0, |i| {
                value_unit(&scales, run.info.observables[i].quantity, snap.units).0
            });
            let floor = ROUND_OFF_FLOOR
                * spectrum
                    .amplitude
                    .iter()
                    .skip(1)
                    .fold(0.0, |a: f64, b| a.max(*b))
                * factor;
            lines.push(
                spectrum
                    .frequency
                    .iter()
                    .zip(&spectrum.amplitude)
                    .skip(1)
                    .take_while(|(w, _)| **w <= limit)
                    .map(|(w, a)| {
                        let a = a * factor;
                        let y = if *log_amplitude {
                            a.max(floor).max(f64::MIN_POSITIVE).log10()
                        } else {
                            a
                        };
                        PlotPoint::new(w * frequency_factor, y)
                    })
                    .collect(),
            );
        }
        let y_label = if *log_amplitude {
            format!("log10 {}", axis_label(key, unit))
        } else {
            axis_label(key, unit)
        };
        let width = 1.2 * snap.line_scale;
        let lines = &*lines;
        let coupled = first.info.coefficients.meshes.len() > 1;
        let rho = first.info.coefficients.rho;
        let id = plot_id();
        let plot = crate::plot::labelled_plot("spectrum", frequency_label, y_label).id(id);
        // Its legend names the mesh lines (and the runs, if more than one), where it fits
        // (not in a narrow cell), in the corner where it covers the least of the spectrum.
        let mut entries = vec![MESH_1.to_string()];
        if coupled || snap.overlay {
            entries.push(MESH_2.to_string());
        }
        entries.extend(crate::plot::run_entries(snap.runs));
        let survey = Survey::of(ui, id, &entries, lines.iter().flatten().copied());
        let plot = crate::plot::with_legend(plot, ui.ctx(), &survey);
        plot.show(ui, |plot_ui| {
            plot_ui.vline(
                VLine::new(MESH_1, speed * frequency_factor)
                    .color(egui::Color32::GRAY)
                    .width(0.8),
            );
            if coupled || snap.overlay {
                plot_ui.vline(
                    VLine::new(MESH_2, rho * speed * frequency_factor)
                        .color(egui::Color32::DARK_GRAY)
                        .width(0.8),
                );
            }
            crate::plot::run_lines(plot_ui, lines, snap.runs, width);
        });
        command
    }
}

/// The spectrum's bin width, its window and, on a log axis, its floor, as the panel's line
/// ("bin 4.77 Hz · whole periods · floor 1e-12": short enough for the panel at 1280 × 820)
/// and in full for its tooltip.
fn describe(
    spectrum: &Spectrum,
    frequency_factor: f64,
    units: geardyn::model::UnitSystem,
    log: bool,
) -> (String, String) {
    let bin = crate::plot::significant(spectrum.resolution() * frequency_factor, 3);
    let bin = match units {
        geardyn::model::UnitSystem::Physical => format!("{bin} Hz"),
        geardyn::model::UnitSystem::Dimensionless => format!("Δω = {bin} ω_n"),
    };
    let (window, in_full) = match spectrum.window {
        Window::Rectangular => (
            "whole periods".to_string(),
            "over whole periods, no window".to_string(),
        ),
        other => {
            let name = geardyn::schema::Choice::label(other);
            (name.to_string(), format!("{name} window"))
        }
    };
    let (floor, floor_in_full) = if log {
        (
            " · floor 1e-12",
            " · amplitudes below 1e-12 × the largest are round-off, drawn at that floor",
        )
    } else {
        ("", "")
    };
    (
        format!("bin {bin} · {window}{floor}"),
        format!("bin {bin} · {in_full}{floor_in_full}"),
    )
}

/// The plot's id (one per window): its memory holds where it was drawn.
fn plot_id() -> egui::Id {
    egui::Id::unique("spectrum")
}
