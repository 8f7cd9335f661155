//! What the worker streams, as the window keeps it: the runs of the current generation, their
//! live spectra and the bifurcation sweep; the worker's events applied to them.

use std::time::Instant;

use crate::worker::{Event, RunHistory, Slot};
use geardyn::analysis::Spectrum;
use geardyn::scenario::Scenario;

use super::super::panels::spectrum::SPECTRUM_SAMPLES;
use super::{App, DRAIN_BUDGET};
use crate::views::StudyView;

/// How often the live spectra are recomputed.
const SPECTRUM_INTERVAL: std::time::Duration = std::time::Duration::from_millis(250);

/// The streamed state.
#[derive(Default)]
pub struct Streamed {
    /// Live runs of the current generation.
    pub runs: Vec<RunHistory>,
    /// Their spectra of the analysed observable (aligned with `runs`).
    pub spectra: Vec<Spectrum>,
    spectra_at: Option<Instant>,
    data_changed: bool,
    /// Paused, as asked.
    pub paused: bool,
    /// Paused, as the worker confirmed (every chunk sent before has arrived).
    pub worker_paused: bool,
    /// The bifurcation sweep.
    pub sweep: StudyView,
    /// The continued branches.
    pub continuation: StudyView,
    /// The regime map or basin picture.
    pub map: StudyView,
    /// The curves over the map's plane.
    pub curves: StudyView,
}

impl Streamed {
    /// The study of `slot`.
    pub fn study(&mut self, slot: Slot) -> &mut StudyView {
        match slot {
            Slot::Sweep => &mut self.sweep,
            Slot::Continuation => &mut self.continuation,
            Slot::Map => &mut self.map,
            Slot::Curves => &mut self.curves,
        }
    }

    /// Forgets the runs of an older generation.
    pub fn clear(&mut self) {
        self.runs.clear();
        self.spectra.clear();
    }

    /// Recomputes the live spectra when new data came in (at most every 250 ms).
    pub fn refresh_spectra(&mut self, scenario: &Scenario) {
        let due = self
            .spectra_at
            .is_none_or(|t| t.elapsed() >= SPECTRUM_INTERVAL);
        if !(self.data_changed && due) {
            return;
        }
        self.spectra_at = Some(Instant::now());
        self.data_changed = false;
        let key = scenario.run.observable;
        self.spectra = self
            .runs
            .iter()
            .map(|r| {
                r.info
                    .observable_index(key)
                    .map(|i| r.spectrum(i, SPECTRUM_SAMPLES))
                    .unwrap_or_default()
            })
            .collect();
    }
}

impl App {
    /// Drains the worker's events for at most [`DRAIN_BUDGET`]; never blocks.
    pub(super) fn drain(&mut self, ctx: &egui::Context) {
        let started = Instant::now();
        while let Some(event) = self.worker.try_recv() {
            self.apply_event(event);
            if started.elapsed() > DRAIN_BUDGET {
                ctx.request_repaint();
                break;
            }
        }
    }

    /// Applies one event of the worker; events of older generations are dropped.
    pub fn apply_event(&mut self, event: Event) {
        let current = self.worker.generation();
        let live = &mut self.live;
        match event {
            Event::Started {
                generation,
                runs,
                note,
            } if generation == current => {
                live.runs = runs.into_iter().map(RunHistory::new).collect();
                live.spectra = vec![Spectrum::default(); live.runs.len()];
                if let Some(note) = note {
                    self.note(note, false);
                }
            }
            Event::Chunk {
                generation,
                run,
                chunk,
                progress,
            } if generation == current => {
                if let Some(r) = live.runs.get_mut(run) {
                    r.absorb(chunk);
                    r.progress = progress;
                    live.data_changed = true;
                }
            }
            Event::Status {
                generation,
                run,
                status,
            } if generation == current => {
                if let Some(r) = live.runs.get_mut(run) {
                    r.status = Some(status);
                }
            }
            Event::Spectrum {
                generation,
                run,
                spectrum,
            } if generation == current => {
                if let Some(r) = live.runs.get_mut(run) {
                    r.spectrum = Some(spectrum);
                }
            }
            Event::Diverged {
                generation,
                run,
                message,
            } if generation == current => {
                let label = live.runs.get(run).map(|r| r.info.label.clone());
                if let Some(r) = live.runs.get_mut(run) {
                    r.diverged = Some(message.clone());
                }
                self.note(
                    format!(
                        "the {} run diverged: {message}. Change a parameter or press Reset.",
                        label.unwrap_or_default()
                    ),
                    true,
                );
            }
            Event::Failed {
                generation,
                message,
            } if generation == current => self.note(format!("cannot run: {message}"), true),
            Event::Panicked { message } => self.note(
                format!(
                    "the worker panicked ({message}); change a parameter or press Reset to restart"
                ),
                true,
            ),
            Event::Paused(paused) => live.worker_paused = paused,
            Event::StudyProgress {
                slot,
                generation,
                fraction,
            } if generation == self.worker.study_generation(slot) => {
                live.study(slot).state.fraction = fraction;
            }
            Event::StudyUpdate {
                slot,
                generation,
                update,
            } if generation == self.worker.study_generation(slot) => {
                live.study(slot).absorb(&update);
            }
            Event::StudyDone {
                slot,
                generation,
                outcome,
            } if generation == self.worker.study_generation(slot) => {
                live.study(slot).finish(*outcome);
            }
            Event::StudyFailed {
                slot,
                generation,
                message,
            } if generation == self.worker.study_generation(slot) => {
                live.study(slot).fail(message);
            }
            _ => {}
        }
    }
}
