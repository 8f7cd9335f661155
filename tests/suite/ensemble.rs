//! The lane-batched ensemble against the scalar path: every member's trajectory equals its own
//! scalar integration (1e-12 relative; in fact bit for bit), whatever the lane count, the
//! members' parameters and starts, on every instruction set; a diverging member stops alone;
//! and through the stages of a run, a map cell, a sweep value and a basin cell in a batch find
//! what they find alone.

use geardyn::ensemble::{
    Batch, Ensemble, LANES, LaneGroup, Member, Settle, settle_batch, with_trains,
};
use geardyn::model::{GearTrain, Model, build};
use geardyn::scenario::{Scenario, preset};
use geardyn::simulation::{
    Integration, Monitor, Plan, Quiet, Session, Settled, Staged, grid_steps, settle_watching,
};
use geardyn::solver::SolverError;
use proptest::prelude::*;

/// A member's variation: speed, half backlash (m), mesh damping (N s/m), start offset (b_c).
type Variation = (f64, f64, f64, f64);

fn variation() -> impl Strategy<Value = Variation> {
    (
        0.3f64..1.8,
        10e-6f64..100e-6,
        100.0f64..2000.0,
        -3.0f64..3.0,
    )
}

/// The model of `base` varied by `v`, with its start.
fn member_model(base: &Scenario, v: Variation) -> (Model, Scenario) {
    let scenario = base
        .with_assignments(&[
            format!("speed={}", v.0),
            format!("backlash={}", v.1),
            format!("mesh_damping={}", v.2),
        ])
        .expect("a valid member");
    (
        build(&geardyn::model::Coefficients::new(&scenario.params)),
        scenario,
    )
}

/// Compares `count` steps of the batch with each member's own scalar integration (to
/// 1e-12); returns how many numbers it compared and how many matched bit for bit.
fn compare<const N: usize, const NM: usize>(
    members: &[(GearTrain<N, NM>, Scenario, f64)],
    count: u64,
    arch: pulp::Arch,
) -> (usize, usize) {
    let batch: Vec<Member<N, NM>> = members
        .iter()
        .map(|(system, scenario, offset)| {
            let mut state = system.equilibrium;
            state[0] += offset;
            Member {
                system: system.clone(),
                steps: grid_steps(system, &scenario.run),
                state,
            }
        })
        .collect();
    let mut ensemble = Ensemble::with_arch(&batch, 0, 1e6, arch).expect("a batch");
    let strobe = batch[0].steps as u64;
    let mut strobes: Vec<Vec<[f64; N]>> = vec![Vec::new(); batch.len()];
    ensemble.record(count, strobe, |e| {
        assert_eq!(e.index() % strobe, 0);
        for (k, s) in strobes.iter_mut().enumerate() {
            s.push(e.state(k));
        }
    });
    // The kernel without the tally and the strobes ends where the recording one does.
    let mut unrecorded = Ensemble::with_arch(&batch, 0, 1e6, arch).expect("a batch");
    unrecorded.run(count);
    assert_eq!(unrecorded.index(), ensemble.index());
    let (mut compared, mut exact) = (0, 0);
    for (k, (member, (_, scenario, _))) in batch.iter().zip(members).enumerate() {
        assert_eq!(
            unrecorded.state(k),
            ensemble.state(k),
            "member {k} unrecorded"
        );
        assert_eq!(
            ensemble.recorded(k).dte.count(),
            count,
            "member {k} tallied"
        );
        let mut scalar = Integration::new(member.system.clone(), &scenario.run, member.state, 0);
        let mut points = Vec::new();
        scalar
            .advance(count, |n, y| {
                if n % strobe == 0 {
                    points.push(*y);
                }
            })
            .expect("bounded");
        assert!(ensemble.diverged(k).is_none());
        let lane = ensemble.state(k);
        for (got, want) in lane
            .iter()
            .chain(strobes[k].iter().flatten())
            .zip(scalar.state().iter().chain(points.iter().flatten()))
        {
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "member {k}: {got} vs {want}"
            );
            compared += 1;
            exact += usize::from(got.to_bits() == want.to_bits());
        }
        assert_eq!(strobes[k].len(), points.len());
    }
    (compared, exact)
}

/// The instruction sets this CPU has: the best (what `Arch::new` picks), AVX2 + FMA, and
/// the baseline.
fn arches() -> Vec<pulp::Arch> {
    let mut all = vec![pulp::Arch::new(), pulp::Arch::Scalar];
    if let Some(v3) = pulp::x86::V3::try_new() {
        all.push(pulp::Arch::V3(v3));
    }
    all
}

fn check(base: &str, variations: &[Variation], count: u64) {
    check_edited(base, variations, count, |_, _| {});
}

/// [`check`] with member k's model edited by `edit(k, model)`.
fn check_edited(
    base: &str,
    variations: &[Variation],
    count: u64,
    edit: impl Fn(usize, &mut Model),
) {
    let base = preset(base).expect("preset");
    let models: Vec<(Model, Scenario, f64)> = variations
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let (mut model, scenario) = member_model(&base, *v);
            edit(k, &mut model);
            (model, scenario, v.3)
        })
        .collect();
    macro_rules! members {
        ($variant:ident) => {
            models
                .iter()
                .map(|(m, s, o)| match m {
                    Model::$variant(system) => (system.clone(), s.clone(), *o),
                    _ => unreachable!("one shape per preset"),
                })
                .collect::<Vec<_>>()
        };
    }
    for arch in arches() {
        let (compared, exact) = match &models[0].0 {
            Model::Single(_) => compare(&members!(Single), count, arch),
            Model::SingleRigid(_) => compare(&members!(SingleRigid), count, arch),
            Model::Coupled(_) => compare(&members!(Coupled), count, arch),
            Model::CoupledRigid(_) => compare(&members!(CoupledRigid), count, arch),
        };
        // The lane arithmetic is f64's, operation for operation.
        assert_eq!(exact, compared, "{arch:?}: bit for bit");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn each_member_of_a_batch_follows_its_own_scalar_trajectory(
        variations in prop::collection::vec(variation(), 1..=LANES),
        shape in 0usize..4,
    ) {
        let base = ["jump-phenomenon", "linear-resonance", "paper-fig4", "idle-rattle"][shape];
        check(base, &variations, 1500);
    }

    /// Members at two speeds only (as a basin picture's, all at one, or a map's column):
    /// each follows its own trajectory.
    #[test]
    fn members_excited_alike_follow_their_own_trajectories(
        variations in prop::collection::vec(
            (prop::sample::select(vec![0.6, 1.3]), 10e-6f64..100e-6, 100.0f64..2000.0, -3.0f64..3.0),
            2..=LANES,
        ),
        shape in 0usize..4,
    ) {
        let base = ["jump-phenomenon", "linear-resonance", "paper-fig4", "idle-rattle"][shape];
        check(base, &variations, 1500);
    }

    /// Members with different numbers of harmonics (0 to 3 of the stiffness, of the error):
    /// a lane's table adds zero amplitudes past its own last harmonic, and each member
    /// still follows its own trajectory bit for bit.
    #[test]
    fn members_with_different_harmonics_follow_their_own_trajectories(
        members in prop::collection::vec((variation(), 0usize..=3, 0usize..=3), 2..=LANES),
        shape in 0usize..4,
    ) {
        let base = ["jump-phenomenon", "linear-resonance", "paper-fig4", "idle-rattle"][shape];
        let variations: Vec<Variation> = members.iter().map(|m| m.0).collect();
        check_edited(base, &variations, 1500, |k, model| {
            let (_, stiffness, error) = members[k];
            set_harmonics(model, stiffness, error);
        });
    }
}

/// Gives every mesh of `model` `stiffness` stiffness harmonics and `error` error harmonics
/// (dimensionless: a few per cent of its mean stiffness, tenths of the length scale b_c).
fn set_harmonics(model: &mut Model, stiffness: usize, error: usize) {
    fn set<const N: usize, const NM: usize>(train: &mut GearTrain<N, NM>, s: usize, e: usize) {
        for mesh in &mut train.meshes {
            let mean = mesh.stiffness;
            mesh.stiffness_harmonics = (1..=s).map(|h| mean * 0.04 / h as f64).collect();
            mesh.error_harmonics = (1..=e).map(|h| 0.3 / h as f64).collect();
        }
    }
    match model {
        Model::Single(t) => set(t, stiffness, error),
        Model::SingleRigid(t) => set(t, stiffness, error),
        Model::Coupled(t) => set(t, stiffness, error),
        Model::CoupledRigid(t) => set(t, stiffness, error),
    }
}

#[test]
fn a_diverging_member_stops_alone_and_the_others_go_on() {
    let base = preset("jump-phenomenon").expect("preset");
    let (model, scenario) = member_model(&base, (0.7, 50e-6, 650.0, 0.0));
    let Model::SingleRigid(system) = model else {
        panic!("the rigid pair");
    };
    let steps = grid_steps(&system, &scenario.run);
    let member = |offset: f64| {
        let mut state = system.equilibrium;
        state[0] += offset;
        Member {
            system: system.clone(),
            steps,
            state,
        }
    };
    // Members 1 and 6 start far out: beyond the bound after their first step.
    let offsets = [0.5, 5e5, -0.5, 0.2, -0.1, 0.3, -7e5];
    let batch: Vec<_> = offsets.iter().map(|&o| member(o)).collect();
    for arch in arches() {
        let mut recorded = Ensemble::with_arch(&batch, 0, 1e5, arch).expect("a batch");
        recorded.record(600, steps as u64, |_| {});
        let mut run = Ensemble::with_arch(&batch, 0, 1e5, arch).expect("a batch");
        run.run(600);
        for (k, &offset) in offsets.iter().enumerate() {
            // A member that diverged keeps the record window it had: here none.
            let steps = if offset.abs() > 1e5 { 0 } else { 600 };
            assert_eq!(
                recorded.recorded(k).dte.count(),
                steps,
                "{arch:?} member {k}"
            );
        }
        for ensemble in [&recorded, &run] {
            assert_eq!(ensemble.stopped(), 2, "{arch:?}");
            for (k, &offset) in offsets.iter().enumerate() {
                if offset.abs() > 1e5 {
                    let Some(SolverError::Diverged { t, magnitude, .. }) = ensemble.diverged(k)
                    else {
                        panic!("member {k} diverged");
                    };
                    assert_eq!(*t, ensemble.step_size(k), "after its first step");
                    assert!(*magnitude > 1e5);
                    assert_eq!(ensemble.state(k), batch[k].state, "its last bounded state");
                } else {
                    assert!(ensemble.diverged(k).is_none());
                    let mut scalar =
                        Integration::new(system.clone(), &scenario.run, batch[k].state, 0);
                    scalar.advance(600, |_, _| {}).expect("bounded");
                    assert_eq!(&ensemble.state(k), scalar.state(), "{arch:?} member {k}");
                }
            }
        }
    }
}

/// What a study asks of a member: a map cell (every stage), a sweep value (no Lyapunov
/// stretch) or a basin cell (the transient a strobe at a time, watched).
#[derive(Debug, Clone, Copy)]
enum Study {
    MapCell,
    SweepValue,
    BasinCell,
}

impl Study {
    fn plan(self) -> fn(Plan) -> Plan {
        match self {
            Self::MapCell => std::convert::identity,
            Self::SweepValue => Plan::without_lyapunov,
            Self::BasinCell => Plan::whole_strobe_transient,
        }
    }
}

/// A basin cell's watch, a function of the member and its strobes alone (as the basins' is of
/// the attractors known): retires member `k` once its first coordinate has stayed above its
/// start's for `2 + k % 3` strobes in a row.
struct Streaks {
    starts: Vec<f64>,
    streaks: Vec<usize>,
    /// The streak that retires each member.
    lengths: Vec<usize>,
}

/// The streak that retires member `k` of a batch.
fn streak_length(k: usize) -> usize {
    2 + k % 3
}

impl Streaks {
    /// The watch of members starting at `starts`, the first being member `first` of the batch.
    fn new(starts: &[Vec<f64>], first: usize) -> Self {
        Self {
            starts: starts.iter().map(|s| s[0]).collect(),
            streaks: vec![0; starts.len()],
            lengths: (first..first + starts.len()).map(streak_length).collect(),
        }
    }

    fn see(&mut self, k: usize, state: &[f64]) -> bool {
        self.streaks[k] = if state[0] > self.starts[k] {
            self.streaks[k] + 1
        } else {
            0
        };
        self.streaks[k] >= self.lengths[k]
    }
}

/// The members of `scenarios` from `starts` through the stages of `study`, in lanes.
struct InLanes<'a> {
    scenarios: &'a [Scenario],
    starts: &'a [Vec<f64>],
    study: Study,
}

impl Batch for InLanes<'_> {
    type Output = (Vec<Settled>, Vec<usize>);

    fn run<const N: usize, const NM: usize>(self, systems: Vec<GearTrain<N, NM>>) -> Self::Output {
        let states: Vec<[f64; N]> = self
            .starts
            .iter()
            .map(|s| std::array::from_fn(|c| s[c]))
            .collect();
        let plan = (self.study.plan())(Plan::of_train(&systems[0], &self.scenarios[0].run));
        let batch = LaneGroup::new(systems, self.scenarios, &states, 0)
            .expect("an observable of the model")
            .expect("one grid");
        let mut streaks = Streaks::new(self.starts, 0);
        let settled = match self.study {
            Study::BasinCell => settle_watching(
                Staged::with_plan(batch, plan),
                Some(&mut |k, y: &[f64]| streaks.see(k, y)),
                &Quiet,
            ),
            _ => settle_watching(Staged::with_plan(batch, plan), None, &Quiet),
        }
        .expect("a quiet monitor never cancels");
        (settled, streaks.streaks)
    }
}

/// Each member on the scalar path, through the same stages.
fn alone(scenario: &Scenario, start: &[f64], k: usize, study: Study) -> (Settled, usize) {
    let session = Session::resume(scenario, start, 0).expect("a start");
    let plan = (study.plan())(Plan {
        amplitudes: false,
        ..Plan::of(session.coefficients(), session.settings())
    });
    let mut streaks = Streaks::new(&[start.to_vec()], k);
    let staged = Staged::with_plan(session, plan);
    let settled = match study {
        Study::BasinCell => {
            settle_watching(staged, Some(&mut |_, y: &[f64]| streaks.see(0, y)), &Quiet)
        }
        _ => settle_watching(staged, None, &Quiet),
    };
    let mut settled = settled.expect("a quiet monitor never cancels");
    (settled.swap_remove(0), streaks.streaks[0])
}

/// Checks that every member of a batch of `base` varied by `variations` settles in lanes as it
/// does alone, bit for bit (the Debug form of every number), for `study`; with `tight`, under a
/// divergence bound 2 b_c beyond the equilibrium's |y|₁, which the members started or swinging
/// farther out leave.
fn check_study(base: &str, variations: &[Variation], study: Study, tight: bool) {
    let mut base = preset(base)
        .and_then(|s| {
            s.with_assignments(&[
                "transient_periods=24",
                "record_periods=16",
                "lyapunov_periods=12",
                "strobe=mesh",
            ])
        })
        .expect("preset");
    if tight {
        let equilibrium = build(&geardyn::model::Coefficients::new(&base.params)).equilibrium();
        let bound = equilibrium.iter().map(|v| v.abs()).sum::<f64>() + 2.0;
        base = base
            .with_assignments(&[format!("divergence_bound={bound}")])
            .expect("a bound");
    }
    let (scenarios, starts): (Vec<Scenario>, Vec<Vec<f64>>) = variations
        .iter()
        .map(|v| {
            let (model, scenario) = member_model(&base, *v);
            let mut start = model.equilibrium();
            start[0] += v.3;
            (scenario, start)
        })
        .unzip();
    let (together, streaks) = with_trains(
        &scenarios,
        InLanes {
            scenarios: &scenarios,
            starts: &starts,
            study,
        },
    )
    .expect("one shape");
    for (k, (scenario, start)) in scenarios.iter().zip(&starts).enumerate() {
        let (alone, streak) = alone(scenario, start, k, study);
        let retired = streak >= streak_length(k);
        assert_eq!(streaks[k], streak, "{study:?} member {k}: its watch");
        if retired {
            continue;
        }
        assert_eq!(
            format!("{:?}", together[k].outcome),
            format!("{:?}", alone.outcome),
            "{study:?} member {k}"
        );
        assert_eq!(together[k].strobes, alone.strobes, "{study:?} member {k}");
        assert_eq!(
            format!("{:?}", together[k].poincare),
            format!("{:?}", alone.poincare),
            "{study:?} member {k}"
        );
        if alone.outcome.diverged.is_none() {
            assert_eq!(together[k].end, alone.end, "{study:?} member {k}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// A map cell, a sweep value and a basin cell: in a group of lane batches each member
    /// finds, keeps and ends where it does alone on the scalar path, through the one
    /// description of the stages (`Staged`) and of the record window (`Tally`), members that
    /// diverge or are retired by the watch beside members that go on, the group's batches
    /// repacked as members retire.
    #[test]
    fn each_member_of_a_batch_settles_as_it_does_alone(
        variations in prop::collection::vec(variation(), 1..=3 * LANES),
        shape in 0usize..4,
        study in 0usize..3,
        tight in any::<bool>(),
    ) {
        let base = ["jump-phenomenon", "linear-resonance", "paper-fig4", "idle-rattle"][shape];
        let study = [Study::MapCell, Study::SweepValue, Study::BasinCell][study];
        check_study(base, &variations, study, tight);
    }
}

/// A monitor that cancels from its `after`-th look on, counting the looks.
struct CancelAfter {
    after: usize,
    looks: std::sync::atomic::AtomicUsize,
}

impl Monitor for CancelAfter {
    fn cancelled(&self) -> bool {
        self.looks
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed)
            + 1
            >= self.after
    }
}

/// A cancelled batch stops at its next chunk of steps (not at the end of a stage) and settles
/// nobody; lanes and the scalar path (DOPRI5 members) alike.
#[test]
fn a_cancelled_batch_stops_within_a_chunk_and_settles_nobody() {
    for integrator in ["rk4", "dopri5"] {
        let long = preset("paper-fig3")
            .expect("preset")
            .with_assignments(&[
                "transient_periods=1000000".to_string(),
                format!("integrator={integrator}"),
            ])
            .expect("valid");
        let scenarios = vec![long; LANES];
        let monitor = CancelAfter {
            after: 3,
            looks: Default::default(),
        };
        let settled = settle_batch(Settle {
            monitor: &monitor,
            ..Settle::new(&scenarios)
        })
        .expect("runs");
        assert!(
            settled.is_empty(),
            "{integrator}: a cancelled batch settles nobody"
        );
        // Three looks: two chunks ran (10⁶ transient periods would be 2.56 × 10⁸ steps).
        assert_eq!(monitor.looks.into_inner(), 3, "{integrator}");
    }
}
