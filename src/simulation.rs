//! A simulation run over a gear model: integration along the step grid, recording in chunks,
//! cancellation and progress, and the analyses of one run ([`run`]).
//!
//! The grid is `τ_n = n·h` with `h = T_mesh / steps_per_period` (T_mesh = 2π/Ω, pair 1's mesh
//! period), so every strobe falls on a step. [`Session`] is the streaming interface a
//! background worker uses: [`Session::record`] advances a number of steps and returns a
//! [`Chunk`] of samples; the state can be read, replaced and continued.

use std::time::{Duration, Instant};

use crate::analysis::{
    ChaosCriterion, Classification, ContactCounter, ContactState, ContactSummary, LyapunovEstimate,
    LyapunovSettings, Peak, RunningStats, Spectrum, Strobe, amplitude_spectrum, classify,
    detect_period, largest_lyapunov,
};
use crate::model::{Coefficients, GearTrain, MeshForcing, Model, Observable, build};
use crate::scenario::{Integrator, RunSettings, Scenario, ScenarioError};
use crate::solver::dopri5::{Dopri5, Tolerances};
use crate::solver::rk4::Rk4Grid;
use crate::solver::{SolverError, check_bounded};
use crate::with_model;

/// Most adaptive steps between two grid points before the run is stopped.
const MAX_STEPS_PER_GRID_POINT: usize = 100_000;

/// How a grid integration advances.
enum Method<const N: usize, const NM: usize> {
    Rk4(Rk4Grid<N, GearTrain<N, NM>>),
    Dopri5 {
        system: GearTrain<N, NM>,
        solver: Box<Dopri5<N>>,
    },
}

/// Integration of one gear train along the step grid.
pub struct Integration<const N: usize, const NM: usize> {
    method: Method<N, NM>,
    step: f64,
    index: u64,
    state: [f64; N],
    bound: f64,
}

impl<const N: usize, const NM: usize> Integration<N, NM> {
    /// Starts `system` at grid point `index` in `state`.
    #[must_use]
    pub fn new(
        system: GearTrain<N, NM>,
        settings: &RunSettings,
        state: [f64; N],
        index: u64,
    ) -> Self {
        let mesh_period = std::f64::consts::TAU / system.meshes[0].frequency;
        let step = mesh_period / f64::from(settings.steps_per_period);
        let method = match settings.integrator {
            Integrator::Rk4 => {
                let periods = (system.excitation_period / mesh_period).round().max(1.0) as usize;
                Method::Rk4(Rk4Grid::new(
                    system,
                    settings.steps_per_period as usize * periods,
                ))
            }
            Integrator::Dopri5 => {
                let tolerances = Tolerances {
                    rtol: settings.rtol,
                    atol: settings.atol,
                };
                let solver = Dopri5::new(
                    &system,
                    index as f64 * step,
                    state,
                    tolerances,
                    mesh_period / 8.0,
                );
                Method::Dopri5 {
                    system,
                    solver: Box::new(solver),
                }
            }
        };
        Self {
            method,
            step,
            index,
            state,
            bound: settings.divergence_bound,
        }
    }

    /// The system.
    #[must_use]
    pub fn system(&self) -> &GearTrain<N, NM> {
        match &self.method {
            Method::Rk4(grid) => grid.system(),
            Method::Dopri5 { system, .. } => system,
        }
    }

    /// Current grid index.
    #[must_use]
    pub fn index(&self) -> u64 {
        self.index
    }

    /// Current state.
    #[must_use]
    pub fn state(&self) -> &[f64; N] {
        &self.state
    }

    /// Step size h.
    #[must_use]
    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// The excitation at grid point `n` (tabulated for RK4).
    #[must_use]
    pub fn forcing(&self, n: u64) -> [MeshForcing; NM] {
        match &self.method {
            Method::Rk4(grid) => *grid.forcing_at(n),
            Method::Dopri5 { system, .. } => system.mesh_forcing(n as f64 * self.step),
        }
    }

    /// Advances `steps` grid points, calling `visit(index, state)` at each new one.
    ///
    /// # Errors
    /// Divergence (the state stays at the last bounded grid point) or adaptive-step failure.
    pub fn advance(
        &mut self,
        steps: u64,
        mut visit: impl FnMut(u64, &[f64; N]),
    ) -> Result<(), SolverError> {
        self.advance_forced(steps, |n, y, _| visit(n, y))
    }

    /// [`Self::advance`], also handing `visit` the excitation at each grid point ([`Self::forcing`]:
    /// RK4's table, so observing a step costs no sin or cos).
    ///
    /// # Errors
    /// As [`Self::advance`].
    pub fn advance_forced(
        &mut self,
        steps: u64,
        mut visit: impl FnMut(u64, &[f64; N], &[MeshForcing; NM]),
    ) -> Result<(), SolverError> {
        let step = self.step;
        let bound = self.bound;
        let Self {
            method,
            index,
            state,
            ..
        } = self;
        match method {
            Method::Rk4(grid) => {
                let mut y = *state;
                grid.run(*index, steps, &mut y, bound, |n, y| {
                    *index = n;
                    *state = *y;
                    visit(n, y, grid.forcing_at(n));
                })
            }
            Method::Dopri5 { system, solver } => {
                for _ in 0..steps {
                    let t = (*index + 1) as f64 * step;
                    let y = solver.advance_to(system, t, bound, MAX_STEPS_PER_GRID_POINT)?;
                    check_bounded(t, &y, bound)?;
                    *index += 1;
                    *state = y;
                    visit(*index, state, &system.mesh_forcing(t));
                }
                Ok(())
            }
        }
    }
}

/// Samples of a stretch of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Chunk {
    /// τ of each kept sample.
    pub tau: Vec<f64>,
    /// One column per observable (dimensionless), aligned with `tau`.
    pub values: Vec<Vec<f64>>,
    /// Strobe samples: grid index, τ and every observable.
    pub strobes: Vec<(u64, f64, Vec<f64>)>,
    /// Contact states of each mesh over every step of the chunk.
    pub contact: Vec<ContactCounter>,
    /// Statistics of each observable over every step of the chunk.
    pub stats: Vec<RunningStats>,
    /// Set when the run diverged inside this chunk (the samples stop before it).
    pub diverged: Option<SolverError>,
}

/// The object-safe face of an [`Integration`] of any model shape.
trait Stepper: Send {
    fn record(&mut self, steps: u64, stride: u64, strobe_steps: u64) -> Chunk;
    fn advance_quietly(&mut self, steps: u64) -> Result<(), SolverError>;
    fn state(&self) -> Vec<f64>;
    fn index(&self) -> u64;
    fn step_size(&self) -> f64;
    fn lyapunov(
        &self,
        settings: &LyapunovSettings,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<LyapunovEstimate, SolverError>;
}

impl<const N: usize, const NM: usize> Stepper for Integration<N, NM> {
    fn record(&mut self, steps: u64, stride: u64, strobe_steps: u64) -> Chunk {
        let observables = N + 3 * NM + 1;
        let mut chunk = Chunk {
            values: vec![Vec::with_capacity((steps / stride.max(1)) as usize + 1); observables],
            contact: vec![ContactCounter::default(); NM],
            stats: vec![RunningStats::default(); observables],
            ..Chunk::default()
        };
        let step = self.step;
        let system = self.system().clone();
        let static_force = system.static_mesh_force();
        let mut row = vec![0.0; observables];
        let result = self.advance_forced(steps, |n, y, forcing| {
            let tau = n as f64 * step;
            system.observe_forced(y, forcing, static_force, &mut row);
            for (s, v) in chunk.stats.iter_mut().zip(&row) {
                s.push(*v);
            }
            for (i, counter) in chunk.contact.iter_mut().enumerate() {
                counter.push(ContactState::of(row[N + 3 * i], system.meshes[i].backlash));
            }
            if n % stride.max(1) == 0 {
                chunk.tau.push(tau);
                for (column, v) in chunk.values.iter_mut().zip(&row) {
                    column.push(*v);
                }
            }
            if n % strobe_steps.max(1) == 0 {
                chunk.strobes.push((n, tau, row.clone()));
            }
        });
        chunk.diverged = result.err();
        chunk
    }

    fn advance_quietly(&mut self, steps: u64) -> Result<(), SolverError> {
        self.advance(steps, |_, _| {})
    }

    fn state(&self) -> Vec<f64> {
        self.state.to_vec()
    }

    fn index(&self) -> u64 {
        self.index
    }

    fn step_size(&self) -> f64 {
        self.step
    }

    fn lyapunov(
        &self,
        settings: &LyapunovSettings,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<LyapunovEstimate, SolverError> {
        largest_lyapunov(
            self.system(),
            self.index as f64 * self.step,
            self.state,
            settings,
            cancelled,
        )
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

/// A streaming simulation of one scenario (what a background worker drives).
pub struct Session {
    stepper: Box<dyn Stepper>,
    model: Model,
    coefficients: Coefficients,
    settings: RunSettings,
}

fn stepper<const N: usize, const NM: usize>(
    system: &GearTrain<N, NM>,
    settings: &RunSettings,
    start: Option<(&[f64], u64)>,
) -> Result<Box<dyn Stepper>, RunError> {
    let mut state = system.equilibrium;
    let mut index = 0;
    if let Some((values, at)) = start {
        if values.len() != N || values.iter().any(|v| !v.is_finite()) {
            return Err(RunError::BadState(format!(
                "expected {N} finite values, got {values:?}"
            )));
        }
        state.copy_from_slice(values);
        index = at;
    }
    Ok(Box::new(Integration::new(
        system.clone(),
        settings,
        state,
        index,
    )))
}

impl Session {
    /// Starts `scenario` from its static equilibrium.
    ///
    /// # Errors
    /// An unknown observable.
    pub fn new(scenario: &Scenario) -> Result<Self, RunError> {
        Self::start(scenario, None)
    }

    /// Starts `scenario` from `state` at grid index `index` ("continue"); the state must have
    /// the model's size.
    ///
    /// # Errors
    /// A state of the wrong size or non-finite, an unknown observable.
    pub fn resume(scenario: &Scenario, state: &[f64], index: u64) -> Result<Self, RunError> {
        Self::start(scenario, Some((state, index)))
    }

    fn start(scenario: &Scenario, start: Option<(&[f64], u64)>) -> Result<Self, RunError> {
        let coefficients = Coefficients::new(&scenario.params);
        let model = build(&coefficients);
        if model.observable(&scenario.run.observable).is_none() {
            return Err(RunError::UnknownObservable {
                key: scenario.run.observable.clone(),
                available: model
                    .observables()
                    .iter()
                    .map(|o| o.key.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let stepper = with_model!(&model, sys => stepper(sys, &scenario.run, start)?);
        Ok(Self {
            stepper,
            model,
            coefficients,
            settings: scenario.run.clone(),
        })
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Its dimensionless coefficients.
    #[must_use]
    pub fn coefficients(&self) -> &Coefficients {
        &self.coefficients
    }

    /// The run settings.
    #[must_use]
    pub fn settings(&self) -> &RunSettings {
        &self.settings
    }

    /// Grid steps between two strobes of `strobe`.
    #[must_use]
    pub fn strobe_steps(&self, strobe: Strobe) -> u64 {
        let periods = match strobe {
            Strobe::Mesh => 1,
            Strobe::Common => self.coefficients.common_period_meshes,
        };
        u64::from(self.settings.steps_per_period) * u64::from(periods)
    }

    /// Step size h (τ).
    #[must_use]
    pub fn step_size(&self) -> f64 {
        self.stepper.step_size()
    }

    /// Current τ.
    #[must_use]
    pub fn tau(&self) -> f64 {
        self.stepper.index() as f64 * self.stepper.step_size()
    }

    /// Current grid index.
    #[must_use]
    pub fn index(&self) -> u64 {
        self.stepper.index()
    }

    /// Current state.
    #[must_use]
    pub fn state(&self) -> Vec<f64> {
        self.stepper.state()
    }

    /// Advances `steps` without recording.
    ///
    /// # Errors
    /// Divergence.
    pub fn advance(&mut self, steps: u64) -> Result<(), SolverError> {
        self.stepper.advance_quietly(steps)
    }

    /// Advances `steps`, keeping every `stride`-th sample and the strobes of the configured
    /// strobe.
    pub fn record(&mut self, steps: u64, stride: u64) -> Chunk {
        let strobe_steps = self.strobe_steps(self.settings.strobe);
        self.stepper.record(steps, stride, strobe_steps)
    }

    /// Largest Lyapunov exponent from the current state (the session does not move).
    ///
    /// # Errors
    /// Divergence.
    pub fn lyapunov(
        &self,
        mesh_periods: u32,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<LyapunovEstimate, SolverError> {
        let settings = LyapunovSettings {
            step: self.step_size(),
            steps_per_renormalisation: self.settings.steps_per_period as usize,
            renormalisations: mesh_periods as usize,
            discard_fraction: 0.2,
            blocks: 10,
            bound: self.settings.divergence_bound,
        };
        self.stepper.lyapunov(&settings, cancelled)
    }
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

/// Stages of [`run`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Discarding the transient.
    Transient,
    /// Recording.
    Record,
    /// Integrating the variational equations.
    Lyapunov,
}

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
    /// The recorded window.
    pub history: Chunk,
    /// Spectrum of the analysed observable over the recorded window.
    pub spectrum: Spectrum,
    /// The largest peaks of `spectrum`.
    pub peaks: Vec<Peak>,
    /// Largest Lyapunov exponent per unit τ (if computed).
    pub lyapunov: Option<LyapunovEstimate>,
    /// Strobe period, τ.
    pub strobe_period: f64,
    /// The response.
    pub classification: Classification,
    /// Contact regime of each mesh.
    pub contact: Vec<ContactSummary>,
    /// Why the run stopped early, if it diverged.
    pub diverged: Option<SolverError>,
    /// Whether the monitor cancelled the run.
    pub cancelled: bool,
    /// Wall time.
    pub elapsed: Duration,
    /// Things the user should know (coarse steps, short windows).
    pub warnings: Vec<String>,
}

impl RunReport {
    /// λ and its error per strobe period, if computed.
    #[must_use]
    pub fn lyapunov_per_period(&self) -> Option<(f64, f64)> {
        self.lyapunov.as_ref().map(|l| {
            (
                l.exponent * self.strobe_period,
                l.error * self.strobe_period,
            )
        })
    }
}

/// Most samples a run keeps in its history (more steps are strided).
pub const MAX_HISTORY_SAMPLES: u64 = 1 << 20;

/// Advances `session` by `steps` in chunks of whole mesh periods, reporting progress; returns
/// `Ok(false)` when cancelled.
fn advance_monitored(
    session: &mut Session,
    steps: u64,
    monitor: &dyn Monitor,
    stage: Stage,
) -> Result<bool, SolverError> {
    let chunk = u64::from(session.settings.steps_per_period).max(1);
    let mut done = 0;
    while done < steps {
        if monitor.cancelled() {
            return Ok(false);
        }
        let n = chunk.min(steps - done);
        session.advance(n)?;
        done += n;
        monitor.progress(stage, done as f64 / steps as f64);
    }
    Ok(true)
}

/// Runs a scenario: transient, recorded window, spectrum, Lyapunov exponent, classification.
///
/// # Errors
/// An invalid scenario or observable. Divergence is not an error: the report says
/// [`Classification::Diverged`] and holds the samples up to it.
pub fn run(scenario: &Scenario, monitor: &dyn Monitor) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let mut session = Session::new(scenario)?;
    let settings = scenario.run.clone();
    let per_period = u64::from(settings.steps_per_period);
    let observables = session.model.observables();
    let observable = observables
        .iter()
        .position(|o| o.key == settings.observable)
        .unwrap_or(0);
    let mut diverged = None;
    let mut cancelled = false;
    match advance_monitored(
        &mut session,
        per_period * u64::from(settings.transient_periods),
        monitor,
        Stage::Transient,
    ) {
        Ok(finished) => cancelled = !finished,
        Err(e) => diverged = Some(e),
    }
    let record_steps = per_period * u64::from(settings.record_periods);
    let stride = record_steps.div_ceil(MAX_HISTORY_SAMPLES).max(1);
    let mut history = Chunk::default();
    if diverged.is_none() && !cancelled {
        history = session.record(record_steps, stride);
        monitor.progress(Stage::Record, 1.0);
        diverged = history.diverged.clone();
    }
    let strobe_period = session.strobe_steps(settings.strobe) as f64 * session.step_size();
    let lyapunov = if diverged.is_none() && !cancelled && settings.lyapunov_periods > 0 {
        match session.lyapunov(settings.lyapunov_periods, &|| monitor.cancelled()) {
            Ok(estimate) => Some(estimate),
            Err(e) => {
                diverged = Some(e);
                None
            }
        }
    } else {
        None
    };
    monitor.progress(Stage::Lyapunov, 1.0);
    let signal = history
        .values
        .get(observable)
        .map(Vec::as_slice)
        .unwrap_or_default();
    let spectrum = amplitude_spectrum(
        signal,
        stride as f64 * session.step_size(),
        settings.window,
        true,
    );
    let peaks = spectrum.peaks(5);
    let coordinates = 2 * session.model.coordinates().len();
    let classification = if diverged.is_some() {
        Classification::Diverged
    } else {
        let period = detect_period(
            &strobe_states(&history, coordinates),
            settings.max_period as usize,
            period_tolerance(&history, coordinates),
        );
        let lambda = lyapunov
            .as_ref()
            .map(|l| (l.exponent * strobe_period, l.error * strobe_period));
        classify(period, lambda, &ChaosCriterion::default())
    };
    let warnings = warnings(&session, &settings);
    Ok(RunReport {
        scenario: scenario.clone(),
        coefficients: session.coefficients.clone(),
        observables,
        observable,
        contact: history
            .contact
            .iter()
            .map(ContactCounter::summary)
            .collect(),
        history,
        spectrum,
        peaks,
        lyapunov,
        strobe_period,
        classification,
        diverged,
        cancelled,
        elapsed: started.elapsed(),
        warnings,
    })
}

/// The state part (coordinates and velocities) of each strobe sample.
fn strobe_states(history: &Chunk, coordinates: usize) -> Vec<Vec<f64>> {
    history
        .strobes
        .iter()
        .map(|(_, _, row)| row[..coordinates].to_vec())
        .collect()
}

/// Tolerance for repeating Poincaré points, in b_c (and b_c per unit τ): 1e-3 of the larger of
/// b_c and the largest peak-to-peak motion of any state component. Slowly decaying support
/// modes (ζ ≈ 0.002 reaches them only through the mesh) leave residuals far below that.
fn period_tolerance(history: &Chunk, coordinates: usize) -> f64 {
    let spread = history
        .stats
        .iter()
        .take(coordinates)
        .map(RunningStats::peak_to_peak)
        .fold(0.0, f64::max);
    1e-3 * spread.max(1.0)
}

/// Warnings about settings that make results unreliable.
fn warnings(session: &Session, settings: &RunSettings) -> Vec<String> {
    let mut out = Vec::new();
    let highest = session.model.modes().last().map_or(1.0, |m| m.frequency);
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
}
