//! Computes the units of a grid (cells, or whole rows of a map walked along x) in parallel
//! batches, handing each finished batch to a sink in order, with progress and cancellation.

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

/// Units per batch when a unit holds `cells` cells: about four cells per thread (at least a
/// unit per thread), so a batch ends every few cell times (a progressive picture, a prompt
/// cancel, a journal that loses little).
pub(crate) fn batch_size(cells: usize) -> usize {
    let threads = rayon::current_num_threads();
    threads * (4 / cells.max(1)).max(1)
}

/// Computes `units` (each of about `cells` cells) in parallel batches of [`batch_size`]; each
/// unit yields its cells, and each batch's cells go to `sink` in the order of `units`.
///
/// Returns `false` when the monitor cancelled (the batch under way is dropped).
///
/// # Errors
/// A unit's [`RunError`] or the sink's I/O error.
pub(crate) fn compute<U: Sync, C: Send>(
    units: &[U],
    cells: usize,
    compute: impl Fn(&U) -> Result<Vec<(usize, C)>, RunError> + Sync,
    tracker: &mut Tracker<'_>,
    sink: &mut dyn FnMut(Vec<(usize, C)>) -> std::io::Result<()>,
) -> Result<bool, MapError> {
    for batch in units.chunks(batch_size(cells)) {
        if tracker.monitor.cancelled() {
            return Ok(false);
        }
        let results: Result<Vec<Vec<(usize, C)>>, RunError> = batch
            .par_iter()
            .map(|unit| {
                if tracker.monitor.cancelled() {
                    Ok(Vec::new())
                } else {
                    compute(unit)
                }
            })
            .collect();
        if tracker.monitor.cancelled() {
            return Ok(false);
        }
        let cells: Vec<(usize, C)> = results?.into_iter().flatten().collect();
        let count = cells.len();
        sink(cells)?;
        tracker.add(count);
    }
    Ok(true)
}
