//! Background studies of many runs of one scenario (a bifurcation sweep, a continuation of
//! periodic orbits), each on a helper thread with progress and cancel; one of each kind at a
//! time, a new one cancels the old.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};

use crate::orbits::{Branch, ContinuationSpec, continue_range};
use crate::scenario::Scenario;
use crate::simulation::{Monitor, Stage};
use crate::sweep::{SweepPoint, SweepSpec, sweep};

use super::{Event, Outbox, panic_message};

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub enum Study {
    /// A bifurcation sweep.
    Sweep(SweepSpec),
    /// A continuation of periodic orbits of period `period` ([`continue_range`]).
    Continuation {
        /// The range, key and steps.
        spec: ContinuationSpec,
        /// Period of the start orbit.
        period: u32,
    },
}

/// The kinds of study (one of each runs at a time).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StudyKind {
    /// Bifurcation sweeps.
    Sweep,
    /// Continuations.
    Continuation,
}

impl StudyKind {
    /// Every kind.
    pub const ALL: [Self; 2] = [Self::Sweep, Self::Continuation];

    /// Index into per-kind arrays.
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }

    /// Lower-case name, for messages.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Sweep => "sweep",
            Self::Continuation => "continuation",
        }
    }
}

impl Study {
    /// Its kind.
    #[must_use]
    pub fn kind(&self) -> StudyKind {
        match self {
            Self::Sweep(_) => StudyKind::Sweep,
            Self::Continuation { .. } => StudyKind::Continuation,
        }
    }
}

/// What a study found.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyResult {
    /// The sweep's points (those done so far when cancelled).
    Sweep(Vec<SweepPoint>),
    /// The continued branches.
    Branches(Vec<Branch>),
}

/// Cancels a study and reports its progress (at most once per percent).
struct StudyMonitor {
    cancel: Arc<AtomicBool>,
    outbox: Outbox,
    kind: StudyKind,
    generation: u64,
    last: AtomicU32,
}

impl Monitor for StudyMonitor {
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    fn progress(&self, _stage: Stage, fraction: f64) {
        let percent = (fraction * 100.0).floor() as u32;
        if self.last.fetch_max(percent, Ordering::Relaxed) < percent {
            self.outbox.send(Event::StudyProgress {
                kind: self.kind,
                generation: self.generation,
                fraction,
            });
        }
    }
}

/// Runs `study` of `scenario` on a helper thread that reports to `outbox`.
pub(super) fn spawn(
    outbox: &Outbox,
    cancel: Arc<AtomicBool>,
    generation: u64,
    scenario: Scenario,
    study: Study,
) {
    let kind = study.kind();
    let failed = move |message: String| Event::StudyFailed {
        kind,
        generation,
        message,
    };
    let thread_outbox = outbox.clone();
    let spawned = std::thread::Builder::new()
        .name(format!("geardyn-{}", kind.name()))
        .spawn(move || {
            let outbox = thread_outbox;
            let monitor = StudyMonitor {
                cancel,
                outbox: outbox.clone(),
                kind,
                generation,
                last: AtomicU32::new(0),
            };
            let result = catch_unwind(AssertUnwindSafe(|| match &study {
                Study::Sweep(spec) => sweep(&scenario, spec, &monitor)
                    .map(StudyResult::Sweep)
                    .map_err(|e| e.to_string()),
                Study::Continuation { spec, period } => {
                    continue_range(&scenario, spec, *period, &monitor)
                        .map(StudyResult::Branches)
                        .map_err(|e| e.to_string())
                }
            }));
            outbox.send(match result {
                Ok(Ok(result)) => Event::StudyDone { generation, result },
                Ok(Err(message)) => failed(message),
                Err(payload) => failed(format!(
                    "the {} panicked: {}",
                    kind.name(),
                    panic_message(payload.as_ref())
                )),
            });
        });
    if let Err(e) = spawned {
        outbox.send(failed(format!(
            "cannot start the {} thread: {e}",
            kind.name()
        )));
    }
}
