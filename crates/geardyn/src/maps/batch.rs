//! Cells side by side in SIMD lanes: [`settle_batch`] runs up to [`LANES`] scenarios through
//! the stages of [`settle`] as one ensemble. The transient and the record window run in
//! lanes, the record's tally (every step's contact state of each mesh, δ1's statistics, each
//! state component's range, the strobes) per lane; the Lyapunov stretch, when asked for, runs
//! member by member on the scalar path from the member's end state. Each member's result is
//! [`settle`]'s, number for number.

use crate::analysis::{Classification, ContactCounter, RunningStats};
use crate::ensemble::{Batch, Ensemble, LANES, Lane, lock_step, with_trains};
use crate::model::GearTrain;
use crate::model::observables::{Dimension, Scales};
use crate::scenario::Scenario;
use crate::simulation::{RunError, Session, classify_window, observable_index};
use crate::solver::lanes::Real;

use super::cell::{Cell, Settled, settle};

/// Runs each of `scenarios` (at most [`LANES`]) from its static equilibrium, or from
/// `starts` (a state per scenario, all at one grid index), through the stages of a run: in one
/// ensemble when they can share one, one by one otherwise.
///
/// # Errors
/// An invalid scenario or start state.
pub fn settle_batch(
    scenarios: &[Scenario],
    starts: Option<(&[Vec<f64>], u64)>,
) -> Result<Vec<Settled>, RunError> {
    let batch = SettleBatch { scenarios, starts };
    if let Some(settled) = with_trains(scenarios, batch).flatten() {
        return settled;
    }
    scenarios
        .iter()
        .enumerate()
        .map(|(k, s)| {
            settle(
                s,
                starts.map(|(states, index)| (states[k].as_slice(), index)),
            )
        })
        .collect()
}

struct SettleBatch<'a> {
    scenarios: &'a [Scenario],
    starts: Option<(&'a [Vec<f64>], u64)>,
}

/// What a member's record window has seen.
#[derive(Clone)]
struct Record<const NM: usize> {
    contact: [ContactCounter; NM],
    dte: RunningStats,
    strobes: Vec<Vec<f64>>,
}

/// The record window's tally of every lane at once: δ1's statistics and, per mesh, the
/// steps in drive-side (δ > b) and back-side (δ < −b) contact, the rest separated, as
/// [`crate::analysis::ContactState::of`] counts them. A member that stops keeps the tally
/// it had ([`Tallies`]).
#[derive(Clone, Copy)]
struct Tally<const NM: usize> {
    dte: RunningStats<Lane>,
    drive: [Lane; NM],
    back: [Lane; NM],
}

impl<const NM: usize> Tally<NM> {
    fn new() -> Self {
        Self {
            dte: RunningStats::default(),
            drive: [Lane::splat(0.0); NM],
            back: [Lane::splat(0.0); NM],
        }
    }

    #[inline(always)]
    fn push(&mut self, deflections: &[Lane; NM], backlash: &[Lane; NM]) {
        self.dte.push(deflections[0]);
        let one_where =
            |test: &dyn Fn(usize) -> bool| Lane::from_fn(|k| if test(k) { 1.0 } else { 0.0 });
        for i in 0..NM {
            let (d, b) = (deflections[i], backlash[i]);
            self.drive[i] += one_where(&|k| d.lane(k) > b.lane(k));
            self.back[i] += one_where(&|k| d.lane(k) < -b.lane(k));
        }
    }

    /// Lane `k`'s statistics and contact counts.
    fn member(&self, k: usize) -> (RunningStats, [ContactCounter; NM]) {
        let steps = self.dte.count();
        let contact = std::array::from_fn(|i| {
            let (drive, back) = (self.drive[i].lane(k) as u64, self.back[i].lane(k) as u64);
            ContactCounter::from_counts(drive, steps - drive - back, back)
        });
        (self.dte.lane(k), contact)
    }
}

/// Every lane's tally, and the tally each stopped member had when it stopped.
struct Tallies<const NM: usize> {
    running: Tally<NM>,
    stopped: [Option<Tally<NM>>; LANES],
    seen: usize,
}

impl<const NM: usize> Tallies<NM> {
    /// Keeps the tally of members that stopped since the last call.
    fn note_stops<const N: usize>(&mut self, ensemble: &Ensemble<N, NM>) {
        if ensemble.stopped() == self.seen {
            return;
        }
        self.seen = ensemble.stopped();
        for (k, slot) in self.stopped.iter_mut().enumerate() {
            if slot.is_none() && !ensemble.alive(k) {
                *slot = Some(self.running);
            }
        }
    }

    fn member(&self, k: usize) -> (RunningStats, [ContactCounter; NM]) {
        self.stopped[k].as_ref().unwrap_or(&self.running).member(k)
    }
}

impl Batch for SettleBatch<'_> {
    type Output = Option<Result<Vec<Settled>, RunError>>;

    fn run<const N: usize, const NM: usize>(self, systems: Vec<GearTrain<N, NM>>) -> Self::Output {
        let scenarios = self.scenarios;
        if scenarios.len() > LANES {
            return None;
        }
        for s in scenarios {
            let model = crate::model::build(&crate::model::Coefficients::new(&s.params));
            if let Err(e) = observable_index(&model, &s.run.observable) {
                return Some(Err(e));
            }
        }
        // A start of the wrong size or not finite: the scalar path says which.
        let (states, index): (Vec<[f64; N]>, u64) = match self.starts {
            None => (systems.iter().map(|s| s.equilibrium).collect(), 0),
            Some((states, index)) => (
                states
                    .iter()
                    .map(|s| <[f64; N]>::try_from(s.as_slice()).ok())
                    .collect::<Option<Vec<_>>>()
                    .filter(|s| s.iter().flatten().all(|v| v.is_finite()))?,
                index,
            ),
        };
        let (mut ensemble, strobe) = lock_step(&systems, scenarios, &states, index)?;
        let run = &scenarios[0].run;
        let per_period = u64::from(run.steps_per_period);
        ensemble.advance(per_period * u64::from(run.transient_periods), |_| {});
        // A member that diverged in the transient records nothing, as on its own.
        let mut tallies = Tallies {
            running: Tally::new(),
            stopped: [None; LANES],
            seen: usize::MAX,
        };
        tallies.note_stops(&ensemble);
        let mut strobes: Vec<Vec<Vec<f64>>> = vec![Vec::new(); scenarios.len()];
        let backlash: [Lane; NM] = std::array::from_fn(|i| {
            Lane::from_fn(|k| systems[k.min(systems.len() - 1)].meshes[i].backlash)
        });
        let mut low = [Lane::splat(f64::INFINITY); N];
        let mut high = [Lane::splat(f64::NEG_INFINITY); N];
        // Grid points to the next strobe (a countdown: no division a step).
        let mut to_strobe = strobe - ensemble.index() % strobe;
        ensemble.advance(
            per_period * u64::from(run.record_periods),
            #[inline(always)]
            |e| {
                tallies.note_stops(e);
                let y = e.lanes();
                for c in 0..N {
                    low[c] = low[c].min(y[c]);
                    high[c] = high[c].max(y[c]);
                }
                let deflections: [Lane; NM] = std::array::from_fn(|i| e.deflection(i));
                tallies.running.push(&deflections, &backlash);
                to_strobe -= 1;
                if to_strobe == 0 {
                    to_strobe = strobe;
                    for (k, member) in strobes.iter_mut().enumerate() {
                        if tallies.stopped[k].is_none() {
                            member.push(y.iter().map(|v| v.lane(k)).collect());
                        }
                    }
                }
            },
        );
        let lyapunov_steps = per_period * u64::from(run.lyapunov_periods);
        let settled = strobes
            .into_iter()
            .enumerate()
            .map(|(k, strobes)| {
                let (dte, contact) = tallies.member(k);
                let record = Record {
                    contact,
                    dte,
                    strobes,
                };
                let spread = (0..N)
                    .map(|c| high[c].lane(k) - low[c].lane(k))
                    .fold(0.0, f64::max);
                let end = (ensemble.state(k).to_vec(), ensemble.index());
                let strobe_period = strobe as f64 * ensemble.step_size(k);
                conclude(
                    &scenarios[k],
                    record,
                    spread,
                    ensemble.alive(k),
                    end,
                    lyapunov_steps,
                    strobe_period,
                )
            })
            .collect();
        Some(settled)
    }
}

/// A member's cell from its record window: the Lyapunov stretch (scalar) from its end state,
/// when asked for, then the classification as [`settle`] makes it.
fn conclude<const NM: usize>(
    scenario: &Scenario,
    record: Record<NM>,
    spread: f64,
    alive: bool,
    end: (Vec<f64>, u64),
    lyapunov_steps: u64,
    strobe_period: f64,
) -> Result<Settled, RunError> {
    let (mut diverged, mut end, mut lyapunov) = (!alive, end, None);
    if alive && lyapunov_steps > 0 {
        let mut session = Session::resume(scenario, &end.0, end.1)?;
        session.begin_lyapunov();
        diverged = session.advance(lyapunov_steps).is_err();
        lyapunov = session
            .end_lyapunov()
            .map(|l| (l.exponent * strobe_period, l.error * strobe_period));
        end = (session.state(), session.index());
    }
    let classification = if diverged {
        Classification::Diverged
    } else {
        classify_window(&record.strobes, spread, scenario.run.max_period, lyapunov)
    };
    let params = &scenario.params;
    let coefficients = crate::model::Coefficients::new(params);
    let length = Scales::new(&coefficients, params)
        .unit(Dimension::Length, scenario.run.units)
        .0;
    let mut contact = [None; 2];
    for (slot, counter) in contact.iter_mut().zip(&record.contact) {
        *slot = Some(counter.summary().regime);
    }
    let dte = &record.dte;
    Ok(Settled {
        cell: Cell {
            classification,
            lyapunov,
            contact,
            dte_rms: dte.rms_fluctuation() * length,
            dte_peak_to_peak: dte.peak_to_peak() * length,
        },
        strobes: record.strobes,
        end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Key;

    fn cells(name: &str, lengths: &[&str], speeds: &[f64]) -> Vec<Scenario> {
        let base = crate::scenario::preset(name)
            .and_then(|s| s.with_assignments(lengths))
            .expect("preset");
        let key = Key::named("speed").expect("key");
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
                let lanes = SettleBatch {
                    scenarios: &scenarios,
                    starts: start,
                };
                let batch = with_trains(&scenarios, lanes)
                    .flatten()
                    .expect("the cells share an ensemble")
                    .expect("batch");
                for (k, (scenario, together)) in scenarios.iter().zip(&batch).enumerate() {
                    let alone =
                        settle(scenario, start.map(|(s, i)| (s[k].as_slice(), i))).expect("cell");
                    let at = format!("{name} {lengths:?} speed {} start {starts:?}", speeds[k]);
                    assert_eq!(
                        together.cell.classification, alone.cell.classification,
                        "{at}"
                    );
                    assert_eq!(together.cell.contact, alone.cell.contact, "{at}");
                    assert_eq!(together.cell.lyapunov, alone.cell.lyapunov, "{at}");
                    assert_eq!(
                        together.cell.dte_rms.to_bits(),
                        alone.cell.dte_rms.to_bits(),
                        "{at}"
                    );
                    assert_eq!(
                        together.cell.dte_peak_to_peak.to_bits(),
                        alone.cell.dte_peak_to_peak.to_bits(),
                        "{at}"
                    );
                    assert_eq!(together.strobes, alone.strobes, "{at}");
                    if alone.cell.diverged() {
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
