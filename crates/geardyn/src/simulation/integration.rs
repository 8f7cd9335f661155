//! Integration of one gear train along the step grid `τ_n = n·h`.
//!
//! The grid's RK4 table of the excitation is always there: RK4 steps with it, every recorded
//! grid point reads the excitation from it (no sin or cos per sample), and so does the tangent.
//! DOPRI5, when chosen, advances the state from grid point to grid point with error control
//! and event location. While a tangent rides along ([`Integration::begin_tangent`]) the state
//! and its tangent advance together by the grid's RK4 ([`Rk4Grid::step_with_tangent`]),
//! whatever the integrator: the Lyapunov estimate uses RK4 (docs/model.md §8).

use crate::analysis::lyapunov::Renormaliser;
use crate::analysis::{LyapunovSettings, LyapunovSpectrum, spectrum_along};
use crate::model::{GearTrain, MeshForcing};
use crate::scenario::{Integrator, RunSettings};
use crate::solver::dopri5::{Dopri5, Tolerances};
use crate::solver::rk4::{Rk4Grid, WithTangent};
use crate::solver::{SolverError, check_bounded};

/// Most adaptive steps between two grid points before the run is stopped.
const MAX_STEPS_PER_GRID_POINT: usize = 100_000;

/// A tangent riding along the state: renormalised every `every` steps.
struct Tangent<const N: usize> {
    renormaliser: Renormaliser<N>,
    every: u64,
    since: u64,
}

/// RK4 steps per excitation period of `system` with `settings` (`steps_per_period` per mesh
/// period of pair 1, times the mesh periods in one excitation period): the grid every run
/// and every ensemble member steps on.
#[must_use]
pub fn grid_steps<const N: usize, const NM: usize>(
    system: &GearTrain<N, NM>,
    settings: &RunSettings,
) -> usize {
    settings.steps_per_period as usize * system.excitation_meshes.max(1) as usize
}

/// The grid's step h = T_mesh / `steps_per_period` (τ; T_mesh = 2π/Ω, pair 1's mesh period):
/// the unit of a run's τ, of its strobe period and of its tangent's renormalisation.
#[must_use]
pub fn grid_step<const N: usize, const NM: usize>(
    system: &GearTrain<N, NM>,
    settings: &RunSettings,
) -> f64 {
    let mesh_period = std::f64::consts::TAU / system.meshes[0].frequency;
    mesh_period / f64::from(settings.steps_per_period)
}

/// Integration of one gear train along the step grid.
pub struct Integration<const N: usize, const NM: usize> {
    grid: Rk4Grid<N, GearTrain<N, NM>>,
    adaptive: Option<Box<Dopri5<N>>>,
    tolerances: Tolerances,
    tangent: Option<Tangent<N>>,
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
        let step = grid_step(&system, settings);
        let steps = grid_steps(&system, settings);
        let grid = Rk4Grid::new(system, steps);
        let tolerances = Tolerances {
            rtol: settings.rtol,
            atol: settings.atol,
        };
        let mut integration = Self {
            step,
            grid,
            adaptive: None,
            tolerances,
            tangent: None,
            index,
            state,
            bound: settings.divergence_bound,
        };
        if settings.integrator == Integrator::Dopri5 {
            integration.restart_adaptive();
        }
        integration
    }

    /// (Re)starts DOPRI5 at the current grid point.
    fn restart_adaptive(&mut self) {
        let mesh_period = std::f64::consts::TAU / self.system().meshes[0].frequency;
        self.adaptive = Some(Box::new(Dopri5::new(
            self.grid.system(),
            self.index as f64 * self.step,
            self.state,
            self.tolerances,
            mesh_period / 8.0,
        )));
    }

    /// The system.
    #[must_use]
    pub fn system(&self) -> &GearTrain<N, NM> {
        self.grid.system()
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

    /// The excitation at grid point `n` (from the grid's table).
    #[must_use]
    pub fn forcing(&self, n: u64) -> &[MeshForcing; NM] {
        self.grid.forcing_at(n)
    }

    /// From now on a tangent advances beside the state, renormalised every `every` steps.
    pub fn begin_tangent(&mut self, every: u64) {
        self.tangent = Some(Tangent {
            renormaliser: Renormaliser::new(every.max(1) as f64 * self.step),
            every: every.max(1),
            since: 0,
        });
    }

    /// The tangent's bookkeeping so far, if one rides along.
    #[must_use]
    pub fn tangent(&self) -> Option<&Renormaliser<N>> {
        self.tangent.as_ref().map(|t| &t.renormaliser)
    }

    /// Stops the tangent (DOPRI5 resumes from the current grid point) and returns its
    /// bookkeeping.
    pub fn end_tangent(&mut self) -> Option<Renormaliser<N>> {
        let tangent = self.tangent.take()?;
        if self.adaptive.is_some() {
            self.restart_adaptive();
        }
        Some(tangent.renormaliser)
    }

    /// The whole Lyapunov spectrum from the current grid point over `renormalisations`
    /// stretches of `every` steps (docs/model.md (L1)): the state and N tangents by the grid's
    /// RK4, whatever the integrator, as for λ; the integration itself does not move.
    ///
    /// # Errors
    /// Divergence.
    pub fn lyapunov_spectrum(
        &self,
        renormalisations: usize,
        every: u64,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<LyapunovSpectrum, SolverError> {
        let settings = LyapunovSettings {
            step: self.step,
            steps_per_renormalisation: every.max(1) as usize,
            renormalisations,
            bound: self.bound,
        };
        let n0 = self.index;
        spectrum_along(
            n0 as f64 * self.step,
            self.state,
            &settings,
            cancelled,
            |k, x| self.grid.step_with_tangents(n0 + k, x),
        )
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

    /// [`Self::advance`], also handing `visit` the excitation at each grid point (the grid's
    /// table, so observing a step costs no sin or cos).
    ///
    /// # Errors
    /// As [`Self::advance`].
    pub fn advance_forced(
        &mut self,
        steps: u64,
        mut visit: impl FnMut(u64, &[f64; N], &[MeshForcing; NM]),
    ) -> Result<(), SolverError> {
        let Self {
            grid,
            adaptive,
            tangent,
            step,
            index,
            state,
            bound,
            ..
        } = self;
        let (step, bound) = (*step, *bound);
        let mut land = |n: u64, y: &[f64; N], index: &mut u64, state: &mut [f64; N]| {
            check_bounded(n as f64 * step, y, bound)?;
            *index = n;
            *state = *y;
            visit(n, y, grid.forcing_at(n));
            Ok::<(), SolverError>(())
        };
        let first = *index;
        match (tangent, adaptive) {
            (Some(tangent), _) => {
                let mut x = WithTangent {
                    y: *state,
                    v: tangent.renormaliser.tangent,
                };
                for n in first..first + steps {
                    grid.step_with_tangent(n, &mut x);
                    tangent.since += 1;
                    if tangent.since == tangent.every {
                        tangent.since = 0;
                        tangent.renormaliser.tangent = x.v;
                        tangent.renormaliser.renormalise();
                        x.v = tangent.renormaliser.tangent;
                    }
                    land(n + 1, &x.y, index, state)?;
                }
                tangent.renormaliser.tangent = x.v;
                Ok(())
            }
            (None, Some(solver)) => {
                for n in first..first + steps {
                    let t = (n + 1) as f64 * step;
                    let y = solver.advance_to(grid.system(), t, bound, MAX_STEPS_PER_GRID_POINT)?;
                    land(n + 1, &y, index, state)?;
                }
                Ok(())
            }
            (None, None) => {
                let mut y = *state;
                for n in first..first + steps {
                    grid.step(n, &mut y);
                    land(n + 1, &y, index, state)?;
                }
                Ok(())
            }
        }
    }
}
