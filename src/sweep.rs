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
use crate::model::{Coefficients, GearTrain, build};
use crate::scenario::{Key, Scenario};
use crate::simulation::{Integration, Monitor, RunError, Stage, observable_index, strobe_steps};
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
            Start::Equilibrium => scenarios
                .par_iter()
                .map(|s| {
                    let point = if monitor.cancelled() {
                        None
                    } else {
                        Some(point_from(s, None)?.0)
                    };
                    tick();
                    Ok(point)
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
