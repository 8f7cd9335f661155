//! From scenarios to an ensemble: whether a batch of scenarios can run in lanes (one model
//! shape, RK4, one step grid, one strobe), and the ensemble that runs them.

use crate::model::{Coefficients, GearTrain, Model, build};
use crate::scenario::{Integrator, Scenario};
use crate::simulation::{grid_steps, strobe_steps};

use super::{Ensemble, Member};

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
    let models: Vec<Model> = scenarios
        .iter()
        .map(|s| build(&Coefficients::new(&s.params)))
        .collect();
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
pub fn lock_step<const N: usize, const NM: usize>(
    systems: &[GearTrain<N, NM>],
    scenarios: &[Scenario],
    states: &[[f64; N]],
    index: u64,
) -> Option<(Ensemble<N, NM>, u64)> {
    let run = &scenarios[0].run;
    let same_stages = scenarios.iter().all(|s| {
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
    let strobes: Vec<u64> = scenarios
        .iter()
        .map(|s| strobe_steps(&Coefficients::new(&s.params), &s.run, s.run.strobe))
        .collect();
    if !same_stages || strobes.iter().any(|&s| s != strobes[0]) {
        return None;
    }
    let members: Vec<Member<N, NM>> = systems
        .iter()
        .zip(scenarios)
        .zip(states)
        .map(|((system, s), state)| Member {
            system: system.clone(),
            steps: grid_steps(system, &s.run),
            state: *state,
        })
        .collect();
    let ensemble = Ensemble::new(&members, index, run.divergence_bound).ok()?;
    Some((ensemble, strobes[0]))
}
