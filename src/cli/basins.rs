//! `geardyn basins`: a grid of initial conditions on the Poincaré section, the attractor each
//! settles on, as CSV (one row per cell), a JSON file of the attractors and optionally a PNG.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use geardyn::export::BasinsSummary;
use geardyn::maps::{self, Axis, BasinSpec, Grid, Probe};
use geardyn::scenario::Scenario;
use geardyn::shard::{self, Merged, Part};

use geardyn::request::BasinsRequest;

use geardyn_figure::kinds::{BasinPicture, basin_picture};

use super::map::{MAP_PAGE, write_csv_and_json, write_png, written};
use super::{Failure, Progress, out};

/// What the command line asks a basin picture for.
#[derive(Debug, Clone, clap::Args)]
pub struct Request {
    /// The picture: the plane of two state coordinates and the stage lengths of each cell.
    #[command(flatten)]
    pub basins: BasinsRequest,
    /// Also write the picture as a PNG (what it shows is in its text chunks).
    #[arg(long)]
    pub png: Option<std::path::PathBuf>,
    /// Compute only shard I of N into FILE, a shard file for `geardyn merge`: the finest
    /// level's cells u with u mod N = I − 1 (every shard also computes the coarser levels, a
    /// quarter of the cells, whose attractors the finer cells settle on early).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Part>,
}

/// Computes the basins and writes `path`, its `.json` and the PNG if asked.
///
/// # Errors
/// Bad input or an unwritable path (exit 2).
pub fn run(scenario: &Scenario, request: &Request, path: &Path) -> Result<(), Failure> {
    let (base, spec) = prepare(scenario, request)?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    let started = std::time::Instant::now();
    let progress = Progress::new(Some("basins"));
    if let Some(part) = request.shard {
        let probes = maps::basin_probes(&base, &spec, part, &progress).map_err(Failure::input)?;
        drop(progress);
        let Some(probes) = probes else {
            return Err(Failure::Input("basins: cancelled".to_string()));
        };
        let request = ShardRequest {
            x: spec.grid.x.clone(),
            y: spec.grid.y.clone(),
            png: request.png.clone(),
        };
        let header = shard::Header::new(
            "basins",
            part,
            identity(&base, &spec),
            spec.grid.len(),
            String::new(),
            base.to_toml(),
            serde_json::to_value(&request).map_err(anyhow::Error::from)?,
        );
        let rows: Vec<(usize, String)> = probes.iter().map(|(c, p)| (*c, p.row())).collect();
        shard::write(path, &header, &rows).map_err(Failure::input)?;
        return out::line(format_args!(
            "shard {part}: {} of {} cells of {} × {} in {:.2} s; written to {}",
            rows.len(),
            spec.grid.len(),
            spec.grid.x.name,
            spec.grid.y.name,
            started.elapsed().as_secs_f64(),
            path.display()
        ));
    }
    let basins = maps::basins(&base, &spec, &progress, &mut |_, _| {}).map_err(Failure::input)?;
    drop(progress);
    let summary = write_basins(&base, &spec, &basins, path, request.png.as_deref())?;
    let timing = format!(" in {:.2} s", started.elapsed().as_secs_f64());
    out::line(written(&spec.grid, &timing, &summary.shares(), path))
}

/// The scenario with the cells' stage lengths and the checked plane of a basins request.
///
/// # Errors
/// Bad input (exit 2).
pub(super) fn prepare(
    scenario: &Scenario,
    request: &Request,
) -> Result<(Scenario, BasinSpec), Failure> {
    Ok(request.basins.prepare(scenario)?)
}

/// What a basin shard's header keeps of the request, for the merge to write the rest.
#[derive(Debug, Serialize, Deserialize)]
struct ShardRequest {
    x: Axis,
    y: Axis,
    png: Option<PathBuf>,
}

/// What a basin picture's shards belong to: the geardyn version, the scenario, the grid.
fn identity(base: &Scenario, spec: &BasinSpec) -> u64 {
    maps::fnv1a(
        format!(
            "{}\n{}\n{:016x}",
            env!("CARGO_PKG_VERSION"),
            base.to_toml(),
            spec.grid.hash()
        )
        .as_bytes(),
    )
}

/// Writes a whole basin picture: `path` (CSV), `path.json` (the attractors) and the PNG if
/// asked.
fn write_basins(
    base: &Scenario,
    spec: &BasinSpec,
    basins: &maps::Basins,
    path: &Path,
    png: Option<&Path>,
) -> Result<BasinsSummary, Failure> {
    let summary = BasinsSummary::of(base, spec, basins);
    let csv = |out: &mut dyn std::io::Write| {
        maps::basins_csv(&spec.grid, &basins.labels, &basins.attractors, out)
    };
    write_csv_and_json(path, csv, &summary)?;
    if let Some(png_path) = png {
        let picture = BasinPicture {
            scenario: base,
            grid: &spec.grid,
            labels: &basins.labels,
            attractors: &basins.attractors,
        };
        let command: Vec<String> = std::env::args().collect();
        let figure = basin_picture(&picture, MAP_PAGE, &command.join(" "));
        write_png(png_path, &figure)?;
    }
    Ok(summary)
}

/// Writes the whole basin picture of the shards `merged` to `path` (and its JSON and PNG), as
/// the picture without shards writes it: the probes resolved level by level.
///
/// # Errors
/// Shards this geardyn cannot read back, an unwritable path.
pub(super) fn merge(merged: &Merged, path: &Path) -> Result<String, Failure> {
    let bad = |what: &dyn std::fmt::Display| Failure::Input(format!("merge: {what}"));
    let base = merged.scenario().map_err(|e| bad(&e))?;
    let request: ShardRequest = merged.request().map_err(|e| bad(&e))?;
    let grid = Grid::new(request.x, request.y).map_err(Failure::input)?;
    let spec = BasinSpec::new(&base, grid).map_err(Failure::input)?;
    merged
        .check_hash(identity(&base, &spec))
        .map_err(|e| bad(&e))?;
    let probes = merged
        .rows
        .iter()
        .map(|(c, row)| Probe::parse(row).map(|p| (*c, p)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| bad(&e))?;
    let basins = maps::basins_from_probes(&base, &spec, &probes).map_err(|e| bad(&e))?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    let summary = write_basins(&base, &spec, &basins, path, request.png.as_deref())?;
    Ok(written(&spec.grid, "", &summary.shares(), path))
}
