//! What goes between the caller and the worker thread: the commands it takes, the events it
//! sends back, and the sending side that counts the chunks in flight and wakes the caller.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::Sender;

use geardyn::export::SpectrumSummary;
use geardyn::scenario::Scenario;
use geardyn::simulation::Chunk;

use super::history::{Progress, RunInfo, Status};
use super::job::{Job, Slot};

/// The closure the worker calls after each event.
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// Where a (re)start begins.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum StartFrom {
    /// The static equilibrium (docs/model.md §3, "Initial state").
    #[default]
    Equilibrium,
    /// The current state of the running sessions ("continue"), when the model keeps its shape.
    Current,
    /// A given state at τ = 0 (a periodic orbit's Poincaré point), for the first run.
    State(Vec<f64>),
}

/// What the worker is asked to do.
#[derive(Debug)]
#[expect(
    clippy::large_enum_variant,
    reason = "a start holds its scenario; commands are few"
)]
#[allow(
    clippy::manual_non_exhaustive,
    reason = "the hidden variant is the tests' panic, not a variant to come"
)]
pub enum Cmd {
    /// (Re)start the live run: one session, or two (coupled and uncoupled) with `overlay`.
    Start {
        /// Generation of the new run; events of older generations are stale.
        generation: u64,
        /// The scenario.
        scenario: Scenario,
        /// Run the coupled and the uncoupled model side by side.
        overlay: bool,
        /// Where to begin.
        from: StartFrom,
    },
    /// Stop integrating (the sessions are kept).
    Pause,
    /// Continue integrating.
    Resume,
    /// Wall-clock pace in mesh periods per second (`None`: as fast as possible).
    Pace(Option<f64>),
    /// Compute a study in the background.
    Study {
        /// Its slot.
        slot: Slot,
        /// Generation of the study (per slot).
        generation: u64,
        /// The planned study.
        job: Job,
    },
    /// Cancel the running study of a slot.
    CancelStudy(Slot),
    /// Panic inside the worker (to test that the panic is reported and survived).
    #[doc(hidden)]
    Panic,
    /// End the thread.
    Shutdown,
}

/// What the worker reports.
#[derive(Debug, Clone)]
pub enum Event {
    /// A run started; `runs[i]` describes run `i` of the chunks that follow.
    Started {
        /// Generation.
        generation: u64,
        /// One entry per session.
        runs: Vec<RunInfo>,
        /// Set when a "continue" fell back to the equilibrium (with the reason).
        note: Option<String>,
    },
    /// Samples of run `run`.
    Chunk {
        /// Generation.
        generation: u64,
        /// Index into `Started::runs`.
        run: usize,
        /// The samples.
        chunk: Chunk,
        /// How far the run's analysis has come after them.
        progress: Progress,
    },
    /// The analysis of run `run` finished.
    Status {
        /// Generation.
        generation: u64,
        /// Index into `Started::runs`.
        run: usize,
        /// The result.
        status: Status,
    },
    /// The whole Lyapunov spectrum of run `run`, when its scenario asked for it.
    Spectrum {
        /// Generation.
        generation: u64,
        /// Index into `Started::runs`.
        run: usize,
        /// The spectrum, or why there is none.
        spectrum: Result<SpectrumSummary, String>,
    },
    /// Run `run` diverged; it stopped, the others go on.
    Diverged {
        /// Generation.
        generation: u64,
        /// Index into `Started::runs`.
        run: usize,
        /// The solver's message (where and how far).
        message: String,
    },
    /// The scenario could not start (unknown observable, bad state, …).
    Failed {
        /// Generation.
        generation: u64,
        /// What is wrong.
        message: String,
    },
    /// A panic inside the worker or one of its helper threads; the run stopped.
    Panicked {
        /// The panic message.
        message: String,
    },
    /// Pause state changed.
    Paused(bool),
    /// Study progress, `fraction ∈ [0, 1]`.
    StudyProgress {
        /// Its slot.
        slot: Slot,
        /// Generation of the study.
        generation: u64,
        /// Done so far.
        fraction: f64,
    },
    /// A study finished (or was cancelled, with what was done so far).
    StudyDone {
        /// Its slot.
        slot: Slot,
        /// Generation of the study.
        generation: u64,
        /// Its plan and what it found.
        outcome: Box<geardyn::request::Outcome>,
    },
    /// Results of a study as they come (a map's cells, coarse to fine).
    StudyUpdate {
        /// Its slot.
        slot: Slot,
        /// Generation of the study.
        generation: u64,
        /// The results.
        update: geardyn::request::Update,
    },
    /// A study could not run.
    StudyFailed {
        /// Its slot.
        slot: Slot,
        /// Generation of the study.
        generation: u64,
        /// What is wrong, in the controls' words.
        message: String,
    },
}

/// Chunks the worker lets be in flight before it waits for the receiver (about three frames'
/// worth at the default pace with two runs; ≈ 17 MB of coupled samples at most).
pub const MAX_PENDING_CHUNKS: usize = 64;

/// The sending side: events plus the wake call.
#[derive(Clone)]
pub(super) struct Outbox {
    pub(super) events: Sender<Event>,
    pub(super) wake: Wake,
    /// Chunks sent and not yet received (shared with [`Worker`](super::Worker)).
    pub(super) pending: Arc<AtomicUsize>,
}

impl Outbox {
    pub(super) fn send(&self, event: Event) {
        let chunk = matches!(event, Event::Chunk { .. });
        if chunk {
            self.pending.fetch_add(1, Ordering::AcqRel);
        }
        if self.events.send(event).is_err() && chunk {
            self.pending.fetch_sub(1, Ordering::AcqRel);
        }
        (self.wake)();
    }

    /// Whether the receiver has fallen [`MAX_PENDING_CHUNKS`] behind.
    pub(super) fn backlogged(&self) -> bool {
        self.pending.load(Ordering::Acquire) >= MAX_PENDING_CHUNKS
    }
}

/// A panic payload as text.
pub(super) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}
