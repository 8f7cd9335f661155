//! Computes the units of a grid (cells, or whole rows of a map walked along x) in parallel,
//! in groups, handing each finished group to a sink in order, with progress and
//! cancellation.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

use rayon::prelude::*;

use crate::simulation::{Monitor, RunError, Stage};

use super::MapError;

/// Counts finished cells for the monitor.
pub(crate) struct Tracker<'a> {
    monitor: &'a dyn Monitor,
    done: usize,
    total: usize,
}

impl<'a> Tracker<'a> {
    /// `done` of `total` cells already there.
    pub(crate) fn new(monitor: &'a dyn Monitor, done: usize, total: usize) -> Self {
        Self {
            monitor,
            done,
            total,
        }
    }

    fn add(&mut self, cells: usize) {
        self.done += cells;
        self.monitor
            .progress(Stage::Record, self.done as f64 / self.total.max(1) as f64);
    }
}

/// Cells a thread computes before it hands them on: a group of units, so a group's hand-over
/// (the receiving thread woken by a futex: 4 % of a basin picture's CPU time a unit of eight
/// cells) is paid every few dozen cells; a unit as long as that goes alone.
const GROUP_CELLS: usize = 32;

/// Computes `units` (each of about `cells` cells) in parallel, in groups of about
/// [`GROUP_CELLS`] cells, each thread taking the next group as it finishes one (no round that
/// waits for its slowest unit: basin cells retire early, and a round of one unit a thread
/// left a core idle at its end), and hands each group's cells to `sink` in the order of
/// `units` as soon as every group before it is done: the picture fills and the journal grows
/// group by group.
///
/// Returns `false` when the monitor cancelled (groups under way are dropped).
///
/// # Errors
/// A unit's [`RunError`] or the sink's I/O error (the groups under way then finish, no new
/// one starts).
pub(crate) fn compute<U: Sync, C: Send>(
    units: &[U],
    cells: usize,
    compute: impl Fn(&U) -> Result<Vec<(usize, C)>, RunError> + Sync,
    tracker: &mut Tracker<'_>,
    sink: &mut dyn FnMut(Vec<(usize, C)>) -> std::io::Result<()>,
) -> Result<bool, MapError> {
    let monitor = tracker.monitor;
    let stop = AtomicBool::new(false);
    let halted = || stop.load(Ordering::Relaxed) || monitor.cancelled();
    let group = |units: &[U]| -> Option<Result<Vec<(usize, C)>, RunError>> {
        let mut cells = Vec::new();
        for unit in units {
            if halted() {
                return None;
            }
            match compute(unit) {
                Ok(unit_cells) => cells.extend(unit_cells),
                Err(e) => return Some(Err(e)),
            }
        }
        Some(Ok(cells))
    };
    let groups: Vec<&[U]> = units.chunks((GROUP_CELLS / cells.max(1)).max(1)).collect();
    let (done, finished) = mpsc::channel();
    std::thread::scope(|scope| {
        scope.spawn(|| {
            groups
                .iter()
                .enumerate()
                .par_bridge()
                .for_each_with(done, |done, (k, units)| {
                    // A closed channel: the receiver returned early; nothing is waiting.
                    let _ = done.send((k, group(units)));
                });
        });
        let result = in_order(groups.len(), &finished, tracker, sink);
        stop.store(true, Ordering::Relaxed);
        result
    })
}

/// A group's index and its cells, `None` when it did not run (stopped or cancelled).
type Finished<C> = (usize, Option<Result<Vec<(usize, C)>, RunError>>);

/// Takes the `count` groups' results from `finished` (as their threads send them) and hands
/// them to `sink` in order.
fn in_order<C>(
    count: usize,
    finished: &mpsc::Receiver<Finished<C>>,
    tracker: &mut Tracker<'_>,
    sink: &mut dyn FnMut(Vec<(usize, C)>) -> std::io::Result<()>,
) -> Result<bool, MapError> {
    let mut waiting = BTreeMap::new();
    let mut next = 0;
    while next < count {
        let Ok((k, result)) = finished.recv() else {
            break;
        };
        waiting.insert(k, result);
        while let Some(result) = waiting.remove(&next) {
            let Some(cells) = result else {
                return Ok(false);
            };
            let cells = cells?;
            let sunk = cells.len();
            sink(cells)?;
            tracker.add(sunk);
            next += 1;
        }
    }
    Ok(next == count && !tracker.monitor.cancelled())
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicUsize;
    use std::time::Duration;

    use super::*;
    use crate::simulation::Quiet;

    /// Unit k: its one cell (k, k), after a pause that varies from unit to unit, so they
    /// finish out of order.
    fn slow(k: &usize) -> Result<Vec<(usize, usize)>, RunError> {
        std::thread::sleep(Duration::from_micros(((k * 7919) % 13) as u64 * 100));
        Ok(vec![(*k, *k)])
    }

    #[test]
    fn units_of_uneven_lengths_reach_the_sink_in_order() {
        let units: Vec<usize> = (0..64).collect();
        let mut tracker = Tracker::new(&Quiet, 0, units.len());
        let mut seen = Vec::new();
        let finished = compute(&units, 1, slow, &mut tracker, &mut |cells| {
            seen.extend(cells.into_iter().map(|(k, _)| k));
            Ok(())
        })
        .expect("no errors");
        assert!(finished);
        assert_eq!(seen, units);
        assert_eq!(tracker.done, units.len());
    }

    #[test]
    fn a_units_error_ends_the_computation_after_the_units_before_it() {
        let units: Vec<usize> = (0..64).collect();
        let mut tracker = Tracker::new(&Quiet, 0, units.len());
        let mut seen = Vec::new();
        let failing = |k: &usize| {
            if *k == 20 {
                Err(RunError::BadState("unit 20".to_string()))
            } else {
                slow(k)
            }
        };
        let result = compute(&units, 8, failing, &mut tracker, &mut |cells| {
            seen.extend(cells.into_iter().map(|(k, _)| k));
            Ok(())
        });
        assert!(matches!(result, Err(MapError::Run(RunError::BadState(_)))));
        assert_eq!(seen, (0..20).collect::<Vec<_>>());
    }

    /// Cancels once the sink has taken `after` units.
    struct CancelAfter {
        sunk: AtomicUsize,
        after: usize,
    }

    impl Monitor for CancelAfter {
        fn cancelled(&self) -> bool {
            self.sunk.load(Ordering::Relaxed) >= self.after
        }
    }

    #[test]
    fn a_cancel_stops_the_units_and_says_so() {
        let units: Vec<usize> = (0..200).collect();
        let monitor = CancelAfter {
            sunk: AtomicUsize::new(0),
            after: 10,
        };
        let mut tracker = Tracker::new(&monitor, 0, units.len());
        let ran = AtomicUsize::new(0);
        let counted = |k: &usize| {
            ran.fetch_add(1, Ordering::Relaxed);
            slow(k)
        };
        let mut seen = Vec::new();
        let finished = compute(&units, 8, counted, &mut tracker, &mut |cells| {
            seen.extend(cells.into_iter().map(|(k, _)| k));
            monitor.sunk.fetch_add(1, Ordering::Relaxed);
            Ok(())
        })
        .expect("no errors");
        assert!(!finished);
        // What the sink took is a prefix, and the units after the cancel did not run.
        assert_eq!(seen, (0..seen.len()).collect::<Vec<_>>());
        assert!(seen.len() >= 10 && ran.load(Ordering::Relaxed) < units.len());
    }
}
