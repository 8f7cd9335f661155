//! `geardyn map`: a regime map of a scenario over a plane of two keys, as CSV (one row per
//! cell), a JSON summary and optionally a PNG; resumable from its journal.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use geardyn::files;
use geardyn::maps::{self, Axis, Cell, Colouring, Grid, Journal, MapSpec, Table};
use geardyn::scenario::{Key, PlaneAxis, Scenario};
use geardyn::schema::{Shape, Value};
use geardyn::shard::{self, Merged, Part};
use geardyn::sweep::Start;

use super::{Failure, Progress, out};

/// A plane of two axes, as the command line gives it; what it leaves out comes from the
/// scenario's `plane_*` keys.
#[derive(Debug, Clone, clap::Args)]
pub struct Plane {
    /// What varies along x (default: the scenario's plane_x).
    #[arg(long)]
    pub x: Option<String>,
    /// First x value (default: the scenario's plane_x_from).
    #[arg(long, allow_negative_numbers = true)]
    pub x_from: Option<f64>,
    /// Last x value (default: the scenario's plane_x_to).
    #[arg(long, allow_negative_numbers = true)]
    pub x_to: Option<f64>,
    /// Number of x values.
    #[arg(long, default_value_t = 100)]
    pub x_steps: usize,
    /// What varies along y (default: the scenario's plane_y).
    #[arg(long)]
    pub y: Option<String>,
    /// First y value (default: the scenario's plane_y_from).
    #[arg(long, allow_negative_numbers = true)]
    pub y_from: Option<f64>,
    /// Last y value (default: the scenario's plane_y_to).
    #[arg(long, allow_negative_numbers = true)]
    pub y_to: Option<f64>,
    /// Number of y values.
    #[arg(long, default_value_t = 100)]
    pub y_steps: usize,
}

impl Plane {
    /// The checked grid: the command line's axes, else the scenario's plane.
    ///
    /// # Errors
    /// An axis given by neither, the same axis twice, too few steps, an empty range, too many
    /// cells.
    pub fn grid(&self, scenario: &Scenario) -> Result<Grid, Failure> {
        let run = &scenario.run;
        let axis = |flag: &str,
                    (name, from, to, steps): (&Option<String>, Option<f64>, Option<f64>, usize),
                    (preset, preset_from, preset_to): (
            Option<PlaneAxis>,
            Option<f64>,
            Option<f64>,
        )| {
            let preset = preset.map_or("", PlaneAxis::name);
            let name = match name.as_deref().or(Some(preset).filter(|p| !p.is_empty())) {
                Some(name) => name.to_string(),
                None => {
                    return Err(Failure::Input(format!(
                        "no --{flag}: give it, or set plane_{flag} in the scenario"
                    )));
                }
            };
            let same = name == preset;
            let end = |given: Option<f64>, preset: Option<f64>, end: &str| {
                given.or(preset.filter(|_| same)).ok_or_else(|| {
                    Failure::Input(format!(
                        "no --{flag}-{end}: give it, or set plane_{flag}_{end} in the scenario (with plane_{flag} = {name})"
                    ))
                })
            };
            Ok(Axis {
                from: end(from, preset_from, "from")?,
                to: end(to, preset_to, "to")?,
                name,
                steps,
            })
        };
        let x = axis(
            "x",
            (&self.x, self.x_from, self.x_to, self.x_steps),
            (run.plane_x, run.plane_x_from, run.plane_x_to),
        )?;
        let y = axis(
            "y",
            (&self.y, self.y_from, self.y_to, self.y_steps),
            (run.plane_y, run.plane_y_from, run.plane_y_to),
        )?;
        Grid::new(x, y).map_err(Failure::input)
    }
}

/// What the command line asks a map for.
#[derive(Debug, Clone, clap::Args)]
pub struct Request {
    /// The plane: two real scenario keys and their ranges.
    #[command(flatten)]
    pub plane: Plane,
    /// Stage lengths of each cell.
    #[command(flatten)]
    pub lengths: CellLengths,
    /// Start of each cell: the static equilibrium (cells in parallel), or continuation along
    /// each row from its left neighbour (rows in parallel), so hysteresis shows.
    #[arg(long, default_value = "equilibrium", value_parser = out::choice::<Start>())]
    pub start: Start,
    /// Also write the map as a PNG (what it shows is in its text chunks).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// What the PNG's colours show.
    #[arg(long, default_value = "period", value_parser = out::choice::<Colouring>())]
    pub color: Colouring,
    /// Resume from the journal an interrupted map left beside FILE (FILE.journal).
    #[arg(long)]
    pub resume: bool,
    /// Compute only shard I of N (cells u with u mod N = I − 1; rows with --start
    /// continuation) into FILE, a shard file for `geardyn merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Part>,
}

/// The stages of each cell of a map or a basin picture, as the command line gives them.
#[derive(Debug, Clone, clap::Args)]
pub struct CellLengths {
    /// Transient mesh periods per cell (default: the scenario's; a basin cell stops early once
    /// it is on an attractor already found).
    #[arg(long)]
    pub transient: Option<u32>,
    /// Recorded mesh periods per cell (default: the scenario's).
    #[arg(long)]
    pub record: Option<u32>,
    /// Mesh periods of the Lyapunov stretch per cell (0: not computed, and a cell that is not
    /// periodic cannot be told chaotic: "aperiodic" in a map, "unsettled" in basins; it costs).
    #[arg(long, default_value_t = 0)]
    pub lyapunov: u32,
}

impl CellLengths {
    /// `scenario` with these lengths.
    ///
    /// # Errors
    /// A length outside its key's range.
    pub fn apply(&self, scenario: &Scenario) -> Result<Scenario, Failure> {
        with_periods(
            scenario,
            &[
                (Key::TRANSIENT_PERIODS, self.transient),
                (Key::RECORD_PERIODS, self.record),
                (Key::LYAPUNOV_PERIODS, Some(self.lyapunov)),
            ],
        )
    }
}

/// A scenario with the stage lengths the command line gives (`None`: the scenario's).
///
/// # Errors
/// A length outside its key's range.
pub(super) fn with_periods(
    scenario: &Scenario,
    lengths: &[(Key, Option<u32>)],
) -> Result<Scenario, Failure> {
    let assignments: Vec<(Key, Value)> = lengths
        .iter()
        .filter_map(|(key, periods)| periods.map(|p| (*key, Value::Integer(p.into()))))
        .collect();
    scenario.with(&assignments).map_err(Failure::input)
}

/// The key named on `--x` or `--y`: a real-valued one.
fn plane_key(flag: &str, name: &str) -> Result<Key, Failure> {
    let key = Key::named(name).map_err(|e| Failure::Input(format!("--{flag}: {e}")))?;
    if key.shape() != Shape::Real {
        return Err(Failure::Input(format!(
            "--{flag} {name}: a map varies real-valued keys ({name} takes {})",
            key.expected()
        )));
    }
    Ok(key)
}

/// What a map shard's header keeps of the request, for the merge to write the rest.
#[derive(Debug, Serialize, Deserialize)]
struct ShardRequest {
    x: Axis,
    y: Axis,
    start: Start,
    png: Option<PathBuf>,
    color: Colouring,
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
    let grid = request.plane.grid(scenario)?;
    let spec = MapSpec {
        x: plane_key("x", &grid.x.name)?,
        y: plane_key("y", &grid.y.name)?,
        grid,
        start: request.start,
    };
    let base = request.lengths.apply(scenario)?;
    spec.check(&base).map_err(Failure::input)?;
    Ok((base, spec))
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
    color: Colouring,
) -> Result<Summary, Failure> {
    let summary = Summary::of(base, spec, cells);
    write_csv_and_json(path, |out| table.write(cells, out), &summary)?;
    if let Some(png_path) = png {
        let title = format!(
            "geardyn map: {} × {} coloured by {}",
            spec.grid.x.name, spec.grid.y.name, color
        );
        let picture = maps::paint(cells, color, table.length_unit);
        write_png(png_path, base, &spec.grid, picture, title)?;
    }
    Ok(summary)
}

/// Writes the whole map of the shards `merged` to `path` (and its JSON and PNG), as the map
/// without shards writes it.
///
/// # Errors
/// Shards this geardyn cannot read back (another version's columns), an unwritable path.
pub(super) fn merge(merged: &Merged, path: &Path) -> Result<String, Failure> {
    let bad = |what: &dyn std::fmt::Display| Failure::Input(format!("merge: {what}"));
    let base = merged.scenario().map_err(|e| bad(&e))?;
    let request: ShardRequest = merged.request().map_err(|e| bad(&e))?;
    let spec = MapSpec {
        x: plane_key("x", &request.x.name)?,
        y: plane_key("y", &request.y.name)?,
        grid: Grid::new(request.x, request.y).map_err(Failure::input)?,
        start: request.start,
    };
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

/// Writes a picture of `grid` (`colours`, `legend`) as a PNG titled `title`, with the
/// scenario in its text.
pub(super) fn write_png(
    path: &Path,
    base: &Scenario,
    grid: &Grid,
    (colours, legend): (Vec<Option<maps::Rgb>>, maps::Legend),
    title: String,
) -> Result<(), Failure> {
    let bytes = maps::png(
        grid,
        &colours,
        &legend,
        &[("Title", title), ("Scenario", base.to_toml())],
    )
    .map_err(anyhow::Error::from)?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    out::write(path, &bytes)
}

/// `FILE.json`: the plane, the counts of each classification and the scenario.
#[derive(Debug, Serialize)]
struct Summary {
    grid: Grid,
    start: String,
    cells: usize,
    /// Cells per classification label (`period-1`, `chaotic`, …), largest first.
    classifications: Vec<(String, usize)>,
    diverged: usize,
    version: &'static str,
    scenario: String,
}

impl Summary {
    fn of(base: &Scenario, spec: &MapSpec, cells: &[Option<Cell>]) -> Self {
        let mut counts: Vec<(String, usize)> = Vec::new();
        for cell in cells.iter().flatten() {
            let label = cell.classification.label();
            match counts.iter_mut().find(|(l, _)| *l == label) {
                Some((_, n)) => *n += 1,
                None => counts.push((label, 1)),
            }
        }
        counts.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        Self {
            grid: spec.grid.clone(),
            start: spec.start.to_string(),
            cells: cells.len(),
            diverged: cells.iter().flatten().filter(|c| c.diverged()).count(),
            classifications: counts,
            version: env!("CARGO_PKG_VERSION"),
            scenario: base.to_toml(),
        }
    }

    /// "period-1 62 %, chaotic 20 %, …".
    fn shares(&self) -> String {
        self.classifications
            .iter()
            .map(|(label, n)| format!("{label} {:.0} %", 100.0 * *n as f64 / self.cells as f64))
            .collect::<Vec<_>>()
            .join(", ")
    }
}
