//! The figure of each plot kind, built from the files geardyn wrote: a run directory
//! (`geardyn run --out DIR`: history, phase portrait, Poincaré map, spectrum) or a regime map's
//! CSV with its JSON summary. Headers carry the units, the scenario comes from the files, so
//! a figure can be made again from the data alone.

use std::path::{Path, PathBuf};

use geardyn::analysis::decimate::{Decimated, per_column};
use geardyn::maps::{self, Axis as GridAxis, Cell, Colouring, Grid, Legend, Table as MapTable};
use geardyn::model::Coefficients;
use geardyn::model::observables::{Dimension, Scales};
use geardyn::scenario::{Key as ScenarioKey, Scenario};
use geardyn::schema::Shape as ValueShape;

use crate::data::{self, DataError, Table};
use crate::model::{Axis, Dash, Figure, Image, Key, Layer, Marker, Page, Provenance, Rgb, Shape};

geardyn::choice! {
    /// What a figure shows.
    pub enum Kind {
        /// An observable against time (a run directory's history.csv).
        #[default]
        History = "history" / "time history",
        /// An observable against its rate (history.csv).
        Phase = "phase" / "phase portrait",
        /// The strobed states (poincare.csv).
        Poincare = "poincare" / "Poincaré map",
        /// Amplitude against frequency (spectrum.csv).
        Spectrum = "spectrum" / "spectrum",
        /// A regime map (`geardyn map`'s CSV and its JSON).
        Map = "map" / "regime map",
    }
}

/// What to plot and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// The kind.
    pub kind: Kind,
    /// A run directory, or a map's CSV (its JSON beside it).
    pub from: PathBuf,
    /// Size, font, style.
    pub page: Page,
    /// The x range shown (default: the data's, padded).
    pub x_range: Option<(f64, f64)>,
    /// The y range shown.
    pub y_range: Option<(f64, f64)>,
    /// The observable (default: the scenario's).
    pub observable: Option<String>,
    /// A map's colours (default: the period, or where no cell is periodic λ if computed,
    /// else the DTE amplitude).
    pub colouring: Option<Colouring>,
}

/// Colour of series `k` (the window's run colours: coupled blue, uncoupled orange).
#[must_use]
pub fn series_colour(k: usize) -> Rgb {
    const COLOURS: [Rgb; 3] = [[31, 119, 200], [230, 110, 20], [40, 160, 60]];
    COLOURS[k % COLOURS.len()]
}

/// Pixel columns a dense history is reduced to (a 170 mm figure at 300 dpi has 2000).
const COLUMNS: usize = 2000;

/// The figure `plot` asks for.
///
/// # Errors
/// A file that is missing, empty or not geardyn's, a column it lacks; one line, named.
pub fn figure(plot: &Plot) -> Result<Figure, DataError> {
    match plot.kind {
        Kind::Map => map(plot),
        kind => run(plot, kind),
    }
}

/// A run directory's file `name`.
fn run_file(dir: &Path, name: &str) -> Result<PathBuf, DataError> {
    if !dir.is_dir() {
        return Err(DataError::new(
            dir,
            "not a directory: history, phase, poincare and spectrum read a `geardyn run --out DIR` directory",
        ));
    }
    let path = dir.join(name);
    if path.is_file() {
        Ok(path)
    } else {
        Err(DataError::new(
            dir,
            format!("no {name}: not a `geardyn run --out` directory"),
        ))
    }
}

/// An axis label with its unit: `y1g [b_c]`; time as the window writes it.
fn label(name: &str, unit: &str) -> String {
    match (name, unit) {
        ("tau", "") => "τ = ω_n t".into(),
        (_, "") | (_, "-") => name.to_string(),
        _ => format!("{name} [{}]", if unit == "um" { "µm" } else { unit }),
    }
}

/// The finite range of `values`, at least the [`floor`](crate::range::floor) of an axis of
/// `scale` (so a period-1 orbit's strobes make one point, not a cloud of their last digits),
/// padded by 5 %; (0, 1) without finite values.
fn padded(values: impl Iterator<Item = f64>, scale: Option<f64>) -> (f64, f64) {
    let (low, high) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(high >= low) {
        return (0.0, 1.0);
    }
    let (low, high) = crate::range::floor(low, high, scale).unwrap_or((low, high));
    let span = (high - low).max(f64::MIN_POSITIVE);
    (low - 0.05 * span, high + 0.05 * span)
}

/// The size of b_c (a length) or b_c per unit τ (a rate) in `unit`, as the files of
/// `scenario` write them; `None` for a unit that is neither.
fn scale_of(unit: &str, scenario: &Scenario) -> Option<f64> {
    let scales = Scales::new(&Coefficients::new(&scenario.params), &scenario.params);
    [Dimension::Length, Dimension::Velocity]
        .into_iter()
        .map(|d| scales.unit(d, scenario.run.units))
        .find(|(_, u)| *u == unit || (*u == "µm" && unit == "um"))
        .map(|(factor, _)| factor)
}

/// The program and its version, as a figure names its maker.
fn software() -> String {
    format!("geardyn {}", env!("CARGO_PKG_VERSION"))
}

/// How `plot` is made again: its command line.
fn description(plot: &Plot) -> String {
    format!(
        "geardyn plot {} --from {}",
        geardyn::schema::Choice::word(plot.kind),
        plot.from.display()
    )
}

fn provenance(plot: &Plot, scenario: &Scenario, title: &str) -> Provenance {
    Provenance {
        title: title.to_string(),
        software: software(),
        scenario: scenario.to_toml(),
        description: description(plot),
    }
}

/// The figure of a run directory.
fn run(plot: &Plot, kind: Kind) -> Result<Figure, DataError> {
    let dir = &plot.from;
    let scenario = data::scenario(&run_file(dir, "scenario.toml")?)?;
    let observable = plot
        .observable
        .clone()
        .unwrap_or_else(|| scenario.run.observable.to_string());
    let file = match kind {
        Kind::Poincare => "poincare.csv",
        Kind::Spectrum => "spectrum.csv",
        _ => "history.csv",
    };
    let table = Table::read(&run_file(dir, file)?)?;
    let colour = series_colour(0);
    let (x_axis, y_axis, layers) = match kind {
        Kind::History => {
            let (time, time_unit) = (&table.values[0], table.columns[0].1.as_str());
            let (values, unit) = table.column(&observable)?;
            let x_range = plot.x_range.unwrap_or_else(|| {
                let (a, b) = padded(time.iter().copied(), None);
                (a + (b - a) / 22.0, b - (b - a) / 22.0)
            });
            let (points, shape) = trace(time, values, x_range);
            (
                Axis {
                    label: label(&table.columns[0].0, time_unit),
                    range: x_range,
                    log: false,
                },
                Axis {
                    label: label(&observable, unit),
                    range: plot.y_range.unwrap_or_else(|| {
                        padded(values.iter().copied(), scale_of(unit, &scenario))
                    }),
                    log: false,
                },
                vec![series("", colour, points, shape)],
            )
        }
        Kind::Phase | Kind::Poincare => {
            let (x, x_unit) = table.column(&observable)?;
            let rate = format!("{observable}_dot");
            let (y, y_unit) = table.column(&rate)?;
            let points: Vec<[f64; 2]> = x.iter().zip(y).map(|(&a, &b)| [a, b]).collect();
            let shape = if kind == Kind::Phase {
                Shape::Line(Dash::Solid)
            } else {
                Shape::Points(Marker::Disk, 2.0)
            };
            (
                Axis {
                    label: label(&observable, x_unit),
                    range: plot
                        .x_range
                        .unwrap_or_else(|| padded(x.iter().copied(), scale_of(x_unit, &scenario))),
                    log: false,
                },
                Axis {
                    label: label(&rate, y_unit),
                    range: plot
                        .y_range
                        .unwrap_or_else(|| padded(y.iter().copied(), scale_of(y_unit, &scenario))),
                    log: false,
                },
                vec![series("", colour, points, shape)],
            )
        }
        _ => {
            let (frequency, f_unit) = table.column("frequency")?;
            let (name, amplitude, unit) =
                table.column_starting(&format!("{observable} amplitude"))?;
            let largest = amplitude
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max);
            // As the window: up to four times pair 1's mesh frequency.
            let (order, _) = table.column("order")?;
            let mesh = frequency
                .iter()
                .zip(order)
                .find(|(_, o)| **o > 0.0)
                .map_or(f64::NAN, |(f, o)| f / o);
            let top = frequency.iter().copied().fold(0.0, f64::max);
            let shown = if mesh.is_finite() {
                (4.0 * mesh).min(top)
            } else {
                top
            };
            let x_range = plot.x_range.unwrap_or((0.0, shown));
            let (points, shape) = trace(frequency, amplitude, x_range);
            (
                Axis {
                    label: label("f", f_unit),
                    range: x_range,
                    log: false,
                },
                Axis {
                    label: label(name, unit),
                    range: plot.y_range.unwrap_or((largest * 1e-8, largest * 2.0)),
                    log: true,
                },
                vec![series("", colour, points, shape)],
            )
        }
    };
    check_range(dir, "x", x_axis.range)?;
    check_range(dir, "y", y_axis.range)?;
    let title = format!(
        "{} · {}",
        capitalised(geardyn::schema::Choice::label(kind)),
        scenario_name(&scenario)
    );
    Ok(Figure {
        page: plot.page,
        provenance: provenance(plot, &scenario, &title),
        title,
        x: x_axis,
        y: y_axis,
        layers,
        key: Key::None,
        notes: Vec::new(),
    })
}

fn series(name: &str, colour: Rgb, points: Vec<[f64; 2]>, shape: Shape) -> Layer {
    Layer::Series {
        name: name.to_string(),
        colour,
        points,
        shape,
    }
}

/// A series over ascending x as drawn over `x_range`: its points where they are few, the
/// band of each of [`COLUMNS`] columns where they are many (a long time history, a fine
/// spectrum), as the window decimates its traces.
fn trace(x: &[f64], y: &[f64], (from, to): (f64, f64)) -> (Vec<[f64; 2]>, Shape) {
    match per_column(x, y, from, to, COLUMNS) {
        Decimated::Points(points) => (points, Shape::Line(Dash::Solid)),
        Decimated::Envelope(band) => (
            band.x
                .iter()
                .zip(&band.low)
                .map(|(&x, &y)| [x, y])
                .collect(),
            Shape::Band { upper: band.high },
        ),
    }
}

/// An axis range that can be drawn.
fn check_range(path: &Path, axis: &str, (low, high): (f64, f64)) -> Result<(), DataError> {
    if low.is_finite() && high.is_finite() && high > low {
        Ok(())
    } else {
        Err(DataError::new(
            path,
            format!(
                "the {axis} range {low} to {high} is empty: give --{axis}-range A:B with A < B"
            ),
        ))
    }
}

/// `text` with its first letter upper case (a title's start).
fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

/// How a scenario is named in a title: its description before a parenthesis or a
/// semicolon, at most 48 characters (cut at a word), or its model.
fn scenario_name(scenario: &Scenario) -> String {
    let first = scenario
        .description
        .split(['(', ';'])
        .next()
        .unwrap_or("")
        .trim();
    if first.is_empty() {
        return if scenario.params.coupled {
            "coupled model"
        } else {
            "uncoupled model"
        }
        .into();
    }
    if first.chars().count() <= 48 {
        return first.to_string();
    }
    let cut: String = first.chars().take(48).collect();
    format!(
        "{}…",
        cut.rsplit_once(' ')
            .map_or(cut.as_str(), |(head, _)| head)
            .trim_end_matches([',', ':'])
    )
}

/// The regime map of a `geardyn map` CSV and its JSON summary.
fn map(plot: &Plot) -> Result<Figure, DataError> {
    let csv = &plot.from;
    let json = csv.with_extension("json");
    let summary: serde_json::Value = {
        let text = geardyn::files::read_text(&json, 1 << 26).map_err(|e| {
            DataError::new(
                &json,
                format!("{e} (a map's figure reads its CSV and the JSON beside it)"),
            )
        })?;
        serde_json::from_str(&text).map_err(|e| DataError::new(&json, format!("not JSON: {e}")))?
    };
    let grid: Grid = serde_json::from_value::<(GridAxis, GridAxis)>(serde_json::json!([
        summary["grid"]["x"],
        summary["grid"]["y"]
    ]))
    .ok()
    .and_then(|(x, y)| Grid::new(x, y).ok())
    .ok_or_else(|| DataError::new(&json, "no grid: not a `geardyn map` summary"))?;
    let scenario = Scenario::from_toml(
        summary["scenario"].as_str().unwrap_or(""),
        &json.display().to_string(),
    )
    .map_err(|e| DataError::new(&json, format!("its scenario: {e}")))?;
    let cells = map_cells(csv, &scenario, &grid)?;
    let map = RegimeMap {
        scenario: &scenario,
        grid: &grid,
        cells: &cells,
        colouring: plot.colouring,
    };
    let mut figure = regime_map(&map, plot.page, &description(plot));
    if let Some(range) = plot.x_range {
        figure.x.range = range;
    }
    if let Some(range) = plot.y_range {
        figure.y.range = range;
    }
    Ok(figure)
}

/// A regime map's data: what `geardyn map` computed, or read back from its files.
#[derive(Debug, Clone, Copy)]
pub struct RegimeMap<'a> {
    /// The map's base scenario.
    pub scenario: &'a Scenario,
    /// Its plane.
    pub grid: &'a Grid,
    /// Its cells (`None`: not computed).
    pub cells: &'a [Option<Cell>],
    /// What the colours show (default: the period; where no cell is periodic, λ if
    /// computed, else the DTE amplitude).
    pub colouring: Option<Colouring>,
}

/// The figure of a regime map: the cells as an image over the keys' axes (in their shown
/// units), the period's or the regime's colours as swatches, λ's or the DTE's as a colour
/// bar, and a title saying what it is; `description` says how it was made.
#[must_use]
pub fn regime_map(map: &RegimeMap<'_>, page: Page, description: &str) -> Figure {
    let (scenario, grid, cells) = (map.scenario, map.grid, map.cells);
    let colouring = map.colouring.unwrap_or_else(|| default_colouring(cells));
    let table = MapTable::of(scenario, grid);
    let (colours, legend) = maps::paint(cells, colouring, table.length_unit);
    let (fx, ux) = shown(&grid.x.name, scenario);
    let (fy, uy) = shown(&grid.y.name, scenario);
    let edges = |axis: &GridAxis, factor: f64| {
        let half = axis.spacing().abs() / 2.0;
        let (a, b) = (axis.from.min(axis.to) - half, axis.from.max(axis.to) + half);
        (a * factor, b * factor)
    };
    let (x_edges, y_edges) = (edges(&grid.x, fx), edges(&grid.y, fy));
    let image = cells_image(grid, &colours, [x_edges.0, x_edges.1, y_edges.0, y_edges.1]);
    let key = match legend {
        Legend::Categories(entries) => Key::Categories(entries),
        Legend::Scale {
            label,
            min,
            max,
            gradient,
        } => Key::Scale {
            label,
            min,
            max,
            colours: (0..64)
                .map(|k| gradient.eval_continuous(f64::from(k) / 63.0).into_array())
                .collect(),
        },
    };
    let done = cells.iter().flatten().count();
    let title = format!(
        "Regime map, {} × {} cells, {} · {}",
        grid.x.steps,
        grid.y.steps,
        geardyn::schema::Choice::label(colouring),
        scenario_name(scenario)
    );
    let mut notes = Vec::new();
    if done < grid.len() {
        notes.push(format!("{done} of {} cells computed", grid.len()));
    }
    Figure {
        page,
        provenance: Provenance {
            title: title.clone(),
            software: software(),
            scenario: scenario.to_toml(),
            description: description.to_string(),
        },
        title,
        x: Axis {
            label: label(&grid.x.name, ux),
            range: x_edges,
            log: false,
        },
        y: Axis {
            label: label(&grid.y.name, uy),
            range: y_edges,
            log: false,
        },
        layers: vec![Layer::Image(image)],
        key,
        notes,
    }
}

/// Shown value per stored value of a map axis and the shown unit (µm for metres).
/// (A state coordinate of a basin plane: 1 and b_c.) The window's map panel draws its axes so.
#[must_use]
pub fn shown(name: &str, scenario: &Scenario) -> (f64, &'static str) {
    ScenarioKey::named(name)
        .ok()
        .filter(|k| k.shape() == ValueShape::Real)
        .map_or((1.0, "b_c"), |k| (k.shown_factor(scenario), k.shown_unit()))
}

/// What shows structure where nothing is periodic: the period where a cell is, else λ where
/// computed, else the DTE amplitude.
fn default_colouring(cells: &[Option<Cell>]) -> Colouring {
    let cells = || cells.iter().flatten();
    if cells().any(|c| c.classification.period().is_some()) {
        Colouring::Period
    } else if cells().any(|c| c.lyapunov.is_some()) {
        Colouring::Lyapunov
    } else {
        Colouring::Amplitude
    }
}

/// The cells of a map's CSV, each at the grid index of its x and y.
fn map_cells(csv: &Path, scenario: &Scenario, grid: &Grid) -> Result<Vec<Option<Cell>>, DataError> {
    let text =
        geardyn::files::read_text(csv, 1 << 30).map_err(|e| DataError::new(csv, e.to_string()))?;
    let table = MapTable::of(scenario, grid);
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .ok_or_else(|| DataError::new(csv, "empty: no header and no rows"))?;
    if header != table.header() {
        return Err(DataError::new(
            csv,
            "its header is not the one of its JSON's map",
        ));
    }
    let mut cells = vec![None; grid.len()];
    for (k, row) in lines.enumerate() {
        let bad = |message: String| DataError::new(csv, format!("row {}: {message}", k + 1));
        let cell = table.parse(row).map_err(|e| bad(e.to_string()))?;
        let mut fields = row.split(',');
        let mut index = |axis: &GridAxis| -> Option<usize> {
            let v: f64 = fields.next()?.parse().ok()?;
            let i = ((v - axis.from) / axis.spacing()).round();
            (i >= 0.0 && i < axis.steps as f64).then_some(i as usize)
        };
        let (Some(i), Some(j)) = (index(&grid.x), index(&grid.y)) else {
            return Err(bad("its x or y is not on the JSON's grid".into()));
        };
        cells[j * grid.x.steps + i] = Some(cell);
    }
    if cells.iter().all(Option::is_none) {
        return Err(DataError::new(csv, "no rows under the header"));
    }
    Ok(cells)
}

/// The cells as an image (row 0 of the grid at the bottom), each cell a block of pixels so
/// that a viewer's smoothing cannot blur the cells into each other; cells not computed
/// transparent.
fn cells_image(grid: &Grid, colours: &[Option<Rgb>], extent: [f64; 4]) -> Image {
    let (nx, ny) = (grid.x.steps, grid.y.steps);
    let block = (800 / nx.max(ny)).max(1);
    let (width, height) = (nx * block, ny * block);
    let mut rgba = vec![0_u8; width * height * 4];
    let flip = |i: usize, n: usize, ascending: bool| if ascending { i } else { n - 1 - i };
    for (index, colour) in colours.iter().enumerate() {
        let Some([r, g, b]) = *colour else { continue };
        let (i, j) = grid.position(index);
        let (i, j) = (
            flip(i, nx, grid.x.to > grid.x.from),
            flip(j, ny, grid.y.to > grid.y.from),
        );
        for row in 0..block {
            let y = (ny - 1 - j) * block + row;
            let start = (y * width + i * block) * 4;
            for pixel in rgba[start..start + block * 4].chunks_exact_mut(4) {
                pixel.copy_from_slice(&[r, g, b, 255]);
            }
        }
    }
    Image {
        extent,
        width,
        height,
        rgba,
    }
}
