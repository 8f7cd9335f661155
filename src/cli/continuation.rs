//! `geardyn continue`: periodic orbits followed in one parameter, with their stability and
//! special points; one CSV row per branch point and a JSON file of the special points.

use std::path::Path;

use geardyn::export::{self, ContinuationSummary};
use geardyn::request::ContinuationRequest;
use geardyn::scenario::Scenario;

use super::{Failure, Progress, out};

/// Continues the orbit a run settles on at `from` and writes `path` (CSV) and its
/// `.json` beside it.
///
/// # Errors
/// Bad input, no orbit at the start, an unwritable path (exit 2).
pub fn run(scenario: &Scenario, request: &ContinuationRequest, path: &Path) -> Result<(), Failure> {
    let started = std::time::Instant::now();
    let progress = Progress::new(Some("continue"));
    let (base, spec, branches) = request.run(scenario, &progress)?;
    let key = spec.key;
    drop(progress);
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        out::create_dir(parent)?;
    }
    out::write(path, &export::branches_of(&base, key, &branches).csv())?;
    let json = serde_json::to_string_pretty(&ContinuationSummary::of(&base, key.name(), &branches))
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
                    neutral_words(export::neutral_directions(b)),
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

/// How the line says that an orbit is not isolated (docs/model.md §10, the anchor condition).
fn neutral_words(neutral: usize) -> String {
    match neutral {
        0 => String::new(),
        1 => ", 1 neutral direction (a free coordinate) fixed by an anchor condition".into(),
        n => format!(", {n} neutral directions (free coordinates) fixed by anchor conditions"),
    }
}
