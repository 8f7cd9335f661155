//! The help panel: keyboard shortcuts and how to use the window.

use egui::{RichText, Ui};

/// The keyboard shortcuts, as (key, action).
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Space", "pause / resume the live run"),
    ("R", "reset: restart from the static equilibrium"),
    ("S", "save a screenshot of the window (PNG)"),
    (
        "P",
        "presentation mode (large fonts, thick lines, light theme)",
    ),
    ("T", "teaching panel (equations and parameters)"),
    ("F1 or H", "this help"),
];

/// The help panel.
#[derive(Default)]
pub struct Help;

impl Help {
    /// Draws the panel's contents.
    pub fn ui(&mut self, ui: &mut Ui) {
        ui.heading("Keyboard shortcuts");
        egui::Grid::new("shortcuts").num_columns(2).show(ui, |ui| {
            for (key, action) in SHORTCUTS {
                ui.label(RichText::new(*key).monospace().strong());
                ui.label(*action);
                ui.end_row();
            }
        });
        ui.add_space(8.0);
        ui.heading("Using the window");
        ui.label(
            "Move a slider or type a value and press Enter: the run restarts at once. \
             Each panel has CSV and PNG buttons. The bifurcation diagram is computed in the \
             background; click it to jump to that speed. Headless: geardyn run | sweep | info | presets.",
        );
    }
}
