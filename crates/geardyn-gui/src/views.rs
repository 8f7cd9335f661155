//! What the panels draw from: the [`Snapshot`] of the app's state each frame, and the views of
//! the studies (sweep, branches, map) as they fill in.

use crate::worker::RunHistory;
use crate::worker::{MapStudy, MapUpdate};
use geardyn::analysis::Spectrum;
use geardyn::maps::{Attractor, Cell, Label};
use geardyn::model::{ObservableName, UnitSystem};
use geardyn::orbits::Branch;
use geardyn::scenario::{Key, Scenario};
use geardyn::sweep::SweepPoint;

/// How a background study stands.
#[derive(Debug, Clone, Default)]
pub struct StudyState {
    /// Running now.
    pub running: bool,
    /// Progress of the running study.
    pub fraction: f64,
    /// The key it varies.
    pub key: Option<Key>,
    /// Why the last one failed.
    pub error: Option<String>,
}

impl StudyState {
    /// A study of `key` starts.
    pub fn start(&mut self, key: Key) {
        *self = Self {
            running: true,
            fraction: 0.0,
            key: Some(key),
            error: None,
        };
    }
}

/// The bifurcation sweep.
#[derive(Debug, Clone, Default)]
pub struct SweepView {
    /// How it stands.
    pub state: StudyState,
    /// The last finished points.
    pub points: Vec<SweepPoint>,
    /// The observable of the points (`None` before the first sweep).
    pub observable: Option<ObservableName>,
}

/// The continued branches of periodic orbits.
#[derive(Debug, Clone, Default)]
pub struct BranchesView {
    /// How it stands.
    pub state: StudyState,
    /// The last finished branches.
    pub branches: Vec<Branch>,
}

/// The curves of special points over the regime map's plane.
#[derive(Debug, Clone, Default)]
pub struct CurvesView {
    /// How it stands.
    pub state: StudyState,
    /// What they follow (`None` before the first).
    pub spec: Option<geardyn::orbits::CurveSpec>,
    /// The scenario they vary (a click starts the live run from it).
    pub scenario: Option<Scenario>,
    /// The last finished curves.
    pub curves: Vec<geardyn::orbits::Curve>,
}

/// A regime map or a basin picture as it fills in, coarse to fine.
#[derive(Debug, Clone, Default)]
pub struct MapView {
    /// How it stands.
    pub state: StudyState,
    /// What it computes (`None` before the first).
    pub study: Option<MapStudy>,
    /// The scenario its cells vary (a click starts the live run from it).
    pub scenario: Option<Scenario>,
    /// Regime-map cells (`None`: not done yet).
    pub cells: Vec<Option<Cell>>,
    /// Basin cells.
    pub labels: Vec<Option<Label>>,
    /// The attractors found so far.
    pub attractors: Vec<Attractor>,
    /// Bumped on every change, so the panel repaints its picture only then.
    pub revision: u64,
}

impl MapView {
    /// A new picture of `study` over `scenario` starts.
    pub fn start(&mut self, study: MapStudy, scenario: Scenario) {
        let cells = study.grid().len();
        *self = Self {
            state: StudyState {
                running: true,
                ..StudyState::default()
            },
            cells: vec![None; cells],
            labels: vec![None; cells],
            study: Some(study),
            scenario: Some(scenario),
            attractors: Vec::new(),
            revision: self.revision + 1,
        };
    }

    /// Takes in cells as they are done.
    pub fn apply(&mut self, update: MapUpdate) {
        match update {
            MapUpdate::Regime(cells) => {
                for (index, cell) in cells {
                    if let Some(slot) = self.cells.get_mut(index) {
                        *slot = Some(cell);
                    }
                }
            }
            MapUpdate::Basins(labels, attractors) => {
                for (index, label) in labels {
                    if let Some(slot) = self.labels.get_mut(index) {
                        *slot = Some(label);
                    }
                }
                self.attractors = attractors;
            }
        }
        self.revision += 1;
    }
}

/// Everything the panels draw from (read-only).
pub struct Snapshot<'a> {
    /// The scenario the controls show.
    pub scenario: &'a Scenario,
    /// The live runs (one, or coupled and uncoupled in overlay mode).
    pub runs: &'a [RunHistory],
    /// Their generation (a restart makes new runs with a new one).
    pub generation: u64,
    /// Their spectra of the analysed observable (aligned with `runs`).
    pub spectra: &'a [Spectrum],
    /// Display units.
    pub units: UnitSystem,
    /// Line-width factor (presentation mode).
    pub line_scale: f32,
    /// Overlay mode.
    pub overlay: bool,
    /// Paused.
    pub paused: bool,
    /// Continue from the current state on a change.
    pub continue_on_change: bool,
    /// Pace, mesh periods per second (`None`: unlimited).
    pub pace: Option<f64>,
    /// The bifurcation sweep.
    pub sweep: &'a SweepView,
    /// The continued branches.
    pub continuation: &'a BranchesView,
    /// The regime map or basin picture.
    pub map: &'a MapView,
    /// The curves of special points over the map's plane.
    pub curves: &'a CurvesView,
    /// Messages (newest last).
    pub messages: &'a [Message],
    /// The preset last loaded.
    pub preset: Option<&'a str>,
    /// Presentation mode.
    pub presentation: bool,
}

/// A message in the status strip.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// The text.
    pub text: String,
    /// An error (red) rather than a note.
    pub error: bool,
}
