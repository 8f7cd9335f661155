//! `geardyn basins`: a grid of initial conditions on the Poincaré section, the attractor each
//! settles on, as CSV (one row per cell), a JSON file of the attractors and optionally a PNG.

use std::path::Path;

use serde::Serialize;

use crate::files;
use crate::maps::{self, BasinSpec, Grid, Label};
use crate::scenario::Scenario;

use super::map::{CellLengths, Plane, write_png};
use super::{Failure, Progress, out};

/// What the command line asks a basin picture for.
#[derive(Debug, Clone, clap::Args)]
pub struct Request {
    /// The plane: two state coordinates (e.g. z1 and z1_dot; dimensionless, b_c and b_c per
    /// unit τ) and their ranges; the others start at the static equilibrium.
    #[command(flatten)]
    pub plane: Plane,
    /// Stage lengths of each cell.
    #[command(flatten)]
    pub lengths: CellLengths,
    /// Also write the picture as a PNG (what it shows is in its text chunks).
    #[arg(long)]
    pub png: Option<std::path::PathBuf>,
}

/// Computes the basins and writes `path`, its `.json` and the PNG if asked.
///
/// # Errors
/// Bad input or an unwritable path (exit 2).
pub fn run(scenario: &Scenario, request: &Request, path: &Path) -> Result<(), Failure> {
    let grid = request.plane.grid(scenario)?;
    let base = request.lengths.apply(scenario)?;
    let spec = BasinSpec::new(&base, grid).map_err(Failure::Input)?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    let started = std::time::Instant::now();
    let progress = Progress::new(Some("basins"));
    let basins = maps::basins(&base, &spec, &progress, &mut |_, _| {}).map_err(Failure::input)?;
    drop(progress);
    files::write_atomic_with(path, |out| {
        maps::basins_csv(&spec.grid, &basins.labels, &basins.attractors, out)
    })
    .map_err(Failure::input)?;
    let summary = Summary::of(&base, &spec, &basins);
    let json_path = path.with_extension("json");
    let json = serde_json::to_string_pretty(&summary).map_err(anyhow::Error::from)?;
    out::write(&json_path, json.as_bytes())?;
    if let Some(png_path) = &request.png {
        let title = format!(
            "geardyn basins: {} × {} on the Poincaré section",
            spec.grid.x.name, spec.grid.y.name
        );
        let picture = maps::paint_basins(&basins.labels, &basins.attractors);
        write_png(png_path, &base, &spec.grid, picture, title)?;
    }
    out::line(format_args!(
        "{} cells of {} × {} in {:.2} s: {}; written to {} and {}",
        spec.grid.len(),
        spec.grid.x.name,
        spec.grid.y.name,
        started.elapsed().as_secs_f64(),
        summary.shares(),
        path.display(),
        json_path.display()
    ))
}

/// One attractor in `FILE.json`.
#[derive(Debug, Serialize)]
struct AttractorEntry {
    id: usize,
    classification: String,
    period: Option<usize>,
    /// A Poincaré point on it: state coordinate → value (dimensionless).
    point: serde_json::Map<String, serde_json::Value>,
    /// Every Poincaré point of a periodic attractor (n of them), in the order of `point`'s keys.
    points: Vec<Vec<f64>>,
    /// Fraction of the cells that settle on it.
    basin_fraction: f64,
}

/// `FILE.json`.
#[derive(Debug, Serialize)]
struct Summary {
    grid: Grid,
    cells: usize,
    attractors: Vec<AttractorEntry>,
    diverged_fraction: f64,
    unsettled_fraction: f64,
    version: &'static str,
    scenario: String,
}

impl Summary {
    fn of(base: &Scenario, spec: &BasinSpec, basins: &maps::Basins) -> Self {
        let names = maps::state_names(base);
        Self {
            grid: spec.grid.clone(),
            cells: basins.labels.len(),
            attractors: basins
                .attractors
                .iter()
                .map(|a| AttractorEntry {
                    id: a.id,
                    classification: a.classification.name().to_string(),
                    period: a.classification.period(),
                    point: names
                        .iter()
                        .zip(a.points.first().into_iter().flatten())
                        .map(|(n, v)| (n.clone(), serde_json::json!(v)))
                        .collect(),
                    points: a.points.clone(),
                    basin_fraction: basins.fraction(Label::Attractor(a.id)),
                })
                .collect(),
            diverged_fraction: basins.fraction(Label::Diverged),
            unsettled_fraction: basins.fraction(Label::Unsettled),
            version: env!("CARGO_PKG_VERSION"),
            scenario: base.to_toml(),
        }
    }

    /// "attractor 1 (period-1) 62 %, attractor 2 (period-1) 38 %".
    fn shares(&self) -> String {
        let mut parts: Vec<String> = self
            .attractors
            .iter()
            .map(|a| {
                let kind = a
                    .period
                    .map_or(a.classification.clone(), |p| format!("period-{p}"));
                format!(
                    "attractor {} ({kind}) {:.1} %",
                    a.id,
                    100.0 * a.basin_fraction
                )
            })
            .collect();
        for (name, f) in [
            ("diverged", self.diverged_fraction),
            ("unsettled", self.unsettled_fraction),
        ] {
            if f > 0.0 {
                parts.push(format!("{name} {:.1} %", 100.0 * f));
            }
        }
        parts.join(", ")
    }
}
