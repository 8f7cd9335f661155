//! The toolbar and the keyboard shortcuts (window settings, not scenario keys).

use crate::model::{Coefficients, UnitSystem};
use crate::scenario::Scenario;

use super::super::shared::Command;
use super::Settings;

/// The commands of the shortcut keys pressed this frame (none while a text box has focus).
pub fn shortcuts(ctx: &egui::Context, s: &Settings) -> Vec<Command> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    let table = [
        (egui::Key::Space, Command::TogglePause),
        (egui::Key::R, Command::Reset),
        (egui::Key::S, Command::ScreenshotWindow),
        (egui::Key::P, Command::Presentation(!s.presentation)),
        (egui::Key::T, Command::ShowTeaching(!s.show_teaching)),
        (egui::Key::F1, Command::ShowHelp(!s.show_help)),
        (egui::Key::H, Command::ShowHelp(!s.show_help)),
    ];
    table
        .into_iter()
        .filter(|(key, _)| ctx.input(|i| i.key_pressed(*key)))
        .map(|(_, c)| c)
        .collect()
}

/// The toolbar: the model, units, presentation, teaching, help, bifurcation, screenshot.
pub fn toolbar(ui: &mut egui::Ui, settings: &Settings, scenario: &Scenario) -> Command {
    let mut command = Command::Nothing;
    ui.horizontal(|ui| {
        ui.strong("geardyn");
        ui.label(egui::RichText::new(Coefficients::new(&scenario.params).model.describe()).weak());
        ui.separator();
        let mut units = settings.units;
        ui.selectable_value(&mut units, UnitSystem::Physical, "physical units")
            .on_hover_text("µm, m/s, N, ms, Hz");
        ui.selectable_value(&mut units, UnitSystem::Dimensionless, "dimensionless")
            .on_hover_text("τ = ω_n t, lengths in b_c, forces in k_m b_c (docs/model.md §2)");
        if units != settings.units {
            command = Command::Units(units);
        }
        ui.separator();
        let toggles = [
            (
                settings.presentation,
                "Presentation",
                "Large fonts, thick lines, light theme (P)",
                Command::Presentation as fn(bool) -> Command,
            ),
            (
                settings.show_teaching,
                "Teaching",
                "The model's equations and parameters (T)",
                Command::ShowTeaching,
            ),
            (
                settings.show_help,
                "Help",
                "Shortcuts (F1)",
                Command::ShowHelp,
            ),
            (
                settings.show_bifurcation,
                "Bifurcation",
                "Show the bifurcation diagram",
                Command::ShowBifurcation,
            ),
        ];
        for (mut on, label, hint, make) in toggles {
            if ui
                .toggle_value(&mut on, label)
                .on_hover_text(hint)
                .changed()
            {
                command = make(on);
            }
        }
        if ui
            .button("Screenshot")
            .on_hover_text("Save a PNG of the window (S)")
            .clicked()
        {
            command = Command::ScreenshotWindow;
        }
    });
    command
}
