//! Files a run produces: CSV tables and the JSON summary. Each table takes only what it
//! writes (the columns, their scales and units, the samples), so the command line's report and
//! the window's live buffers go through the same functions. Files are written whole or not at
//! all ([`crate::files::write_atomic`]).

use serde::Serialize;

use crate::analysis::{Classification, LyapunovSpectrum, Spectrum, ZeroOne};
use crate::model::derived::speed_from_paper;
use crate::model::observables::Scales;
use crate::model::observables::{Dimension, ObservableName};
use crate::model::{Observable, UnitSystem};
use crate::simulation::RunReport;

mod studies;
mod summaries;
mod table;
mod words;

pub use studies::{DteMeasure, branch_table, branches_of, curves_of, sweep_of, sweep_table};
pub use summaries::{
    AttractorEntry, BasinsSummary, BranchSummary, Codim2Entry, ContinuationSummary, CurveEnd,
    CurveSummary, CurvesSummary, MapSummary, SpecialPoint, SweepSummary, neutral_directions,
};
pub use table::{Column, Table, Values, number};
pub use words::{
    floating_mesh, lyapunov_estimate, lyapunov_unit, lyapunov_words, run_headline, spectrum_line,
    spectrum_words, zero_one_disagreement, zero_one_line,
};

/// One strobe sample: grid index, τ and every observable (dimensionless).
pub type StrobeSample = (u64, f64, Vec<f64>);

/// The columns of a table: which observables, their scales and the units written.
#[derive(Debug, Clone, Copy)]
pub struct Columns<'a> {
    /// The observables, in column order.
    pub observables: &'a [Observable],
    /// Dimensionless-to-physical scales of the run.
    pub scales: Scales,
    /// Units of the file.
    pub units: UnitSystem,
}

impl Columns<'_> {
    /// The columns of a run's report in `units`.
    #[must_use]
    pub fn of(report: &RunReport, units: UnitSystem) -> Columns<'_> {
        Columns {
            observables: &report.observables,
            scales: Scales::new(&report.coefficients, &report.scenario.params),
            units,
        }
    }

    /// Each observable's column of the dimensionless `values` it takes: its name, unit and
    /// dimension, the values in the file's units.
    #[must_use]
    pub fn column(&self, observable: usize, values: impl Iterator<Item = f64>) -> Column {
        let o = &self.observables[observable];
        let dimension = o.quantity.dimension();
        let (factor, unit) = self.scales.unit(dimension, self.units);
        Column::new(
            crate::schema::Choice::word(o.key),
            Values::Numbers(values.map(|v| v * factor).collect()),
        )
        .in_unit(unit)
        .of(dimension)
    }

    /// The time column of the dimensionless `tau`: τ, or t in the file's unit.
    #[must_use]
    pub fn time(&self, tau: impl Iterator<Item = f64>) -> Column {
        let (factor, unit) = self.scales.time(self.units);
        let name = match self.units {
            UnitSystem::Dimensionless => "tau",
            UnitSystem::Physical => "t",
        };
        let unit = if self.units == UnitSystem::Physical {
            unit
        } else {
            ""
        };
        Column::new(name, Values::Numbers(tau.map(|t| t * factor).collect())).in_unit(unit)
    }
}

/// The history table (`history.csv`): τ (or t) and each observable of `columns` at every
/// sample; `values[j]` is observable `j`'s column, aligned with `tau`.
#[must_use]
pub fn history(columns: &Columns<'_>, tau: &[f64], values: &[&[f64]]) -> Table {
    Table::of(
        std::iter::once(columns.time(tau.iter().copied()))
            .chain(
                values
                    .iter()
                    .enumerate()
                    .map(|(j, v)| columns.column(j, v.iter().copied())),
            )
            .collect(),
    )
}

/// The Poincaré table (`poincare.csv`): strobe number, τ (or t) and every observable at each
/// strobe.
#[must_use]
pub fn poincare(columns: &Columns<'_>, strobes: &[StrobeSample], strobe_period: f64) -> Table {
    let strobe = strobes
        .iter()
        .map(|(_, tau, _)| (tau / strobe_period).round());
    let mut table = vec![
        Column::new("strobe", Values::Numbers(strobe.collect())),
        columns.time(strobes.iter().map(|(_, tau, _)| *tau)),
    ];
    table.extend(
        (0..columns.observables.len())
            .map(|j| columns.column(j, strobes.iter().map(|(_, _, row)| row[j]))),
    );
    Table::of(table)
}

/// The spectrum table (`spectrum.csv`) of observable `observable` of `columns`: frequency as
/// ω/ω_n, in Hz and in mesh orders of pair 1 (mesh frequency Ω = `speed`), and the amplitude.
#[must_use]
pub fn spectrum(
    columns: &Columns<'_>,
    observable: usize,
    spectrum: &Spectrum,
    speed: f64,
) -> Table {
    let omega_n = columns.scales.omega_n;
    let omega = &spectrum.frequency;
    let mut amplitude = columns.column(observable, spectrum.amplitude.iter().copied());
    amplitude.name = amplitude_column(columns.observables[observable].key);
    let numbers = |name: &str, unit: &str, values: Vec<f64>| {
        Column::new(name, Values::Numbers(values)).in_unit(unit)
    };
    Table::of(vec![
        numbers("omega", "omega_n", omega.clone()),
        numbers(
            "frequency",
            "Hz",
            omega
                .iter()
                .map(|w| w * omega_n / std::f64::consts::TAU)
                .collect(),
        ),
        numbers("order", "mesh 1", omega.iter().map(|w| w / speed).collect()),
        amplitude,
    ])
}

/// The name of a spectrum's amplitude column of `observable` (`y1g amplitude`).
#[must_use]
pub fn amplitude_column(observable: ObservableName) -> String {
    format!("{observable} amplitude")
}

/// The three tables of a run's report, by file name: history, Poincaré and spectrum.
#[must_use]
pub fn report_tables(report: &RunReport, units: UnitSystem) -> [(&'static str, Table); 3] {
    let columns = Columns::of(report, units);
    let h = &report.history;
    let values: Vec<&[f64]> = h.values.iter().map(Vec::as_slice).collect();
    [
        ("history.csv", history(&columns, &h.tau, &values)),
        (
            "poincare.csv",
            poincare(&columns, &h.strobes, report.outcome.strobe_period),
        ),
        (
            "spectrum.csv",
            spectrum(
                &columns,
                report.observable,
                &report.spectrum,
                report.coefficients.speed,
            ),
        ),
    ]
}

/// The three tables of a run's report as CSV files.
#[must_use]
pub fn report_csvs(report: &RunReport, units: UnitSystem) -> [(&'static str, Vec<u8>); 3] {
    report_tables(report, units).map(|(name, table)| (name, table.csv()))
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

/// The whole Lyapunov spectrum of a run (docs/model.md (L1)).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectrumSummary {
    /// λ_1 ≥ λ_2 ≥ … per strobe period.
    pub per_period: Vec<f64>,
    /// Their standard errors.
    pub errors: Vec<f64>,
    /// Σ λ_j per strobe period.
    pub sum_per_period: f64,
    /// The Jacobian's trace times the strobe period: what the sum must be (Liouville).
    pub trace_per_period: f64,
    /// The Kaplan–Yorke dimension.
    pub kaplan_yorke_dimension: f64,
    /// How it was computed.
    pub method: &'static str,
}

impl SpectrumSummary {
    /// `spectrum` (per unit τ) of a model whose Jacobian's trace is `jacobian_trace`, per
    /// strobe period `strobe_period` (τ).
    #[must_use]
    pub fn new(spectrum: &LyapunovSpectrum, jacobian_trace: f64, strobe_period: f64) -> Self {
        let per_period: Vec<f64> = spectrum
            .exponents
            .iter()
            .map(|l| l * strobe_period)
            .collect();
        Self {
            sum_per_period: per_period.iter().sum(),
            per_period,
            errors: spectrum.errors.iter().map(|e| e * strobe_period).collect(),
            trace_per_period: jacobian_trace * strobe_period,
            kaplan_yorke_dimension: spectrum.kaplan_yorke_dimension,
            method: SPECTRUM_METHOD,
        }
    }

    /// The spectrum of `report`, if it has one.
    #[must_use]
    pub fn of(report: &RunReport) -> Option<Self> {
        let spectrum = report.lyapunov_spectrum.as_ref()?;
        Some(Self::new(
            spectrum,
            report.jacobian_trace,
            report.outcome.strobe_period,
        ))
    }
}

/// The 0–1 test of a run (docs/model.md (L2)) beside the classification, which keeps λ as its
/// basis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZeroOneSummary {
    /// K: near 0 regular, near 1 chaotic.
    pub k: f64,
    /// Samples of the series (its last 2000 at most).
    pub samples: usize,
    /// What the series is.
    pub series: &'static str,
    /// `chaotic` (K > 1/2) or `regular`.
    pub verdict: &'static str,
    /// Whether λ's classification says the same (chaotic, or not), when λ was computed.
    pub agrees_with_lambda: Option<bool>,
}

impl ZeroOneSummary {
    /// `test` beside a run's `classification`, by λ when `lambda` (it was computed).
    #[must_use]
    pub fn new(test: ZeroOne, classification: Classification, lambda: bool) -> Self {
        Self {
            k: test.k,
            samples: test.samples,
            series: ZERO_ONE_SERIES,
            verdict: if test.chaotic() { "chaotic" } else { "regular" },
            agrees_with_lambda: lambda
                .then(|| test.chaotic() == (classification == Classification::Chaotic)),
        }
    }

    /// The 0–1 test of `report`, if it has one.
    #[must_use]
    pub fn of(report: &RunReport) -> Option<Self> {
        report
            .zero_one
            .map(|test| Self::new(test, report.classification(), report.lyapunov().is_some()))
    }
}

/// The 0–1 test's series, as summaries say it.
pub const ZERO_ONE_SERIES: &str =
    "the analysed observable once a mesh period of pair 1 over the record and the Lyapunov stretch";

/// How the spectrum is computed (docs/model.md (L1)).
pub const SPECTRUM_METHOD: &str =
    "RK4 variational equations on the step grid, QR re-orthonormalised every mesh period";

/// `summary.json`.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// periodic, quasi-periodic, chaotic, aperiodic (λ not computed) or diverged.
    pub classification: String,
    /// n, for a periodic response (in strobe periods).
    pub period: Option<usize>,
    /// Strobe: mesh or common.
    pub strobe: String,
    /// Strobe period in τ.
    pub strobe_period_tau: f64,
    /// Mesh periods of pair 1 in one strobe period.
    pub strobe_mesh_periods: u32,
    /// λ per strobe period.
    pub lyapunov_per_period: Option<f64>,
    /// Its standard error.
    pub lyapunov_error: Option<f64>,
    /// How λ was computed (the variational equations by RK4 on the step grid, whatever the
    /// integrator; docs/model.md §8).
    pub lyapunov_method: Option<&'static str>,
    /// λ per unit τ.
    pub lyapunov_per_tau: Option<f64>,
    /// The whole Lyapunov spectrum, when the scenario asked for it (`lyapunov_spectrum`).
    pub lyapunov_spectrum: Option<SpectrumSummary>,
    /// The 0–1 test for chaos, when the record and the Lyapunov stretch have 100 mesh periods.
    pub zero_one: Option<ZeroOneSummary>,
    /// Contact per mesh.
    pub contact: Vec<ContactEntry>,
    /// RMS of the dynamic transmission error δ1's fluctuation over the recorded window (in
    /// `units`).
    pub dte_rms: f64,
    /// Peak-to-peak of every observable over the recorded window (in `units`).
    pub amplitude: serde_json::Map<String, serde_json::Value>,
    /// Largest spectral peaks of the analysed observable.
    pub dominant_frequencies: Vec<FrequencySummary>,
    /// The spectrum's window: `rectangular` over whole periods of a periodic response (each
    /// line one bin wide), else the scenario's `window` over the whole record.
    pub spectrum_window: &'static str,
    /// The spectrum's bin width, Hz.
    pub spectrum_resolution_hz: f64,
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

/// How every λ is computed (docs/model.md §8).
pub const LYAPUNOV_METHOD: &str = "RK4 variational equations on the step grid";

/// The summary of a run.
#[must_use]
pub fn summary(report: &RunReport, units: UnitSystem) -> Summary {
    let scales = Scales::new(&report.coefficients, &report.scenario.params);
    let c = &report.coefficients;
    let outcome = &report.outcome;
    let amplitude = report
        .observables
        .iter()
        .zip(&report.amplitudes)
        .map(|(o, s)| {
            let factor = scales.unit(o.quantity.dimension(), units).0;
            (
                o.key.to_string(),
                serde_json::json!(s.peak_to_peak() * factor),
            )
        })
        .collect();
    let dimension = report.observables[report.observable].quantity.dimension();
    let lambda = outcome.lyapunov_per_period();
    let dte_rms = outcome.dte.rms_fluctuation() * scales.unit(Dimension::Length, units).0;
    Summary {
        classification: outcome.classification.name().to_string(),
        period: outcome.classification.period(),
        strobe: report.scenario.run.strobe.to_string(),
        strobe_period_tau: outcome.strobe_period,
        strobe_mesh_periods: report.strobe_meshes(),
        lyapunov_per_period: lambda.map(|l| l.0),
        lyapunov_error: lambda.map(|l| l.1),
        lyapunov_method: lambda.map(|_| LYAPUNOV_METHOD),
        lyapunov_per_tau: outcome.lyapunov.as_ref().map(|l| l.exponent),
        lyapunov_spectrum: SpectrumSummary::of(report),
        zero_one: ZeroOneSummary::of(report),
        contact: outcome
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
        dte_rms,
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
        observable: report.observables[report.observable].key.to_string(),
        units,
        model: c.model.describe(),
        speed: c.speed,
        paper_speed: c.speed / speed_from_paper(1.0, report.scenario.params.teeth_1g, c.omega_n),
        mesh_frequency_hz: c.speed * c.omega_n / std::f64::consts::TAU,
        spectrum_window: crate::schema::Choice::word(report.spectrum.window),
        spectrum_resolution_hz: report.spectrum.resolution() * c.omega_n / std::f64::consts::TAU,
        diverged: outcome.diverged.as_ref().map(ToString::to_string),
        warnings: report.warnings.clone(),
        elapsed_s: report.elapsed.as_secs_f64(),
    }
}

/// An RGBA image (`width` × `height`, 8 bits a channel, rows top down) as a PNG with text
/// chunks: `Software` (the geardyn version) and `text`'s (e.g. `Title`, `Scenario`: what made
/// it, so a figure in a report says how to make it again).
///
/// # Errors
/// The encoder's (pixels of the wrong size).
pub fn png_with_text(
    width: usize,
    height: usize,
    rgba: &[u8],
    text: &[(&str, String)],
) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width as u32, height as u32);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.add_itxt_chunk(
            "Software".into(),
            format!("geardyn {}", env!("CARGO_PKG_VERSION")),
        )?;
        for (key, value) in text {
            encoder.add_itxt_chunk((*key).to_string(), value.clone())?;
        }
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgba)?;
        writer.finish()?;
    }
    Ok(bytes)
}
