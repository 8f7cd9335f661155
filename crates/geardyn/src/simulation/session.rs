//! A streaming simulation of one scenario, whatever the model's shape: [`Session::record`]
//! advances a number of grid steps and returns a [`Chunk`] of samples; a tangent can ride
//! along for the Lyapunov exponent; the state can be read and continued. A session is the one
//! member of [`Members`] that [`super::Staged`] drives through the stages of `geardyn run` and
//! of the live window; it keeps its record window ([`Tally`], strobes, amplitudes) itself.

use crate::analysis::lyapunov::Renormaliser;
use crate::analysis::{
    Classification, LyapunovEstimate, LyapunovSpectrum, RunningStats, Strobe, ZeroOne,
    zero_one_test,
};
use crate::model::{Coefficients, GearTrain, Model, Observable, ObservableName, build};
use crate::scenario::{RunSettings, Scenario};
use crate::solver::SolverError;
use crate::with_model;

use super::integration::Integration;
use super::stages::{Members, Tallying};
use super::window::{Record, Tally};
use super::{Chunk, RunError};

/// What a session's record window has seen.
struct Window<const N: usize, const NM: usize> {
    tally: Tally<f64, N, NM>,
    /// Statistics of every observable (kept with [`Tallying::WithAmplitudes`]).
    amplitudes: Vec<RunningStats>,
    /// The state part of each strobe.
    strobes: Vec<Vec<f64>>,
    /// The observable at each strobe.
    poincare: Vec<f64>,
    /// The observable at the start of each mesh period of pair 1 over the record window and
    /// the Lyapunov stretch: the 0–1 test's series (docs/model.md (L2)).
    series: Vec<f64>,
}

impl<const N: usize, const NM: usize> Default for Window<N, NM> {
    fn default() -> Self {
        Self {
            tally: Tally::default(),
            amplitudes: Vec::new(),
            strobes: Vec::new(),
            poincare: Vec::new(),
            series: Vec::new(),
        }
    }
}

/// An [`Integration`] of one shape with its record window.
struct Stepping<const N: usize, const NM: usize> {
    integration: Integration<N, NM>,
    window: Window<N, NM>,
    observable: usize,
    /// Grid steps a mesh period of pair 1.
    steps_per_period: u64,
}

/// The object-safe face of a [`Stepping`] of any model shape.
trait Stepper: Send {
    fn advance(
        &mut self,
        steps: u64,
        stride: Option<u64>,
        strobe_steps: u64,
        tallying: Tallying,
    ) -> Chunk;
    fn state(&self) -> Vec<f64>;
    fn index(&self) -> u64;
    fn step_size(&self) -> f64;
    fn begin_tangent(&mut self, every: u64);
    fn tangent_estimate(&self) -> Option<LyapunovEstimate>;
    fn end_tangent(&mut self) -> Option<LyapunovEstimate>;
    fn lyapunov_spectrum(
        &self,
        renormalisations: usize,
        every: u64,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<LyapunovSpectrum, SolverError>;
    fn jacobian_trace(&self) -> f64;
    fn record(&self) -> Record;
    fn strobes(&self) -> &[Vec<f64>];
    fn poincare(&self) -> &[f64];
    fn series(&self) -> &[f64];
    fn amplitudes(&self) -> &[RunningStats];
}

impl<const N: usize, const NM: usize> Stepping<N, NM> {
    /// Advances `steps` keeping nothing but, with `series`, the observable at the start of
    /// each mesh period (the 0–1 test's series).
    fn advance_series(&mut self, steps: u64, series: bool) -> Result<(), SolverError> {
        if !series {
            return self.integration.advance(steps, |_, _| {});
        }
        let system = self.integration.system().clone();
        let static_force = system.static_mesh_force();
        let (observable, per_period) = (self.observable, self.steps_per_period);
        let mut row = vec![0.0; N + 3 * NM + 1];
        let kept = &mut self.window.series;
        self.integration.advance_forced(steps, |n, y, forcing| {
            if n % per_period == 0 {
                system.observe_forced(y, forcing, static_force, &mut row);
                kept.push(row[observable]);
            }
        })
    }
}

impl<const N: usize, const NM: usize> Stepper for Stepping<N, NM> {
    fn advance(
        &mut self,
        steps: u64,
        stride: Option<u64>,
        strobe_steps: u64,
        tallying: Tallying,
    ) -> Chunk {
        if stride.is_none() && !tallying.in_window() {
            return Chunk {
                diverged: self
                    .advance_series(steps, tallying == Tallying::Series)
                    .err(),
                ..Chunk::default()
            };
        }
        let observables = N + 3 * NM + 1;
        let stride = stride.map(|s| s.max(1));
        let mut chunk = Chunk {
            values: match stride {
                Some(s) => vec![Vec::with_capacity((steps / s) as usize + 1); observables],
                None => Vec::new(),
            },
            ..Chunk::default()
        };
        let window = &mut self.window;
        if tallying == Tallying::WithAmplitudes && window.amplitudes.is_empty() {
            window.amplitudes = vec![RunningStats::default(); observables];
        }
        let step = self.integration.step_size();
        let system: GearTrain<N, NM> = self.integration.system().clone();
        let backlash: [f64; NM] = std::array::from_fn(|i| system.meshes[i].backlash);
        let static_force = system.static_mesh_force();
        let observable = self.observable;
        let strobe_steps = strobe_steps.max(1);
        let per_period = self.steps_per_period;
        let mut row = vec![0.0; observables];
        let result = self.integration.advance_forced(steps, |n, y, forcing| {
            let sampled = stride.is_some_and(|s| n % s == 0);
            let strobed = n % strobe_steps == 0;
            let amplitudes = tallying == Tallying::WithAmplitudes;
            let meshed = tallying != Tallying::Off && n % per_period == 0;
            let observed = sampled || strobed || amplitudes || meshed;
            if observed {
                system.observe_forced(y, forcing, static_force, &mut row);
            }
            if meshed {
                window.series.push(row[observable]);
            }
            if tallying.in_window() {
                // δ_i is a column of the row when it was observed.
                let deflections: [f64; NM] = std::array::from_fn(|i| {
                    if observed {
                        row[N + 3 * i]
                    } else {
                        system.mesh_state(i, y, &forcing[i]).deflection
                    }
                });
                window.tally.push(y, &deflections, &backlash);
                if amplitudes {
                    for (s, v) in window.amplitudes.iter_mut().zip(&row) {
                        s.push(*v);
                    }
                }
                if strobed {
                    window.strobes.push(y.to_vec());
                    window.poincare.push(row[observable]);
                }
            }
            if sampled {
                chunk.tau.push(n as f64 * step);
                for (column, v) in chunk.values.iter_mut().zip(&row) {
                    column.push(*v);
                }
            }
            if strobed && stride.is_some() {
                chunk.strobes.push((n, n as f64 * step, row.clone()));
            }
        });
        chunk.diverged = result.err();
        chunk
    }

    fn state(&self) -> Vec<f64> {
        self.integration.state().to_vec()
    }

    fn index(&self) -> u64 {
        self.integration.index()
    }

    fn step_size(&self) -> f64 {
        self.integration.step_size()
    }

    fn begin_tangent(&mut self, every: u64) {
        self.integration.begin_tangent(every);
    }

    fn tangent_estimate(&self) -> Option<LyapunovEstimate> {
        self.integration.tangent().map(Renormaliser::estimate)
    }

    fn end_tangent(&mut self) -> Option<LyapunovEstimate> {
        self.integration.end_tangent().map(|r| r.estimate())
    }

    fn lyapunov_spectrum(
        &self,
        renormalisations: usize,
        every: u64,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<LyapunovSpectrum, SolverError> {
        self.integration
            .lyapunov_spectrum(renormalisations, every, cancelled)
    }

    fn jacobian_trace(&self) -> f64 {
        self.integration.system().trace()
    }

    fn record(&self) -> Record {
        self.window.tally.member(0)
    }

    fn strobes(&self) -> &[Vec<f64>] {
        &self.window.strobes
    }

    fn poincare(&self) -> &[f64] {
        &self.window.poincare
    }

    fn series(&self) -> &[f64] {
        &self.window.series
    }

    fn amplitudes(&self) -> &[RunningStats] {
        &self.window.amplitudes
    }
}

/// A streaming simulation of one scenario (what a run and the live worker drive).
pub struct Session {
    stepper: Box<dyn Stepper>,
    model: Model,
    coefficients: Coefficients,
    settings: RunSettings,
    observable: usize,
    /// Why the last stretch stopped early, if it diverged.
    diverged: Option<SolverError>,
    /// Taken out of a run by its caller.
    retired: bool,
}

/// Index of the observable `key` among `observables` (a model's).
///
/// # Errors
/// [`RunError::UnknownObservable`] listing the model's observables.
pub fn observable_index(
    observables: &[Observable],
    key: ObservableName,
) -> Result<usize, RunError> {
    observables
        .iter()
        .position(|o| o.key == key)
        .ok_or_else(|| RunError::UnknownObservable {
            key: key.to_string(),
            available: observables
                .iter()
                .map(|o| o.key.to_string())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Grid steps between two strobes of `strobe` (mesh: one mesh period of pair 1; common: the
/// period of both meshes' excitation).
#[must_use]
pub fn strobe_steps(coefficients: &Coefficients, run: &RunSettings, strobe: Strobe) -> u64 {
    strobe_grid_steps(coefficients.common_period_meshes, run, strobe)
}

/// Samples (every `stride` grid steps) in one period of a periodic response
/// (`classification` period-n), or `None` when it is not periodic or its period is not a whole
/// number of samples. The period is n strobes made whole with the excitation's common period:
/// a motion that repeats at the mesh strobe repeats in full only when both meshes' excitation
/// does too (their least common multiple). The spectrum is taken over whole such periods.
#[must_use]
pub fn response_period_samples(
    coefficients: &Coefficients,
    run: &RunSettings,
    classification: Classification,
    stride: u64,
) -> Option<usize> {
    let Classification::Periodic { period } = classification else {
        return None;
    };
    let strobes = period as u64 * strobe_steps(coefficients, run, run.strobe);
    let common = strobe_steps(coefficients, run, Strobe::Common);
    if strobes == 0 || common == 0 || stride == 0 {
        return None;
    }
    let steps = strobes / crate::model::gcd(strobes, common) * common;
    steps
        .is_multiple_of(stride)
        .then(|| (steps / stride) as usize)
}

/// [`strobe_steps`] of a train's scenario.
#[must_use]
pub fn train_strobe_steps<const N: usize, const NM: usize>(
    system: &GearTrain<N, NM>,
    run: &RunSettings,
    strobe: Strobe,
) -> u64 {
    strobe_grid_steps(system.excitation_meshes, run, strobe)
}

fn strobe_grid_steps(excitation_meshes: u32, run: &RunSettings, strobe: Strobe) -> u64 {
    let periods = match strobe {
        Strobe::Mesh => 1,
        Strobe::Common => excitation_meshes,
    };
    u64::from(run.steps_per_period) * u64::from(periods)
}

fn stepper<const N: usize, const NM: usize>(
    system: &GearTrain<N, NM>,
    settings: &RunSettings,
    start: Option<(&[f64], u64)>,
    observable: usize,
) -> Result<Box<dyn Stepper>, RunError> {
    let (state, index) = match start {
        None => (system.equilibrium, 0),
        Some((values, at)) => {
            let state: [f64; N] = values
                .try_into()
                .ok()
                .filter(|v: &[f64; N]| v.iter().all(|x| x.is_finite()))
                .ok_or_else(|| {
                    RunError::BadState(format!("expected {N} finite values, got {values:?}"))
                })?;
            (state, at)
        }
    };
    Ok(Box::new(Stepping {
        integration: Integration::new(system.clone(), settings, state, index),
        window: Window::default(),
        observable,
        steps_per_period: u64::from(settings.steps_per_period),
    }))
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
        let observable = observable_index(&model.observables(), scenario.run.observable)?;
        let stepper = with_model!(&model, sys => stepper(sys, &scenario.run, start, observable)?);
        Ok(Self {
            stepper,
            model,
            coefficients,
            settings: scenario.run.clone(),
            observable,
            diverged: None,
            retired: false,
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

    /// Index of the scenario's observable among the model's observables.
    #[must_use]
    pub fn observable(&self) -> usize {
        self.observable
    }

    /// Grid steps between two strobes of `strobe`.
    #[must_use]
    pub fn strobe_steps(&self, strobe: Strobe) -> u64 {
        strobe_steps(&self.coefficients, &self.settings, strobe)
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

    /// Advances `steps` without keeping samples.
    ///
    /// # Errors
    /// Divergence.
    pub fn advance(&mut self, steps: u64) -> Result<(), SolverError> {
        let strobe_steps = self.strobe_steps(self.settings.strobe);
        match self
            .stepper
            .advance(steps, None, strobe_steps, Tallying::Off)
            .diverged
        {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Advances `steps`, keeping every `stride`-th sample and the strobes of the configured
    /// strobe.
    pub fn record(&mut self, steps: u64, stride: u64) -> Chunk {
        let strobe_steps = self.strobe_steps(self.settings.strobe);
        self.stepper
            .advance(steps, Some(stride), strobe_steps, Tallying::Off)
    }

    /// Statistics of every observable over the record window so far (dimensionless; empty
    /// unless the window kept them: [`super::Plan::amplitudes`]).
    #[must_use]
    pub fn amplitudes(&self) -> &[RunningStats] {
        self.stepper.amplitudes()
    }

    /// From now on a tangent rides along, renormalised every mesh period (the variational
    /// equations by RK4 on the grid, docs/model.md §8).
    pub fn begin_lyapunov(&mut self) {
        self.stepper
            .begin_tangent(u64::from(self.settings.steps_per_period));
    }

    /// The Lyapunov estimate so far, while a tangent rides along.
    #[must_use]
    pub fn lyapunov(&self) -> Option<LyapunovEstimate> {
        self.stepper.tangent_estimate()
    }

    /// Stops the tangent and returns the estimate.
    pub fn end_lyapunov(&mut self) -> Option<LyapunovEstimate> {
        self.stepper.end_tangent()
    }

    /// The whole Lyapunov spectrum per unit τ from where the session is, over
    /// `lyapunov_periods` mesh periods renormalised every mesh period as λ is (docs/model.md
    /// (L1)); the session does not move.
    ///
    /// # Errors
    /// Divergence.
    pub fn lyapunov_spectrum(
        &self,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<LyapunovSpectrum, SolverError> {
        self.stepper.lyapunov_spectrum(
            self.settings.lyapunov_periods as usize,
            u64::from(self.settings.steps_per_period),
            cancelled,
        )
    }

    /// The analysed observable at the start of each mesh period of pair 1 over the record
    /// window and the Lyapunov stretch so far: the 0–1 test's series (docs/model.md (L2)).
    #[must_use]
    pub fn zero_one_series(&self) -> &[f64] {
        self.stepper.series()
    }

    /// The 0–1 test of [`Self::zero_one_series`] (docs/model.md (L2)), unless the run
    /// diverged or the series is shorter than 100.
    #[must_use]
    pub fn zero_one(&self) -> Option<ZeroOne> {
        self.diverged
            .is_none()
            .then(|| zero_one_test(self.zero_one_series()))
            .flatten()
    }

    /// The trace of the model's Jacobian, per unit τ: the phase-space contraction rate the
    /// spectrum sums to (Liouville).
    #[must_use]
    pub fn jacobian_trace(&self) -> f64 {
        self.stepper.jacobian_trace()
    }
}

impl Members for Session {
    type Samples = Chunk;

    fn len(&self) -> usize {
        1
    }

    fn advance(&mut self, steps: u64, stride: Option<u64>, tallying: Tallying) -> Chunk {
        if !self.is_running(0) {
            return Chunk {
                diverged: self.diverged.clone(),
                ..Chunk::default()
            };
        }
        let strobe_steps = self.strobe_steps(self.settings.strobe);
        let chunk = self.stepper.advance(steps, stride, strobe_steps, tallying);
        self.diverged.clone_from(&chunk.diverged);
        chunk
    }

    fn is_running(&self, _k: usize) -> bool {
        self.diverged.is_none() && !self.retired
    }

    fn retire(&mut self, _k: usize) {
        self.retired = true;
    }

    fn begin_lyapunov(&mut self) {
        Session::begin_lyapunov(self);
    }

    fn end_lyapunov(&mut self) -> Vec<Option<LyapunovEstimate>> {
        vec![Session::end_lyapunov(self)]
    }

    fn diverged(&self, _k: usize) -> Option<SolverError> {
        self.diverged.clone()
    }

    fn tallied(&self, _k: usize) -> Record {
        self.stepper.record()
    }

    fn strobes(&self, _k: usize) -> &[Vec<f64>] {
        self.stepper.strobes()
    }

    fn poincare(&self, _k: usize) -> &[f64] {
        self.stepper.poincare()
    }

    fn strobe_period(&self, _k: usize) -> f64 {
        self.strobe_steps(self.settings.strobe) as f64 * self.step_size()
    }

    fn write_state(&self, _k: usize, state: &mut Vec<f64>) {
        *state = Session::state(self);
    }

    fn index(&self) -> u64 {
        Session::index(self)
    }
}
