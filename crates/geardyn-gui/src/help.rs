//! The help panel: keyboard shortcuts and how to use the window.

use egui::{RichText, Ui};

use super::HEADLESS_HINT;
use super::app::SHORTCUTS;

/// The help panel.
#[derive(Default)]
pub struct Help;

impl Help {
    /// Draws the panel's contents.
    pub fn ui(&mut self, ui: &mut Ui) {
        ui.heading("Keyboard shortcuts");
        egui::Grid::new("shortcuts").num_columns(2).show(ui, |ui| {
            for shortcut in SHORTCUTS {
                ui.label(RichText::new(shortcut.name).monospace().strong());
                ui.label(shortcut.action);
                ui.end_row();
            }
        });
        ui.add_space(8.0);
        ui.heading("Using the window");
        ui.label(format!(
            "Move a slider or type a value and press Enter: the run restarts at once. \
             Each panel has CSV, PNG and Maximize buttons. The bifurcation diagram is computed \
             in the background; click it to jump to that speed. Its frequency-response view \
             continues the periodic orbits (stable solid, unstable dashed); click an orbit to \
             run from it. For batch runs and figures, {HEADLESS_HINT}."
        ));
    }
}
