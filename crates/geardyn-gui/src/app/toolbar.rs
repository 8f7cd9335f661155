//! The toolbar and the keyboard shortcuts (window settings, not scenario keys).

use geardyn::model::{Coefficients, UnitSystem};
use geardyn::scenario::Scenario;

use super::Settings;
use crate::command::Command;

/// A keyboard shortcut: its keys, how the help names them, what it does, and its command in
/// the current settings (`None`: nothing to do now).
pub struct Shortcut {
    /// The keys that trigger it.
    pub keys: &'static [egui::Key],
    /// The keys as the help names them.
    pub name: &'static str,
    /// What it does, in the help's words.
    pub action: &'static str,
    command: fn(&Settings) -> Option<Command>,
}

/// Every keyboard shortcut (the help panel lists them from here).
pub const SHORTCUTS: &[Shortcut] = &[
    Shortcut {
        keys: &[egui::Key::Space],
        name: "Space",
        action: "pause / resume the live run",
        command: |_| Some(Command::TogglePause),
    },
    Shortcut {
        keys: &[egui::Key::R],
        name: "R",
        action: "reset: restart from the static equilibrium",
        command: |_| Some(Command::Reset),
    },
    Shortcut {
        keys: &[egui::Key::S],
        name: "S",
        action: "save a screenshot of the window (PNG)",
        command: |_| Some(Command::ScreenshotWindow),
    },
    Shortcut {
        keys: &[egui::Key::P],
        name: "P",
        action: "presentation mode (large fonts, thick lines, light theme)",
        command: |s| Some(Command::Presentation(!s.presentation)),
    },
    Shortcut {
        keys: &[egui::Key::T],
        name: "T",
        action: "teaching panel (equations and parameters)",
        command: |s| Some(Command::ShowTeaching(!s.show_teaching)),
    },
    Shortcut {
        keys: &[egui::Key::F1, egui::Key::H],
        name: "F1 or H",
        action: "this help",
        command: |s| Some(Command::ShowHelp(!s.show_help)),
    },
    Shortcut {
        keys: &[egui::Key::Escape],
        name: "Esc",
        action: "every panel again after a panel's Maximize",
        command: |s| s.maximized.map(|_| Command::Maximize(None)),
    },
];

/// The commands of the shortcut keys pressed this frame (none while a text box has focus).
pub fn shortcuts(ctx: &egui::Context, s: &Settings) -> Vec<Command> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    SHORTCUTS
        .iter()
        .filter(|shortcut| ctx.input(|i| shortcut.keys.iter().any(|key| i.key_pressed(*key))))
        .filter_map(|shortcut| (shortcut.command)(s))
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
                "Studies",
                "Show the studies row: the bifurcation diagram and the regime map / basins",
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
        ui.separator();
        ui.menu_button("Lessons", |ui| {
            for (name, title) in geardyn::lessons::shipped_titles() {
                if ui.button(title).clicked() {
                    command = Command::OpenLesson((*name).to_string());
                }
            }
            ui.separator();
            if ui
                .button("Open a lesson file…")
                .on_hover_text(
                    "A lesson of your own: a TOML file of steps (see lessons/ for the format)",
                )
                .clicked()
            {
                command = Command::OpenLessonFile;
            }
        });
    });
    command
}
