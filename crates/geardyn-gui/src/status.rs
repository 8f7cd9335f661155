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

/// One run's status as text: "period-1 · λ = −0.012 ± 0.003 · mesh 1: no impact · p-p 3.2 µm".
#[must_use]
pub fn status_text(run: &crate::worker::RunHistory, units: geardyn::model::UnitSystem) -> String {
    if let Some(message) = &run.diverged {
        return format!("diverged: {message}");
    }
    let Some(status) = &run.status else {
        let progress = run.progress;
        return format!(
            "analysing: {} {:.0} %",
            progress.stage.name(),
            100.0 * progress.fraction
        );
    };
    let mut parts = vec![status.classification.label()];
    if let Some((lambda, error)) = status.lyapunov_per_period {
        parts.push(format!(
            "λ = {lambda:+.4} ± {error:.4} {}",
            geardyn::export::lyapunov_unit(status.strobe_meshes)
        ));
    }
    for (i, regime) in status.contact.iter().enumerate() {
        parts.push(format!("mesh {}: {}", i + 1, regime.label()));
    }
    let scales = run.info.scales();
    if let Some(i) = run.info.observable_index(status.observable) {
        let (factor, unit) = value_unit(&scales, run.info.observables[i].quantity, units);
        let unit = if unit == "um" { "µm" } else { unit };
        parts.push(format!(
            "{} p-p {} {unit}",
            status.observable,
            significant(status.amplitude * factor, 4)
        ));
    }
    parts.join(" · ")
}

/// `value` with `digits` significant digits (no exponent: amplitudes stay readable).
fn significant(value: f64, digits: i32) -> String {
    let magnitude = if value == 0.0 || !value.is_finite() {
        0
    } else {
        value.abs().log10().floor() as i32
    };
    let decimals = (digits - 1 - magnitude).clamp(0, 12) as usize;
    format!("{value:.decimals$}")
}

impl StatusStrip {
    /// Draws the strip.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let mut command = Command::Nothing;
        ui.horizontal_wrapped(|ui| {
            let pause = if snap.paused { "Resume" } else { "Pause" };
            command = buttons(
                ui,
                [
                    (pause, "Pause or resume (space)", Command::TogglePause),
                    ("Reset", "Restart from the static equilibrium (r)", Command::Reset),
                    (
                        "Continue",
                        "Restart from the current state with the current parameters",
                        Command::ContinueNow,
                    ),
                ],
            );
            ui.separator();
            for (k, run) in snap.runs.iter().enumerate() {
                let color = match run.status.as_ref().map(|s| s.classification) {
                    Some(Classification::Chaotic) => egui::Color32::from_rgb(200, 40, 40),
                    Some(Classification::Diverged) => ui.visuals().error_fg_color,
                    _ => ui.visuals().text_color(),
                };
                ui.label(RichText::new(format!("{}:", run.info.label)).color(run_color(k)));
                ui.label(RichText::new(status_text(run, snap.units)).color(color))
                    .on_hover_text(
                        run.status
                            .as_ref()
                            .map(|s| {
                                format!(
                                    "analysis of the streamed run (transient, record, Lyapunov) done after {:.2} s{}",
                                    s.elapsed.as_secs_f64(),
                                    s.warnings.iter().map(|w| format!("\nwarning: {w}")).collect::<String>()
                                )
                            })
                            .unwrap_or_default(),
                    );
                ui.separator();
            }
        });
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
