//! What the panels and the app's parts ask the app to do ([`Command`], applied in one place:
//! [`crate::App`]), and which panel a command is about ([`PanelId`]).

use crate::worker::{MapStudy, StudyKind};
use geardyn::model::UnitSystem;
use geardyn::orbits::ContinuationSpec;
use geardyn::scenario::Key;
use geardyn::schema::Value;
use geardyn::sweep::SweepSpec;

geardyn::choice! {
    /// The plot panels (the word is the file-name stem of their exports).
    pub enum PanelId {
        /// Time history.
        #[default]
        TimeHistory = "history" / "Time history",
        /// Phase portrait.
        Phase = "phase" / "Phase portrait",
        /// Poincaré map.
        Poincare = "poincare" / "Poincaré map",
        /// Amplitude spectrum.
        Spectrum = "spectrum" / "Spectrum (FFT)",
        /// Bifurcation diagram.
        Bifurcation = "bifurcation" / "Bifurcation diagram",
        /// Regime map or basins of attraction.
        Map = "map" / "Regime map / basins",
    }
}

impl PanelId {
    /// A file-name stem.
    #[must_use]
    pub fn stem(self) -> &'static str {
        geardyn::schema::Choice::word(self)
    }
}

/// What a panel asks the app to do; applied in one place ([`crate::App`]).
#[must_use]
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Nothing.
    Nothing,
    /// Set keys of the scenario to typed values, all or none (the app checks them; a refused
    /// value becomes a message naming the control, the value and the allowed range).
    Set {
        /// The control's label, for the message.
        label: &'static str,
        /// The keys and their new values.
        changes: Vec<(Key, Value)>,
    },
    /// A typed text that is no value: its message (naming the control and what it takes).
    Refuse(String),
    /// Run the coupled and uncoupled models side by side, or not.
    Overlay(bool),
    /// Continue from the current state on a change (instead of the equilibrium).
    ContinueOnChange(bool),
    /// Wall-clock pace, mesh periods per second (`None`: unlimited).
    Pace(Option<f64>),
    /// Load a shipped preset.
    LoadPreset(String),
    /// Open a scenario file through the dialog.
    OpenPresetFile,
    /// Save the scenario as a preset file through the dialog.
    SavePresetFile,
    /// Pause or resume.
    TogglePause,
    /// Restart from the equilibrium.
    Reset,
    /// Restart from the current state with the current parameters.
    ContinueNow,
    /// Export what a panel shows as CSV.
    ExportCsv(PanelId),
    /// Export what a panel shows as a figure for a report.
    ExportFigure {
        /// Which panel.
        panel: PanelId,
        /// SVG or PDF.
        format: crate::panels::FigureFormat,
        /// Its size on the page.
        size: crate::panels::FigureSize,
    },
    /// Save a PNG of the window.
    ScreenshotWindow,
    /// Save a PNG of one panel.
    ScreenshotPanel(PanelId),
    /// Compute a bifurcation diagram.
    ComputeSweep(SweepSpec),
    /// Continue the periodic orbits of period `period` over a range.
    ComputeContinuation {
        /// The range.
        spec: ContinuationSpec,
        /// Period of the start orbit.
        period: u32,
    },
    /// Compute a regime map or a basin picture, with these stage lengths per cell.
    ComputeMap {
        /// What to compute.
        study: MapStudy,
        /// `transient_periods`, `record_periods`, `lyapunov_periods` for each cell.
        lengths: Vec<(Key, Value)>,
    },
    /// Follow the curves of special points over a regime map's plane.
    ComputeCurves(geardyn::orbits::CurveSpec),
    /// Cancel a running study.
    CancelStudy(StudyKind),
    /// Run the live view from an orbit: set the keys, start from its Poincaré point.
    StartFromOrbit {
        /// The control's label, for a message.
        label: &'static str,
        /// The keys and their values at the orbit.
        changes: Vec<(Key, Value)>,
        /// Its state at τ = 0.
        state: Vec<f64>,
    },
    /// Run the live view from a curve point's orbit (as [`Command::StartFromOrbit`]) and
    /// continue its orbits in speed over the curves' range, so that the bifurcation panel's
    /// frequency response shows the special point at the live value.
    StartFromCurvePoint {
        /// The keys and their values at the point.
        changes: Vec<(Key, Value)>,
        /// Its orbit's state at τ = 0.
        state: Vec<f64>,
        /// The continuation in speed, and the period of its start orbit.
        follow: Option<(ContinuationSpec, u32)>,
    },
    /// Display units.
    Units(UnitSystem),
    /// Presentation mode on or off.
    Presentation(bool),
    /// Show or hide the teaching panel.
    ShowTeaching(bool),
    /// Show or hide the help panel.
    ShowHelp(bool),
    /// Show or hide the bifurcation diagram.
    ShowBifurcation(bool),
    /// Let one plot panel fill the central area alone (`None`: all of them again).
    Maximize(Option<PanelId>),
    /// Start a shipped lesson (by name).
    OpenLesson(String),
    /// Start a lesson from a file the user picks.
    OpenLessonFile,
    /// Go to step `k` (from 0) of the lesson.
    LessonStep(usize),
    /// Close the lesson.
    EndLesson,
}

impl Command {
    /// Keeps the first command of a frame: takes `other` only while `self` is
    /// [`Command::Nothing`].
    pub fn keep(&mut self, other: Self) {
        if *self == Self::Nothing {
            *self = other;
        }
    }
}
