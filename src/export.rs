//! Files a run produces: CSV tables and the JSON summary, each written whole or not at all
//! (to a temporary file in the same directory, then renamed over the target).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::model::derived::speed_from_paper;
use crate::model::observables::Scales;
use crate::model::{Coefficients, Observable, UnitSystem};
use crate::simulation::RunReport;
use crate::sweep::SweepPoint;

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {source}")]
pub struct ExportError {
    /// The target.
    pub path: PathBuf,
    /// The cause.
    #[source]
    pub source: std::io::Error,
}

/// Writes `bytes` to `path` atomically: a temporary sibling file, flushed and synced, then
/// renamed over `path`. On failure the target is untouched and the temporary file removed.
///
/// # Errors
/// Any I/O failure, with the path.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    let fail = |source| ExportError {
        path: path.to_path_buf(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut temp = tempfile::NamedTempFile::new_in(dir).map_err(fail)?;
    temp.write_all(bytes).map_err(fail)?;
    temp.as_file().sync_all().map_err(fail)?;
    temp.persist(path).map_err(|e| fail(e.error))?;
    Ok(())
}

/// Display scales of a run's coefficients.
#[must_use]
pub fn scales(c: &Coefficients, reference_length: f64, mesh_stiffness: f64) -> Scales {
    Scales {
        reference_length,
        omega_n: c.omega_n,
        force: mesh_stiffness * reference_length,
    }
}

fn report_scales(report: &RunReport) -> Scales {
    let p = &report.scenario.params;
    scales(&report.coefficients, p.reference_length, p.mesh_stiffness)
}

/// A CSV table as text: a header row, then rows of numbers.
#[must_use]
pub fn csv_text(headers: &[String], rows: impl Iterator<Item = Vec<f64>>) -> Vec<u8> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    // Writing into a Vec cannot fail.
    let _ = writer.write_record(headers);
    for row in rows {
        let _ = writer.write_record(row.iter().map(|v| format!("{v:.10e}")));
    }
    writer.into_inner().unwrap_or_default()
}

/// Headers and factors of the observables in `units`.
fn columns(
    observables: &[Observable],
    scales: &Scales,
    units: UnitSystem,
) -> (Vec<String>, Vec<f64>) {
    observables
        .iter()
        .map(|o| {
            (
                o.header(scales, units),
                scales.unit(o.quantity.dimension(), units).0,
            )
        })
        .unzip()
}

/// `history.csv`: τ (or t) and every observable at every kept sample.
#[must_use]
pub fn history_csv(report: &RunReport, units: UnitSystem) -> Vec<u8> {
    let scales = report_scales(report);
    let (time_factor, time_unit) = scales.time(units);
    let (mut headers, factors) = columns(&report.observables, &scales, units);
    headers.insert(
        0,
        if units == UnitSystem::Physical {
            format!("t [{time_unit}]")
        } else {
            "tau".into()
        },
    );
    let h = &report.history;
    csv_text(
        &headers,
        (0..h.tau.len()).map(|k| {
            std::iter::once(h.tau[k] * time_factor)
                .chain(h.values.iter().zip(&factors).map(|(c, f)| c[k] * f))
                .collect()
        }),
    )
}

/// `poincare.csv`: strobe number, τ and every observable at each strobe.
#[must_use]
pub fn poincare_csv(report: &RunReport, units: UnitSystem) -> Vec<u8> {
    let scales = report_scales(report);
    let (time_factor, time_unit) = scales.time(units);
    let (observables, factors) = columns(&report.observables, &scales, units);
    let time = if units == UnitSystem::Physical {
        format!("t [{time_unit}]")
    } else {
        "tau".into()
    };
    let headers: Vec<String> = ["strobe".to_string(), time]
        .into_iter()
        .chain(observables)
        .collect();
    let period = report.strobe_period;
    csv_text(
        &headers,
        report.history.strobes.iter().map(|(_, tau, row)| {
            [(tau / period).round(), tau * time_factor]
                .into_iter()
                .chain(row.iter().zip(&factors).map(|(v, f)| v * f))
                .collect()
        }),
    )
}

/// `spectrum.csv`: frequency as ω/ω_n, in Hz and in mesh orders, and the amplitude.
#[must_use]
pub fn spectrum_csv(report: &RunReport, units: UnitSystem) -> Vec<u8> {
    let scales = report_scales(report);
    let observable = &report.observables[report.observable];
    let (factor, unit) = scales.unit(observable.quantity.dimension(), units);
    let headers = vec![
        "omega [omega_n]".to_string(),
        "frequency [Hz]".to_string(),
        "order [mesh 1]".to_string(),
        format!("{} amplitude [{unit}]", observable.key),
    ];
    let c = &report.coefficients;
    let s = &report.spectrum;
    csv_text(
        &headers,
        s.frequency.iter().zip(&s.amplitude).map(|(w, a)| {
            vec![
                *w,
                w * c.omega_n / std::f64::consts::TAU,
                w / c.speed,
                a * factor,
            ]
        }),
    )
}

/// One dominant frequency in `summary.json`.
#[derive(Debug, Serialize)]
pub struct FrequencySummary {
    /// ω/ω_n.
    pub omega: f64,
    /// Hz.
    pub hz: f64,
    /// Mesh orders of pair 1.
    pub order: f64,
    /// Amplitude (in the file's units).
    pub amplitude: f64,
}

/// Contact of one mesh in `summary.json`.
#[derive(Debug, Serialize)]
pub struct ContactEntry {
    /// 1 or 2.
    pub mesh: usize,
    /// Fraction of time in drive-side contact.
    pub drive: f64,
    /// Fraction of time separated.
    pub separated: f64,
    /// Fraction of time in back-side contact.
    pub back: f64,
    /// The regime.
    pub regime: String,
}

/// `summary.json`.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// periodic, quasi-periodic, chaotic or diverged.
    pub classification: String,
    /// n, for a periodic response (in strobe periods).
    pub period: Option<usize>,
    /// Strobe: mesh or common.
    pub strobe: String,
    /// Strobe period in τ.
    pub strobe_period_tau: f64,
    /// λ per strobe period.
    pub lyapunov_per_period: Option<f64>,
    /// Its standard error.
    pub lyapunov_error: Option<f64>,
    /// λ per unit τ.
    pub lyapunov_per_tau: Option<f64>,
    /// Contact per mesh.
    pub contact: Vec<ContactEntry>,
    /// Peak-to-peak of every observable over the recorded window (in `units`).
    pub amplitude: serde_json::Map<String, serde_json::Value>,
    /// Largest spectral peaks of the analysed observable.
    pub dominant_frequencies: Vec<FrequencySummary>,
    /// The analysed observable.
    pub observable: String,
    /// Units of amplitudes.
    pub units: UnitSystem,
    /// Model description.
    pub model: String,
    /// Ω.
    pub speed: f64,
    /// The paper's ω.
    pub paper_speed: f64,
    /// Mesh frequency of pair 1, Hz.
    pub mesh_frequency_hz: f64,
    /// Why the run diverged.
    pub diverged: Option<String>,
    /// Warnings.
    pub warnings: Vec<String>,
    /// Wall time, s.
    pub elapsed_s: f64,
}

/// The summary of a run.
#[must_use]
pub fn summary(report: &RunReport, units: UnitSystem) -> Summary {
    let scales = report_scales(report);
    let c = &report.coefficients;
    let amplitude = report
        .observables
        .iter()
        .zip(&report.history.stats)
        .map(|(o, s)| {
            let factor = scales.unit(o.quantity.dimension(), units).0;
            (o.key.clone(), serde_json::json!(s.peak_to_peak() * factor))
        })
        .collect();
    let dimension = report.observables[report.observable].quantity.dimension();
    let lambda = report.lyapunov_per_period();
    Summary {
        classification: report.classification.name().to_string(),
        period: report.classification.period(),
        strobe: format!("{:?}", report.scenario.run.strobe).to_lowercase(),
        strobe_period_tau: report.strobe_period,
        lyapunov_per_period: lambda.map(|l| l.0),
        lyapunov_error: lambda.map(|l| l.1),
        lyapunov_per_tau: report.lyapunov.as_ref().map(|l| l.exponent),
        contact: report
            .contact
            .iter()
            .enumerate()
            .map(|(i, s)| ContactEntry {
                mesh: i + 1,
                drive: s.drive,
                separated: s.separated,
                back: s.back,
                regime: s.regime.label().to_string(),
            })
            .collect(),
        amplitude,
        dominant_frequencies: report
            .peaks
            .iter()
            .map(|p| FrequencySummary {
                omega: p.frequency,
                hz: p.frequency * c.omega_n / std::f64::consts::TAU,
                order: p.frequency / c.speed,
                amplitude: p.amplitude * scales.unit(dimension, units).0,
            })
            .collect(),
        observable: report.observables[report.observable].key.clone(),
        units,
        model: c.model.describe(),
        speed: c.speed,
        paper_speed: c.speed / speed_from_paper(1.0, report.scenario.params.teeth_1g, c.omega_n),
        mesh_frequency_hz: c.speed * c.omega_n / std::f64::consts::TAU,
        diverged: report.diverged.as_ref().map(ToString::to_string),
        warnings: report.warnings.clone(),
        elapsed_s: report.elapsed.as_secs_f64(),
    }
}

/// A sweep as CSV: one row per Poincaré point, with the frequency-response columns.
#[must_use]
pub fn sweep_csv(
    key: &str,
    observable: &str,
    points: &[SweepPoint],
    observable_unit: (f64, &str),
    length: (f64, &str),
) -> Vec<u8> {
    let headers = vec![
        key.to_string(),
        "direction".to_string(),
        "point".to_string(),
        format!("{observable} [{}]", observable_unit.1),
        format!("dte_rms [{}]", length.1),
        format!("dte_peak_to_peak [{}]", length.1),
        "diverged".to_string(),
    ];
    let mut writer = csv::Writer::from_writer(Vec::new());
    let _ = writer.write_record(&headers);
    for p in points {
        let direction = if p.downward { "down" } else { "up" };
        let diverged = if p.diverged.is_some() {
            "true"
        } else {
            "false"
        };
        let rows: Vec<Option<f64>> = if p.poincare.is_empty() {
            vec![None]
        } else {
            p.poincare.iter().copied().map(Some).collect()
        };
        for (k, value) in rows.iter().enumerate() {
            let number = |v: f64, factor: f64| format!("{:.10e}", v * factor);
            let _ = writer.write_record([
                format!("{:.10e}", p.value),
                direction.to_string(),
                k.to_string(),
                value
                    .map(|v| number(v, observable_unit.0))
                    .unwrap_or_default(),
                number(p.dte_rms, length.0),
                number(p.dte_peak_to_peak, length.0),
                diverged.to_string(),
            ]);
        }
    }
    writer.into_inner().unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_whole_or_leaves_the_old_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("out.csv");
        write_atomic(&path, b"old").expect("writes");
        write_atomic(&path, b"new contents").expect("writes");
        assert_eq!(std::fs::read(&path).expect("reads"), b"new contents");
        // A target in a missing directory fails and leaves nothing behind.
        let missing = dir.path().join("no/such/dir/out.csv");
        assert!(write_atomic(&missing, b"x").is_err());
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).expect("dir").collect();
        assert_eq!(leftovers.len(), 1, "only out.csv remains");
    }
}
