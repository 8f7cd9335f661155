//! The headless command line: the same library calls as the window, files instead of plots.
//!
//! Exit codes: 0 success, 2 bad input (one line on stderr naming what is wrong),
//! 3 the run diverged (files are still written, `classification = "diverged"`).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};

use crate::export;
use crate::model::observables::Dimension;
use crate::model::{Coefficients, build, coupling};
use crate::scenario::{self, KEYS, Kind, Scenario};
use crate::simulation::{self, Monitor, Stage};
use crate::sweep::{self, Direction, Start, SweepSpec};

/// Nonlinear dynamics of an automated mechanical transmission's gears.
#[derive(Debug, Parser)]
#[command(name = "geardyn", version, about, long_about = None)]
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
    Sweep {
        #[command(flatten)]
        input: Input,
        /// Scenario key to vary (speed, paper_speed, backlash, mesh_damping, ...).
        #[arg(long, default_value = "speed")]
        param: String,
        /// First value.
        #[arg(long)]
        from: f64,
        /// Last value.
        #[arg(long)]
        to: f64,
        /// Number of values.
        #[arg(long, default_value_t = 200)]
        steps: usize,
        /// Transient mesh periods per value (default: the scenario's).
        #[arg(long)]
        transient: Option<u32>,
        /// Recorded mesh periods per value (default: the scenario's).
        #[arg(long)]
        record: Option<u32>,
        /// Sweep direction.
        #[arg(long, value_enum, default_value_t = Direction::Up)]
        direction: Direction,
        /// Start of each value: continuation from the previous one, or equilibrium (parallel).
        #[arg(long, value_enum, default_value_t = Start::Continuation)]
        start: Start,
        /// Output CSV file.
        #[arg(long)]
        out: PathBuf,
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
    },
    /// List the shipped presets.
    Presets,
    /// Open the window (the default without a subcommand).
    Gui(GuiArgs),
}

/// Options of the window.
#[derive(Debug, Args, Default, Clone)]
pub struct GuiArgs {
    /// Save a PNG of the window after `--frames` frames and exit.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Preset to open with.
    #[arg(long)]
    pub preset: Option<String>,
    /// Frames to run before the screenshot.
    #[arg(long, default_value_t = 60)]
    pub frames: u32,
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

/// A failure with its exit code.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad input: exit 2.
    #[error("{0}")]
    Input(String),
    /// The run diverged: exit 3 (files written).
    #[error("{0}")]
    Diverged(String),
    /// Anything else (I/O): exit 1.
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

impl Failure {
    /// Process exit code.
    #[must_use]
    pub fn exit_code(&self) -> i32 {
        match self {
            Self::Input(_) => 2,
            Self::Diverged(_) => 3,
            Self::Other(_) => 1,
        }
    }
}

fn input_error(e: impl std::fmt::Display) -> Failure {
    Failure::Input(e.to_string())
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
        .map_err(input_error)?;
        base.with_assignments(&self.set).map_err(input_error)
    }
}

/// A progress bar on a terminal, nothing otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    label: &'static str,
}

impl Progress {
    fn new(label: &'static str) -> Self {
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
            let stage = match stage {
                Stage::Transient => "transient",
                Stage::Record if self.label == "sweep" => "sweep",
                Stage::Record => "record",
                Stage::Lyapunov => "lyapunov",
            };
            bar.set_message(stage);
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

/// Runs a parsed command line (not `gui`).
///
/// # Errors
/// See [`Failure`].
pub fn execute(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run { input, out } => run(&input.scenario()?, &out),
        Command::Sweep {
            input,
            param,
            from,
            to,
            steps,
            transient,
            record,
            direction,
            start,
            out,
        } => {
            let mut scenario = input.scenario()?;
            if let Some(t) = transient {
                scenario = scenario
                    .with_assignments(&[format!("transient_periods={t}")])
                    .map_err(input_error)?;
            }
            if let Some(r) = record {
                scenario = scenario
                    .with_assignments(&[format!("record_periods={r}")])
                    .map_err(input_error)?;
            }
            if !(2..=100_000).contains(&steps) {
                return Err(Failure::Input(format!(
                    "--steps = {steps} is outside the allowed range [2, 100000]"
                )));
            }
            let spec = SweepSpec {
                key: param,
                from,
                to,
                steps,
                direction,
                start,
            };
            run_sweep(&scenario, &spec, &out)
        }
        Command::Info { input, json, keys } => {
            if keys {
                print_keys();
                return Ok(());
            }
            info(&input.scenario()?, json)
        }
        Command::Presets => {
            for (name, _) in scenario::PRESETS {
                let description = scenario::preset(name)
                    .map(|s| s.description)
                    .unwrap_or_else(|e| e.to_string());
                println!("{name:<22} {description}");
            }
            Ok(())
        }
        Command::Gui(_) => Err(Failure::Input(
            "the window is started by main, not by cli::execute".into(),
        )),
    }
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    export::write_atomic(path, bytes).map_err(|e| Failure::Other(e.into()))
}

fn run(scenario: &Scenario, out: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let report = simulation::run(scenario, &Progress::new("run")).map_err(input_error)?;
    let units = scenario.run.units;
    write(
        &out.join("history.csv"),
        &export::history_csv(&report, units),
    )?;
    write(
        &out.join("poincare.csv"),
        &export::poincare_csv(&report, units),
    )?;
    write(
        &out.join("spectrum.csv"),
        &export::spectrum_csv(&report, units),
    )?;
    let summary = export::summary(&report, units);
    let json = serde_json::to_string_pretty(&summary).context("summary")?;
    write(&out.join("summary.json"), json.as_bytes())?;
    for warning in &report.warnings {
        eprintln!("warning: {warning}");
    }
    let lambda = summary
        .lyapunov_per_period
        .zip(summary.lyapunov_error)
        .map(|(l, e)| format!(", λ = {l:.4} ± {e:.4} per period"))
        .unwrap_or_default();
    println!(
        "{}: {}{lambda}; files in {} ({:.2} s)",
        summary.model,
        report.classification.label(),
        out.display(),
        summary.elapsed_s
    );
    match &report.diverged {
        Some(e) => Err(Failure::Diverged(format!("the run diverged: {e}"))),
        None => Ok(()),
    }
}

fn run_sweep(scenario: &Scenario, spec: &SweepSpec, out: &Path) -> Result<(), Failure> {
    match scenario::key_spec(&spec.key).map(|s| s.kind) {
        Some(Kind::Number(_)) => {}
        Some(_) => {
            return Err(Failure::Input(format!(
                "--param {}: only real-valued keys can be swept",
                spec.key
            )));
        }
        None => return Err(Failure::Input(format!("--param {}: unknown key", spec.key))),
    }
    let started = std::time::Instant::now();
    let points = sweep::sweep(scenario, spec, &Progress::new("sweep")).map_err(input_error)?;
    let coefficients = Coefficients::new(&scenario.params);
    let model = build(&coefficients);
    let scales = export::scales(
        &coefficients,
        scenario.params.reference_length,
        scenario.params.mesh_stiffness,
    );
    let units = scenario.run.units;
    let observable = model.observable(&scenario.run.observable);
    let dimension = observable
        .as_ref()
        .map_or(Dimension::Length, |o| o.quantity.dimension());
    let csv = export::sweep_csv(
        &spec.key,
        &scenario.run.observable,
        &points,
        scales.unit(dimension, units),
        scales.unit(Dimension::Length, units),
    );
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
    }
    write(out, &csv)?;
    let diverged = points.iter().filter(|p| p.diverged.is_some()).count();
    println!(
        "{} values of {} in {:.2} s{}; written to {}",
        points.len(),
        spec.key,
        started.elapsed().as_secs_f64(),
        if diverged > 0 {
            format!(" ({diverged} diverged)")
        } else {
            String::new()
        },
        out.display()
    );
    Ok(())
}

fn info(scenario: &Scenario, json: bool) -> Result<(), Failure> {
    let p = &scenario.params;
    let c = Coefficients::new(p);
    let model = build(&c);
    if json {
        let text = serde_json::to_string_pretty(&c).context("coefficients")?;
        println!("{text}");
        return Ok(());
    }
    let g = crate::model::Geometry::new(p);
    println!("model: {}", c.model.describe());
    println!(
        "transverse pressure angle α_t = {:.4}°",
        g.transverse_pressure_angle.to_degrees()
    );
    let [r1p, r1g, r2p, r2g] = g.base_radius.map(|r| r * 1e3);
    println!(
        "base radii: r1p = {r1p:.3} mm, r1g = {r1g:.3} mm, r2p = {r2p:.3} mm, r2g = {r2g:.3} mm"
    );
    println!(
        "centre distances: {:.2} mm, {:.2} mm",
        g.centre_distance[0] * 1e3,
        g.centre_distance[1] * 1e3
    );
    let [t1p, t1g, t2p, t2g] = g.torsional_mass;
    println!("torsional masses I/r²: {t1p:.5}, {t1g:.5}, {t2p:.5}, {t2g:.5} kg");
    println!("reference mass m_e = {:.6} kg", g.reference_mass);
    println!(
        "ω_n = {:.2} rad/s ({:.1} Hz); ζ = {:.7}",
        c.omega_n,
        c.omega_n / std::f64::consts::TAU,
        c.zeta
    );
    println!(
        "F_m = {:.2} N, F̃ = {:.6}; ε = {:.6}, k̃_s = {:.6}, b̃ = {}, ẽ = {}",
        g.mesh_force, c.fm, c.eps, c.ks, c.b, c.e
    );
    println!(
        "M1 = {:.6}, M2 = {:.6}; m_a = {:.6}, m_b = {:.6}, m_c = {:.6}",
        c.m1, c.m2, c.ma, c.mb, c.mc
    );
    if let Some(mz) = c.mz {
        println!(
            "M_z = [[{:.6}, {:.6}], [{:.6}, {:.6}]]",
            mz[0][0], mz[0][1], mz[1][0], mz[1][1]
        );
    }
    println!(
        "β = {:.6}, ρ = {:.6}; common period = {} mesh periods",
        c.beta, c.rho, c.common_period_meshes
    );
    let input_rpm = c.speed * c.omega_n / f64::from(p.teeth_1p) * 60.0 / std::f64::consts::TAU;
    println!(
        "speed Ω = {:.6} (paper ω = {:.4}); mesh frequency {:.1} Hz; input {:.0} rpm, output {:.0} rpm",
        c.speed,
        c.speed / crate::model::derived::speed_from_paper(1.0, p.teeth_1g, c.omega_n),
        c.speed * c.omega_n / std::f64::consts::TAU,
        input_rpm,
        input_rpm * f64::from(p.teeth_1p) / f64::from(p.teeth_1g)
    );
    println!("natural frequencies (b = 0, ε = 0), over ω_n:");
    for (k, mode) in model.modes().iter().enumerate() {
        let shape: Vec<String> = model
            .coordinates()
            .iter()
            .zip(&mode.shape)
            .map(|(n, v)| format!("{n} {v:+.3}"))
            .collect();
        println!(
            "  mode {}: {:.6} ({:.1} Hz)  shape: {}",
            k + 1,
            mode.frequency,
            mode.frequency * c.omega_n / std::f64::consts::TAU,
            shape.join(", ")
        );
    }
    println!(
        "shaft coupling ratio α (MODEL.md §5), L = {} m, c1 = {} m, a2 = {} m:",
        p.bearing_span, p.pair1_position, p.pair2_position
    );
    for term in coupling::alpha_series(
        p.bearing_span,
        p.pair1_position,
        p.pair2_position,
        p.series_terms.min(12),
    ) {
        println!(
            "  r = {}: {:+.6e} / {:+.6e}  → α = {:.6}",
            term.mode, term.cross, term.direct, term.partial_ratio
        );
    }
    println!(
        "  exact beam ratio (R → ∞) = {:.6}; used α = {:.6}{}",
        coupling::beam_influence_ratio(p.bearing_span, p.pair1_position, p.pair2_position),
        c.alpha,
        if p.alpha.is_some() { " (typed in)" } else { "" }
    );
    Ok(())
}

fn print_keys() {
    for spec in KEYS {
        let kind = match spec.kind {
            Kind::Number(r) => format!("number {r}"),
            Kind::List(r) => format!("list of numbers in {r}"),
            Kind::Integer(r) => format!("integer {r}"),
            Kind::Bool => "true | false".to_string(),
            Kind::Choice(words) => words.join(" | "),
            Kind::Text => "text".to_string(),
        };
        let unit = if spec.unit.is_empty() {
            String::new()
        } else {
            format!(" [{}]", spec.unit)
        };
        println!("{:<26} {kind}{unit}\n{:<26} {}", spec.key, "", spec.doc);
    }
}
