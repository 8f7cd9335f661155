//! The status strip: per run the classification, λ and its error, the contact regime of each
//! mesh and the amplitude of the observable; then the newest message.

use egui::{RichText, Ui};

use geardyn::analysis::Classification;

use crate::command::Command;
use crate::plot::{run_color, value_unit};
use crate::views::Snapshot;
use crate::widgets::buttons;

/// The status strip.
#[derive(Default)]
pub struct StatusStrip;

/// One run's status as phrases: "period-1", "λ = -0.0120 ± 0.0031 per strobe period (1 mesh
/// period)", "mesh 1: no impact", the 0–1 test ([`zero_one_line`]), the whole spectrum when
/// the scenario asks for it ([`spectrum_line`], a phrase a clause), "y1g p-p 3.2 µm" (λ worded as everywhere: [`lyapunov_words`]). The
/// strip wraps between phrases, never inside one.
///
/// [`spectrum_line`]: geardyn::export::spectrum_line
/// [`zero_one_line`]: geardyn::export::zero_one_line
///
/// [`lyapunov_words`]: geardyn::export::lyapunov_words
#[must_use]
pub fn status_phrases(
    run: &crate::worker::RunHistory,
    units: geardyn::model::UnitSystem,
) -> Vec<String> {
    if let Some(message) = &run.diverged {
        return vec![format!("diverged: {message}")];
    }
    let Some(status) = &run.status else {
        let progress = run.progress;
        return vec![format!(
            "analysing: {} {:.0} %",
            progress.stage.name(),
            100.0 * progress.fraction
        )];
    };
    let mut parts = vec![status.classification.label()];
    if let Some((lambda, error)) = status.lyapunov_per_period {
        let floating = geardyn::export::floating_mesh(status.contact.iter().copied());
        parts.push(geardyn::export::lyapunov_words(
            lambda,
            error,
            status.strobe_meshes,
            floating,
        ));
    }
    for (i, regime) in status.contact.iter().enumerate() {
        parts.push(format!("mesh {}: {}", i + 1, regime.label()));
    }
    if let Some(test) = &status.zero_one {
        parts.push(geardyn::export::zero_one_line(test, status.classification));
    }
    if run.info.scenario.run.lyapunov_spectrum {
        match &run.spectrum {
            None => parts.push("Lyapunov spectrum: computing".to_string()),
            // The line's clauses are phrases of their own, so the strip wraps between them.
            Some(Ok(spectrum)) => parts.extend(
                geardyn::export::spectrum_line(spectrum, status.strobe_meshes)
                    .split("; ")
                    .map(str::to_string),
            ),
            Some(Err(message)) => parts.push(format!("Lyapunov spectrum: {message}")),
        }
    }
    let scales = run.info.scales();
    if let Some(i) = run.info.observable_index(status.observable) {
        let (factor, unit) = value_unit(&scales, run.info.observables[i].quantity, units);
        let unit = if unit == "um" { "µm" } else { unit };
        parts.push(format!(
            "{} p-p {} {unit}",
            status.observable,
            crate::plot::significant(status.amplitude * factor, 4)
        ));
    }
    parts
}

impl StatusStrip {
    /// Draws the strip: the run's buttons, then each run's status, one model per line when
    /// two are overlaid, wrapping between phrases where a line does not fit.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let mut command = Command::Nothing;
        let overlaid = snap.runs.len() > 1;
        ui.horizontal_wrapped(|ui| {
            let pause = if snap.paused { "Resume" } else { "Pause" };
            command = buttons(
                ui,
                [
                    (pause, "Pause or resume (space)", Command::TogglePause),
                    (
                        "Reset",
                        "Restart from the static equilibrium (r)",
                        Command::Reset,
                    ),
                    (
                        "Continue",
                        "Restart from the current state with the current parameters",
                        Command::ContinueNow,
                    ),
                ],
            );
            if !overlaid {
                ui.separator();
                if let Some(run) = snap.runs.first() {
                    run_status(ui, snap, 0, run);
                }
            }
        });
        if overlaid {
            for (k, run) in snap.runs.iter().enumerate() {
                ui.horizontal_wrapped(|ui| run_status(ui, snap, k, run));
            }
        }
        if let Some(message) = snap.messages.last() {
            let color = if message.error {
                ui.visuals().error_fg_color
            } else {
                ui.visuals().weak_text_color()
            };
            ui.label(RichText::new(&message.text).color(color));
        }
        command
    }
}

/// Run `k`'s name and status phrases, each phrase whole (it moves to the next line rather than
/// break), its analysis time on hover.
fn run_status(ui: &mut Ui, snap: &Snapshot<'_>, k: usize, run: &crate::worker::RunHistory) {
    let color = match run.status.as_ref().map(|s| s.classification) {
        Some(Classification::Chaotic) => egui::Color32::from_rgb(200, 40, 40),
        Some(Classification::Diverged) => ui.visuals().error_fg_color,
        _ => ui.visuals().text_color(),
    };
    let hover = run
        .status
        .as_ref()
        .map(|s| {
            format!(
                "analysis of the streamed run (transient, record, Lyapunov) done after {:.2} s{}",
                s.elapsed.as_secs_f64(),
                s.warnings
                    .iter()
                    .map(|w| format!("\nwarning: {w}"))
                    .collect::<String>()
            )
        })
        .unwrap_or_default();
    ui.label(RichText::new(format!("{}:", run.info.label)).color(run_color(k)));
    let phrases = status_phrases(run, snap.units);
    let last = phrases.len().saturating_sub(1);
    for (i, phrase) in phrases.into_iter().enumerate() {
        let text = if i < last {
            format!("{phrase} ·")
        } else {
            phrase
        };
        ui.add(egui::Label::new(RichText::new(text).color(color)).extend())
            .on_hover_text(&hover);
    }
}
