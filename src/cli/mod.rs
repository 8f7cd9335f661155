//! The headless command line: the same library calls as the window, files instead of plots.
//!
//! Exit codes: 0 success (also when stdout is a pipe that was closed, as Unix tools do),
//! 1 an unexpected failure, 2 bad input (one line on stderr naming what is wrong: a key, a
//! value, a file, an output path), 3 the run diverged (files are still written,
//! `classification = "diverged"`).

mod docs;
mod gearbox;
mod info;
mod merge;
mod out;
mod plot;
mod run;
mod slurm;
mod study;
mod window;

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use geardyn::request::{
    BasinsRequest, ContinuationRequest, CurvesRequest, MapRequest, SweepRequest,
};
use geardyn::scenario::{self, Scenario};
use geardyn::simulation::{Monitor, Stage};

pub use out::{Failure, Flags};
use study::{Files, MapFiles, PictureFiles, StudyArgs, UnitFiles};
use window::GuiArgs;

/// `geardyn --version`: the version and the commit it was built from (build.rs).
pub const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("GEARDYN_COMMIT"), ")");

/// Nonlinear dynamics of an automated mechanical transmission's gears.
#[derive(Debug, Parser)]
#[command(name = "geardyn", version = VERSION, long_about = None)]
pub struct Cli {
    /// What to do (default: open the window).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Integrate one scenario; write history, Poincaré, spectrum CSVs and summary.json.
    Run {
        #[command(flatten)]
        input: Input,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Sweep one parameter: bifurcation points and frequency response, as CSV.
    Sweep(StudyArgs<SweepRequest, UnitFiles>),
    /// Periodic orbits followed in one parameter: stability, folds, period doubling, grazing.
    Continue(StudyArgs<ContinuationRequest, Files>),
    /// Curves of special points in a plane of two keys: folds, period doublings, grazings followed from x to y, with their cusps and other codimension-two points
    Curves(StudyArgs<CurvesRequest, Files>),
    /// A regime map: a plane of two keys, each cell classified (period, λ, contact, DTE).
    Map(StudyArgs<MapRequest, MapFiles>),
    /// Basins of attraction: a plane of initial conditions, the attractor each settles on.
    Basins(StudyArgs<BasinsRequest, PictureFiles>),
    /// A figure for a report from the files geardyn wrote: SVG, PDF or PNG at a size in mm.
    Plot(plot::Request),
    /// Put the shards of a map, sweep or basin picture together (`--shard I/N` runs):
    /// byte for byte the files of the same run without shards.
    Merge {
        /// The shard files, in any order.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The whole output (CSV; a map or basin picture also writes its .json, and its PNG
        /// if the shards were asked for one).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run a map, sweep or basin picture on a Slurm cluster: a job array of shards and a
    /// merge job after it (afterok); writes the sbatch scripts, or submits them with --submit.
    Slurm {
        #[command(subcommand)]
        study: slurm::Study,
    },
    /// Derived quantities, natural frequencies and the α series.
    Info {
        #[command(flatten)]
        input: Input,
        /// Print the dimensionless coefficients as JSON.
        #[arg(long)]
        json: bool,
        /// List every scenario key with its unit, range and meaning.
        #[arg(long)]
        keys: bool,
        /// A gearbox file: each mesh's geometry and ISO 6336-1 stiffness, each rotor's speed.
        #[arg(long, conflicts_with_all = ["preset", "params", "set", "keys"])]
        gearbox: Option<PathBuf>,
    },
    /// List the shipped presets.
    Presets,
    /// Open the window (the default without a subcommand).
    Gui(GuiArgs),
    /// Print the shell completions for bash, zsh, fish, elvish or powershell (e.g. `geardyn
    /// completions bash > ~/.local/share/bash-completion/completions/geardyn`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: docs::Shell,
    },
    /// Write the manual pages (geardyn.1 and one per subcommand) into DIR, or print geardyn.1.
    Man {
        /// Where to write them (default: print geardyn.1 on standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Where the scenario comes from.
#[derive(Debug, Args, Clone)]
pub struct Input {
    /// A shipped preset (see `geardyn presets`).
    #[arg(long, conflicts_with = "params")]
    pub preset: Option<String>,
    /// A scenario TOML file.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Override a key: KEY=VALUE (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl Input {
    /// The scenario: preset or file (default: `paper-fig3`), then the `--set` overrides.
    ///
    /// # Errors
    /// Unknown preset, unreadable or malformed file, bad override.
    pub fn scenario(&self) -> Result<Scenario, Failure> {
        let base = match (&self.preset, &self.params) {
            (_, Some(path)) => Scenario::from_file(path),
            (Some(name), None) => scenario::preset(name),
            (None, None) => scenario::preset("paper-fig3"),
        }
        .map_err(Failure::input)?;
        base.with_assignments(&self.set).map_err(Failure::input)
    }
}

/// A progress bar on a terminal, nothing otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    /// Shown instead of the stage's name (a sweep has one stage).
    label: Option<&'static str>,
}

impl Progress {
    fn new(label: Option<&'static str>) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new(1000);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{msg:>10} [{bar:40}] {percent:>3}% ({eta})",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar
        });
        Self { bar, label }
    }
}

impl Monitor for Progress {
    fn progress(&self, stage: Stage, fraction: f64) {
        if let Some(bar) = &self.bar {
            bar.set_message(self.label.unwrap_or_else(|| stage.name()));
            bar.set_position((fraction * 1000.0) as u64);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Runs a parsed command line.
///
/// # Errors
/// See [`Failure`].
pub fn execute(command: Option<Command>) -> Result<(), Failure> {
    match command {
        None => window::open(&GuiArgs::default()),
        Some(Command::Gui(args)) => window::open(&args),
        Some(Command::Run { input, out }) => run::run(&input.scenario()?, &out),
        Some(Command::Sweep(args)) => study::run(&args),
        Some(Command::Continue(args)) => study::run(&args),
        Some(Command::Curves(args)) => study::run(&args),
        Some(Command::Map(args)) => study::run(&args),
        Some(Command::Basins(args)) => study::run(&args),
        Some(Command::Plot(request)) => plot::run(&request),
        Some(Command::Merge { files, out }) => merge::run(&files, &out),
        Some(Command::Slurm { study }) => slurm::run(&study),
        Some(Command::Info {
            input,
            json,
            keys,
            gearbox,
        }) => match (keys, gearbox) {
            (true, _) => info::keys(),
            (false, Some(path)) => gearbox::info(&path, json),
            (false, None) => info::info(&input.scenario()?, json),
        },
        Some(Command::Presets) => info::presets(),
        Some(Command::Completions { shell }) => docs::completions(shell),
        Some(Command::Man { out }) => docs::man(out.as_deref()),
    }
}
