//! A streaming simulation of one scenario, whatever the model's shape: [`Session::record`]
//! advances a number of grid steps and returns a [`Chunk`] of samples; a tangent can ride
//! along for the Lyapunov exponent; the state can be read and continued.

use crate::analysis::lyapunov::Renormaliser;
use crate::analysis::{ContactState, LyapunovEstimate, Strobe};
use crate::model::{Coefficients, GearTrain, Model, build};
use crate::scenario::{RunSettings, Scenario};
use crate::solver::SolverError;
use crate::with_model;

use super::integration::Integration;
use super::{Chunk, RunError, Tally};

/// The object-safe face of an [`Integration`] of any model shape.
trait Stepper: Send {
    fn record(
        &mut self,
        steps: u64,
        stride: u64,
        strobe_steps: u64,
        tally: Option<&mut Tally>,
    ) -> Chunk;
    fn advance(&mut self, steps: u64) -> Result<(), SolverError>;
    fn state(&self) -> Vec<f64>;
    fn index(&self) -> u64;
    fn step_size(&self) -> f64;
    fn begin_tangent(&mut self, every: u64);
    fn tangent_estimate(&self) -> Option<LyapunovEstimate>;
    fn end_tangent(&mut self) -> Option<LyapunovEstimate>;
}

impl<const N: usize, const NM: usize> Stepper for Integration<N, NM> {
    fn record(
        &mut self,
        steps: u64,
        stride: u64,
        strobe_steps: u64,
        mut tally: Option<&mut Tally>,
    ) -> Chunk {
        let observables = N + 3 * NM + 1;
        let stride = stride.max(1);
        let mut chunk = Chunk {
            values: vec![Vec::with_capacity((steps / stride) as usize + 1); observables],
            ..Chunk::default()
        };
        let step = self.step_size();
        let system: GearTrain<N, NM> = self.system().clone();
        let static_force = system.static_mesh_force();
        let mut row = vec![0.0; observables];
        let result = self.advance_forced(steps, |n, y, forcing| {
            let tau = n as f64 * step;
            system.observe_forced(y, forcing, static_force, &mut row);
            if let Some(tally) = tally.as_deref_mut() {
                for (s, v) in tally.stats.iter_mut().zip(&row) {
                    s.push(*v);
                }
                for (i, counter) in tally.contact.iter_mut().enumerate() {
                    counter.push(ContactState::of(row[N + 3 * i], system.meshes[i].backlash));
                }
            }
            if n % stride == 0 {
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

    fn advance(&mut self, steps: u64) -> Result<(), SolverError> {
        Integration::advance(self, steps, |_, _| {})
    }

    fn state(&self) -> Vec<f64> {
        self.state().to_vec()
    }

    fn index(&self) -> u64 {
        self.index()
    }

    fn step_size(&self) -> f64 {
        self.step_size()
    }

    fn begin_tangent(&mut self, every: u64) {
        Integration::begin_tangent(self, every);
    }

    fn tangent_estimate(&self) -> Option<LyapunovEstimate> {
        self.tangent().map(Renormaliser::estimate)
    }

    fn end_tangent(&mut self) -> Option<LyapunovEstimate> {
        Integration::end_tangent(self).map(|r| r.estimate())
    }
}

/// A streaming simulation of one scenario (what a run and the live worker drive).
pub struct Session {
    stepper: Box<dyn Stepper>,
    model: Model,
    coefficients: Coefficients,
    settings: RunSettings,
    observable: usize,
}

/// Index of the observable `key` of `model`.
///
/// # Errors
/// [`RunError::UnknownObservable`] listing the model's observables.
pub fn observable_index(model: &Model, key: &str) -> Result<usize, RunError> {
    let observables = model.observables();
    observables
        .iter()
        .position(|o| o.key == key)
        .ok_or_else(|| RunError::UnknownObservable {
            key: key.to_string(),
            available: observables
                .iter()
                .map(|o| o.key.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Grid steps between two strobes of `strobe` (mesh: one mesh period of pair 1; common: the
/// period of both meshes' excitation).
#[must_use]
pub fn strobe_steps(coefficients: &Coefficients, run: &RunSettings, strobe: Strobe) -> u64 {
    let periods = match strobe {
        Strobe::Mesh => 1,
        Strobe::Common => coefficients.common_period_meshes,
    };
    u64::from(run.steps_per_period) * u64::from(periods)
}

fn stepper<const N: usize, const NM: usize>(
    system: &GearTrain<N, NM>,
    settings: &RunSettings,
    start: Option<(&[f64], u64)>,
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
        let observable = observable_index(&model, &scenario.run.observable)?;
        let stepper = with_model!(&model, sys => stepper(sys, &scenario.run, start)?);
        Ok(Self {
            stepper,
            model,
            coefficients,
            settings: scenario.run.clone(),
            observable,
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
        self.stepper.advance(steps)
    }

    /// Advances `steps`, keeping every `stride`-th sample and the strobes of the configured
    /// strobe.
    pub fn record(&mut self, steps: u64, stride: u64) -> Chunk {
        let strobe_steps = self.strobe_steps(self.settings.strobe);
        self.stepper.record(steps, stride, strobe_steps, None)
    }

    /// [`Self::record`], also adding every step's contact states and observables to `tally`.
    pub fn record_into(&mut self, steps: u64, stride: u64, tally: &mut Tally) -> Chunk {
        let strobe_steps = self.strobe_steps(self.settings.strobe);
        self.stepper
            .record(steps, stride, strobe_steps, Some(tally))
    }

    /// An empty tally of this model's observables and meshes.
    #[must_use]
    pub fn tally(&self) -> Tally {
        Tally::new(self.model.observables().len(), self.model.mesh_count())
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
}
