//! A run through its stages: transient, record, Lyapunov (docs/model.md §8), then free
//! streaming. [`Staged`] is the one path of the analysis: `geardyn run` drives it in large
//! chunks and keeps the recorded window; the live window drives it in small ones as it
//! streams, so its status strip shows exactly what `geardyn run` reports, from the samples
//! it streamed and not from a second integration.

use crate::analysis::{
    ChaosCriterion, Classification, ContactCounter, ContactSummary, LyapunovEstimate, RunningStats,
    classify, detect_period,
};
use crate::solver::SolverError;

use super::{Chunk, Session, Tally};

/// The stretches of a run, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Discarding the transient (`transient_periods`).
    Transient,
    /// Recording and analysing the window (`record_periods`): period, contact, amplitude.
    Record,
    /// Integrating a tangent beside the state for λ (`lyapunov_periods`).
    Lyapunov,
    /// The analysis is done (or the run diverged); a live run goes on streaming.
    Free,
}

impl Stage {
    /// Lower-case name, as in messages ("transient", "record", "lyapunov", "free").
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Transient => "transient",
            Self::Record => "record",
            Self::Lyapunov => "lyapunov",
            Self::Free => "free",
        }
    }
}

/// Which samples a step keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Samples {
    /// None outside the record window (inside it the analysis still sees every step).
    OnlyRecord(u64),
    /// Every `n`-th grid step, in every stage.
    Every(u64),
}

/// What a run finds over its record window and Lyapunov stretch.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The response.
    pub classification: Classification,
    /// Largest Lyapunov exponent per unit τ (if computed).
    pub lyapunov: Option<LyapunovEstimate>,
    /// Strobe period, τ.
    pub strobe_period: f64,
    /// Contact regime of each mesh over the record window.
    pub contact: Vec<ContactSummary>,
    /// Statistics of each observable over the record window (dimensionless).
    pub stats: Vec<RunningStats>,
    /// Why the run stopped early, if it diverged.
    pub diverged: Option<SolverError>,
}

impl Outcome {
    /// λ and its standard error per strobe period, if computed.
    #[must_use]
    pub fn lyapunov_per_period(&self) -> Option<(f64, f64)> {
        self.lyapunov.as_ref().map(|l| {
            (
                l.exponent * self.strobe_period,
                l.error * self.strobe_period,
            )
        })
    }
}

/// What the record window has seen so far.
#[derive(Debug, Clone, Default)]
struct Window {
    /// State part (coordinates and velocities) of each strobe.
    strobes: Vec<Vec<f64>>,
    /// Every step's contact states and observables.
    tally: Tally,
}

/// A session driven through the stages of a run.
pub struct Staged {
    session: Session,
    stage: Stage,
    /// Grid steps of each stage (transient, record, Lyapunov).
    plan: [u64; 3],
    /// Steps done in the current stage.
    done: u64,
    window: Window,
    outcome: Option<Outcome>,
}

impl Staged {
    /// Starts `session` at the beginning of its transient.
    #[must_use]
    pub fn new(session: Session) -> Self {
        let run = session.settings();
        let per_period = u64::from(run.steps_per_period);
        let plan = [
            run.transient_periods,
            run.record_periods,
            run.lyapunov_periods,
        ]
        .map(|periods| per_period * u64::from(periods));
        let window = Window {
            strobes: Vec::new(),
            tally: session.tally(),
        };
        let mut staged = Self {
            session,
            stage: Stage::Transient,
            plan,
            done: 0,
            window,
            outcome: None,
        };
        staged.skip_empty_stages();
        staged
    }

    /// The session.
    #[must_use]
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The current stage.
    #[must_use]
    pub fn stage(&self) -> Stage {
        self.stage
    }

    /// Fraction of the current stage done.
    #[must_use]
    pub fn fraction(&self) -> f64 {
        match self.stage {
            Stage::Free => 1.0,
            stage => self.done as f64 / self.plan[stage as usize].max(1) as f64,
        }
    }

    /// The findings, once the Lyapunov stretch (or a divergence) ended the analysis.
    #[must_use]
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }

    /// Grid steps left in the current stage (unbounded once free).
    #[must_use]
    pub fn left(&self) -> u64 {
        match self.stage {
            Stage::Free => u64::MAX,
            stage => self.plan[stage as usize] - self.done,
        }
    }

    /// Advances at most `max_steps` grid steps, never past the end of the current stage,
    /// keeping `samples`; the record window's steps feed the analysis.
    pub fn step(&mut self, max_steps: u64, samples: Samples) -> Chunk {
        let steps = max_steps.min(self.left());
        let stage = self.stage;
        let chunk = match (stage, samples) {
            (Stage::Record, Samples::OnlyRecord(stride) | Samples::Every(stride)) => {
                let chunk = self
                    .session
                    .record_into(steps, stride, &mut self.window.tally);
                let coordinates = 2 * self.session.model().coordinates().len();
                self.window.strobes.extend(
                    chunk
                        .strobes
                        .iter()
                        .map(|(_, _, row)| row[..coordinates].to_vec()),
                );
                chunk
            }
            (_, Samples::Every(stride)) => self.session.record(steps, stride),
            (_, Samples::OnlyRecord(_)) => Chunk {
                diverged: self.session.advance(steps).err(),
                ..Chunk::default()
            },
        };
        self.done += steps;
        if let Some(error) = chunk.diverged.clone().filter(|_| self.outcome.is_none()) {
            self.finish(Some(error));
        } else if stage != Stage::Free && self.done >= self.plan[stage as usize] {
            self.next_stage();
        }
        chunk
    }

    fn next_stage(&mut self) {
        self.stage = match self.stage {
            Stage::Transient => Stage::Record,
            Stage::Record => Stage::Lyapunov,
            Stage::Lyapunov | Stage::Free => Stage::Free,
        };
        self.done = 0;
        self.skip_empty_stages();
    }

    /// Moves past stages of no steps; starts the tangent on entering the Lyapunov stretch and
    /// concludes on reaching the end.
    fn skip_empty_stages(&mut self) {
        while self.stage != Stage::Free && self.plan[self.stage as usize] == 0 {
            self.stage = match self.stage {
                Stage::Transient => Stage::Record,
                _ => Stage::Free,
            };
        }
        match self.stage {
            Stage::Lyapunov => self.session.begin_lyapunov(),
            Stage::Free if self.outcome.is_none() => self.finish(None),
            _ => {}
        }
    }

    /// Concludes the analysis (at the end, or at a divergence).
    fn finish(&mut self, diverged: Option<SolverError>) {
        let lyapunov = self.session.end_lyapunov();
        let strobe_period = self.session.strobe_steps(self.session.settings().strobe) as f64
            * self.session.step_size();
        let settings = self.session.settings();
        let coordinates = 2 * self.session.model().coordinates().len();
        let classification = if diverged.is_some() {
            Classification::Diverged
        } else {
            let spread = self
                .window
                .tally
                .stats
                .iter()
                .take(coordinates)
                .map(RunningStats::peak_to_peak)
                .fold(0.0, f64::max);
            let lambda = lyapunov
                .as_ref()
                .map(|l| (l.exponent * strobe_period, l.error * strobe_period));
            classify_window(&self.window.strobes, spread, settings.max_period, lambda)
        };
        self.outcome = Some(Outcome {
            classification,
            lyapunov,
            strobe_period,
            contact: self
                .window
                .tally
                .contact
                .iter()
                .map(ContactCounter::summary)
                .collect(),
            stats: self.window.tally.stats.clone(),
            diverged,
        });
        self.stage = Stage::Free;
    }
}

/// The response of a record window: its period among the strobes' states (`strobes`, at
/// most `max_period`), the points repeating within 1e-3 of the larger of b_c and `spread` (the
/// largest peak-to-peak motion of any state component), then λ per strobe period if computed.
/// Slowly decaying support modes (ζ ≈ 0.002 reaches them only through the mesh) leave
/// residuals far below that tolerance.
#[must_use]
pub fn classify_window(
    strobes: &[Vec<f64>],
    spread: f64,
    max_period: u32,
    lambda_per_period: Option<(f64, f64)>,
) -> Classification {
    let period = detect_period(strobes, max_period as usize, 1e-3 * spread.max(1.0));
    classify(period, lambda_per_period, &ChaosCriterion::default())
}
