//! `geardyn map`: a regime map of a scenario over a plane of two keys, as CSV (one row per
//! cell), a JSON summary and optionally a PNG; resumable from its journal.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use geardyn::export::MapSummary;
use geardyn::files;
use geardyn::maps::{self, Axis, Cell, Colouring, Grid, Journal, MapSpec, Table};
use geardyn::request::{MapRequest, map_spec};
use geardyn::scenario::Scenario;
use geardyn::shard::{self, Merged, Part};
use geardyn::sweep::Start;

use geardyn_figure::Page;
use geardyn_figure::kinds::{RegimeMap, regime_map};

use super::{Failure, Progress, out};

/// What the command line asks a map for.
#[derive(Debug, Clone, clap::Args)]
pub struct Request {
    /// The map: the plane, the stage lengths of each cell, their start.
    #[command(flatten)]
    pub map: MapRequest,
    /// Also write the map as a PNG (what it shows is in its text chunks).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// What the PNG's colours show (default: the period; where no cell is periodic, λ if
    /// computed, else the DTE amplitude).
    #[arg(long, value_parser = out::choice::<Colouring>())]
    pub color: Option<Colouring>,
    /// Resume from the journal an interrupted map left beside FILE (FILE.journal).
    #[arg(long)]
    pub resume: bool,
    /// Compute only shard I of N (cells u with u mod N = I − 1; rows with --start
    /// continuation) into FILE, a shard file for `geardyn merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Part>,
}

/// What a map shard's header keeps of the request, for the merge to write the rest.
#[derive(Debug, Serialize, Deserialize)]
struct ShardRequest {
    x: Axis,
    y: Axis,
    start: Start,
    png: Option<PathBuf>,
    color: Option<Colouring>,
}

/// Runs the map (or its shard) and writes `path`, its `.json` and the PNG if asked.
///
/// # Errors
/// Bad input, a journal of another map, an unwritable path (exit 2).
pub fn run(scenario: &Scenario, request: &Request, path: &Path) -> Result<(), Failure> {
    let (base, spec) = prepare(scenario, request)?;
    let table = Table::of(&base, &spec.grid);
    let identity = identity(&base, &spec, &table);
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    // A row walked by continuation is one unit; a cell otherwise.
    let nx = spec.grid.x.steps;
    let unit = |cell: usize| match spec.start {
        Start::Equilibrium => cell,
        Start::Continuation => cell / nx,
    };
    let part = request.shard;
    let journal_identity = part.map_or(identity, |p| {
        maps::fnv1a(format!("{identity:016x} {p}").as_bytes())
    });
    let journal_path = Journal::path_for(path);
    let mut cells: Vec<Option<Cell>> = vec![None; spec.grid.len()];
    let (mut journal, resumed) = if request.resume {
        Journal::resume(&journal_path, journal_identity, &table, &mut cells)
            .map_err(Failure::input)?
    } else {
        let journal = Journal::create(&journal_path, journal_identity)
            .map_err(|e| Failure::Input(format!("cannot write {}: {e}", journal_path.display())))?;
        (journal, 0)
    };
    let started = std::time::Instant::now();
    let progress = Progress::new(Some("map"));
    let done: Vec<bool> = (0..cells.len())
        .map(|c| cells[c].is_some() || part.is_some_and(|p| !p.owns(unit(c))))
        .collect();
    maps::map(&base, &spec, &|c| done[c], &progress, &mut |batch| {
        journal.append(&table, &batch)?;
        for (index, cell) in batch {
            cells[index] = Some(cell);
        }
        Ok(())
    })
    .map_err(|e| match e {
        maps::MapError::Io(e) => {
            Failure::Input(format!("cannot write {}: {e}", journal_path.display()))
        }
        e => Failure::input(e),
    })?;
    drop(progress);
    let elapsed = started.elapsed().as_secs_f64();
    let from_journal = if resumed > 0 {
        format!(" ({resumed} from the journal)")
    } else {
        String::new()
    };
    let written = match part {
        Some(part) => {
            let units = match spec.start {
                Start::Equilibrium => spec.grid.len(),
                Start::Continuation => spec.grid.y.steps,
            };
            let request = ShardRequest {
                x: spec.grid.x.clone(),
                y: spec.grid.y.clone(),
                start: spec.start,
                png: request.png.clone(),
                color: request.color,
            };
            let header = shard::Header::new(
                "map",
                part,
                identity,
                units,
                table.header(),
                base.to_toml(),
                serde_json::to_value(&request).map_err(anyhow::Error::from)?,
            );
            // Each cell's line under its unit (a row's cells in order under the row's).
            let rows: Vec<(usize, String)> = cells
                .iter()
                .enumerate()
                .filter_map(|(c, cell)| Some((unit(c), table.row(c, cell.as_ref()?))))
                .collect();
            shard::write(path, &header, &rows).map_err(Failure::input)?;
            format!(
                "shard {part}: {} of {} cells of {} × {} in {elapsed:.2} s{from_journal}; written to {}",
                rows.len(),
                spec.grid.len(),
                spec.grid.x.name,
                spec.grid.y.name,
                path.display()
            )
        }
        None => {
            let summary = write_map(
                &base,
                &spec,
                &table,
                &cells,
                path,
                request.png.as_deref(),
                request.color,
            )?;
            written(
                &spec.grid,
                &format!(" in {elapsed:.2} s{from_journal}"),
                &summary.shares(),
                path,
            )
        }
    };
    journal
        .remove()
        .map_err(|e| Failure::Input(format!("cannot remove {}: {e}", journal_path.display())))?;
    out::line(format_args!("{written}"))
}

/// The scenario with the cells' stage lengths and the checked plane of a map request.
///
/// # Errors
/// Bad input (exit 2).
pub(super) fn prepare(
    scenario: &Scenario,
    request: &Request,
) -> Result<(Scenario, MapSpec), Failure> {
    Ok(request.map.prepare(scenario)?)
}

/// Writes `path` (the CSV `csv` writes) and `path.json` (`summary`), each whole or not at all.
pub(super) fn write_csv_and_json(
    path: &Path,
    csv: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    summary: &impl Serialize,
) -> Result<(), Failure> {
    files::write_atomic_with(path, csv).map_err(Failure::input)?;
    let json = serde_json::to_string_pretty(summary).map_err(anyhow::Error::from)?;
    out::write(&path.with_extension("json"), json.as_bytes())
}

/// Writes a whole map: `path` (CSV), `path.json` (summary) and the PNG if asked.
fn write_map(
    base: &Scenario,
    spec: &MapSpec,
    table: &Table,
    cells: &[Option<Cell>],
    path: &Path,
    png: Option<&Path>,
    color: Option<Colouring>,
) -> Result<MapSummary, Failure> {
    let summary = MapSummary::of(base, spec, cells);
    write_csv_and_json(path, |out| table.write(cells, out), &summary)?;
    if let Some(png_path) = png {
        let map = RegimeMap {
            scenario: base,
            grid: &spec.grid,
            cells,
            colouring: color,
        };
        let command: Vec<String> = std::env::args().collect();
        let figure = regime_map(&map, MAP_PAGE, &command.join(" "));
        write_png(png_path, &figure)?;
    }
    Ok(summary)
}

/// The page of a map's or a basin picture's `--png` figure: 160 × 120 mm, 9 pt text.
pub(super) const MAP_PAGE: Page = Page {
    size_mm: (160.0, 120.0),
    font_pt: 9.0,
    style: geardyn_figure::Style::Colour,
};

/// `--png`'s resolution (945 × 709 pixels).
const MAP_DPI: f64 = 150.0;

/// Writes the whole map of the shards `merged` to `path` (and its JSON and PNG), as the map
/// without shards writes it.
///
/// # Errors
/// Shards this geardyn cannot read back (another version's columns), an unwritable path.
pub(super) fn merge(merged: &Merged, path: &Path) -> Result<String, Failure> {
    let bad = |what: &dyn std::fmt::Display| Failure::Input(format!("merge: {what}"));
    let base = merged.scenario().map_err(|e| bad(&e))?;
    let request: ShardRequest = merged.request().map_err(|e| bad(&e))?;
    let spec = map_spec(
        Grid::new(request.x, request.y).map_err(Failure::input)?,
        request.start,
    )?;
    let table = Table::of(&base, &spec.grid);
    merged
        .check_hash(identity(&base, &spec, &table))
        .map_err(|e| bad(&e))?;
    // A unit is a cell, or with continuation a row whose cells follow in order.
    let nx = spec.grid.x.steps;
    let mut cells: Vec<Option<Cell>> = vec![None; spec.grid.len()];
    let mut previous: Option<(usize, usize)> = None;
    for (unit, row) in &merged.rows {
        let index = match (spec.start, previous) {
            (Start::Equilibrium, _) => *unit,
            (Start::Continuation, Some((last, index))) if last == *unit => index + 1,
            (Start::Continuation, _) => unit * nx,
        };
        previous = Some((*unit, index));
        let cell = table
            .parse(row)
            .map_err(|e| bad(&format!("cell {index}: {e}")))?;
        let slot = cells
            .get_mut(index)
            .ok_or_else(|| bad(&format!("unit {unit} has more cells than a row")))?;
        *slot = Some(cell);
    }
    if let Some(missing) = cells.iter().position(Option::is_none) {
        return Err(bad(&format!("cell {missing} is in no shard")));
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    let summary = write_map(
        &base,
        &spec,
        &table,
        &cells,
        path,
        request.png.as_deref(),
        request.color,
    )?;
    Ok(written(&spec.grid, "", &summary.shares(), path))
}

/// What a whole map or basin picture says it wrote: "N cells of X × Y{timing}: SHARES;
/// written to FILE and FILE.json".
pub(super) fn written(grid: &Grid, timing: &str, shares: &str, path: &Path) -> String {
    format!(
        "{} cells of {} × {}{timing}: {shares}; written to {} and {}",
        grid.len(),
        grid.x.name,
        grid.y.name,
        path.display(),
        path.with_extension("json").display()
    )
}

/// What a journal belongs to: the geardyn version, the scenario, the grid, the start and
/// the columns.
fn identity(base: &Scenario, spec: &MapSpec, table: &Table) -> u64 {
    maps::fnv1a(
        format!(
            "{}\n{}\n{:016x}\n{}\n{}",
            env!("CARGO_PKG_VERSION"),
            base.to_toml(),
            spec.grid.hash(),
            spec.start,
            table.header()
        )
        .as_bytes(),
    )
}

/// Writes a map's or a basin picture's `--png`: `figure` at [`MAP_DPI`], whole or not at all.
pub(super) fn write_png(path: &Path, figure: &geardyn_figure::Figure) -> Result<(), Failure> {
    let bytes = geardyn_figure::png(figure, MAP_DPI).map_err(anyhow::Error::from)?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    out::write(path, &bytes)
}
