//! The explorer window (egui): a thin client of the engine. The only module that depends on
//! egui, eframe, egui_plot and rfd.
//!
//! [`app::App`] owns the persisted [`app::Settings`], the [`crate::worker::Worker`] handle and
//! one struct per panel (`controls`, `time_history`, `phase`, `poincare`, `spectrum`,
//! `bifurcation`, `status`, `teaching`, `help`); each panel's `ui(&mut self, ui, &Snapshot)`
//! returns a [`Command`] that the app applies in one place.

pub mod app;
pub mod bifurcation;
pub mod controls;
pub mod dialog;
pub mod help;
pub mod perf;
pub mod phase;
pub mod poincare;
pub mod raster;
pub mod shared;
pub mod spectrum;
pub mod status;
pub mod teaching;
pub mod time_history;

use std::sync::Arc;

pub use app::{App, AppOptions, Settings};
pub use dialog::{FileDialog, FileFilter, RfdDialog};
pub use shared::{Command, PanelId, Snapshot};

use crate::cli::{Failure, GuiArgs};

/// The one-line hint given when there is no display.
pub const HEADLESS_HINT: &str = "use the headless commands: geardyn run | sweep | info | presets";

/// Opens the window (or, with `--screenshot`, opens it, runs `--frames` frames, saves the PNG
/// and exits).
///
/// # Errors
/// No display: a one-line message naming the headless commands (exit 2). An unknown preset.
pub fn launch(args: &GuiArgs) -> Result<(), Failure> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        return Err(Failure::Input(format!(
            "no display (neither DISPLAY nor WAYLAND_DISPLAY is set): {HEADLESS_HINT}"
        )));
    }
    if let Some(name) = &args.preset {
        crate::scenario::preset(name).map_err(|e| Failure::Input(e.to_string()))?;
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 820.0])
            .with_min_inner_size([800.0, 520.0])
            .with_title("geardyn: gear transmission explorer")
            .with_app_id("geardyn"),
        renderer: eframe::Renderer::Glow,
        persist_window: args.screenshot.is_none(),
        // egui's dithering (noise against banding in gradients, which geardyn does not draw)
        // is per-pixel shader work: about 4 ms a frame on Mesa's llvmpipe.
        dithering: false,
        ..Default::default()
    };
    let outcome = Arc::new(std::sync::Mutex::new(None::<String>));
    let app_options = AppOptions {
        preset: args.preset.clone(),
        screenshot: args.screenshot.clone(),
        frames: args.frames,
        outcome: outcome.clone(),
        ..AppOptions::default()
    };
    eframe::run_native(
        "geardyn",
        options,
        Box::new(move |cc| Ok(Box::new(App::with_options(cc, app_options)))),
    )
    .map_err(|e| Failure::Input(format!("no display ({e}): {HEADLESS_HINT}")))?;
    let failure = outcome.lock().ok().and_then(|mut o| o.take());
    match failure {
        Some(message) => Err(Failure::Other(anyhow::anyhow!(message))),
        None => Ok(()),
    }
}
