//! A simulation run over a gear model: integration along the step grid, recording in chunks,
//! cancellation and progress, and the analyses of one run ([`run`]).
//!
//! The grid is `τ_n = n·h` with `h = T_mesh / steps_per_period` (T_mesh = 2π/Ω, pair 1's mesh
//! period), so every strobe falls on a step. [`Session`] is the streaming interface:
//! [`Session::record`] advances a number of steps and returns a [`Chunk`] of samples;
//! [`Staged`] drives [`Members`] (a session, or a batch of members in SIMD lanes) through the
//! stages of a run (transient, record, Lyapunov): the one analysis path of `geardyn run`, the
//! live window, and every member of a sweep, a map and a basin picture.

mod integration;
mod session;
mod stages;
pub(crate) mod window;

use std::time::{Duration, Instant};

use crate::analysis::{Classification, ContactSummary};
use crate::analysis::{
    LyapunovEstimate, LyapunovSpectrum, Peak, RunningStats, Spectrum, ZeroOne, record_spectrum,
};
use crate::model::{Coefficients, Observable};
use crate::scenario::{Integrator, Scenario, ScenarioError};
use crate::solver::SolverError;

pub use integration::{Integration, grid_step, grid_steps};
pub use session::{
    Session, observable_index, response_period_samples, strobe_steps, train_strobe_steps,
};
pub use stages::{
    Members, Outcome, Plan, Samples, Settled, Stage, Staged, Tallying, Watch, classify_window,
    conclude, settle, settle_watching,
};

/// Samples of a stretch of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Chunk {
    /// τ of each kept sample.
    pub tau: Vec<f64>,
    /// One column per observable (dimensionless), aligned with `tau`.
    pub values: Vec<Vec<f64>>,
    /// Strobe samples: grid index, τ and every observable.
    pub strobes: Vec<(u64, f64, Vec<f64>)>,
    /// Set when the run diverged inside this chunk (the samples stop before it).
    pub diverged: Option<SolverError>,
}

impl Chunk {
    /// Appends the samples of the chunk that follows this one.
    fn append(&mut self, next: Self) {
        self.tau.extend(next.tau);
        if self.values.is_empty() {
            self.values = next.values;
        } else {
            for (column, more) in self.values.iter_mut().zip(next.values) {
                column.extend(more);
            }
        }
        self.strobes.extend(next.strobes);
    }
}

/// Why a run could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The observable does not exist in this model.
    #[error("unknown observable `{key}` for this model (available: {available})")]
    UnknownObservable { key: String, available: String },
    /// A state of the wrong size or with non-finite values was given to continue from.
    #[error("cannot continue from the given state: {0}")]
    BadState(String),
}

/// Observes a run: cancellation and progress.
pub trait Monitor: Sync {
    /// Polled between chunks; `true` stops the run.
    fn cancelled(&self) -> bool {
        false
    }
    /// Progress of a stage, `fraction ∈ [0, 1]`.
    fn progress(&self, _stage: Stage, _fraction: f64) {}
}

/// A monitor that never cancels and reports nothing.
pub struct Quiet;
impl Monitor for Quiet {}

/// Everything one run computes.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The scenario run.
    pub scenario: Scenario,
    /// Its dimensionless coefficients.
    pub coefficients: Coefficients,
    /// The model's observables (the columns of `history`).
    pub observables: Vec<Observable>,
    /// Index of the analysed observable in `observables`.
    pub observable: usize,
    /// The recorded window: τ, the observables (strided to at most [`MAX_HISTORY_SAMPLES`])
    /// and the strobes.
    pub history: Chunk,
    /// Spectrum of the analysed observable over the recorded window.
    pub spectrum: Spectrum,
    /// The largest peaks of `spectrum`.
    pub peaks: Vec<Peak>,
    /// What the analysis found.
    pub outcome: Outcome,
    /// The whole Lyapunov spectrum per unit τ, when asked for (`lyapunov_spectrum`) and the
    /// run got through its stages.
    pub lyapunov_spectrum: Option<LyapunovSpectrum>,
    /// The 0–1 test for chaos of the analysed observable once a mesh period over the record
    /// and the Lyapunov stretch (docs/model.md (L2)), when they have enough mesh periods and
    /// the run did not diverge.
    pub zero_one: Option<ZeroOne>,
    /// The trace of the model's Jacobian per unit τ, the sum the spectrum must have
    /// (Liouville; docs/model.md (L1)).
    pub jacobian_trace: f64,
    /// Statistics of every observable (the columns of `history`) over the record window,
    /// dimensionless: the amplitudes.
    pub amplitudes: Vec<RunningStats>,
    /// Whether the monitor cancelled the run.
    pub cancelled: bool,
    /// Wall time.
    pub elapsed: Duration,
    /// Things the user should know (coarse steps, short windows).
    pub warnings: Vec<String>,
}

impl RunReport {
    /// The response.
    #[must_use]
    pub fn classification(&self) -> Classification {
        self.outcome.classification
    }

    /// Largest Lyapunov exponent per unit τ (if computed).
    #[must_use]
    pub fn lyapunov(&self) -> Option<&LyapunovEstimate> {
        self.outcome.lyapunov.as_ref()
    }

    /// λ and its standard error per strobe period, if computed.
    #[must_use]
    pub fn lyapunov_per_period(&self) -> Option<(f64, f64)> {
        self.outcome.lyapunov_per_period()
    }

    /// Contact regime of each mesh.
    #[must_use]
    pub fn contact(&self) -> &[ContactSummary] {
        &self.outcome.contact
    }

    /// Mesh periods of pair 1 in one strobe period (the unit of λ per strobe period).
    #[must_use]
    pub fn strobe_meshes(&self) -> u32 {
        let mesh_period = std::f64::consts::TAU / self.coefficients.speed;
        (self.outcome.strobe_period / mesh_period).round() as u32
    }

    /// Why the run stopped early, if it diverged.
    #[must_use]
    pub fn diverged(&self) -> Option<&SolverError> {
        self.outcome.diverged.as_ref()
    }
}

/// Most samples a run keeps in its history (more steps are strided).
pub const MAX_HISTORY_SAMPLES: u64 = 1 << 20;

/// Grid steps per chunk of [`run`] outside the record window (cancellation and progress
/// granularity), in mesh periods.
const CHUNK_PERIODS: u64 = 16;

/// Runs a scenario: transient, recorded window, Lyapunov exponent ([`Staged`]), spectrum and
/// classification.
///
/// # Errors
/// An invalid scenario or observable. Divergence is not an error: the report says
/// [`Classification::Diverged`] and holds the samples up to it.
pub fn run(scenario: &Scenario, monitor: &dyn Monitor) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let session = Session::new(scenario)?;
    let settings = &scenario.run;
    let per_period = u64::from(settings.steps_per_period);
    let record_steps = per_period * u64::from(settings.record_periods);
    let stride = record_steps.div_ceil(MAX_HISTORY_SAMPLES).max(1);
    let warnings = warnings(&session);
    let mut staged = Staged::new(session);
    let mut history = Chunk::default();
    let mut cancelled = false;
    while staged.outcome().is_none() {
        if monitor.cancelled() {
            cancelled = true;
            break;
        }
        let stage = staged.stage();
        let chunk = staged.step(CHUNK_PERIODS * per_period, Samples::OnlyRecord(stride));
        if stage == Stage::Record {
            history.append(chunk);
        }
        monitor.progress(
            stage,
            if staged.stage() == stage {
                staged.fraction()
            } else {
                1.0
            },
        );
    }
    let session = staged.session();
    let mut warnings = warnings;
    let lyapunov_spectrum =
        if settings.lyapunov_spectrum && !cancelled && settings.lyapunov_periods > 0 {
            spectrum_after(session, staged.outcome(), monitor, &mut warnings)
        } else {
            None
        };
    let cancelled = cancelled || monitor.cancelled();
    let observables = session.model().observables();
    let observable = session.observable();
    let outcome = staged.outcome().cloned().unwrap_or_else(|| Outcome {
        classification: Classification::Aperiodic,
        lyapunov: None,
        strobe_period: session.strobe_steps(settings.strobe) as f64 * session.step_size(),
        contact: Vec::new(),
        dte: RunningStats::default(),
        diverged: None,
    });
    let signal = history
        .values
        .get(observable)
        .map(Vec::as_slice)
        .unwrap_or_default();
    // Over whole periods of a periodic response, where its period is whole in samples.
    let period = response_period_samples(
        session.coefficients(),
        settings,
        outcome.classification,
        stride,
    );
    let spectrum = record_spectrum(
        signal,
        stride as f64 * session.step_size(),
        period,
        settings.window,
    );
    let zero_one = session.zero_one();
    Ok(RunReport {
        scenario: scenario.clone(),
        coefficients: session.coefficients().clone(),
        observables,
        observable,
        peaks: spectrum.peaks(5),
        spectrum,
        history,
        outcome,
        lyapunov_spectrum,
        zero_one,
        jacobian_trace: session.jacobian_trace(),
        amplitudes: session.amplitudes().to_vec(),
        cancelled,
        elapsed: started.elapsed(),
        warnings,
    })
}

/// How far (relative) the spectrum's sum may miss the trace before a run warns: RK4's
/// determinant error, which shrinks with the step as h⁴ or faster (docs/model.md (L1)).
pub const SPECTRUM_SUM_TOLERANCE: f64 = 1e-3;

/// The spectrum from where `session` ended its stages (the attractor λ was measured on),
/// unless the run diverged; a divergence of its own becomes a warning.
fn spectrum_after(
    session: &Session,
    outcome: Option<&Outcome>,
    monitor: &dyn Monitor,
    warnings: &mut Vec<String>,
) -> Option<LyapunovSpectrum> {
    outcome.filter(|o| o.diverged.is_none())?;
    monitor.progress(Stage::Lyapunov, 0.0);
    match session.lyapunov_spectrum(&|| monitor.cancelled()) {
        Ok(spectrum) => {
            let (sum, trace) = (
                spectrum.exponents.iter().sum::<f64>(),
                session.jacobian_trace(),
            );
            let miss = (sum / trace - 1.0).abs();
            if miss > SPECTRUM_SUM_TOLERANCE {
                warnings.push(format!(
                    "the Lyapunov spectrum's sum misses the Jacobian's trace by {:.1e} of it (RK4's error): raise steps_per_period",
                    miss
                ));
            }
            Some(spectrum)
        }
        Err(e) => {
            warnings.push(format!("the Lyapunov spectrum was not computed: {e}"));
            None
        }
    }
}

/// Warnings about settings that make results unreliable.
pub fn warnings(session: &Session) -> Vec<String> {
    let settings = session.settings();
    let mut out = Vec::new();
    let highest = session.model().modes().last().map_or(1.0, |m| m.frequency);
    let resolution = session.step_size() * highest;
    if settings.integrator == Integrator::Rk4 && resolution > 0.2 {
        out.push(format!(
            "steps_per_period = {} gives h·ω_max = {resolution:.2} for the highest mode ({highest:.3} ω_n): raise steps_per_period to at least {} for accuracy",
            settings.steps_per_period,
            (f64::from(settings.steps_per_period) * resolution / 0.1).ceil()
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::with_model;

    /// The recording path takes the excitation from RK4's table and F̃ once per chunk; each
    /// recorded row must still be the model's observables at that time and state.
    #[test]
    fn recorded_observables_are_the_models_at_each_state() {
        let scenario = crate::scenario::preset("paper-fig4").expect("preset");
        let mut session = Session::new(&scenario).expect("session");
        // Three and a bit mesh periods, so the table wraps.
        let chunk = session.record(3 * 256 + 17, 1);
        with_model!(session.model(), system => {
            let width = chunk.values.len();
            for k in [0, 1, 255, 256, 600, chunk.tau.len() - 1] {
                let y = std::array::from_fn(|j| chunk.values[j][k]);
                let mut expected = vec![0.0; width];
                system.observe(chunk.tau[k], &y, &mut expected);
                for (j, want) in expected.iter().enumerate() {
                    let got = chunk.values[j][k];
                    assert!((got - want).abs() <= 1e-12 * (1.0 + want.abs()), "sample {k}, column {j}: {got} vs {want}");
                }
            }
        });
    }

    /// The live window drives the same stages in small chunks: its findings must be those of
    /// a whole run, number for number.
    #[test]
    fn small_chunks_find_exactly_what_a_whole_run_finds() {
        let scenario = crate::scenario::preset("paper-fig4")
            .and_then(|s| {
                s.with_assignments(&[
                    "transient_periods=40",
                    "record_periods=24",
                    "lyapunov_periods=50",
                ])
            })
            .expect("scenario");
        let whole = run(&scenario, &Quiet).expect("run");
        let mut staged = Staged::new(Session::new(&scenario).expect("session"));
        while staged.outcome().is_none() {
            let _ = staged.step(37, Samples::Every(1));
        }
        assert_eq!(staged.outcome(), Some(&whole.outcome));
        assert_eq!(staged.session().amplitudes(), whole.amplitudes.as_slice());
        assert!(whole.outcome.lyapunov.is_some());
    }
}
