//! `geardyn continue`: periodic orbits followed in one parameter, with their stability and
//! special points; one CSV row per branch point and a JSON file of the special points.

use std::path::Path;

use serde::Serialize;

use geardyn::export::{self, Columns};
use geardyn::model::observables::Scales;
use geardyn::model::{Coefficients, build};
use geardyn::orbits::{Branch, ContinuationSpec, OrbitError, Special, continue_range};
use geardyn::scenario::Scenario;
use geardyn::schema::short_number;

use super::sweep::{StudyRange, study};
use super::{Failure, Progress, out};

/// What the command line asks a continuation for.
#[derive(Debug, Clone, clap::Args)]
pub struct Request {
    /// The key and its range: the branches start from the orbits a run settles on at either
    /// end.
    #[command(flatten)]
    pub range: StudyRange,
    /// Period of the start orbit, in excitation periods.
    #[arg(long, default_value_t = 1)]
    pub period: u32,
    /// Most points per branch.
    #[arg(long, default_value_t = 300)]
    pub max_points: usize,
    /// First step, in the key's units (default: 1/100 of the range).
    #[arg(long)]
    pub step: Option<f64>,
}

/// Most points per branch.
const MAX_POINTS: usize = 100_000;

/// Continues the orbit a run settles on at `from` and writes `path` (CSV) and its
/// `.json` beside it.
///
/// # Errors
/// Bad input, no orbit at the start, an unwritable path (exit 2).
pub fn run(scenario: &Scenario, request: &Request, path: &Path) -> Result<(), Failure> {
    let (key, from, to) = study(scenario, &request.range)?;
    if !(2..=MAX_POINTS).contains(&request.max_points) {
        return Err(Failure::Input(format!(
            "--max-points = {} is outside the allowed range [2, {MAX_POINTS}]",
            request.max_points
        )));
    }
    if !(1..=64).contains(&request.period) {
        return Err(Failure::Input(format!(
            "--period = {} is outside the allowed range [1, 64]",
            request.period
        )));
    }
    let base = scenario.with_value(key, from).map_err(Failure::input)?;
    scenario.with_value(key, to).map_err(Failure::input)?;
    let coefficients = Coefficients::new(&base.params);
    let spec = ContinuationSpec {
        key,
        from,
        to,
        max_points: request.max_points,
        step: request.step.unwrap_or((to - from).abs() / 100.0),
        samples: base.run.steps_per_period * coefficients.common_period_meshes,
    };
    let started = std::time::Instant::now();
    let progress = Progress::new(Some("continue"));
    let branches =
        continue_range(scenario, &spec, request.period, &progress).map_err(|e| match e {
            OrbitError::Run(e) => Failure::input(e),
            e => Failure::Input(format!(
                "no period-{} orbit where a run settles at {} = {}: {e}",
                request.period,
                key.name(),
                short_number(from)
            )),
        })?;
    drop(progress);
    let scales = Scales::new(&coefficients, &base.params);
    let observables = build(&coefficients).observables();
    let columns = Columns {
        observables: &observables,
        scales,
        units: base.run.units,
    };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    out::write(path, &export::branch_csv(key.name(), &columns, &branches))?;
    let json = serde_json::to_string_pretty(&Summary::of(&base, key.name(), &branches))
        .map_err(anyhow::Error::from)?;
    let json_path = path.with_extension("json");
    out::write(&json_path, json.as_bytes())?;
    let points: usize = branches.iter().map(|b| b.points.len()).sum();
    let special = branches
        .iter()
        .flat_map(|b| &b.points)
        .filter_map(|p| p.special.map(|s| format!("{} at {:.4}", s.word(), p.param)))
        .collect::<Vec<_>>();
    out::line(format_args!(
        "{} branch{}, {} points in all, in {:.2} s ({}); {}; written to {} and {}",
        branches.len(),
        if branches.len() == 1 { "" } else { "es" },
        points,
        started.elapsed().as_secs_f64(),
        branches
            .iter()
            .map(|b| match b.points.first() {
                Some(start) => format!(
                    "period {} from {:.4}{}: {}",
                    start.orbit.period,
                    start.param,
                    neutral_words(neutral_directions(b)),
                    b.end
                ),
                None => b.end.to_string(),
            })
            .collect::<Vec<_>>()
            .join("; "),
        if special.is_empty() {
            "no special points".to_string()
        } else {
            special.join(", ")
        },
        path.display(),
        json_path.display()
    ))
}

/// The most neutral directions (multipliers 1 of a free coordinate) an orbit of the branch has.
fn neutral_directions(branch: &Branch) -> usize {
    branch
        .points
        .iter()
        .map(|p| p.orbit.neutral)
        .max()
        .unwrap_or(0)
}

/// How the line says that an orbit is not isolated (docs/model.md §10, the anchor condition).
fn neutral_words(neutral: usize) -> String {
    match neutral {
        0 => String::new(),
        1 => ", 1 neutral direction (a free coordinate) fixed by an anchor condition".into(),
        n => format!(", {n} neutral directions (free coordinates) fixed by anchor conditions"),
    }
}

/// `FILE.json`: the scenario, and each branch's special points with their multipliers.
#[derive(Debug, Serialize)]
struct Summary {
    key: String,
    scenario: String,
    branches: Vec<BranchSummary>,
}

#[derive(Debug, Serialize)]
struct BranchSummary {
    period: u32,
    points: usize,
    end: String,
    neutral_directions: usize,
    special_points: Vec<SpecialPoint>,
}

#[derive(Debug, Serialize)]
struct SpecialPoint {
    kind: &'static str,
    mesh: Option<usize>,
    value: f64,
    stable: bool,
    multipliers: Vec<[f64; 2]>,
    state: Vec<f64>,
}

impl Summary {
    fn of(scenario: &Scenario, key: &str, branches: &[Branch]) -> Self {
        Self {
            key: key.to_string(),
            scenario: scenario.to_toml(),
            branches: branches
                .iter()
                .map(|b| BranchSummary {
                    period: b.points.first().map_or(0, |p| p.orbit.period),
                    points: b.points.len(),
                    end: b.end.clone(),
                    neutral_directions: neutral_directions(b),
                    special_points: b
                        .points
                        .iter()
                        .filter_map(|p| {
                            let kind = p.special?;
                            Some(SpecialPoint {
                                kind: kind.word(),
                                mesh: match kind {
                                    Special::Grazing { mesh } => Some(mesh + 1),
                                    _ => None,
                                },
                                value: p.param,
                                stable: p.orbit.stable(),
                                multipliers: p
                                    .orbit
                                    .multipliers
                                    .iter()
                                    .map(|m| [m.re, m.im])
                                    .collect(),
                                state: p.orbit.state.clone(),
                            })
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}
