//! `geardyn gui`: the window's options, and the window itself when this build has it (the
//! default `gui` feature); a headless build says in one line that it has none (exit 2).

#[cfg(feature = "gui")]
use std::path::PathBuf;

use clap::Args;

use super::Failure;

/// Options of the window.
#[cfg(feature = "gui")]
#[derive(Debug, Args, Default, Clone)]
pub struct GuiArgs {
    /// A scenario file to open (a saved .toml, e.g. a run's scenario.toml).
    #[arg(conflicts_with = "preset")]
    pub file: Option<PathBuf>,
    /// Save a PNG of the window after `--frames` frames and exit.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Preset to open with.
    #[arg(long)]
    pub preset: Option<String>,
    /// Frames to run before the screenshot.
    #[arg(long, default_value_t = 60)]
    pub frames: u32,
    /// A settings file to read and save instead of the user's (a classroom setup, a
    /// measurement); the screenshot mode only reads one when given.
    #[arg(long)]
    pub settings: Option<PathBuf>,
    /// With --screenshot: capture only this panel (history, phase, poincare, spectrum,
    /// bifurcation).
    #[arg(long, value_parser = super::out::choice::<geardyn_gui::PanelId>())]
    pub panel: Option<geardyn_gui::PanelId>,
    /// Window size in points, WIDTHxHEIGHT (default 1280x820; a projector: 1920x1080).
    #[arg(long, value_parser = window_size)]
    pub size: Option<[f32; 2]>,
    /// Open in presentation mode (large fonts, thick lines, light theme).
    #[arg(long)]
    pub presentation: bool,
    /// Open with a shipped lesson (coupling, route-to-chaos, idle-rattle).
    #[arg(long)]
    pub lesson: Option<String>,
}

/// Options of the window, in a build without one: taken as they come, so that `geardyn gui
/// ...` reaches [`open`] and is told why there is no window rather than how to spell the
/// options.
#[cfg(not(feature = "gui"))]
#[derive(Debug, Args, Default, Clone)]
pub struct GuiArgs {
    /// The window's options (this build has no window).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
    pub options: Vec<String>,
}

/// The one line a headless build gives for `geardyn gui` (and for no subcommand), naming the
/// subcommands it has.
#[cfg(not(feature = "gui"))]
fn no_window() -> String {
    use clap::CommandFactory;
    let commands: Vec<String> = super::Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .filter(|name| name != "gui")
        .collect();
    format!(
        "this geardyn was built without the window (cargo feature `gui`): use the headless commands: geardyn {}",
        commands.join(" | ")
    )
}

/// Opens the window with `args`.
///
/// # Errors
/// No display, an unknown preset or lesson, a screenshot that could not be saved; in a
/// headless build always [`Failure::Input`] saying so.
#[cfg(feature = "gui")]
pub fn open(args: &GuiArgs) -> Result<(), Failure> {
    geardyn_gui::launch(&args.clone().into()).map_err(Failure::from)
}

/// A headless build has no window to open.
///
/// # Errors
/// Always: [`Failure::Input`], one line naming the headless commands.
#[cfg(not(feature = "gui"))]
pub fn open(_args: &GuiArgs) -> Result<(), Failure> {
    Err(Failure::Input(no_window()))
}

#[cfg(feature = "gui")]
/// `WIDTHxHEIGHT` in points, each 400 to 8192.
fn window_size(text: &str) -> Result<[f32; 2], String> {
    let bad =
        || format!("--size {text}: expected WIDTHxHEIGHT with each in [400, 8192], e.g. 1920x1080");
    let (w, h) = text.split_once('x').ok_or_else(bad)?;
    let parse = |v: &str| {
        v.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| (400.0..=8192.0).contains(v))
    };
    Ok([parse(w).ok_or_else(bad)?, parse(h).ok_or_else(bad)?])
}

#[cfg(feature = "gui")]
impl From<GuiArgs> for geardyn_gui::Launch {
    fn from(args: GuiArgs) -> Self {
        Self {
            preset: args.preset,
            file: args.file,
            screenshot: args.screenshot,
            frames: args.frames,
            settings: args.settings,
            panel: args.panel,
            size: args.size,
            presentation: args.presentation,
            lesson: args.lesson,
            version: super::VERSION.to_string(),
        }
    }
}

#[cfg(feature = "gui")]
impl From<geardyn_gui::LaunchError> for Failure {
    fn from(e: geardyn_gui::LaunchError) -> Self {
        match e {
            geardyn_gui::LaunchError::Input(message) => Self::Input(message),
            geardyn_gui::LaunchError::Failed(message) => Self::Other(anyhow::anyhow!(message)),
        }
    }
}
