//! A run through its stages: transient, record, Lyapunov (docs/model.md §8), then free
//! streaming, written once for every caller. [`Staged`] drives [`Members`] through them: one
//! [`super::Session`] (`geardyn run`, the live window, a map cell walked from its neighbour, a
//! sweep value by continuation) or up to eight members in SIMD lanes
//! ([`crate::ensemble::LaneBatch`]: map cells, sweep values and basin cells side by side). The
//! record window's tally is [`super::window::Tally`] over either number type, and every
//! member's findings are [`conclude`]d the same way, so a member in a batch finds exactly what
//! it finds alone.

use crate::analysis::{
    ChaosCriterion, Classification, ContactCounter, ContactSummary, LyapunovEstimate, RunningStats,
    classify, detect_period,
};
use crate::model::{Coefficients, GearTrain};
use crate::scenario::RunSettings;
use crate::solver::SolverError;

use super::window::Record;
use super::{strobe_steps, train_strobe_steps};

/// The stretches of a run, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Discarding the transient (`transient_periods`).
    Transient,
    /// Recording and analysing the window (`record_periods`): period, contact, amplitude.
    Record,
    /// Integrating a tangent beside the state for λ (`lyapunov_periods`).
    Lyapunov,
    /// The analysis is done (or every member diverged); a live run goes on streaming.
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
    /// None outside the record window; inside it every `n`-th grid step (`u64::MAX`: none;
    /// the record's tally still sees every step).
    OnlyRecord(u64),
    /// Every `n`-th grid step, in every stage.
    Every(u64),
    /// None (a study's member: the record's tally and strobes only).
    None,
}

impl Samples {
    /// The stride of the samples kept in `stage`, if any.
    fn stride(self, stage: Stage) -> Option<u64> {
        match (self, stage) {
            (Self::OnlyRecord(stride), Stage::Record) | (Self::Every(stride), _) => Some(stride),
            (Self::OnlyRecord(_) | Self::None, _) => None,
        }
    }
}

/// Whether a stretch of steps belongs to the record window, and what its tally keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tallying {
    /// Not in the record window.
    Off,
    /// The record window's `super::window::Tally` and strobes.
    Window,
    /// That, and the statistics of every observable (a run's amplitudes; a lane batch keeps
    /// δ1's only and takes this as [`Self::Window`]).
    WithAmplitudes,
    /// Not in the record window, but the 0–1 test's series goes on (the Lyapunov stretch of a
    /// session; a lane batch takes this as [`Self::Off`]).
    Series,
}

impl Tallying {
    /// Whether the steps belong to the record window.
    #[must_use]
    pub fn in_window(self) -> bool {
        matches!(self, Self::Window | Self::WithAmplitudes)
    }
}

/// The stages of a run in grid steps, and how its record window is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plan {
    /// Grid steps of the transient, the record window and the Lyapunov stretch.
    pub steps: [u64; 3],
    /// Grid steps between two strobes (the scenario's `strobe`).
    pub strobe: u64,
    /// Longest period the classifier looks for, in strobes.
    pub max_period: u32,
    /// Whether the record window also keeps the statistics of every observable (the
    /// amplitudes `geardyn run` and the live window report); studies keep δ1's only.
    pub amplitudes: bool,
}

impl Plan {
    /// The stages of `run` for a model of `coefficients`, with the amplitudes.
    #[must_use]
    pub fn of(coefficients: &Coefficients, run: &RunSettings) -> Self {
        Self::with_strobe(run, strobe_steps(coefficients, run, run.strobe))
    }

    /// The stages of `run` for `system` (a member of a study), without the amplitudes.
    #[must_use]
    pub fn of_train<const N: usize, const NM: usize>(
        system: &GearTrain<N, NM>,
        run: &RunSettings,
    ) -> Self {
        Self {
            amplitudes: false,
            ..Self::with_strobe(run, train_strobe_steps(system, run, run.strobe))
        }
    }

    fn with_strobe(run: &RunSettings, strobe: u64) -> Self {
        let per_period = u64::from(run.steps_per_period);
        Self {
            steps: [
                run.transient_periods,
                run.record_periods,
                run.lyapunov_periods,
            ]
            .map(|periods| per_period * u64::from(periods)),
            strobe,
            max_period: run.max_period,
            amplitudes: true,
        }
    }

    /// Without the Lyapunov stretch (a sweep value: Poincaré points and the DTE).
    #[must_use]
    pub fn without_lyapunov(self) -> Self {
        let [transient, record, _] = self.steps;
        Self {
            steps: [transient, record, 0],
            ..self
        }
    }

    /// With the transient cut to whole strobes (a basin cell, watched a strobe at a time).
    #[must_use]
    pub fn whole_strobe_transient(self) -> Self {
        let [transient, record, lyapunov] = self.steps;
        Self {
            steps: [transient / self.strobe * self.strobe, record, lyapunov],
            ..self
        }
    }

    /// Grid steps of `stage` (unbounded once free).
    #[must_use]
    pub fn stage_steps(&self, stage: Stage) -> u64 {
        match stage {
            Stage::Free => u64::MAX,
            stage => self.steps[stage as usize],
        }
    }
}

/// What a run finds over its record window and Lyapunov stretch: of one member.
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
    /// δ1 over the record window (dimensionless): the dynamic transmission error.
    pub dte: RunningStats,
    /// Why the member stopped early, if it diverged.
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

/// Members driven through the stages together, each on its own trajectory: one session, or a
/// batch of members in SIMD lanes. Members that diverge stop alone, keeping the record window
/// they had; members retired by the caller (a basin cell that settled early) take no more part.
pub trait Members {
    /// What a stretch of steps hands back: a session's samples, nothing for a batch.
    type Samples: Default;
    /// Number of members.
    fn len(&self) -> usize;
    /// Whether there are none.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Advances every running member `steps` grid steps, keeping every `stride`-th sample if
    /// given, and adding every step to the record window as `tallying` says.
    fn advance(&mut self, steps: u64, stride: Option<u64>, tallying: Tallying) -> Self::Samples;
    /// Whether member `k` is still running (not diverged, not retired).
    fn is_running(&self, k: usize) -> bool;
    /// Whether any member is still running.
    fn running(&self) -> bool {
        (0..self.len()).any(|k| self.is_running(k))
    }
    /// Takes member `k` out of the run (its findings are then not read).
    fn retire(&mut self, k: usize);
    /// From now on a tangent rides along each running member (docs/model.md §8).
    fn begin_lyapunov(&mut self);
    /// Stops the tangents: each member's estimate, if it had one.
    fn end_lyapunov(&mut self) -> Vec<Option<LyapunovEstimate>>;
    /// Why member `k` stopped, if it diverged.
    fn diverged(&self, k: usize) -> Option<SolverError>;
    /// Member `k`'s record window so far.
    fn tallied(&self, k: usize) -> Record;
    /// The state part (coordinates and velocities) of each strobe of member `k`'s record window.
    fn strobes(&self, k: usize) -> &[Vec<f64>];
    /// The scenario's observable at each strobe of member `k`'s record window (its Poincaré
    /// points).
    fn poincare(&self, k: usize) -> &[f64];
    /// Member `k`'s strobe period, τ.
    fn strobe_period(&self, k: usize) -> f64;
    /// Writes member `k`'s state (its last bounded one, if it diverged) over `state`: a
    /// watched transient reads every member's after every strobe into one buffer.
    fn write_state(&self, k: usize, state: &mut Vec<f64>);
    /// The grid index (the same for every member).
    fn index(&self) -> u64;
}

/// Members driven through the stages of a [`Plan`].
pub struct Staged<M> {
    members: M,
    plan: Plan,
    stage: Stage,
    /// Steps done in the current stage.
    done: u64,
    outcomes: Option<Vec<Outcome>>,
}

impl<M: Members> Staged<M> {
    /// Starts `members` at the beginning of the transient of `plan`.
    #[must_use]
    pub fn with_plan(members: M, plan: Plan) -> Self {
        let mut staged = Self {
            members,
            plan,
            stage: Stage::Transient,
            done: 0,
            outcomes: None,
        };
        staged.enter_stage();
        staged
    }

    /// The members.
    #[must_use]
    pub fn members(&self) -> &M {
        &self.members
    }

    /// The plan.
    #[must_use]
    pub fn plan(&self) -> &Plan {
        &self.plan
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
            stage => self.done as f64 / self.plan.stage_steps(stage).max(1) as f64,
        }
    }

    /// Grid steps left in the current stage (unbounded once free).
    #[must_use]
    pub fn left(&self) -> u64 {
        self.plan.stage_steps(self.stage) - self.done
    }

    /// Every member's findings, once the Lyapunov stretch ended the analysis, or every member
    /// stopped (diverged or retired).
    #[must_use]
    pub fn outcomes(&self) -> Option<&[Outcome]> {
        self.outcomes.as_deref()
    }

    /// Advances at most `max_steps` grid steps, never past the end of the current stage,
    /// keeping `samples`; the record window's steps feed the analysis.
    pub fn step(&mut self, max_steps: u64, samples: Samples) -> M::Samples {
        let steps = max_steps.min(self.left());
        let stage = self.stage;
        let tallying = match stage {
            Stage::Record if self.plan.amplitudes => Tallying::WithAmplitudes,
            Stage::Record => Tallying::Window,
            Stage::Lyapunov => Tallying::Series,
            _ => Tallying::Off,
        };
        let out = self.members.advance(steps, samples.stride(stage), tallying);
        self.done += steps;
        if self.outcomes.is_none() && !self.members.running() {
            self.finish();
        } else if stage != Stage::Free && self.done >= self.plan.stage_steps(stage) {
            self.stage = match stage {
                Stage::Transient => Stage::Record,
                Stage::Record => Stage::Lyapunov,
                Stage::Lyapunov | Stage::Free => Stage::Free,
            };
            self.done = 0;
            self.enter_stage();
        }
        out
    }

    /// Takes member `k` out of the run; the analysis ends when no member is left.
    pub fn retire(&mut self, k: usize) {
        self.members.retire(k);
        if self.outcomes.is_none() && !self.members.running() {
            self.finish();
        }
    }

    /// Drives the stages to their end; every member's findings.
    pub fn settle(mut self) -> (M, Vec<Outcome>) {
        self.drive(&super::Quiet);
        (self.members, self.outcomes.unwrap_or_default())
    }

    /// Drives the stages to their end, `CHUNK_STEPS` at a time while `monitor` does not
    /// cancel (the results do not depend on the chunks); whether it got there.
    pub fn drive(&mut self, monitor: &dyn super::Monitor) -> bool {
        while self.outcomes.is_none() {
            if monitor.cancelled() {
                return false;
            }
            let _ = self.step(CHUNK_STEPS, Samples::None);
        }
        true
    }

    /// Moves past stages of no steps; starts the tangents on entering the Lyapunov stretch and
    /// concludes on reaching the end.
    fn enter_stage(&mut self) {
        while self.stage != Stage::Free && self.plan.stage_steps(self.stage) == 0 {
            self.stage = match self.stage {
                Stage::Transient => Stage::Record,
                _ => Stage::Free,
            };
        }
        match self.stage {
            Stage::Lyapunov => self.members.begin_lyapunov(),
            Stage::Free if self.outcomes.is_none() => self.finish(),
            _ => {}
        }
    }

    /// Concludes every member (at the end, or when none is running).
    fn finish(&mut self) {
        let lyapunov = self.members.end_lyapunov();
        let members = &self.members;
        self.outcomes = Some(
            lyapunov
                .into_iter()
                .enumerate()
                .map(|(k, lyapunov)| {
                    conclude(
                        &members.tallied(k),
                        members.strobes(k),
                        lyapunov,
                        members.diverged(k),
                        members.strobe_period(k),
                        self.plan.max_period,
                    )
                })
                .collect(),
        );
        self.stage = Stage::Free;
    }
}

impl Staged<super::Session> {
    /// A run of `session` through the stages of its scenario, with the amplitudes of every
    /// observable (what `geardyn run` and the live window drive).
    #[must_use]
    pub fn new(session: super::Session) -> Self {
        let plan = Plan::of(session.coefficients(), session.settings());
        Self::with_plan(session, plan)
    }

    /// The session.
    #[must_use]
    pub fn session(&self) -> &super::Session {
        &self.members
    }

    /// The findings, once the Lyapunov stretch (or a divergence) ended the analysis.
    #[must_use]
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcomes().and_then(<[Outcome]>::first)
    }

    /// Drives the run through every stage left: what the session keeps.
    #[must_use]
    pub fn settle_session(self) -> Settled {
        // A session is one member: its run settles one.
        settle(self).swap_remove(0)
    }
}

/// One member's findings from its record window (`record`, the state part of its `strobes`),
/// its Lyapunov estimate and whether it diverged.
#[must_use]
pub fn conclude(
    record: &Record,
    strobes: &[Vec<f64>],
    lyapunov: Option<LyapunovEstimate>,
    diverged: Option<SolverError>,
    strobe_period: f64,
    max_period: u32,
) -> Outcome {
    let classification = if diverged.is_some() {
        Classification::Diverged
    } else {
        let lambda = lyapunov
            .as_ref()
            .map(|l| (l.exponent * strobe_period, l.error * strobe_period));
        classify_window(strobes, record.spread, max_period, lambda)
    };
    Outcome {
        classification,
        lyapunov,
        strobe_period,
        contact: record.contact.iter().map(ContactCounter::summary).collect(),
        dte: record.dte,
        diverged,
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

/// What one member of a settled run keeps: its findings, the strobes of its record window and
/// where it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// The findings.
    pub outcome: Outcome,
    /// The state part (coordinates, velocities) of each strobe of the record window.
    pub strobes: Vec<Vec<f64>>,
    /// The observable at each strobe of the record window (dimensionless): the Poincaré points.
    pub poincare: Vec<f64>,
    /// End state and grid index, to continue from.
    pub end: (Vec<f64>, u64),
}

/// Grid steps a member batch takes between looks at its monitor: a few milliseconds for eight
/// lanes, so a cancelled study stops well within a second.
pub const CHUNK_STEPS: u64 = 4096;

/// Drives `staged` through every stage left: what each member keeps.
pub fn settle<M: Members>(staged: Staged<M>) -> Vec<Settled> {
    let (members, outcomes) = staged.settle();
    outcomes
        .into_iter()
        .enumerate()
        .map(|(k, outcome)| {
            let mut end = Vec::new();
            members.write_state(k, &mut end);
            Settled {
                outcome,
                strobes: members.strobes(k).to_vec(),
                poincare: members.poincare(k).to_vec(),
                end: (end, members.index()),
            }
        })
        .collect()
}

/// Sees member `k` and its state after each strobe of the transient; `true` retires it (a
/// basin cell that has settled on a known attractor).
pub type Watch<'a> = dyn FnMut(usize, &[f64]) -> bool + 'a;

/// [`settle`], with the transient a strobe at a time under `watch` when given: `watch(k,
/// state)` sees each running member after each strobe and may retire it. `None` when
/// `monitor` cancelled first.
pub fn settle_watching<M: Members>(
    mut staged: Staged<M>,
    watch: Option<&mut Watch<'_>>,
    monitor: &dyn super::Monitor,
) -> Option<Vec<Settled>> {
    if let Some(watch) = watch {
        let strobe = staged.plan.strobe;
        let mut state = Vec::new();
        while staged.stage == Stage::Transient {
            if monitor.cancelled() {
                return None;
            }
            let _ = staged.step(strobe, Samples::None);
            for k in 0..staged.members.len() {
                if !staged.members.is_running(k) {
                    continue;
                }
                staged.members.write_state(k, &mut state);
                if watch(k, &state) {
                    staged.retire(k);
                }
            }
        }
    }
    staged.drive(monitor).then(|| settle(staged))
}
