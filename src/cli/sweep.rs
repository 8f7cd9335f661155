//! `geardyn sweep`: one parameter over a range, Poincaré points and frequency response, as
//! CSV with a JSON summary beside it (the key, the values, the scenario).

use std::path::Path;

use geardyn::export::{self, SweepSummary};
use geardyn::request::SweepRequest;
use geardyn::scenario::Scenario;
use geardyn::sweep::{self, SweepSpec};

use geardyn::shard::{self, Merged, Part};

use super::{Failure, Progress, map, out};

/// What the command line asks a sweep for.
#[derive(Debug, Clone, clap::Args)]
pub struct Request {
    /// The sweep.
    #[command(flatten)]
    pub sweep: SweepRequest,
    /// Compute only shard I of N (values u with u mod N = I − 1; needs --start equilibrium)
    /// into FILE, a shard file for `geardyn merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Part>,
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
    let csv = export::sweep_of(&scenario, key, &points).csv();
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    match request.shard {
        None => write_csv_and_json(
            path,
            &csv,
            &SweepSummary::of(&scenario, key.name(), values.len()),
        )?,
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
    Ok(request.sweep.prepare(scenario, sharded)?)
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

/// Writes `path` (the CSV `csv`) and `path.json` (`summary`), each whole or not at all.
fn write_csv_and_json(path: &Path, csv: &[u8], summary: &SweepSummary) -> Result<(), Failure> {
    map::write_csv_and_json(path, |out| out.write_all(csv), summary)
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
    let key = merged.header.columns.split(',').next().unwrap_or_default();
    let scenario = merged
        .scenario()
        .map_err(|e| Failure::Input(format!("merge: {e}")))?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    let summary = SweepSummary::of(&scenario, key, merged.header.units);
    write_csv_and_json(path, &csv, &summary)?;
    Ok(format!(
        "{} values in {} rows; written to {}",
        merged.header.units,
        merged.rows.len(),
        path.display()
    ))
}
