//! A background thread that integrates the live scenario and streams its samples, with no
//! window dependency (the GUI, the tests and a CLI can all drive it).
//!
//! [`Cmd`] goes in and [`Event`] comes out over `std::sync::mpsc`; after every event the worker
//! calls the `wake` closure it was given (the GUI passes `move || ctx.request_repaint()`).
//! Every start carries a generation number chosen by the caller, and every event carries the
//! generation it belongs to, so chunks still in the channel after a restart are recognised and
//! dropped. The worker checks for commands between chunks of at most a few milliseconds, so a
//! restart takes effect within one frame. The stream is bounded: at most
//! [`MAX_PENDING_CHUNKS`] chunks are in flight (sent, not yet received), and the worker waits
//! while that many are, so a window that draws slower than the worker integrates slows the
//! stream, never grows the channel. A panic inside the worker is caught and reported as
//! [`Event::Panicked`]; the thread stays alive and waits for the next start.
//!
//! Each stream goes through the stages of a run
//! ([`Staged`](geardyn::simulation::Staged): transient, record, Lyapunov) as it streams, so
//! the analysis of the status strip (classification, λ, contact regime) comes from
//! the samples shown, with exactly the numbers `geardyn run` reports, and arrives as
//! [`Event::Status`] when the Lyapunov stretch ends. Studies of many runs (a sweep, a
//! continuation of periodic orbits: [`study`]) run on helper threads, each cancelled by the
//! next of its kind.

pub mod cost;
mod events;
pub mod history;
mod job;
mod spectrum;
pub mod study;
mod thread;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;
use std::time::Duration;

use geardyn::scenario::Scenario;

use events::Outbox;
pub use events::{Cmd, Event, MAX_PENDING_CHUNKS, StartFrom, Wake};
pub use history::{HISTORY_CAP, Progress, Ring, RunHistory, RunInfo, STROBE_CAP, Status};
pub use job::{Job, Slot};
pub use thread::DEFAULT_PACE;
use thread::WorkerThread;

/// The caller's handle: sends commands, receives events, joins the thread on drop.
pub struct Worker {
    commands: Sender<Cmd>,
    events: Receiver<Event>,
    /// Chunks sent and not yet received.
    pending: Arc<AtomicUsize>,
    thread: Option<JoinHandle<()>>,
    generation: u64,
    study_generations: [u64; Slot::ALL.len()],
}

impl Worker {
    /// Starts the thread; it waits for [`Cmd::Start`]. `wake` is called after each event.
    #[must_use]
    pub fn spawn(wake: impl Fn() + Send + Sync + 'static) -> Self {
        let (commands, command_rx) = mpsc::channel();
        let (event_tx, events) = mpsc::channel();
        let wake: Wake = Arc::new(wake);
        let pending = Arc::new(AtomicUsize::new(0));
        let outbox = Outbox {
            events: event_tx,
            wake,
            pending: pending.clone(),
        };
        let thread = std::thread::Builder::new()
            .name("geardyn-worker".into())
            .spawn(move || WorkerThread::new(outbox).serve(&command_rx))
            .ok();
        Self {
            commands,
            events,
            pending,
            thread,
            generation: 0,
            study_generations: [0; Slot::ALL.len()],
        }
    }

    /// Sends a command (ignored once the thread has ended).
    pub fn send(&self, cmd: Cmd) {
        let _ = self.commands.send(cmd);
    }

    /// Restarts the live run with a new generation, which it returns.
    pub fn start(&mut self, scenario: &Scenario, overlay: bool, from: StartFrom) -> u64 {
        self.generation += 1;
        self.send(Cmd::Start {
            generation: self.generation,
            scenario: scenario.clone(),
            overlay,
            from,
        });
        self.generation
    }

    /// Starts a study in `slot` with a new generation of the slot, which it returns.
    pub fn study(&mut self, slot: Slot, job: Job) -> u64 {
        let generation = &mut self.study_generations[slot.index()];
        *generation += 1;
        let generation = *generation;
        self.send(Cmd::Study {
            slot,
            generation,
            job,
        });
        generation
    }

    /// Generation of the latest start.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Generation of the latest study of `slot`.
    #[must_use]
    pub fn study_generation(&self, slot: Slot) -> u64 {
        self.study_generations[slot.index()]
    }

    /// The next event, if one is waiting (never blocks).
    #[must_use]
    pub fn try_recv(&self) -> Option<Event> {
        self.events.try_recv().ok().map(|e| self.received(e))
    }

    /// The next event, waiting at most `timeout` (for tests and the command line).
    #[must_use]
    pub fn recv_timeout(&self, timeout: Duration) -> Option<Event> {
        self.events
            .recv_timeout(timeout)
            .ok()
            .map(|e| self.received(e))
    }

    /// Chunks sent by the worker and not yet received.
    #[must_use]
    pub fn pending_chunks(&self) -> usize {
        self.pending.load(Ordering::Acquire)
    }

    fn received(&self, event: Event) -> Event {
        if matches!(event, Event::Chunk { .. }) {
            self.pending.fetch_sub(1, Ordering::AcqRel);
        }
        event
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.send(Cmd::Shutdown);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    fn quick(coupled: bool) -> Scenario {
        geardyn::scenario::preset("paper-fig4")
            .and_then(|s| {
                s.with_assignments(&[
                    format!("coupled={coupled}"),
                    "transient_periods=2".into(),
                    "record_periods=4".into(),
                    "lyapunov_periods=0".into(),
                    "steps_per_period=64".into(),
                ])
            })
            .expect("a valid test scenario")
    }

    fn next_matching(worker: &Worker, mut want: impl FnMut(&Event) -> bool) -> Option<Event> {
        let deadline = Instant::now() + Duration::from_secs(30);
        while Instant::now() < deadline {
            if let Some(e) = worker.recv_timeout(Duration::from_millis(100))
                && want(&e)
            {
                return Some(e);
            }
        }
        None
    }

    #[test]
    fn a_start_streams_chunks_of_its_generation() {
        let mut worker = Worker::spawn(|| {});
        worker.send(Cmd::Pace(None));
        let generation = worker.start(&quick(true), false, StartFrom::Equilibrium);
        let started = next_matching(&worker, |e| matches!(e, Event::Started { .. }));
        let Some(Event::Started { runs, .. }) = started else {
            panic!("no start event");
        };
        assert_eq!(runs.len(), 1);
        assert_eq!(runs[0].observables.len(), 15);
        let chunk = next_matching(&worker, |e| matches!(e, Event::Chunk { .. }));
        assert!(matches!(chunk, Some(Event::Chunk { generation: g, .. }) if g == generation));
    }

    #[test]
    fn a_receiver_that_falls_behind_holds_the_stream_bounded() {
        // The wake closure runs right after each send and tells the test of it.
        let (woken, wakes) = mpsc::channel();
        let mut worker = Worker::spawn(move || {
            let _ = woken.send(());
        });
        worker.send(Cmd::Pace(None));
        // A transient long enough that no status event comes in between.
        let scenario = quick(true)
            .with_assignments(&["transient_periods=100000"])
            .expect("scenario");
        let _ = worker.start(&scenario, true, StartFrom::Equilibrium);
        // Nobody receives: the worker sends Started and then chunks of both runs until
        // MAX_PENDING_CHUNKS are in flight (the 30 s are a failure guard, not a wait).
        let guard = Duration::from_secs(30);
        for _ in 0..=MAX_PENDING_CHUNKS {
            assert!(
                wakes.recv_timeout(guard).is_ok(),
                "the worker stalled early"
            );
        }
        assert_eq!(worker.pending_chunks(), MAX_PENDING_CHUNKS);
        // Paused (the worker reads commands while it waits): its answer is queued behind every
        // chunk it sent, so counting the chunks before it shows that it sent no more.
        worker.send(Cmd::Pause);
        let mut chunks = 0;
        while let Some(event) = next_matching(&worker, |_| true) {
            chunks += usize::from(matches!(event, Event::Chunk { .. }));
            if matches!(event, Event::Paused(true)) {
                break;
            }
        }
        assert_eq!(chunks, MAX_PENDING_CHUNKS);
        assert_eq!(worker.pending_chunks(), 0);
        // Receiving again lets it go on.
        worker.send(Cmd::Resume);
        let next = next_matching(&worker, |e| matches!(e, Event::Chunk { .. }));
        assert!(next.is_some());
    }

    #[test]
    fn overlay_runs_a_coupled_and_an_uncoupled_session() {
        let mut worker = Worker::spawn(|| {});
        let _ = worker.start(&quick(true), true, StartFrom::Equilibrium);
        let Some(Event::Started { runs, .. }) =
            next_matching(&worker, |e| matches!(e, Event::Started { .. }))
        else {
            panic!("no start event");
        };
        let shapes: Vec<usize> = runs.iter().map(|r| r.observables.len()).collect();
        assert_eq!(shapes, vec![15, 10]);
    }

    #[test]
    fn a_panic_is_reported_and_the_worker_survives() {
        let mut worker = Worker::spawn(|| {});
        worker.send(Cmd::Panic);
        assert!(next_matching(&worker, |e| matches!(e, Event::Panicked { .. })).is_some());
        let generation = worker.start(&quick(false), false, StartFrom::Equilibrium);
        let chunk = next_matching(&worker, |e| matches!(e, Event::Chunk { .. }));
        assert!(matches!(chunk, Some(Event::Chunk { generation: g, .. }) if g == generation));
    }

    /// `scenario` run whole, and a worker that ran it live with its status.
    fn run_and_status(scenario: &Scenario) -> (geardyn::simulation::RunReport, Worker, Status) {
        let report = geardyn::simulation::run(scenario, &geardyn::simulation::Quiet).expect("run");
        let mut worker = Worker::spawn(|| {});
        worker.send(Cmd::Pace(None));
        let _ = worker.start(scenario, false, StartFrom::Equilibrium);
        let Some(Event::Status { status, .. }) =
            next_matching(&worker, |e| matches!(e, Event::Status { .. }))
        else {
            panic!("no status");
        };
        (report, worker, status)
    }

    #[test]
    fn the_status_is_what_a_whole_run_finds() {
        let scenario = quick(false)
            .with_assignments(&["lyapunov_periods=120"])
            .expect("scenario");
        let (report, _worker, status) = run_and_status(&scenario);
        assert_eq!(status.classification, report.classification());
        assert_eq!(
            status.lyapunov_per_period,
            report.outcome.lyapunov_per_period()
        );
        let regimes: Vec<_> = report.contact().iter().map(|c| c.regime).collect();
        assert_eq!(status.contact, regimes);
        assert!(
            status.zero_one.is_some(),
            "124 mesh periods make a 0–1 test"
        );
        assert_eq!(
            status.zero_one,
            geardyn::export::ZeroOneSummary::of(&report)
        );
    }

    /// Asked for, the spectrum comes after the status, number for number what `geardyn run`
    /// computes, and the status strip words it as the CLI does.
    #[test]
    fn the_spectrum_is_what_a_whole_run_finds() {
        let scenario = quick(true)
            .with_assignments(&["lyapunov_periods=40", "lyapunov_spectrum=true"])
            .expect("scenario");
        let (report, worker, status) = run_and_status(&scenario);
        let session = geardyn::simulation::Session::new(&scenario).expect("session");
        let mut run = RunHistory::new(RunInfo::of_session("run".into(), &scenario, &session));
        run.status = Some(status);
        let units = geardyn::model::UnitSystem::Dimensionless;
        assert!(
            crate::status::status_phrases(&run, units)
                .contains(&"Lyapunov spectrum: computing".into())
        );
        let Some(Event::Spectrum { spectrum, .. }) =
            next_matching(&worker, |e| matches!(e, Event::Spectrum { .. }))
        else {
            panic!("no spectrum");
        };
        let expected = geardyn::export::SpectrumSummary::of(&report).expect("asked for");
        assert_eq!(spectrum.as_ref(), Ok(&expected));
        assert_eq!(expected.per_period.len(), 8);
        run.spectrum = Some(spectrum);
        let line = geardyn::export::spectrum_words(&report).expect("a line");
        assert!(
            line.starts_with("Lyapunov spectrum per strobe period (8 mesh periods): "),
            "{line}"
        );
        let phrases = crate::status::status_phrases(&run, units);
        for clause in line.split("; ") {
            assert!(
                phrases.contains(&clause.to_string()),
                "{clause} in {phrases:?}"
            );
        }
    }

    #[test]
    fn a_diverging_run_reports_divergence() {
        let scenario = quick(false)
            .with_assignments(&["divergence_bound=1e-3"])
            .unwrap_or_default();
        let mut worker = Worker::spawn(|| {});
        let _ = worker.start(&scenario, false, StartFrom::Equilibrium);
        assert!(next_matching(&worker, |e| matches!(e, Event::Diverged { .. })).is_some());
    }
}
