//! The explorer window (egui): a thin client of the `geardyn` engine, and the only crate of
//! the workspace that depends on egui, eframe, egui_plot and rfd.
//!
//! [`worker`] integrates off the UI thread and streams chunks; [`app::App`] coordinates: the
//! persisted [`app::Settings`], the [`worker::Worker`] handle, the side panels (`controls`, `status`, `teaching`, `help`) and the plot
//! [`panels`] behind the [`panels::Panel`] trait. Every panel's `ui(&mut self, ui,
//! &Snapshot)` ([`views`]) returns a [`Command`] ([`command`]) that the app applies in one
//! place; [`plot`] and [`widgets`] are what the panels draw with.

pub mod app;
pub mod command;
pub mod controls;
pub mod dialog;
pub mod help;
pub mod lesson;
pub mod panels;
pub mod perf;
pub mod plot;
pub mod raster;
pub mod status;
pub mod teaching;
pub mod views;
pub mod widgets;
pub mod worker;

use std::path::PathBuf;
use std::sync::Arc;

pub use app::{App, AppOptions, MIN_PRESENTATION_TEXT_PX, Settings, SettingsFile, background};
pub use command::{Command, PanelId};
pub use dialog::{FileDialog, FileFilter, RfdDialog};
pub use views::Snapshot;

/// The one-line hint given when there is no display: an example, and where the list is (the
/// command line's `--help`, which knows its subcommands; a list here would go stale).
pub const HEADLESS_HINT: &str = "use the headless commands, e.g. `geardyn run --preset paper-fig4 --out DIR` (`geardyn --help` lists them)";

/// How to open the window.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Launch {
    /// Preset to open with.
    pub preset: Option<String>,
    /// A scenario file to open (a saved `.toml`), instead of a preset.
    pub file: Option<PathBuf>,
    /// Save a PNG of the window after `frames` frames and exit.
    pub screenshot: Option<PathBuf>,
    /// Frames before the screenshot.
    pub frames: u32,
    /// A settings file to use instead of the user's.
    pub settings: Option<PathBuf>,
    /// Capture only this panel.
    pub panel: Option<PanelId>,
    /// Inner size of the window, points (default 1280 × 820).
    pub size: Option<[f32; 2]>,
    /// Open in presentation mode.
    pub presentation: bool,
    /// Open with this shipped lesson.
    pub lesson: Option<String>,
    /// The version the window names in its help (the command line's, with its commit).
    pub version: String,
}

/// Why the window did not open or ended badly.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LaunchError {
    /// Bad input: no display, an unknown preset (exit 2).
    #[error("{0}")]
    Input(String),
    /// The window failed (a screenshot that could not be saved).
    #[error("{0}")]
    Failed(String),
}

/// Opens the window (or, with a screenshot, opens it, runs the frames, saves the PNG and
/// exits).
///
/// # Errors
/// A scenario file that does not read; no display: a one-line message naming the headless
/// commands; an unknown preset.
pub fn launch(launch: &Launch) -> Result<(), LaunchError> {
    let opened = launch
        .file
        .as_deref()
        .map(geardyn::scenario::Scenario::from_file)
        .transpose()
        .map_err(|e| LaunchError::Input(e.to_string()))?;
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        return Err(LaunchError::Input(format!(
            "no display (neither DISPLAY nor WAYLAND_DISPLAY is set): {HEADLESS_HINT}"
        )));
    }
    if let Some(name) = &launch.preset {
        geardyn::scenario::preset(name).map_err(|e| LaunchError::Input(e.to_string()))?;
    }
    if let Some(name) = &launch.lesson {
        geardyn::lessons::Lesson::shipped(name)
            .map_err(|e| LaunchError::Input(format!("--lesson: {e}")))?;
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(launch.size.unwrap_or([1280.0, 820.0]))
            .with_min_inner_size([800.0, 520.0])
            .with_title("geardyn: gear transmission explorer")
            .with_app_id("geardyn"),
        renderer: eframe::Renderer::Glow,
        persist_window: launch.screenshot.is_none(),
        // eframe restores the last window's geometry from its storage whatever the viewport
        // asks: a screenshot or a `--size` reads none, so it has the size it was given on
        // every machine.
        persistence_path: (launch.screenshot.is_some() || launch.size.is_some()).then(|| {
            std::env::temp_dir().join(format!("geardyn-window-{}.ron", std::process::id()))
        }),
        // egui's dithering (noise against banding in gradients, which geardyn does not draw)
        // is per-pixel shader work: about 4 ms a frame on Mesa's llvmpipe.
        dithering: false,
        ..Default::default()
    };
    let outcome = Arc::new(std::sync::Mutex::new(None::<String>));
    // A screenshot reads only the settings file it is given, so it shows the same on every
    // machine.
    let settings_file = match (&launch.settings, &launch.screenshot) {
        (Some(path), _) => Some(SettingsFile::at(path.clone())),
        (None, None) => SettingsFile::user(),
        (None, Some(_)) => None,
    };
    let app_options = AppOptions {
        preset: launch.preset.clone(),
        scenario: opened,
        screenshot: launch.screenshot.clone(),
        screenshot_panel: launch.panel,
        frames: launch.frames,
        presentation: launch.presentation,
        lesson: launch.lesson.clone(),
        version: launch.version.clone(),
        outcome: outcome.clone(),
        settings_file,
        ..AppOptions::default()
    };
    eframe::run_native(
        "geardyn",
        options,
        Box::new(move |cc| Ok(Box::new(App::with_options(&cc.egui_ctx, app_options)))),
    )
    .map_err(|e| LaunchError::Input(format!("no display ({e}): {HEADLESS_HINT}")))?;
    let failure = outcome.lock().ok().and_then(|mut o| o.take());
    match failure {
        Some(message) => Err(LaunchError::Failed(message)),
        None => Ok(()),
    }
}
