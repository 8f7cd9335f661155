//! From scenarios to an ensemble: whether a batch of scenarios can run in lanes (one model
//! shape, RK4, one step grid, one strobe), the ensemble that runs them, and [`settle_batch`]:
//! a batch of scenarios through the stages of a run, in lanes when they can share them.

use std::borrow::Borrow;

use crate::model::{Coefficients, GearTrain, Model, build};
use crate::scenario::{Integrator, Scenario};
use crate::simulation::{
    Monitor, Plan, Quiet, RunError, Session, Settled, Staged, Watch, grid_steps, settle_watching,
    train_strobe_steps,
};

use super::{Ensemble, LaneGroup, Member};

/// A computation over the trains of a batch, whatever their shape (Rust has no closures
/// generic over the shape's constants, so a trait).
pub trait Batch {
    /// What it yields.
    type Output;
    /// Runs on `systems`, the trains of the batch's scenarios in order.
    fn run<const N: usize, const NM: usize>(self, systems: Vec<GearTrain<N, NM>>) -> Self::Output;
}

/// Runs `job` on the trains of `scenarios` when they share a model shape and integrate by RK4;
/// `None` otherwise (the caller then goes one by one).
pub fn with_trains<B: Batch>(scenarios: &[Scenario], job: B) -> Option<B::Output> {
    if scenarios.is_empty()
        || scenarios
            .iter()
            .any(|s| s.run.integrator != Integrator::Rk4)
    {
        return None;
    }
    // Each scenario's model, built once for a run of equal parameters (a basin picture's
    // batch is eight cells of one scenario).
    let mut models: Vec<Model> = Vec::with_capacity(scenarios.len());
    for (k, scenario) in scenarios.iter().enumerate() {
        let model = match models.last() {
            Some(last) if scenarios[k - 1].params == scenario.params => last.clone(),
            _ => build(&Coefficients::new(&scenario.params)),
        };
        models.push(model);
    }
    macro_rules! trains {
        ($variant:ident) => {
            models
                .into_iter()
                .map(|m| match m {
                    Model::$variant(system) => Some(system),
                    _ => None,
                })
                .collect::<Option<Vec<_>>>()
                .map(|systems| job.run(systems))
        };
    }
    match models[0] {
        Model::Single(_) => trains!(Single),
        Model::SingleRigid(_) => trains!(SingleRigid),
        Model::Coupled(_) => trains!(Coupled),
        Model::CoupledRigid(_) => trains!(CoupledRigid),
    }
}

/// The ensemble of `systems` (the trains of `scenarios`) from `states` at grid index `index`,
/// and the grid steps of one strobe; `None` when they do not share a step grid, a strobe and
/// the lengths of their stages.
#[must_use]
pub fn lock_step<const N: usize, const NM: usize, S: Borrow<Scenario>>(
    systems: &[GearTrain<N, NM>],
    scenarios: &[S],
    states: &[[f64; N]],
    index: u64,
) -> Option<(Ensemble<N, NM>, u64)> {
    let strobe = shared_stages(systems, scenarios)?;
    let members: Vec<Member<N, NM>> = systems
        .iter()
        .zip(scenarios)
        .zip(states)
        .map(|((system, s), state)| Member {
            system: system.clone(),
            steps: grid_steps(system, &s.borrow().run),
            state: *state,
        })
        .collect();
    let bound = scenarios[0].borrow().run.divergence_bound;
    let ensemble = Ensemble::new(&members, index, bound).ok()?;
    Some((ensemble, strobe))
}

/// The grid steps of the strobe `systems` (the trains of `scenarios`) share, when they share
/// it and the lengths of their stages.
pub(super) fn shared_stages<const N: usize, const NM: usize, S: Borrow<Scenario>>(
    systems: &[GearTrain<N, NM>],
    scenarios: &[S],
) -> Option<u64> {
    let run = &scenarios[0].borrow().run;
    let same_stages = scenarios.iter().map(Borrow::borrow).all(|s: &Scenario| {
        (
            s.run.steps_per_period,
            s.run.transient_periods,
            s.run.record_periods,
            s.run.lyapunov_periods,
            s.run.max_period,
            s.run.divergence_bound.to_bits(),
        ) == (
            run.steps_per_period,
            run.transient_periods,
            run.record_periods,
            run.lyapunov_periods,
            run.max_period,
            run.divergence_bound.to_bits(),
        )
    });
    let strobes: Vec<u64> = systems
        .iter()
        .zip(scenarios.iter().map(Borrow::borrow))
        .map(|(system, s): (_, &Scenario)| train_strobe_steps(system, &s.run, s.run.strobe))
        .collect();
    (same_stages && strobes.iter().all(|&s| s == strobes[0])).then_some(strobes[0])
}

/// What to run: the scenarios (a basin probe's 64 cells, a sweep's or a map's eight values),
/// where they start, how their stages are cut, and an optional watch over the transient.
pub struct Settle<'a> {
    /// The members' scenarios.
    pub scenarios: &'a [Scenario],
    /// A state per scenario, all at one grid index (`None`: each from its static equilibrium).
    pub starts: Option<(&'a [Vec<f64>], u64)>,
    /// The stages of a member from its scenario's ([`Plan::without_lyapunov`] for a sweep
    /// value, [`Plan::whole_strobe_transient`] for a watched basin cell, or as they are).
    pub plan: fn(Plan) -> Plan,
    /// Called after each strobe of the transient, which then runs a strobe at a time.
    pub watch: Option<&'a mut Watch<'a>>,
    /// Looked at between chunks of steps: a cancelled batch settles no member.
    pub monitor: &'a dyn Monitor,
}

impl<'a> Settle<'a> {
    /// `scenarios` from their static equilibria through their stages as they are.
    #[must_use]
    pub fn new(scenarios: &'a [Scenario]) -> Self {
        Self {
            scenarios,
            starts: None,
            plan: std::convert::identity,
            watch: None,
            monitor: &Quiet,
        }
    }
}

/// Runs each of `job.scenarios` through the stages of a run: in batches of SIMD lanes stepped
/// together when they can share them ([`LaneGroup`], [`LANES`](super::LANES) members a
/// batch, repacked as the watch retires members), one by one on the scalar path
/// ([`Session`]) otherwise. Every member's result is the same either way, number for number.
/// A batch whose monitor cancels settles no member (an empty result).
///
/// # Errors
/// An invalid scenario, start state or observable.
pub fn settle_batch(mut job: Settle<'_>) -> Result<Vec<Settled>, RunError> {
    let scenarios = job.scenarios;
    if let Some(settled) = with_trains(scenarios, Lanes(&mut job))
        && let Some(settled) = settled?
    {
        return Ok(settled);
    }
    let mut settled = Vec::with_capacity(scenarios.len());
    for (k, scenario) in scenarios.iter().enumerate() {
        let session = match job.starts {
            None => Session::new(scenario)?,
            Some((states, index)) => Session::resume(scenario, &states[k], index)?,
        };
        let plan = Plan {
            amplitudes: false,
            ..(job.plan)(Plan::of(session.coefficients(), session.settings()))
        };
        let staged = Staged::with_plan(session, plan);
        let member = match job.watch.as_deref_mut() {
            Some(watch) => settle_watching(
                staged,
                Some(&mut |_, state: &[f64]| watch(k, state)),
                job.monitor,
            ),
            None => settle_watching(staged, None, job.monitor),
        };
        match member {
            Some(member) => settled.extend(member),
            None => return Ok(Vec::new()),
        }
    }
    Ok(settled)
}

/// [`settle_batch`]'s lanes: `Ok(None)` when the scenarios cannot share an ensemble or a
/// start state is not one (the scalar path then says which).
struct Lanes<'j, 'a>(&'j mut Settle<'a>);

impl Batch for Lanes<'_, '_> {
    type Output = Result<Option<Vec<Settled>>, RunError>;

    fn run<const N: usize, const NM: usize>(self, systems: Vec<GearTrain<N, NM>>) -> Self::Output {
        let job = self.0;
        let (states, index): (Vec<[f64; N]>, u64) = match job.starts {
            None => (systems.iter().map(|s| s.equilibrium).collect(), 0),
            Some((states, index)) => match states
                .iter()
                .map(|s| <[f64; N]>::try_from(s.as_slice()).ok())
                .collect::<Option<Vec<_>>>()
                .filter(|s| s.iter().flatten().all(|v| v.is_finite()))
            {
                Some(states) => (states, index),
                None => return Ok(None),
            },
        };
        let plan = (job.plan)(Plan::of_train(&systems[0], &job.scenarios[0].run));
        let Some(batch) = LaneGroup::new(systems, job.scenarios, &states, index)? else {
            return Ok(None);
        };
        let watch = job.watch.as_deref_mut().map(|w| w as &mut Watch<'_>);
        Ok(Some(
            settle_watching(Staged::with_plan(batch, plan), watch, job.monitor).unwrap_or_default(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::{Cell, settle};
    use crate::scenario::Key;

    fn cells(name: &str, lengths: &[&str], speeds: &[f64]) -> Vec<Scenario> {
        let base = crate::scenario::preset(name)
            .and_then(|s| s.with_assignments(lengths))
            .expect("preset");
        let key = Key::SPEED;
        speeds
            .iter()
            .map(|&v| base.with_value(key, v).expect("speed"))
            .collect()
    }

    /// Each member of a batch is the cell it makes on its own, number for number: stages with
    /// and without the Lyapunov stretch, from the equilibrium and from given states, with
    /// members that diverge beside members that do not.
    #[test]
    fn a_batch_of_cells_is_each_cell_on_its_own() {
        let speeds = [0.55, 0.7, 0.85, 1.0, 1.2, 1.5, 2.0];
        let cases = [
            (
                "jump-phenomenon",
                vec![
                    "transient_periods=40",
                    "record_periods=24",
                    "lyapunov_periods=0",
                ],
            ),
            (
                "jump-phenomenon",
                vec![
                    "transient_periods=20",
                    "record_periods=16",
                    "lyapunov_periods=30",
                ],
            ),
            (
                "paper-fig4",
                vec![
                    "transient_periods=16",
                    "record_periods=16",
                    "lyapunov_periods=16",
                ],
            ),
            // A bound the larger responses leave: they diverge, the others do not.
            (
                "jump-phenomenon",
                vec![
                    "transient_periods=20",
                    "record_periods=16",
                    "lyapunov_periods=8",
                    "divergence_bound=2.5",
                ],
            ),
        ];
        let mut diverged = 0;
        for (name, lengths) in &cases {
            let scenarios = cells(name, lengths, &speeds);
            for starts in [None, Some(0.3)] {
                let states: Vec<Vec<f64>> = scenarios
                    .iter()
                    .map(|s| {
                        let model =
                            crate::model::build(&crate::model::Coefficients::new(&s.params));
                        let mut state = model.equilibrium();
                        state[0] += starts.unwrap_or(0.0);
                        state
                    })
                    .collect();
                let start = starts.map(|_| (states.as_slice(), 64));
                // The lanes' path itself, not the one-by-one fallback.
                let mut job = Settle {
                    starts: start,
                    ..Settle::new(&scenarios)
                };
                let batch = with_trains(&scenarios, Lanes(&mut job))
                    .expect("one shape")
                    .expect("batch")
                    .expect("the cells share an ensemble");
                for (k, (scenario, together)) in scenarios.iter().zip(&batch).enumerate() {
                    let alone =
                        settle(scenario, start.map(|(s, i)| (s[k].as_slice(), i))).expect("cell");
                    let (together_cell, alone_cell) = (
                        Cell::of(&together.outcome, scenario),
                        Cell::of(&alone.outcome, scenario),
                    );
                    let at = format!("{name} {lengths:?} speed {} start {starts:?}", speeds[k]);
                    assert_eq!(
                        together_cell.classification, alone_cell.classification,
                        "{at}"
                    );
                    assert_eq!(together_cell.contact, alone_cell.contact, "{at}");
                    assert_eq!(together_cell.lyapunov, alone_cell.lyapunov, "{at}");
                    assert_eq!(
                        together_cell.dte_rms.to_bits(),
                        alone_cell.dte_rms.to_bits(),
                        "{at}"
                    );
                    assert_eq!(
                        together_cell.dte_peak_to_peak.to_bits(),
                        alone_cell.dte_peak_to_peak.to_bits(),
                        "{at}"
                    );
                    assert_eq!(together.strobes, alone.strobes, "{at}");
                    if alone_cell.diverged() {
                        diverged += 1;
                    } else {
                        assert_eq!(together.end, alone.end, "{at}");
                    }
                }
            }
        }
        assert!(
            diverged > 0 && diverged < 4 * speeds.len(),
            "{diverged} diverged"
        );
    }
}
