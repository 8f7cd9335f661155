//! A batch of members in SIMD lanes driven through the stages of a run: [`LaneBatch`], the
//! [`Members`] that map cells, sweep values and basin cells share. The transient and the
//! record window run in lanes, the record's tally in lanes too, inside the kernel's loop
//! ([`Ensemble::record`]; a member that diverges keeps the tally it had); the Lyapunov stretch, when the plan has one, runs member by member
//! on the scalar path ([`Integration`]) from the member's state, with the same tangent as a
//! session's. Each member finds what it finds alone, number for number.

use std::borrow::Borrow;

use crate::analysis::LyapunovEstimate;
use crate::model::GearTrain;
use crate::scenario::{RunSettings, Scenario};
use crate::simulation::window::Record;
use crate::simulation::{Integration, Members, RunError, Tallying, grid_step, observable_index};
use crate::solver::SolverError;

use super::{Ensemble, lock_step};

/// Up to [`LANES`](super::LANES) members of one shape in one [`Ensemble`], with their record windows.
pub struct LaneBatch<const N: usize, const NM: usize> {
    ensemble: Ensemble<N, NM>,
    systems: Vec<GearTrain<N, NM>>,
    runs: Vec<RunSettings>,
    /// Each member's F̃ (for the observable at a strobe).
    static_forces: Vec<f64>,
    /// Index of the scenarios' observable.
    observable: usize,
    /// Grid steps per strobe.
    strobe: u64,
    window: Window,
    retired: Vec<bool>,
    /// The Lyapunov stretch: each running member on its own, with its tangent.
    tangents: Vec<Option<Integration<N, NM>>>,
    /// Divergences of the Lyapunov stretch.
    late: Vec<Option<SolverError>>,
}

/// The strobes of a batch's members' record windows.
struct Window {
    strobes: Vec<Vec<Vec<f64>>>,
    poincare: Vec<Vec<f64>>,
}

impl Window {
    /// Keeps every recording member's strobe: its state and the observable.
    fn strobe<const N: usize, const NM: usize>(
        &mut self,
        ensemble: &Ensemble<N, NM>,
        systems: &[GearTrain<N, NM>],
        static_forces: &[f64],
        observable: usize,
        row: &mut [f64],
    ) {
        for (k, system) in systems.iter().enumerate() {
            if !ensemble.alive(k) {
                continue;
            }
            let y = ensemble.state(k);
            system.observe_forced(&y, &ensemble.member_forcing(k), static_forces[k], row);
            self.strobes[k].push(y.to_vec());
            self.poincare[k].push(row[observable]);
        }
    }
}

impl<const N: usize, const NM: usize> LaneBatch<N, NM> {
    /// The batch of `systems` (the trains of `scenarios`) from `states` at grid index `index`;
    /// `None` when they cannot share an ensemble ([`lock_step`]).
    ///
    /// # Errors
    /// An observable the model does not have.
    pub fn new<S: Borrow<Scenario>>(
        systems: Vec<GearTrain<N, NM>>,
        scenarios: &[S],
        states: &[[f64; N]],
        index: u64,
    ) -> Result<Option<Self>, RunError> {
        let Some(first) = systems.first() else {
            return Ok(None);
        };
        let observable =
            observable_index(&first.observables(), scenarios[0].borrow().run.observable)?;
        let Some((ensemble, strobe)) = lock_step(&systems, scenarios, states, index) else {
            return Ok(None);
        };
        let members = systems.len();
        Ok(Some(Self {
            ensemble,
            static_forces: systems.iter().map(GearTrain::static_mesh_force).collect(),
            runs: scenarios.iter().map(|s| s.borrow().run.clone()).collect(),
            systems,
            observable,
            strobe,
            window: Window {
                strobes: vec![Vec::new(); members],
                poincare: vec![Vec::new(); members],
            },
            retired: vec![false; members],
            tangents: (0..members).map(|_| None).collect(),
            late: vec![None; members],
        }))
    }

    /// The record window in lanes: every step tallied, the strobes kept.
    fn record_window(&mut self, steps: u64) {
        let Self {
            ensemble,
            systems,
            static_forces,
            observable,
            strobe,
            window,
            ..
        } = self;
        let mut row = vec![0.0; N + 3 * NM + 1];
        ensemble.record(steps, *strobe, |e| {
            window.strobe(e, systems, static_forces, *observable, &mut row);
        });
    }

    /// Member `k`'s train.
    pub(super) fn system(&self, k: usize) -> &GearTrain<N, NM> {
        &self.systems[k]
    }

    /// Member `k`'s state in the lanes (before the Lyapunov stretch, its state).
    pub(super) fn lane_state(&self, k: usize) -> [f64; N] {
        self.ensemble.state(k)
    }

    fn alive(&self, k: usize) -> bool {
        self.ensemble.alive(k) && self.late[k].is_none()
    }
}

impl<const N: usize, const NM: usize> Members for LaneBatch<N, NM> {
    /// A batch keeps no samples.
    type Samples = ();

    fn len(&self) -> usize {
        self.systems.len()
    }

    /// `stride` is not read (a batch keeps no samples), and [`Tallying::WithAmplitudes`] is
    /// taken as [`Tallying::Window`]: a batch keeps δ1's statistics only (and no 0–1 series).
    fn advance(&mut self, steps: u64, _stride: Option<u64>, tallying: Tallying) {
        if self.tangents.iter().any(Option::is_some) {
            for (k, tangent) in self.tangents.iter_mut().enumerate() {
                if let Some(integration) = tangent.as_mut().filter(|_| self.late[k].is_none()) {
                    self.late[k] = integration.advance(steps, |_, _| {}).err();
                }
            }
        } else if !tallying.in_window() {
            self.ensemble.run(steps);
        } else {
            self.record_window(steps);
        }
    }

    fn is_running(&self, k: usize) -> bool {
        self.alive(k) && !self.retired[k]
    }

    fn retire(&mut self, k: usize) {
        self.retired[k] = true;
    }

    fn begin_lyapunov(&mut self) {
        let index = self.ensemble.index();
        for k in 0..self.len() {
            if self.is_running(k) {
                let run = &self.runs[k];
                let mut integration =
                    Integration::new(self.systems[k].clone(), run, self.ensemble.state(k), index);
                integration.begin_tangent(u64::from(run.steps_per_period));
                self.tangents[k] = Some(integration);
            }
        }
    }

    fn end_lyapunov(&mut self) -> Vec<Option<LyapunovEstimate>> {
        self.tangents
            .iter_mut()
            .map(|t| {
                t.as_mut()
                    .and_then(Integration::end_tangent)
                    .map(|r| r.estimate())
            })
            .collect()
    }

    fn diverged(&self, k: usize) -> Option<SolverError> {
        self.ensemble
            .diverged(k)
            .cloned()
            .or_else(|| self.late[k].clone())
    }

    fn tallied(&self, k: usize) -> Record {
        self.ensemble.recorded(k)
    }

    fn strobes(&self, k: usize) -> &[Vec<f64>] {
        &self.window.strobes[k]
    }

    fn poincare(&self, k: usize) -> &[f64] {
        &self.window.poincare[k]
    }

    fn strobe_period(&self, k: usize) -> f64 {
        self.strobe as f64 * grid_step(&self.systems[k], &self.runs[k])
    }

    fn write_state(&self, k: usize, state: &mut Vec<f64>) {
        state.clear();
        match &self.tangents[k] {
            Some(integration) => state.extend_from_slice(integration.state()),
            None => state.extend_from_slice(&self.lane_state(k)),
        }
    }

    fn index(&self) -> u64 {
        self.tangents
            .iter()
            .flatten()
            .map(Integration::index)
            .max()
            .unwrap_or_else(|| self.ensemble.index())
    }
}
