//! `geardyn sweep`: one parameter over a range, Poincaré points and frequency response.

use std::path::Path;

use geardyn::export;
use geardyn::model::observables::{Dimension, Scales};
use geardyn::model::{Coefficients, build};
use geardyn::scenario::{Key, Scenario};
use geardyn::schema::Shape;
use geardyn::sweep::{self, Direction, Start, SweepSpec};

use geardyn::shard::{self, Merged, Part};

use super::{Failure, Progress, out};

/// Most values of one sweep.
const MAX_VALUES: usize = 100_000;

/// The range a sweep or a continuation covers, as the command line gives it.
#[derive(Debug, Clone, clap::Args)]
pub struct StudyRange {
    /// Scenario key to vary (speed, paper_speed, backlash, mesh_damping, ...; default: the
    /// scenario's study_key).
    #[arg(long)]
    pub param: Option<String>,
    /// Start of the range (default: the scenario's study_from).
    #[arg(long)]
    pub from: Option<f64>,
    /// End of the range (default: the scenario's study_to).
    #[arg(long)]
    pub to: Option<f64>,
}

/// What the command line asks a sweep for.
#[derive(Debug, Clone, clap::Args)]
pub struct Request {
    /// The key and its range.
    #[command(flatten)]
    pub range: StudyRange,
    /// Number of values.
    #[arg(long, default_value_t = 200)]
    pub steps: usize,
    /// Transient mesh periods per value (default: the scenario's).
    #[arg(long)]
    pub transient: Option<u32>,
    /// Recorded mesh periods per value (default: the scenario's).
    #[arg(long)]
    pub record: Option<u32>,
    /// Sweep direction: up, down or both.
    #[arg(long, default_value = "up", value_parser = out::choice::<Direction>())]
    pub direction: Direction,
    /// Start of each value: continuation from the previous one, or equilibrium (parallel).
    #[arg(long, default_value = "continuation", value_parser = out::choice::<Start>())]
    pub start: Start,
    /// Compute only shard I of N (values u with u mod N = I − 1; needs --start equilibrium)
    /// into FILE, a shard file for `geardyn merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Part>,
}

/// The range a sweep or a continuation covers: the command line's, or the scenario's study range.
///
/// # Errors
/// No range given by either, or a key that is not real-valued.
pub(super) fn study(scenario: &Scenario, range: &StudyRange) -> Result<(Key, f64, f64), Failure> {
    let StudyRange { param, from, to } = range;
    let (param, from, to) = (param.as_deref(), *from, *to);
    let run = &scenario.run;
    let key = match param {
        Some(name) => swept_key(name)?,
        None => run.study_key,
    };
    let same_key = key == run.study_key;
    let end = |given: Option<f64>, preset: Option<f64>, flag: &str, name: &str| {
        given.or(preset.filter(|_| same_key)).ok_or_else(|| {
            Failure::Input(format!(
                "no {flag}: give it, or set {name} in the scenario (with study_key = {})",
                key.name()
            ))
        })
    };
    Ok((
        key,
        end(from, run.study_from, "--from", "study_from")?,
        end(to, run.study_to, "--to", "study_to")?,
    ))
}

/// The swept key: a real-valued one.
pub(super) fn swept_key(name: &str) -> Result<Key, Failure> {
    let key = Key::named(name).map_err(|e| Failure::Input(format!("--param: {e}")))?;
    if key.shape() != Shape::Real {
        return Err(Failure::Input(format!(
            "--param {name}: only real-valued keys can be swept ({name} takes {})",
            key.expected()
        )));
    }
    Ok(key)
}

/// Runs the sweep and writes its CSV to `path`.
///
/// # Errors
/// Bad input or an unwritable path (exit 2).
pub fn sweep(scenario: &Scenario, request: &Request, path: &Path) -> Result<(), Failure> {
    let (scenario, spec) = prepare(scenario, request, request.shard.is_some())?;
    let key = spec.key;
    let started = std::time::Instant::now();
    let progress = Progress::new(Some("sweep"));
    let values = spec.values();
    let owned: Vec<(usize, (f64, bool))> = values
        .iter()
        .copied()
        .enumerate()
        .filter(|(u, _)| request.shard.is_none_or(|p| p.owns(*u)))
        .collect();
    let points = match request.shard {
        None => sweep::sweep(&scenario, &spec, &progress),
        Some(_) => {
            let wanted: Vec<(f64, bool)> = owned.iter().map(|(_, v)| *v).collect();
            sweep::from_equilibrium(&scenario, key, &wanted, &progress)
        }
    }
    .map_err(Failure::input)?;
    drop(progress);
    let csv = table(&scenario, key, &points);
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    match request.shard {
        None => out::write(path, &csv)?,
        Some(part) => {
            let header = shard::Header::new(
                "sweep",
                part,
                identity(&scenario, &spec),
                values.len(),
                String::from_utf8_lossy(&csv)
                    .lines()
                    .next()
                    .unwrap_or_default()
                    .to_string(),
                scenario.to_toml(),
                serde_json::Value::Null,
            );
            shard::write(path, &header, &shard_rows(&csv, &points, &owned))
                .map_err(Failure::input)?;
        }
    }
    let diverged = points.iter().filter(|p| p.diverged.is_some()).count();
    out::line(format_args!(
        "{}{} values of {} in {:.2} s{}; written to {}",
        request
            .shard
            .map(|p| format!("shard {p}: "))
            .unwrap_or_default(),
        points.len(),
        key.name(),
        started.elapsed().as_secs_f64(),
        if diverged > 0 {
            format!(" ({diverged} diverged)")
        } else {
            String::new()
        },
        path.display()
    ))
}

/// The scenario with the values' stage lengths and the checked sweep of a request; `sharded`
/// when it will run in shards (which needs values from the equilibrium).
///
/// # Errors
/// Bad input (exit 2).
pub(super) fn prepare(
    scenario: &Scenario,
    request: &Request,
    sharded: bool,
) -> Result<(Scenario, SweepSpec), Failure> {
    let (key, from, to) = study(scenario, &request.range)?;
    if !(2..=MAX_VALUES).contains(&request.steps) {
        return Err(Failure::Input(format!(
            "--steps = {} is outside the allowed range [2, {MAX_VALUES}]",
            request.steps
        )));
    }
    if sharded && request.start != Start::Equilibrium {
        return Err(Failure::Input(
            "--shard: a sweep by continuation walks its values in order; shard it with --start equilibrium"
                .to_string(),
        ));
    }
    let scenario = super::map::with_periods(
        scenario,
        &[
            (Key::TRANSIENT_PERIODS, request.transient),
            (Key::RECORD_PERIODS, request.record),
        ],
    )?;
    let spec = SweepSpec {
        key,
        from,
        to,
        steps: request.steps,
        direction: request.direction,
        start: request.start,
    };
    Ok((scenario, spec))
}

/// The sweep's CSV: a row per Poincaré point (one for a value without any).
fn table(scenario: &Scenario, key: Key, points: &[sweep::SweepPoint]) -> Vec<u8> {
    let coefficients = Coefficients::new(&scenario.params);
    let scales = Scales::new(&coefficients, &scenario.params);
    let units = scenario.run.units;
    let dimension = build(&coefficients)
        .observable(scenario.run.observable)
        .map_or(Dimension::Length, |o| o.quantity.dimension());
    export::sweep_csv(
        key.name(),
        geardyn::schema::Choice::word(scenario.run.observable),
        points,
        scales.unit(dimension, units),
        scales.unit(Dimension::Length, units),
    )
}

/// A shard's rows: the CSV's lines after the header, each with the number of its value.
fn shard_rows(
    csv: &[u8],
    points: &[sweep::SweepPoint],
    owned: &[(usize, (f64, bool))],
) -> Vec<(usize, String)> {
    let text = String::from_utf8_lossy(csv);
    let mut lines = text.lines().skip(1);
    let mut rows = Vec::new();
    for (point, (unit, _)) in points.iter().zip(owned) {
        for _ in 0..point.poincare.len().max(1) {
            rows.extend(lines.next().map(|line| (*unit, line.to_string())));
        }
    }
    rows
}

/// What a sweep's shards belong to: the geardyn version, the scenario and the values.
fn identity(scenario: &Scenario, spec: &SweepSpec) -> u64 {
    geardyn::maps::fnv1a(
        format!(
            "{}\n{}\n{} {} {} {} {} {}",
            env!("CARGO_PKG_VERSION"),
            scenario.to_toml(),
            spec.key.name(),
            spec.from,
            spec.to,
            spec.steps,
            spec.direction,
            spec.start
        )
        .as_bytes(),
    )
}

/// Writes the whole sweep of the shards `merged` to `path`, as the sweep without shards
/// writes it: the columns, then every value's rows in sweep order.
///
/// # Errors
/// An unwritable path.
pub(super) fn merge(merged: &Merged, path: &Path) -> Result<String, Failure> {
    let mut csv = format!("{}\n", merged.header.columns).into_bytes();
    for (_, row) in &merged.rows {
        csv.extend_from_slice(row.as_bytes());
        csv.push(b'\n');
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    out::write(path, &csv)?;
    Ok(format!(
        "{} values in {} rows; written to {}",
        merged.header.units,
        merged.rows.len(),
        path.display()
    ))
}
