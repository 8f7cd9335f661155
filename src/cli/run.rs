//! `geardyn run`: one scenario, its tables and its summary.

use std::path::Path;

use anyhow::Context;

use geardyn::export;
use geardyn::scenario::Scenario;
use geardyn::simulation;

use super::{Failure, Progress, out};

/// Integrates `scenario` and writes `history.csv`, `poincare.csv`, `spectrum.csv`,
/// `summary.json` and `scenario.toml` (the scenario itself: `geardyn run --params
/// DIR/scenario.toml` reproduces the run) into `dir`.
///
/// # Errors
/// Bad input or an unwritable directory (exit 2); a diverged run (exit 3, files written).
pub fn run(scenario: &Scenario, dir: &Path) -> Result<(), Failure> {
    out::create_dir(dir)?;
    let report = simulation::run(scenario, &Progress::new(None)).map_err(Failure::input)?;
    let units = scenario.run.units;
    for (name, bytes) in export::report_csvs(&report, units) {
        out::write(&dir.join(name), &bytes)?;
    }
    out::write(&dir.join("scenario.toml"), scenario.to_toml().as_bytes())?;
    let summary = export::summary(&report, units);
    let json = serde_json::to_string_pretty(&summary).context("summary")?;
    out::write(&dir.join("summary.json"), json.as_bytes())?;
    for warning in &report.warnings {
        eprintln!("warning: {warning}");
    }
    out::line(format_args!(
        "{}; files in {} ({:.2} s)",
        export::run_headline(&report),
        dir.display(),
        summary.elapsed_s
    ))?;
    if let Some(words) = export::spectrum_words(&report) {
        out::line(format_args!("{words}"))?;
    }
    if let Some(words) = export::zero_one_disagreement(&report) {
        eprintln!("note: {words} (the classification keeps λ)");
    }
    match report.diverged() {
        Some(e) => Err(Failure::Diverged(format!("the run diverged: {e}"))),
        None => Ok(()),
    }
}
