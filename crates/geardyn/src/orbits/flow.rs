//! The stroboscopic map P of a gear model and its derivative, whatever the model's shape.
//!
//! P advances the state by one period T of the whole excitation (the common period of both
//! meshes: 8 mesh periods of pair 1 for the coupled model, one for the single pair), from
//! τ = 0 mod T. Its derivative, the monodromy matrix M = ∂P(y)/∂y, comes from the variational
//! equations Φ' = J(τ, y) Φ, Φ(0) = I, integrated beside the state by DOPRI5 with event location
//! (docs/model.md §10): every step ends on a contact boundary |δ_i| = b_i, where the Jacobian
//! jumps, and the slope beyond it is the one of the side the motion enters
//! ([`crate::model::train::backlash_slope`]). The backlash force is continuous, so the
//! saltation matrices are the identity and M is exact to the integrator's tolerance.

use nalgebra::DMatrix;

use crate::analysis::{ContactCounter, ContactState, ContactSummary, RunningStats};
use crate::model::{GearTrain, Model};
use crate::solver::dopri5::{Dopri5, Tolerances};
use crate::solver::{LinearizedForcing, OdeSystem, PeriodicForcing, SolverError};

/// Largest |y|₁ a shooting integration may reach before it counts as diverged (b_c).
const BOUND: f64 = 1e8;

/// Most adaptive steps per excitation period.
const MAX_STEPS: usize = 2_000_000;

/// What the state does along one pass of an orbit, sampled on the step grid.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitSample {
    /// RMS of δ1's fluctuation (b_c).
    pub dte_rms: f64,
    /// Peak-to-peak of δ1 (b_c).
    pub dte_peak_to_peak: f64,
    /// Contact of each mesh.
    pub contact: Vec<ContactSummary>,
    /// Smallest and largest δ_i of each mesh, and its half backlash b̃_i.
    pub extremes: Vec<(f64, f64, f64)>,
}

/// The stroboscopic map of one model.
pub trait Flow: Send + Sync {
    /// Number of state components.
    fn dim(&self) -> usize;
    /// The period T of the map (τ).
    fn period(&self) -> f64;
    /// The state after `n` periods from `y0`.
    ///
    /// # Errors
    /// Divergence or adaptive-step failure.
    fn flow(&self, y0: &[f64], n: u32) -> Result<Vec<f64>, SolverError>;
    /// The state after `n` periods from `y0` and the monodromy matrix of those `n` periods.
    ///
    /// # Errors
    /// As [`Flow::flow`].
    fn flow_with_monodromy(
        &self,
        y0: &[f64],
        n: u32,
    ) -> Result<(Vec<f64>, DMatrix<f64>), SolverError>;
    /// `samples` points per period along `n` periods from `y0`: the DTE and the contacts.
    ///
    /// # Errors
    /// As [`Flow::flow`].
    fn sample(&self, y0: &[f64], n: u32, samples: u32) -> Result<OrbitSample, SolverError>;
    /// The trace of the Jacobian ∂f/∂y: a constant for these models (only the damping term
    /// contributes), so det M = exp(trace · n T) (Liouville).
    fn trace(&self) -> f64;
    /// Every observable of the state `y` at τ = 0 (a Poincaré point).
    fn observe(&self, y: &[f64]) -> Vec<f64>;
}

/// The state and its variational matrix as one vector of `A = N + N·N` components.
struct Variational<'a, const N: usize, const NM: usize, const A: usize> {
    train: &'a GearTrain<N, NM>,
}

impl<const N: usize, const NM: usize, const A: usize> OdeSystem<A> for Variational<'_, N, NM, A> {
    fn rhs(&self, t: f64, x: &[f64; A], dx: &mut [f64; A]) {
        let forcing = self.train.forcing(t);
        let y: [f64; N] = std::array::from_fn(|i| x[i]);
        let mut dy = [0.0; N];
        self.train.rhs_forced(&y, &forcing, &mut dy);
        dx[..N].copy_from_slice(&dy);
        for j in 0..N {
            let column = N + j * N;
            let v: [f64; N] = std::array::from_fn(|i| x[column + i]);
            self.train.tangent_forced(&y, &v, &forcing, &mut dy);
            dx[column..column + N].copy_from_slice(&dy);
        }
    }

    fn event_count(&self) -> usize {
        self.train.event_count()
    }

    fn events(&self, t: f64, x: &[f64; A], out: &mut [f64]) {
        let y: [f64; N] = std::array::from_fn(|i| x[i]);
        self.train.events(t, &y, out);
    }
}

/// The map of a [`GearTrain`] of `N` states (`A = N(N + 1)`) with `NM` meshes.
struct TrainFlow<const N: usize, const NM: usize, const A: usize> {
    train: GearTrain<N, NM>,
    tolerances: Tolerances,
}

impl<const N: usize, const NM: usize, const A: usize> TrainFlow<N, NM, A> {
    const SIZE: () = assert!(A == N * (N + 1), "A must be N(N + 1)");

    fn state(y0: &[f64]) -> Result<[f64; N], SolverError> {
        let () = Self::SIZE;
        y0.try_into().map_err(|_| SolverError::Diverged {
            t: 0.0,
            magnitude: f64::NAN,
            bound: BOUND,
        })
    }

    fn max_step(&self) -> f64 {
        std::f64::consts::TAU / self.train.meshes[0].frequency / 16.0
    }

    /// Integrates `system` from 0 to `n` periods.
    fn integrate<const D: usize, S: OdeSystem<D>>(
        &self,
        system: &S,
        x0: [f64; D],
        n: u32,
    ) -> Result<[f64; D], SolverError> {
        let period = self.train.excitation_period;
        let mut solver = Dopri5::new(system, 0.0, x0, self.tolerances, self.max_step());
        let mut x = x0;
        for k in 1..=n {
            x = solver.advance_to(system, f64::from(k) * period, BOUND, MAX_STEPS)?;
        }
        Ok(x)
    }
}

impl<const N: usize, const NM: usize, const A: usize> Flow for TrainFlow<N, NM, A> {
    fn dim(&self) -> usize {
        N
    }

    fn period(&self) -> f64 {
        self.train.excitation_period
    }

    fn flow(&self, y0: &[f64], n: u32) -> Result<Vec<f64>, SolverError> {
        Ok(self.integrate(&self.train, Self::state(y0)?, n)?.to_vec())
    }

    fn flow_with_monodromy(
        &self,
        y0: &[f64],
        n: u32,
    ) -> Result<(Vec<f64>, DMatrix<f64>), SolverError> {
        let y = Self::state(y0)?;
        let mut x0 = [0.0; A];
        x0[..N].copy_from_slice(&y);
        for j in 0..N {
            x0[N + j * N + j] = 1.0;
        }
        let system = Variational::<N, NM, A> { train: &self.train };
        let x = self.integrate(&system, x0, n)?;
        // Column j of Φ is stored at N + j·N.
        let monodromy = DMatrix::from_fn(N, N, |i, j| x[N + j * N + i]);
        Ok((x[..N].to_vec(), monodromy))
    }

    fn sample(&self, y0: &[f64], n: u32, samples: u32) -> Result<OrbitSample, SolverError> {
        let y = Self::state(y0)?;
        let period = self.train.excitation_period;
        let mut solver = Dopri5::new(&self.train, 0.0, y, self.tolerances, self.max_step());
        let mut dte = RunningStats::default();
        let mut counters = [ContactCounter::default(); NM];
        let mut extremes = [(f64::INFINITY, f64::NEG_INFINITY); NM];
        let points = u64::from(n) * u64::from(samples.max(1));
        for k in 1..=points {
            let t = k as f64 * period / f64::from(samples.max(1));
            let y = solver.advance_to(&self.train, t, BOUND, MAX_STEPS)?;
            let forcing = self.train.forcing(t);
            for i in 0..NM {
                let delta = self.train.mesh_state(i, &y, &forcing[i]).deflection;
                if i == 0 {
                    dte.push(delta);
                }
                counters[i].push(ContactState::of(delta, self.train.meshes[i].backlash));
                extremes[i] = (extremes[i].0.min(delta), extremes[i].1.max(delta));
            }
        }
        Ok(OrbitSample {
            dte_rms: dte.rms_fluctuation(),
            dte_peak_to_peak: dte.peak_to_peak(),
            contact: counters.iter().map(ContactCounter::summary).collect(),
            extremes: (0..NM)
                .map(|i| (extremes[i].0, extremes[i].1, self.train.meshes[i].backlash))
                .collect(),
        })
    }

    fn trace(&self) -> f64 {
        self.train.trace()
    }

    fn observe(&self, y: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; N + 3 * NM + 1];
        if let Ok(state) = Self::state(y) {
            self.train.observe(0.0, &state, &mut out);
        }
        out
    }
}

/// The stroboscopic map of `model`, integrated to `tolerances`.
#[must_use]
pub fn flow_of(model: &Model, tolerances: Tolerances) -> Box<dyn Flow> {
    match model {
        Model::Single(train) => Box::new(TrainFlow::<6, 1, 42> {
            train: train.clone(),
            tolerances,
        }),
        Model::SingleRigid(train) => Box::new(TrainFlow::<2, 1, 6> {
            train: train.clone(),
            tolerances,
        }),
        Model::Coupled(train) => Box::new(TrainFlow::<8, 2, 72> {
            train: train.clone(),
            tolerances,
        }),
        Model::CoupledRigid(train) => Box::new(TrainFlow::<4, 2, 20> {
            train: train.clone(),
            tolerances,
        }),
    }
}
