//! A long engine call from Python: on a thread of its own, with the GIL released, while the
//! calling thread checks for signals (Ctrl-C: `KeyboardInterrupt` within [`POLL`], the call
//! cancelled and waited for, nothing left running) and hands the progress to a callback.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use pyo3::prelude::*;

use geardyn::simulation::{Monitor, Stage};

/// How often the calling thread looks at signals and progress.
pub const POLL: Duration = Duration::from_millis(50);

/// What the engine's call and the calling thread share.
#[derive(Default)]
pub struct Watch {
    cancelled: AtomicBool,
    /// Set by the work's thread when it ends, with `ended` notified.
    finished: Mutex<bool>,
    ended: Condvar,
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

    /// Marks the work ended and wakes the calling thread.
    fn finish(&self) {
        if let Ok(mut finished) = self.finished.lock() {
            *finished = true;
        }
        self.ended.notify_all();
    }

    /// Waits until the work has ended, at most `limit` (`None`: however long it takes);
    /// whether it has. Woken at once when it ends.
    fn wait(&self, limit: Option<Duration>) -> bool {
        let Ok(finished) = self.finished.lock() else {
            return true;
        };
        match limit {
            Some(limit) => self
                .ended
                .wait_timeout_while(finished, limit, |done| !*done)
                .map_or(true, |(f, _)| *f),
            None => self
                .ended
                .wait_while(finished, |done| !*done)
                .map_or(true, |f| *f),
        }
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
            watch.finish();
            result
        });
        let stop = |error: PyErr| {
            watch.cancelled.store(true, Ordering::Relaxed);
            py.detach(|| watch.wait(None));
            Err(error)
        };
        loop {
            if py.detach(|| watch.wait(Some(POLL))) {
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
