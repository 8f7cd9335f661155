//! A long engine call from Python: on a thread of its own, with the GIL released, while the
//! calling thread checks for signals (Ctrl-C: `KeyboardInterrupt` within [`POLL`], the call
//! cancelled and waited for, nothing left running) and hands the progress to a callback.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;

use geardyn::simulation::{Monitor, Stage};

/// How often the calling thread looks at signals and progress.
pub const POLL: Duration = Duration::from_millis(50);

/// What the engine's call and the calling thread share.
#[derive(Default)]
pub struct Watch {
    cancelled: AtomicBool,
    finished: AtomicBool,
    progress: Mutex<Option<(Stage, f64)>>,
}

impl Monitor for Watch {
    fn cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }

    fn progress(&self, stage: Stage, fraction: f64) {
        if let Ok(mut p) = self.progress.lock() {
            *p = Some((stage, fraction));
        }
    }
}

impl Watch {
    /// The progress last reported, taken (each report is handed on once).
    fn take(&self) -> Option<(Stage, f64)> {
        self.progress.lock().ok().and_then(|mut p| p.take())
    }
}

/// Runs `work` with a [`Watch`] as its monitor, the GIL released, and returns what it
/// returns.
///
/// # Errors
/// `KeyboardInterrupt` (or another signal's exception) when a signal arrives: the work is
/// cancelled and waited for first; the callback's exception; a `RuntimeError` if the work
/// panicked.
pub fn long<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Watch) -> T + Send,
) -> PyResult<T> {
    let watch = Watch::default();
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let result = catch_unwind(AssertUnwindSafe(|| work(&watch)));
            watch.finished.store(true, Ordering::Release);
            result
        });
        let stop = |error: PyErr| {
            watch.cancelled.store(true, Ordering::Relaxed);
            py.detach(|| wait(&watch, None));
            Err(error)
        };
        loop {
            if py.detach(|| wait(&watch, Some(POLL))) {
                break;
            }
            if let Err(e) = py.check_signals() {
                return stop(e);
            }
            if let (Some(callback), Some((stage, fraction))) = (progress, watch.take())
                && let Err(e) = callback.call1((stage.name(), fraction))
            {
                return stop(e);
            }
        }
        if let (Some(callback), Some((stage, fraction))) = (progress, watch.take()) {
            callback.call1((stage.name(), fraction))?;
        }
        worker.join().ok().and_then(Result::ok).ok_or_else(|| {
            pyo3::exceptions::PyRuntimeError::new_err(
                "geardyn: internal error (the engine panicked); please report it",
            )
        })
    })
}

/// Waits until the work has finished, at most `limit`; whether it has.
fn wait(watch: &Watch, limit: Option<Duration>) -> bool {
    let started = std::time::Instant::now();
    while !watch.finished.load(Ordering::Acquire) {
        if limit.is_some_and(|l| started.elapsed() >= l) {
            return false;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    true
}
