//! Bifurcation diagrams and frequency-response curves: sweep one parameter of a scenario over
//! a range; at each value discard a transient, then record the Poincaré points of an observable
//! and the RMS and peak-to-peak of the dynamic transmission error δ1.
//!
//! Two modes: independent values in parallel (rayon), each from the static equilibrium, or
//! continuation, each value starting from the previous value's end state, swept up, down or
//! both, so coexisting branches, jumps and hysteresis show. Memory: a value keeps only its
//! Poincaré points and two numbers, never a time history.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::analysis::RunningStats;
use crate::ensemble::{Ensemble, LANES, Member};
use crate::model::{Coefficients, GearTrain, Model, build};
use crate::scenario::{Integrator, Key, Scenario};
use crate::simulation::{
    Integration, Monitor, RunError, Stage, grid_steps, observable_index, strobe_steps,
};
use crate::solver::SolverError;

crate::choice! {
    /// Sweep direction.
    pub enum Direction {
        /// Increasing values.
        #[default]
        Up = "up" / "up",
        /// Decreasing values.
        Down = "down" / "down",
        /// Up, then down.
        Both = "both" / "up and down",
    }
}

crate::choice! {
    /// How the values of a sweep start.
    pub enum Start {
        /// Each value from the static equilibrium, in parallel.
        Equilibrium = "equilibrium" / "equilibrium",
        /// Each value from the previous value's end state (sequential).
        #[default]
        Continuation = "continuation" / "continuation",
    }
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Real-valued scenario key to vary (`speed`, `paper_speed`, `backlash`, `mesh_damping`, …).
    pub key: Key,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 2), evenly spaced.
    pub steps: usize,
    /// Direction.
    pub direction: Direction,
    /// Start of each value.
    pub start: Start,
}

/// The result at one parameter value.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Parameter value.
    pub value: f64,
    /// Whether this value belongs to the downward pass.
    pub downward: bool,
    /// Poincaré points of the observable (dimensionless).
    pub poincare: Vec<f64>,
    /// RMS of δ1's fluctuation (b_c).
    pub dte_rms: f64,
    /// Peak-to-peak of δ1 (b_c).
    pub dte_peak_to_peak: f64,
    /// Set when this value diverged.
    pub diverged: Option<SolverError>,
}

/// The values of one pass, in sweep order.
fn pass_values(spec: &SweepSpec, downward: bool) -> Vec<f64> {
    let n = spec.steps.max(2);
    let mut values: Vec<f64> = (0..n)
        .map(|k| spec.from + (spec.to - spec.from) * k as f64 / (n - 1) as f64)
        .collect();
    if downward {
        values.reverse();
    }
    values
}

/// One value: transient, then record. Returns the point and the end state.
fn sweep_value<const N: usize, const NM: usize>(
    system: GearTrain<N, NM>,
    scenario: &Scenario,
    start: ([f64; N], u64),
    observable: usize,
    strobe_steps: u64,
) -> (SweepPoint, ([f64; N], u64)) {
    let run = &scenario.run;
    let per_period = u64::from(run.steps_per_period);
    let mut integration = Integration::new(system, run, start.0, start.1);
    let mut poincare = Vec::new();
    let mut dte = RunningStats::default();
    let mut row = vec![0.0; N + 3 * NM + 1];
    let transient = integration.advance(per_period * u64::from(run.transient_periods), |_, _| {});
    let system = integration.system().clone();
    let static_force = system.static_mesh_force();
    let result = transient.and_then(|()| {
        // The integrator hands over its tabulated excitation: δ1 costs no sin per step.
        let steps = per_period * u64::from(run.record_periods);
        integration.advance_forced(steps, |n, y, forcing| {
            dte.push(system.mesh_state(0, y, &forcing[0]).deflection);
            if n % strobe_steps == 0 {
                system.observe_forced(y, forcing, static_force, &mut row);
                poincare.push(row[observable]);
            }
        })
    });
    let point = SweepPoint {
        value: f64::NAN,
        downward: false,
        poincare,
        dte_rms: dte.rms_fluctuation(),
        dte_peak_to_peak: dte.peak_to_peak(),
        diverged: result.err(),
    };
    (point, (*integration.state(), integration.index()))
}

/// Runs a sweep of `base`. The observable is `base.run.observable`, strobed per
/// `base.run.strobe`; transient and record lengths are `base.run`'s.
///
/// # Errors
/// An invalid value of the swept key (named with the value), an unknown observable, or a key
/// that changes the model's shape (coupled, supports) mid-sweep.
pub fn sweep(
    base: &Scenario,
    spec: &SweepSpec,
    monitor: &dyn Monitor,
) -> Result<Vec<SweepPoint>, RunError> {
    let passes: &[bool] = match spec.direction {
        Direction::Up => &[false],
        Direction::Down => &[true],
        Direction::Both => &[false, true],
    };
    let total = passes.len() * spec.steps.max(2);
    let done = AtomicUsize::new(0);
    let mut points = Vec::with_capacity(total);
    // Continuation carries the end state across values and from the upward pass into the
    // downward one, so the two passes can settle on different branches.
    let mut state: Option<(Vec<f64>, u64)> = None;
    for &downward in passes {
        let scenarios: Result<Vec<Scenario>, _> = pass_values(spec, downward)
            .into_iter()
            .map(|v| base.with_value(spec.key, v))
            .collect();
        let scenarios = scenarios?;
        let values = pass_values(spec, downward);
        let tick = || {
            monitor.progress(
                Stage::Record,
                done.fetch_add(1, Ordering::Relaxed) as f64 / total as f64,
            )
        };
        let pass = match spec.start {
            // Batches of values side by side in SIMD lanes (each lane the scalar path's
            // trajectory, bit for bit), the batches in parallel.
            Start::Equilibrium => scenarios
                .par_chunks(LANES)
                .map(|batch| {
                    let points = if monitor.cancelled() {
                        Vec::new()
                    } else {
                        batch_points(batch)?
                    };
                    for _ in batch {
                        tick();
                    }
                    Ok(points)
                })
                .collect::<Result<Vec<_>, RunError>>()?
                .into_iter()
                .flatten()
                .collect(),
            Start::Continuation => {
                let mut pass = Vec::with_capacity(scenarios.len());
                for s in &scenarios {
                    if monitor.cancelled() {
                        break;
                    }
                    let (point, end) = point_from(s, state.as_ref())?;
                    state = if point.diverged.is_some() {
                        None
                    } else {
                        Some(end)
                    };
                    pass.push(point);
                    tick();
                }
                pass
            }
        };
        points.extend(pass.into_iter().zip(values).map(|(p, value)| SweepPoint {
            value,
            downward,
            ..p
        }));
    }
    Ok(points)
}

/// The points of a batch of values from the equilibrium: in one ensemble when they share a
/// model shape and a step grid and integrate by RK4, one by one otherwise.
fn batch_points(batch: &[Scenario]) -> Result<Vec<SweepPoint>, RunError> {
    let models: Vec<Model> = batch
        .iter()
        .map(|s| build(&Coefficients::new(&s.params)))
        .collect();
    macro_rules! systems {
        ($variant:ident) => {
            models
                .iter()
                .map(|m| match m {
                    Model::$variant(system) => Some(system.clone()),
                    _ => None,
                })
                .collect::<Option<Vec<_>>>()
                .and_then(|systems| ensemble_points(&systems, batch).transpose())
        };
    }
    let together = match models.first() {
        _ if batch.iter().any(|s| s.run.integrator != Integrator::Rk4) => None,
        Some(Model::Single(_)) => systems!(Single),
        Some(Model::SingleRigid(_)) => systems!(SingleRigid),
        Some(Model::Coupled(_)) => systems!(Coupled),
        Some(Model::CoupledRigid(_)) => systems!(CoupledRigid),
        None => None,
    };
    match together {
        Some(points) => points,
        None => batch
            .iter()
            .map(|s| point_from(s, None).map(|(p, _)| p))
            .collect(),
    }
}

/// The points of `systems` (the models of `batch`) run together as one ensemble: transient,
/// then the record with the DTE and the Poincaré points per member, as [`sweep_value`] does
/// for one. `None` when they do not share a step grid and a strobe.
fn ensemble_points<const N: usize, const NM: usize>(
    systems: &[GearTrain<N, NM>],
    batch: &[Scenario],
) -> Result<Option<Vec<SweepPoint>>, RunError> {
    let run = &batch[0].run;
    let model = build(&Coefficients::new(&batch[0].params));
    let observable = observable_index(&model, &run.observable)?;
    let strobes: Vec<u64> = batch
        .iter()
        .map(|s| strobe_steps(&Coefficients::new(&s.params), &s.run, s.run.strobe))
        .collect();
    let members: Vec<Member<N, NM>> = systems
        .iter()
        .zip(batch)
        .map(|(system, s)| Member {
            system: system.clone(),
            steps: grid_steps(system, &s.run),
            state: system.equilibrium,
        })
        .collect();
    let Ok(mut ensemble) = Ensemble::new(&members, 0, run.divergence_bound) else {
        return Ok(None);
    };
    if strobes.iter().any(|&s| s != strobes[0]) {
        return Ok(None);
    }
    let strobe = strobes[0];
    let per_period = u64::from(run.steps_per_period);
    ensemble.advance(per_period * u64::from(run.transient_periods), |_| {});
    // A member that diverged in the transient records nothing, as on its own.
    let recording: Vec<bool> = (0..systems.len()).map(|k| ensemble.alive(k)).collect();
    let static_forces: Vec<f64> = systems.iter().map(GearTrain::static_mesh_force).collect();
    let mut dte = vec![RunningStats::default(); systems.len()];
    let mut poincare = vec![Vec::new(); systems.len()];
    let mut row = vec![0.0; N + 3 * NM + 1];
    ensemble.advance(per_period * u64::from(run.record_periods), |e| {
        let delta = e.deflection(0);
        let strobed = e.index() % strobe == 0;
        for (k, system) in systems.iter().enumerate() {
            if !(recording[k] && e.alive(k)) {
                continue;
            }
            dte[k].push(delta.lane(k));
            if strobed {
                let y: [f64; N] = std::array::from_fn(|c| e.lanes()[c].lane(k));
                system.observe_forced(&y, &e.member_forcing(k), static_forces[k], &mut row);
                poincare[k].push(row[observable]);
            }
        }
    });
    Ok(Some(
        poincare
            .into_iter()
            .zip(dte)
            .enumerate()
            .map(|(k, (poincare, dte))| SweepPoint {
                value: f64::NAN,
                downward: false,
                poincare,
                dte_rms: dte.rms_fluctuation(),
                dte_peak_to_peak: dte.peak_to_peak(),
                diverged: ensemble.diverged(k).cloned(),
            })
            .collect(),
    ))
}

/// One value of a sweep from the equilibrium or from `start`; also returns the end state.
fn point_from(
    scenario: &Scenario,
    start: Option<&(Vec<f64>, u64)>,
) -> Result<(SweepPoint, (Vec<f64>, u64)), RunError> {
    let coefficients = Coefficients::new(&scenario.params);
    let model = build(&coefficients);
    let observable = observable_index(&model, &scenario.run.observable)?;
    let strobe_steps = strobe_steps(&coefficients, &scenario.run, scenario.run.strobe);
    fn go<const N: usize, const NM: usize>(
        system: &GearTrain<N, NM>,
        scenario: &Scenario,
        start: Option<&(Vec<f64>, u64)>,
        observable: usize,
        strobe_steps: u64,
    ) -> Result<(SweepPoint, (Vec<f64>, u64)), RunError> {
        let initial = match start {
            None => (system.equilibrium, 0),
            Some((state, index)) => {
                let state: [f64; N] = state.as_slice().try_into().map_err(|_| {
                    RunError::BadState(
                        "the swept key changed the model's shape mid-sweep".to_string(),
                    )
                })?;
                (state, *index)
            }
        };
        let (point, (state, index)) =
            sweep_value(system.clone(), scenario, initial, observable, strobe_steps);
        Ok((point, (state.to_vec(), index)))
    }
    crate::with_model!(&model, sys => go(sys, scenario, start, observable, strobe_steps))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The batched sweep from the equilibrium gives each value what the value gives on its
    /// own (the scalar path), number for number.
    #[test]
    fn a_batched_sweep_is_the_scalar_sweep_value_by_value() {
        for name in ["jump-phenomenon", "paper-fig4"] {
            let base = crate::scenario::preset(name)
                .and_then(|s| s.with_assignments(&["transient_periods=30", "record_periods=12"]))
                .expect("preset");
            let key = Key::named("speed").expect("key");
            let spec = SweepSpec {
                key,
                from: 0.5,
                to: 1.5,
                steps: 11,
                direction: Direction::Up,
                start: Start::Equilibrium,
            };
            let points = sweep(&base, &spec, &crate::simulation::Quiet).expect("sweeps");
            assert_eq!(points.len(), 11);
            for point in &points {
                let alone = point_from(&base.with_value(key, point.value).expect("value"), None)
                    .expect("runs")
                    .0;
                assert_eq!(point.poincare, alone.poincare, "{name} at {}", point.value);
                assert_eq!(point.dte_rms.to_bits(), alone.dte_rms.to_bits());
                assert_eq!(
                    point.dte_peak_to_peak.to_bits(),
                    alone.dte_peak_to_peak.to_bits()
                );
                assert_eq!(point.diverged.is_some(), alone.diverged.is_some());
            }
        }
    }
}
