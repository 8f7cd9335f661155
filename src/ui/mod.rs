//! The explorer window (egui). The only module that depends on egui.

use crate::cli::{Failure, GuiArgs};

/// Opens the window.
///
/// # Errors
/// No display: a one-line message naming the headless commands (exit 2).
pub fn launch(_args: &GuiArgs) -> Result<(), Failure> {
    Err(Failure::Input(
        "the explorer window is not available in this build; use the headless commands: geardyn run | sweep | info | presets".into(),
    ))
}
