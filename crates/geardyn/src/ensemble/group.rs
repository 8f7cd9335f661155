//! Members of one shape in several lane batches stepped in lock step, repacked as they
//! retire: [`LaneGroup`], what a basin picture's cells run in. A cell retires when it settles
//! on a known attractor, at its own strobe; in a batch of its own its lane would step on until
//! the batch's last cell is done (3.1 % of a 200 × 200 picture's lane steps; 1.8 % in groups
//! of eight batches). In a group every batch is at the same grid index and stage, so while
//! the transient runs, whenever the members still running fit in fewer batches they move into
//! new ones, their states at that index: each goes on number for number as it would have.

use crate::analysis::LyapunovEstimate;
use crate::model::GearTrain;
use crate::scenario::Scenario;
use crate::simulation::window::Record;
use crate::simulation::{Members, RunError, Tallying};
use crate::solver::SolverError;

use super::{LANES, LaneBatch, batch::shared_stages};

/// Up to any number of members in batches of [`LANES`]; a retired or diverged member stays in
/// the batch it was in, which steps no more once its running members moved on.
pub struct LaneGroup<'a, const N: usize, const NM: usize> {
    /// Every batch so far, the `active` ones stepping.
    batches: Vec<LaneBatch<N, NM>>,
    active: Vec<usize>,
    /// Each member's batch and lane.
    place: Vec<(usize, usize)>,
    scenarios: &'a [Scenario],
    /// Whether the transient still runs (the only stage that repacks: the record window's
    /// tallies and the Lyapunov stretch's tangents stay in their batches).
    transient: bool,
}

impl<'a, const N: usize, const NM: usize> LaneGroup<'a, N, NM> {
    /// The group of `systems` (the trains of `scenarios`) from `states` at grid index
    /// `index`, in batches of [`LANES`] in order; `None` when they do not share a step grid,
    /// a strobe and the lengths of their stages.
    ///
    /// # Errors
    /// An observable the model does not have.
    pub fn new(
        systems: Vec<GearTrain<N, NM>>,
        scenarios: &'a [Scenario],
        states: &[[f64; N]],
        index: u64,
    ) -> Result<Option<Self>, RunError> {
        if systems.is_empty() || shared_stages(&systems, scenarios).is_none() {
            return Ok(None);
        }
        let members = systems.len();
        let mut systems = systems.into_iter();
        let mut batches = Vec::new();
        for start in (0..members).step_by(LANES) {
            let lanes = start..members.min(start + LANES);
            let chunk = systems.by_ref().take(lanes.len()).collect();
            let batch = LaneBatch::new(chunk, &scenarios[lanes.clone()], &states[lanes], index)?;
            let Some(batch) = batch else {
                return Ok(None);
            };
            batches.push(batch);
        }
        Ok(Some(Self {
            active: (0..batches.len()).collect(),
            place: (0..members).map(|k| (k / LANES, k % LANES)).collect(),
            batches,
            scenarios,
            transient: true,
        }))
    }

    /// Batches that step (for the tests: how far the group has been repacked).
    #[must_use]
    pub fn active_batches(&self) -> usize {
        self.active.len()
    }

    /// Drops the active batches with no member running, and moves the running members of
    /// the fewest sparsest others that fit in one batch less into new batches (a batch that
    /// cannot be built leaves them as they are).
    fn repack(&mut self) {
        // One batch: nothing to merge it with (and none running ends the stages).
        if self.active.len() < 2 {
            return;
        }
        let running = |b: usize| {
            let batch = &self.batches[b];
            (0..batch.len()).filter(|&l| batch.is_running(l)).count()
        };
        let mut order: Vec<(usize, usize)> = self.active.iter().map(|&b| (running(b), b)).collect();
        order.sort_unstable();
        let empty = order.iter().take_while(|&&(count, _)| count == 0).count();
        let mut members = 0;
        let mut repacking = 0;
        for (p, &(count, _)) in order[empty..].iter().enumerate() {
            members += count;
            if p > 0 && members <= LANES * p {
                repacking = p + 1;
                break;
            }
        }
        let repacked = repacking > 0 && self.move_members(&order[empty..empty + repacking]);
        let dropped = empty + if repacked { repacking } else { 0 };
        let gone: Vec<usize> = order[..dropped].iter().map(|&(_, b)| b).collect();
        self.active.retain(|b| !gone.contains(b));
    }

    /// Moves the running members of `batches` (running count, batch), in the members' order,
    /// into new active batches of [`LANES`]; whether it could build them.
    fn move_members(&mut self, batches: &[(usize, usize)]) -> bool {
        let moving: Vec<usize> = (0..self.len())
            .filter(|&k| batches.iter().any(|&(_, b)| b == self.place[k].0) && self.is_running(k))
            .collect();
        let index = self.index();
        let mut built = Vec::new();
        for chunk in moving.chunks(LANES) {
            let states: Vec<[f64; N]> = chunk
                .iter()
                .map(|&k| self.batches[self.place[k].0].lane_state(self.place[k].1))
                .collect();
            let scenarios: Vec<&Scenario> = chunk.iter().map(|&k| &self.scenarios[k]).collect();
            let systems = chunk
                .iter()
                .map(|&k| {
                    self.batches[self.place[k].0]
                        .system(self.place[k].1)
                        .clone()
                })
                .collect();
            match LaneBatch::new(systems, &scenarios, &states, index) {
                Ok(Some(batch)) => built.push(batch),
                _ => return false,
            }
        }
        for (chunk, batch) in moving.chunks(LANES).zip(built) {
            let b = self.batches.len();
            for (lane, &k) in chunk.iter().enumerate() {
                self.place[k] = (b, lane);
            }
            self.batches.push(batch);
            self.active.push(b);
        }
        true
    }

    fn member(&self, k: usize) -> (&LaneBatch<N, NM>, usize) {
        let (b, lane) = self.place[k];
        (&self.batches[b], lane)
    }
}

impl<const N: usize, const NM: usize> Members for LaneGroup<'_, N, NM> {
    /// A group keeps no samples.
    type Samples = ();

    fn len(&self) -> usize {
        self.place.len()
    }

    fn advance(&mut self, steps: u64, stride: Option<u64>, tallying: Tallying) {
        self.transient &= !tallying.in_window();
        if self.transient {
            self.repack();
        }
        for &b in &self.active {
            self.batches[b].advance(steps, stride, tallying);
        }
    }

    fn is_running(&self, k: usize) -> bool {
        let (batch, lane) = self.member(k);
        batch.is_running(lane)
    }

    fn retire(&mut self, k: usize) {
        let (b, lane) = self.place[k];
        self.batches[b].retire(lane);
    }

    fn begin_lyapunov(&mut self) {
        self.transient = false;
        for &b in &self.active {
            self.batches[b].begin_lyapunov();
        }
    }

    fn end_lyapunov(&mut self) -> Vec<Option<LyapunovEstimate>> {
        let mut estimates: Vec<Vec<Option<LyapunovEstimate>>> = self
            .batches
            .iter_mut()
            .map(LaneBatch::end_lyapunov)
            .collect();
        self.place
            .iter()
            .map(|&(b, lane)| estimates[b][lane].take())
            .collect()
    }

    fn diverged(&self, k: usize) -> Option<SolverError> {
        let (batch, lane) = self.member(k);
        batch.diverged(lane)
    }

    fn tallied(&self, k: usize) -> Record {
        let (batch, lane) = self.member(k);
        batch.tallied(lane)
    }

    fn strobes(&self, k: usize) -> &[Vec<f64>] {
        let (batch, lane) = self.member(k);
        batch.strobes(lane)
    }

    fn poincare(&self, k: usize) -> &[f64] {
        let (batch, lane) = self.member(k);
        batch.poincare(lane)
    }

    fn strobe_period(&self, k: usize) -> f64 {
        let (batch, lane) = self.member(k);
        batch.strobe_period(lane)
    }

    fn write_state(&self, k: usize, state: &mut Vec<f64>) {
        let (batch, lane) = self.member(k);
        batch.write_state(lane, state);
    }

    /// The active batches' index (the batches left behind stopped before it).
    fn index(&self) -> u64 {
        self.batches.iter().map(LaneBatch::index).max().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::{Batch, with_trains};

    /// Members of paper-fig4 at twenty speeds from displaced starts, in a group that
    /// retires all but seven after a strobe and in one that retires none: the states of
    /// the seven after four more strobes, in both.
    struct Retiring<'a>(&'a [Scenario]);

    /// Active batches before and after the repack, and the seven members' states in the
    /// repacked group and in the whole one.
    type Seen = (usize, usize, Vec<(Vec<f64>, Vec<f64>)>);

    impl Batch for Retiring<'_> {
        type Output = Seen;

        fn run<const N: usize, const NM: usize>(self, systems: Vec<GearTrain<N, NM>>) -> Seen {
            let states: Vec<[f64; N]> = (0..systems.len())
                .map(|k| {
                    let mut y = systems[k].equilibrium;
                    y[0] += 0.05 * k as f64;
                    y
                })
                .collect();
            let group = || {
                LaneGroup::new(systems.clone(), self.0, &states, 0)
                    .expect("an observable")
                    .expect("one grid")
            };
            let (mut repacked, mut whole) = (group(), group());
            // A strobe of the mesh (256 steps), not of the common period (2048): a repack
            // anywhere in the excitation's period.
            let strobe = 256;
            let step = |a: &mut LaneGroup<'_, N, NM>, b: &mut LaneGroup<'_, N, NM>| {
                a.advance(strobe, None, Tallying::Off);
                b.advance(strobe, None, Tallying::Off);
            };
            step(&mut repacked, &mut whole);
            let left: Vec<usize> = (0..systems.len()).step_by(3).collect();
            for k in (0..systems.len()).filter(|k| !left.contains(k)) {
                repacked.retire(k);
            }
            let before = repacked.active_batches();
            for _ in 0..4 {
                step(&mut repacked, &mut whole);
            }
            let after = repacked.active_batches();
            let seen = left
                .iter()
                .map(|&k| {
                    let (mut a, mut b) = (Vec::new(), Vec::new());
                    repacked.write_state(k, &mut a);
                    whole.write_state(k, &mut b);
                    (a, b)
                })
                .collect();
            assert_eq!(repacked.index(), whole.index());
            (before, after, seen)
        }
    }

    /// Seven members left of twenty (three batches) move into one batch and step on bit for
    /// bit as they do in a group that never repacked.
    #[test]
    fn the_members_left_move_into_one_batch_and_step_on_as_they_would_have() {
        let base = crate::scenario::preset("paper-fig4").expect("preset");
        let scenarios: Vec<Scenario> = (0..20)
            .map(|k| {
                base.with_assignments(&[format!("paper_speed={}", 3.0 + 0.1 * f64::from(k))])
                    .expect("a speed")
            })
            .collect();
        let (before, after, seen) = with_trains(&scenarios, Retiring(&scenarios)).expect("RK4");
        assert_eq!((before, after), (3, 1));
        assert_eq!(seen.len(), 7);
        for (k, (repacked, whole)) in seen.iter().enumerate() {
            let bits = |y: &[f64]| y.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(repacked), bits(whole), "member {}", 3 * k);
        }
    }
}
