//! `geardyn curves`: the special points of one-parameter continuations in x, followed through
//! the plane of x and y as curves; one CSV row per curve point and a JSON file of each
//! curve's ends and codimension-two points.

use std::path::Path;

use geardyn::export::{self, CurvesSummary};
use geardyn::orbits;
use geardyn::request::CurvesRequest;
use geardyn::scenario::Scenario;

use super::{Failure, Progress, map, out};

/// Follows the curves and writes `path` (CSV) and its `.json` beside it.
///
/// # Errors
/// Bad input, no orbit at a seed's start, an unwritable path (exit 2).
pub fn run(scenario: &Scenario, request: &CurvesRequest, path: &Path) -> Result<(), Failure> {
    let spec = request.prepare(scenario)?;
    let started = std::time::Instant::now();
    let progress = Progress::new(Some("curves"));
    let curves = orbits::curves(scenario, &spec, &progress).map_err(Failure::input)?;
    drop(progress);
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    let (x, y) = (spec.x.0, spec.y.0);
    let table = export::curves_of(scenario, x, y, &curves);
    let summary = CurvesSummary::of(scenario, x.name(), y.name(), &curves);
    map::write_csv_and_json(path, |out| out.write_all(&table.csv()), &summary)?;
    let points: usize = curves.iter().map(|c| c.points.len()).sum();
    let codim2: Vec<String> = curves
        .iter()
        .flat_map(|c| &c.codim2)
        .map(|p| format!("{} at ({:.4}, {:.4})", p.kind, p.at.0, p.at.1))
        .collect();
    out::line(format_args!(
        "{} curve{}, {points} points in all, in {:.2} s ({}); {}; written to {} and {}",
        curves.len(),
        if curves.len() == 1 { "" } else { "s" },
        started.elapsed().as_secs_f64(),
        curves
            .iter()
            .map(|c| format!(
                "{} of period {}, {} points: {} / {}",
                c.condition.special().word(),
                c.period,
                c.points.len(),
                c.ends[0],
                c.ends[1]
            ))
            .collect::<Vec<_>>()
            .join("; "),
        if codim2.is_empty() {
            "no codimension-two points".to_string()
        } else {
            codim2.join(", ")
        },
        path.display(),
        path.with_extension("json").display()
    ))
}
