//! The worker thread itself: its command loop, the pace it holds, and the live runs it steps
//! through their stages a chunk at a time.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, TryRecvError};
use std::time::{Duration, Instant};

use geardyn::model::Coefficients;
use geardyn::scenario::Scenario;
use geardyn::simulation::{Samples, Session, Stage, Staged};

use super::events::{Cmd, Event, Outbox, StartFrom, panic_message};
use super::history::{Progress, RunInfo, Status};
use super::job::Slot;
use super::{spectrum, study};

/// One live run going through its stages.
struct Stream {
    staged: Staged<Session>,
    /// Its description, for the status.
    info: RunInfo,
    started: Instant,
    /// Whether its status was sent.
    reported: bool,
    stopped: bool,
}

/// The worker thread's state.
pub(super) struct WorkerThread {
    outbox: Outbox,
    generation: u64,
    streams: Vec<Stream>,
    paused: bool,
    pace: Option<f64>,
    paced_since: Instant,
    paced_periods: f64,
    /// Cancel flags of the running studies, per slot.
    study_cancels: [Arc<AtomicBool>; Slot::ALL.len()],
    /// Cancels the spectra of this generation's runs (a new start raises it).
    spectrum_cancel: Arc<AtomicBool>,
}

/// Wait between checks while the receiver is [`MAX_PENDING_CHUNKS`](super::MAX_PENDING_CHUNKS)
/// behind.
const BACKLOG_WAIT: Duration = Duration::from_millis(2);

/// Default pace: mesh periods per second of wall time.
pub const DEFAULT_PACE: f64 = 5000.0;

impl WorkerThread {
    pub(super) fn new(outbox: Outbox) -> Self {
        Self {
            outbox,
            generation: 0,
            streams: Vec::new(),
            paused: false,
            pace: Some(DEFAULT_PACE),
            paced_since: Instant::now(),
            paced_periods: 0.0,
            study_cancels: [(); Slot::ALL.len()].map(|()| Arc::new(AtomicBool::new(false))),
            spectrum_cancel: Arc::new(AtomicBool::new(false)),
        }
    }

    fn running(&self) -> bool {
        !self.paused && self.streams.iter().any(|s| !s.stopped)
    }

    /// The command loop: blocks while idle, polls between chunks while running.
    pub(super) fn serve(mut self, commands: &Receiver<Cmd>) {
        loop {
            let next = if self.running() {
                let backlogged = self.outbox.backlogged();
                let wait = if backlogged {
                    // No catching up afterwards: the pace counts from the end of the wait.
                    self.restart_pace();
                    Some(BACKLOG_WAIT)
                } else {
                    self.pace_delay()
                };
                let received = match wait {
                    Some(delay) => match commands.recv_timeout(delay) {
                        Ok(cmd) => Some(cmd),
                        Err(RecvTimeoutError::Timeout) => None,
                        Err(RecvTimeoutError::Disconnected) => return,
                    },
                    None => match commands.try_recv() {
                        Ok(cmd) => Some(cmd),
                        Err(TryRecvError::Empty) => None,
                        Err(TryRecvError::Disconnected) => return,
                    },
                };
                if received.is_none() && backlogged {
                    continue;
                }
                received
            } else {
                match commands.recv() {
                    Ok(cmd) => Some(cmd),
                    Err(_) => return,
                }
            };
            let outcome = catch_unwind(AssertUnwindSafe(|| match next {
                Some(Cmd::Shutdown) => false,
                Some(cmd) => {
                    self.handle(cmd);
                    true
                }
                None => {
                    self.step_streams();
                    true
                }
            }));
            match outcome {
                Ok(true) => {}
                Ok(false) => break,
                Err(payload) => {
                    self.streams.clear();
                    self.outbox.send(Event::Panicked {
                        message: panic_message(payload.as_ref()),
                    });
                }
            }
        }
        for cancel in &self.study_cancels {
            cancel.store(true, Ordering::Relaxed);
        }
    }

    /// How long to wait before the next chunk to hold the pace, if at all.
    fn pace_delay(&self) -> Option<Duration> {
        let pace = self.pace?;
        let due = self.paced_periods / pace;
        let elapsed = self.paced_since.elapsed().as_secs_f64();
        (due > elapsed).then(|| Duration::from_secs_f64((due - elapsed).min(0.05)))
    }

    fn restart_pace(&mut self) {
        self.paced_since = Instant::now();
        self.paced_periods = 0.0;
    }

    fn handle(&mut self, cmd: Cmd) {
        match cmd {
            Cmd::Start {
                generation,
                scenario,
                overlay,
                from,
            } => self.start(generation, &scenario, overlay, from),
            Cmd::Pause => {
                self.paused = true;
                self.outbox.send(Event::Paused(true));
            }
            Cmd::Resume => {
                self.paused = false;
                self.restart_pace();
                self.outbox.send(Event::Paused(false));
            }
            Cmd::Pace(pace) => {
                self.pace = pace.filter(|p| p.is_finite() && *p > 0.0);
                self.restart_pace();
            }
            Cmd::Study {
                slot,
                generation,
                job,
            } => {
                let cancel = &mut self.study_cancels[slot.index()];
                cancel.store(true, Ordering::Relaxed);
                *cancel = Arc::new(AtomicBool::new(false));
                study::spawn(&self.outbox, cancel.clone(), generation, slot, job);
            }
            Cmd::CancelStudy(slot) => {
                self.study_cancels[slot.index()].store(true, Ordering::Relaxed);
            }
            Cmd::Panic => panic!("panic requested by Cmd::Panic"),
            Cmd::Shutdown => {}
        }
    }

    /// The scenarios of the runs: the scenario itself, or its coupled and uncoupled forms.
    fn scenarios_of(scenario: &Scenario, overlay: bool) -> Vec<(String, Scenario)> {
        if !overlay {
            let label = Coefficients::new(&scenario.params).model.describe();
            return vec![(label, scenario.clone())];
        }
        let mut coupled = scenario.clone();
        coupled.params.coupled = true;
        let mut uncoupled = scenario.clone();
        uncoupled.params.coupled = false;
        // The uncoupled model has no pair-2 observables: pair 1's instead.
        uncoupled.run.observable = uncoupled.run.observable.on_pair1();
        vec![
            ("coupled".to_string(), coupled),
            ("uncoupled".to_string(), uncoupled),
        ]
    }

    fn start(&mut self, generation: u64, scenario: &Scenario, overlay: bool, from: StartFrom) {
        self.generation = generation;
        self.spectrum_cancel.store(true, Ordering::Relaxed);
        self.spectrum_cancel = Arc::new(AtomicBool::new(false));
        let previous = std::mem::take(&mut self.streams);
        let mut note = None;
        let mut streams = Vec::new();
        for (k, (label, scenario)) in Self::scenarios_of(scenario, overlay)
            .into_iter()
            .enumerate()
        {
            let resumed = match (&from, previous.get(k)) {
                (StartFrom::State(state), _) if k == 0 => {
                    match Session::resume(&scenario, state, 0) {
                        Ok(session) => Some(session),
                        Err(e) => {
                            note = Some(format!(
                                "cannot start there ({e}); started from the equilibrium"
                            ));
                            None
                        }
                    }
                }
                (StartFrom::Current, Some(old)) if !old.stopped => {
                    let session = old.staged.session();
                    match Session::resume(&scenario, &session.state(), session.index()) {
                        Ok(session) => Some(session),
                        Err(e) => {
                            note = Some(format!(
                                "cannot continue ({e}); restarted from the equilibrium"
                            ));
                            None
                        }
                    }
                }
                (StartFrom::Current, _) => {
                    note = Some("nothing to continue from; started from the equilibrium".into());
                    None
                }
                _ => None,
            };
            let session = match resumed.map_or_else(|| Session::new(&scenario), Ok) {
                Ok(session) => session,
                Err(e) => {
                    self.outbox.send(Event::Failed {
                        generation,
                        message: e.to_string(),
                    });
                    return;
                }
            };
            streams.push(Stream {
                info: RunInfo::of_session(label, &scenario, &session),
                staged: Staged::new(session),
                started: Instant::now(),
                reported: false,
                stopped: false,
            });
        }
        let infos = streams.iter().map(|s| s.info.clone()).collect();
        self.streams = streams;
        self.restart_pace();
        self.outbox.send(Event::Started {
            generation,
            runs: infos,
            note,
        });
    }

    /// Advances every stream by one chunk (a few milliseconds of work).
    fn step_streams(&mut self) {
        let generation = self.generation;
        let mut periods = 0.0_f64;
        for (run, stream) in self.streams.iter_mut().enumerate() {
            if stream.stopped {
                continue;
            }
            let session = stream.staged.session();
            let per_period = u64::from(session.settings().steps_per_period).max(1);
            let common = session
                .strobe_steps(geardyn::analysis::Strobe::Common)
                .max(per_period);
            // At least 8 mesh periods and one common period per chunk (less at a stage's end).
            let stage = stream.staged.stage();
            let mut chunk = stream
                .staged
                .step(common.max(8 * per_period), Samples::Every(1));
            // The transient streams too, so new data shows within a chunk of any change; its
            // strobes are left out, so the Poincaré map shows the settled motion only.
            if stage == Stage::Transient {
                chunk.strobes.clear();
            }
            periods = periods.max(chunk.tau.len() as f64 / per_period as f64);
            let diverged = chunk.diverged.as_ref().map(ToString::to_string);
            let progress = Progress {
                stage: stream.staged.stage(),
                fraction: stream.staged.fraction(),
            };
            self.outbox.send(Event::Chunk {
                generation,
                run,
                chunk,
                progress,
            });
            if let Some(message) = diverged {
                stream.stopped = true;
                self.outbox.send(Event::Diverged {
                    generation,
                    run,
                    message,
                });
            } else if let Some(outcome) = stream.staged.outcome().filter(|_| !stream.reported) {
                stream.reported = true;
                if stream.info.scenario.run.lyapunov_spectrum {
                    let session = stream.staged.session();
                    spectrum::spawn(
                        &self.outbox,
                        self.spectrum_cancel.clone(),
                        (generation, run),
                        &stream.info.scenario,
                        (session.state(), session.index()),
                    );
                }
                self.outbox.send(Event::Status {
                    generation,
                    run,
                    status: Status::of(
                        outcome,
                        stream.staged.session().amplitudes(),
                        stream.staged.session().zero_one(),
                        &stream.info,
                        stream.started.elapsed(),
                    ),
                });
            }
        }
        self.paced_periods += periods;
    }
}
