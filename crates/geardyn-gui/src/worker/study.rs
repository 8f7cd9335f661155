//! Background studies of many runs of one scenario (a bifurcation sweep, a continuation of
//! periodic orbits, a regime map or a basin picture), each on a helper thread with progress
//! and cancel; one of each kind at a time, a new one cancels the old. A map streams its cells
//! as they are done ([`Event::MapCells`]), so the picture fills in coarse to fine.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};

use geardyn::maps::{Attractor, BasinSpec, Cell, Label, MapSpec};
use geardyn::orbits::{Branch, ContinuationSpec, Curve, CurveSpec, continue_range, curves};
use geardyn::scenario::Scenario;
use geardyn::simulation::{Monitor, Stage};
use geardyn::sweep::{SweepPoint, SweepSpec, sweep};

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
    /// A regime map or a basin picture.
    Map(MapStudy),
    /// Curves of special points over a regime map's plane.
    Curves(CurveSpec),
}

/// A picture over a plane.
#[derive(Debug, Clone, PartialEq)]
pub enum MapStudy {
    /// A regime map over two keys.
    Regime(MapSpec),
    /// Basins over two state coordinates.
    Basins(BasinSpec),
}

impl MapStudy {
    /// Its grid.
    #[must_use]
    pub fn grid(&self) -> &geardyn::maps::Grid {
        match self {
            Self::Regime(spec) => &spec.grid,
            Self::Basins(spec) => &spec.grid,
        }
    }
}

/// Cells of a map study, as they are done.
#[derive(Debug, Clone, PartialEq)]
pub enum MapUpdate {
    /// Regime-map cells.
    Regime(Vec<(usize, Cell)>),
    /// Basin cells, with the attractors known after them.
    Basins(Vec<(usize, Label)>, Vec<Attractor>),
}

/// The kinds of study (one of each runs at a time).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StudyKind {
    /// Bifurcation sweeps.
    Sweep,
    /// Continuations.
    Continuation,
    /// Regime maps and basin pictures.
    Map,
    /// Curves of special points.
    Curves,
}

impl StudyKind {
    /// Every kind.
    pub const ALL: [Self; 4] = [Self::Sweep, Self::Continuation, Self::Map, Self::Curves];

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
            Self::Map => "map",
            Self::Curves => "curves",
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
            Self::Map(_) => StudyKind::Map,
            Self::Curves(_) => StudyKind::Curves,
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
    /// A map finished (its cells came as [`Event::MapCells`]).
    Map,
    /// The curves followed.
    Curves(Vec<Curve>),
}

impl StudyResult {
    /// Its kind.
    #[must_use]
    pub fn kind(&self) -> StudyKind {
        match self {
            Self::Sweep(_) => StudyKind::Sweep,
            Self::Branches(_) => StudyKind::Continuation,
            Self::Map => StudyKind::Map,
            Self::Curves(_) => StudyKind::Curves,
        }
    }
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
                Study::Map(study) => map(&scenario, study, &monitor, &outbox, generation)
                    .map(|()| StudyResult::Map)
                    .map_err(|e| e.to_string()),
                Study::Curves(spec) => curves(&scenario, spec, &monitor)
                    .map(StudyResult::Curves)
                    .map_err(|e| e.to_string()),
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

/// Computes a map study, sending its cells batch by batch.
fn map(
    scenario: &Scenario,
    study: &MapStudy,
    monitor: &StudyMonitor,
    outbox: &Outbox,
    generation: u64,
) -> Result<(), geardyn::maps::MapError> {
    let send = |update| outbox.send(Event::MapCells { generation, update });
    match study {
        MapStudy::Regime(spec) => {
            geardyn::maps::map(scenario, spec, &|_| false, monitor, &mut |cells| {
                send(MapUpdate::Regime(cells));
                Ok(())
            })
            .map(|_| ())
        }
        MapStudy::Basins(spec) => {
            geardyn::maps::basins(scenario, spec, monitor, &mut |labels, attractors| {
                send(MapUpdate::Basins(labels.to_vec(), attractors.to_vec()));
            })
            .map(|_| ())
        }
    }
}
