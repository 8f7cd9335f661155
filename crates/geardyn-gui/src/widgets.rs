//! Small widgets the panels share.

use crate::command::Command;

/// A row of buttons, each with its hover text and the command a click gives.
pub fn buttons<const K: usize>(ui: &mut egui::Ui, row: [(&str, &str, Command); K]) -> Command {
    let mut command = Command::Nothing;
    for (label, hint, clicked) in row {
        if ui.button(label).on_hover_text(hint).clicked() {
            command = clicked;
        }
    }
    command
}

/// A combo box of the words of a [`geardyn::schema::Choice`], showing their labels.
pub fn choice_combo<T: geardyn::schema::Choice + PartialEq + Copy>(
    ui: &mut egui::Ui,
    salt: &str,
    value: &mut T,
    hint: &str,
) {
    egui::ComboBox::from_id_salt(salt)
        .selected_text(value.label())
        .show_ui(ui, |ui| {
            for choice in T::VARIANTS {
                ui.selectable_value(value, *choice, choice.label());
            }
        })
        .response
        .on_hover_text(hint);
}
