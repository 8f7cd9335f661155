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
use crate::ensemble::{Batch, LANES, lock_step, with_trains};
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

impl SweepSpec {
    /// Every value of the sweep with whether it belongs to the downward pass, in sweep order
    /// (the upward pass first).
    #[must_use]
    pub fn values(&self) -> Vec<(f64, bool)> {
        let passes: &[bool] = match self.direction {
            Direction::Up => &[false],
            Direction::Down => &[true],
            Direction::Both => &[false, true],
        };
        let n = self.steps.max(2);
        let mut values = Vec::with_capacity(passes.len() * n);
        for &downward in passes {
            let pass =
                (0..n).map(|k| self.from + (self.to - self.from) * k as f64 / (n - 1) as f64);
            if downward {
                values.extend(pass.rev().map(|v| (v, true)));
            } else {
                values.extend(pass.map(|v| (v, false)));
            }
        }
        values
    }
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
    let values = spec.values();
    if spec.start == Start::Equilibrium {
        return from_equilibrium(base, spec.key, &values, monitor);
    }
    let total = values.len();
    let mut points = Vec::with_capacity(total);
    // Continuation carries the end state across values and from the upward pass into the
    // downward one, so the two passes can settle on different branches.
    let mut state: Option<(Vec<f64>, u64)> = None;
    for (k, &(value, downward)) in values.iter().enumerate() {
        if monitor.cancelled() {
            break;
        }
        let (point, end) = point_from(&base.with_value(spec.key, value)?, state.as_ref())?;
        state = if point.diverged.is_some() {
            None
        } else {
            Some(end)
        };
        points.push(SweepPoint {
            value,
            downward,
            ..point
        });
        monitor.progress(Stage::Record, (k + 1) as f64 / total as f64);
    }
    Ok(points)
}

/// The points of `values` (each a value of `key` and whether it is on the downward pass),
/// each from the static equilibrium: batches of values side by side in SIMD lanes (each
/// lane the scalar path's trajectory, bit for bit), the batches in parallel. A cancelled
/// sweep returns the batches it finished.
///
/// # Errors
/// An invalid value of `key`, an unknown observable.
pub fn from_equilibrium(
    base: &Scenario,
    key: Key,
    values: &[(f64, bool)],
    monitor: &dyn Monitor,
) -> Result<Vec<SweepPoint>, RunError> {
    let scenarios = values
        .iter()
        .map(|&(v, _)| base.with_value(key, v))
        .collect::<Result<Vec<Scenario>, _>>()?;
    let done = AtomicUsize::new(0);
    let batches = scenarios
        .par_chunks(LANES)
        .map(|batch| {
            let points = if monitor.cancelled() {
                Vec::new()
            } else {
                batch_points(batch)?
            };
            let finished = done.fetch_add(batch.len(), Ordering::Relaxed) + batch.len();
            monitor.progress(Stage::Record, finished as f64 / values.len().max(1) as f64);
            Ok(points)
        })
        .collect::<Result<Vec<_>, RunError>>()?;
    Ok(batches
        .into_iter()
        .zip(values.chunks(LANES))
        .flat_map(|(points, values)| {
            points
                .into_iter()
                .zip(values)
                .map(|(p, &(value, downward))| SweepPoint {
                    value,
                    downward,
                    ..p
                })
        })
        .collect())
}

/// The points of a batch of values from the equilibrium: in one ensemble when they can share
/// one ([`crate::ensemble::lock_step`]), one by one otherwise.
fn batch_points(batch: &[Scenario]) -> Result<Vec<SweepPoint>, RunError> {
    match with_trains(batch, EnsemblePoints(batch)).flatten() {
        Some(points) => points,
        None => batch
            .iter()
            .map(|s| point_from(s, None).map(|(p, _)| p))
            .collect(),
    }
}

/// The points of a batch run together as one ensemble: transient, then the record with the
/// DTE and the Poincaré points per member, as [`sweep_value`] does for one. `None` when they
/// cannot share an ensemble.
struct EnsemblePoints<'a>(&'a [Scenario]);

impl Batch for EnsemblePoints<'_> {
    type Output = Option<Result<Vec<SweepPoint>, RunError>>;

    fn run<const N: usize, const NM: usize>(self, systems: Vec<GearTrain<N, NM>>) -> Self::Output {
        let batch = self.0;
        let run = &batch[0].run;
        let model = build(&Coefficients::new(&batch[0].params));
        let observable = match observable_index(&model, &run.observable) {
            Ok(observable) => observable,
            Err(e) => return Some(Err(e)),
        };
        let equilibria: Vec<[f64; N]> = systems.iter().map(|s| s.equilibrium).collect();
        let (mut ensemble, strobe) = lock_step(&systems, batch, &equilibria, 0)?;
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
        Some(Ok(poincare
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
            .collect()))
    }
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
