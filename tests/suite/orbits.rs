//! Periodic orbits against numbers: the linear closed form, Liouville's formula, a
//! finite-difference monodromy, what brute-force sweeps settle on, and where their jumps and
//! period doublings are.

use geardyn::model::{Coefficients, Params, Supports, build};
use geardyn::orbits::{
    Branch, ContinuationSpec, SHOOTING, Special, continue_orbits, find_orbit, flow_of,
    flow_of_scenario, settled_orbit, settled_state, switch_period_doubling,
};
use geardyn::scenario::{Key, Scenario, preset};
use geardyn::simulation::{Quiet, Session};
use geardyn::sweep::{Direction, Start, SweepPoint, SweepSpec, sweep};

use super::linear::{Steady, linear};
use crate::command::geardyn;

fn scenario(name: &str, assignments: &[&str]) -> Scenario {
    preset(name)
        .and_then(|s| s.with_assignments(assignments))
        .expect("a valid scenario")
}

fn speed() -> Key {
    Key::named("speed").expect("the speed key")
}

#[test]
fn linear_orbits_are_the_closed_form_with_the_multipliers_of_the_constant_jacobian() {
    for params in [
        linear(Params {
            coupled: false,
            supports: Supports::Rigid,
            ..Params::default()
        }),
        linear(Params {
            coupled: false,
            ..Params::default()
        }),
        linear(Params {
            coupled: true,
            ..Params::default()
        }),
    ] {
        let model = build(&Coefficients::new(&params));
        let flow = flow_of(&model, SHOOTING);
        let steady = geardyn::with_model!(&model, sys => Steady::of(sys));
        let orbit = find_orbit(flow.as_ref(), &model.equilibrium(), 1).expect("an orbit");
        let exact = steady.at(0.0);
        let scale = steady.scale();
        for (got, want) in orbit.state.iter().zip(&exact) {
            assert!((got - want).abs() <= 1e-8 * scale, "{got} vs {want}");
        }
        // M = exp(J T): its eigenvalues are exp(λ_i T).
        let period = flow.period();
        let mut expected: Vec<_> = steady
            .jacobian
            .complex_eigenvalues()
            .iter()
            .map(|l| (l * period).exp())
            .collect();
        geardyn::orbits::sort_multipliers(&mut expected);
        for (got, want) in orbit.multipliers.iter().zip(&expected) {
            assert!((got - want).norm() <= 1e-8, "{got} vs {want}");
        }
    }
}

#[test]
fn the_multipliers_multiply_to_liouvilles_volume_on_impacting_orbits() {
    for extra in [
        // The rigid single pair: single-sided, then double-sided impacts.
        vec!["speed=0.8"],
        vec!["speed=0.7", "input_torque=5", "transmission_error=20e-6"],
        // The coupled model, rigid and elastic supports: pair 1 impacts, the idle pair floats.
        vec!["speed=0.8", "coupled=true", "steps_per_period=512"],
        vec![
            "speed=0.7",
            "coupled=true",
            "supports=elastic",
            "steps_per_period=512",
        ],
    ] {
        let s = scenario("jump-phenomenon", &extra);
        let flow = flow_of_scenario(&s);
        let orbit = settled_orbit(&s, 1).expect("an orbit");
        let sample = flow.sample(&orbit.state, 1, 512).expect("samples");
        assert!(
            sample.contact[0].regime.label().ends_with("impact"),
            "{extra:?}"
        );
        let product = orbit
            .multipliers
            .iter()
            .fold(nalgebra::Complex::new(1.0, 0.0), |p, m| p * m);
        let volume = (flow.trace() * flow.period()).exp();
        assert!(
            ((product.re - volume) / volume).abs() <= 1e-8 && product.im.abs() <= 1e-8 * volume,
            "{extra:?}: Π μ = {product}, exp(trace T) = {volume:e}"
        );
    }
}

/// A run that settles on chaos (the regime map's light load) gives no orbit from its settled
/// state, but the strobe points after it pass near the attractor's unstable period-1 orbit:
/// `settled_orbit` finds it, a fixed point of the map with a multiplier outside the circle.
#[test]
fn a_chaotic_run_gives_its_unstable_period_1_orbit() {
    let s = scenario("regime-map", &["input_torque=10", "speed=0.5"]);
    let flow = flow_of_scenario(&s);
    let settled = settled_state(&s).expect("settles");
    assert!(
        find_orbit(flow.as_ref(), &settled, 1).is_err(),
        "the settled state itself was expected to be too far from the orbit"
    );
    let orbit = settled_orbit(&s, 1).expect("an orbit");
    let image = flow.flow(&orbit.state, 1).expect("integrates");
    let scale = orbit.state.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    for (a, b) in image.iter().zip(&orbit.state) {
        assert!((a - b).abs() <= 1e-9 * scale, "P(y) = {a} against y = {b}");
    }
    assert!(
        orbit.multipliers[0].norm() > 1.5,
        "{:?}",
        orbit.multipliers[0]
    );
}

#[test]
fn the_monodromy_matches_finite_differences_on_a_double_sided_impact_orbit() {
    let s = scenario(
        "jump-phenomenon",
        &["speed=0.7", "input_torque=5", "transmission_error=20e-6"],
    );
    let flow = flow_of_scenario(&s);
    let orbit = settled_orbit(&s, 1).expect("an orbit");
    let sample = flow.sample(&orbit.state, 1, 512).expect("samples");
    assert_eq!(sample.contact[0].regime.label(), "double-sided impact");
    let n = orbit.state.len();
    for j in 0..n {
        let epsilon = 1e-6 * (1.0 + orbit.state[j].abs());
        let shifted = |sign: f64| {
            let mut y = orbit.state.clone();
            y[j] += sign * epsilon;
            flow.flow(&y, 1).expect("integrates")
        };
        let (plus, minus) = (shifted(1.0), shifted(-1.0));
        for i in 0..n {
            let difference = (plus[i] - minus[i]) / (2.0 * epsilon);
            let m = orbit.monodromy[(i, j)];
            assert!(
                (difference - m).abs() <= 1e-5 * (1.0 + m.abs()),
                "M[{i}][{j}] = {m} vs {difference}"
            );
        }
    }
}

#[test]
fn a_free_idle_gear_is_one_neutral_direction_fixed_by_the_anchor() {
    // paper-fig3: the idle pair 2 never touches, so z2 floats inside its backlash and every
    // shift of it is another periodic orbit: one multiplier exactly 1. Its uncoupled twin has
    // no idle gear and an isolated orbit.
    for (name, neutral) in [("paper-fig3", 1), ("paper-fig3-uncoupled", 0)] {
        let s = scenario(name, &[]);
        let flow = flow_of_scenario(&s);
        let orbit = settled_orbit(&s, 1).expect("an orbit");
        assert_eq!(orbit.neutral, neutral, "{name}");
        let at_one = orbit
            .multipliers
            .iter()
            .filter(|m| (*m - 1.0).norm() <= 1e-6)
            .count();
        assert_eq!(at_one, neutral, "{name}: {:?}", orbit.multipliers);
        assert!(orbit.stable(), "{name}: {:?}", orbit.multipliers);
        // Still a periodic orbit: P(y) = y.
        let image = flow.flow(&orbit.state, 1).expect("integrates");
        let scale = orbit.state.iter().fold(1.0_f64, |m, y| m.max(y.abs()));
        for (a, b) in image.iter().zip(&orbit.state) {
            assert!((a - b).abs() <= 1e-9 * scale, "{name}: {a} vs {b}");
        }
    }
}

fn jump_branches() -> (Scenario, ContinuationSpec, Branch) {
    let s = scenario("jump-phenomenon", &["speed=0.6"]);
    let spec = ContinuationSpec {
        key: speed(),
        from: 0.6,
        to: 1.3,
        max_points: 300,
        step: 0.007,
        samples: 256,
    };
    let start = settled_orbit(&s, 1).expect("an orbit at 0.6");
    let branch = continue_orbits(&s, &spec, &start, &Quiet).expect("continues");
    (s, spec, branch)
}

#[test]
fn stable_branch_points_are_what_a_sweep_settles_on() {
    let (s, _, branch) = jump_branches();
    // The stable part up to the fold, which a sweep up by continuation follows.
    let fold = branch
        .points
        .iter()
        .position(|p| p.special == Some(Special::Fold))
        .expect("a fold");
    let stable: Vec<_> = branch.points[..fold]
        .iter()
        .filter(|p| p.orbit.stable())
        .collect();
    assert!(stable.len() > 5, "{} stable points", stable.len());
    let accurate = |param: f64| {
        s.with_value(speed(), param)
            .and_then(|s| s.with_assignments(&["integrator=dopri5", "rtol=1e-11", "atol=1e-11"]))
            .expect("valid")
    };
    // Brute force: each value from the previous one's end state, 300 periods each.
    let mut state = settled_state(&accurate(stable[0].param)).expect("settles");
    for point in &stable {
        let mut session = Session::resume(&accurate(point.param), &state, 0).expect("resumes");
        session.advance(300 * 256).expect("bounded");
        state = session.state();
        for (a, b) in state.iter().zip(&point.orbit.state) {
            assert!(
                (a - b).abs() <= 1e-6 * (1.0 + b.abs()),
                "Ω = {}: {a} vs {b}",
                point.param
            );
        }
    }
}

/// The values where a sweep's δ1 peak-to-peak changes by more than half between neighbours.
fn jumps(points: &[SweepPoint], downward: bool) -> Vec<(f64, f64)> {
    let pass: Vec<&SweepPoint> = points.iter().filter(|p| p.downward == downward).collect();
    pass.windows(2)
        .filter(|w| {
            let (a, b) = (w[0].dte_peak_to_peak, w[1].dte_peak_to_peak);
            (a - b).abs() > 0.5 * a.min(b)
        })
        .map(|w| (w[0].value, w[1].value))
        .collect()
}

#[test]
fn jump_phenomenon_jumps_sit_at_folds_with_an_unstable_branch_between() {
    let (s, _, branch) = jump_branches();
    let sweep_points = sweep(
        &s,
        &SweepSpec {
            key: speed(),
            from: 0.6,
            to: 1.3,
            steps: 71,
            direction: Direction::Both,
            start: Start::Continuation,
        },
        &Quiet,
    )
    .expect("sweeps");
    let folds: Vec<f64> = branch
        .points
        .iter()
        .filter(|p| p.special == Some(Special::Fold))
        .map(|p| p.param)
        .collect();
    let all: Vec<(f64, f64)> = [false, true]
        .iter()
        .flat_map(|d| jumps(&sweep_points, *d))
        .collect();
    assert!(!all.is_empty(), "the sweep jumps");
    for (a, b) in all {
        let step = (b - a).abs();
        assert!(
            folds
                .iter()
                .any(|f| *f >= a.min(b) - step && *f <= a.max(b) + step),
            "a jump between {a} and {b} but folds at {folds:?}"
        );
    }
    // Past the fold the branch runs back, unstable.
    let fold = branch
        .points
        .iter()
        .position(|p| p.special == Some(Special::Fold))
        .expect("a fold");
    let beyond = &branch.points[fold + 1..];
    assert!(!beyond.is_empty());
    assert!(beyond.iter().all(|p| !p.orbit.stable() && p.slope < 0.0));
}

#[test]
fn period_doubling_is_where_the_sweep_doubles_and_the_switched_branch_has_period_two() {
    let s = scenario("period-doubling", &["speed=0.55"]);
    let spec = ContinuationSpec {
        key: speed(),
        from: 0.55,
        to: 0.7,
        max_points: 300,
        step: 0.002,
        samples: 256,
    };
    let start = settled_orbit(&s, 1).expect("an orbit");
    let branch = continue_orbits(&s, &spec, &start, &Quiet).expect("continues");
    let doubling = branch
        .points
        .iter()
        .find(|p| p.special == Some(Special::PeriodDoubling))
        .expect("a period doubling");
    let step = 0.0025;
    let sweep_points = sweep(
        &s,
        &SweepSpec {
            key: speed(),
            from: 0.55,
            to: 0.7,
            steps: 61,
            direction: Direction::Up,
            start: Start::Continuation,
        },
        &Quiet,
    )
    .expect("sweeps");
    let distinct = |p: &SweepPoint| {
        let mut values: Vec<i64> = p
            .poincare
            .iter()
            .map(|v| (v * 1e4).round() as i64)
            .collect();
        values.sort_unstable();
        values.dedup();
        values.len()
    };
    let first_period_two = sweep_points
        .iter()
        .find(|p| distinct(p) == 2)
        .expect("the sweep doubles")
        .value;
    assert!(
        (doubling.param - first_period_two).abs() <= step,
        "doubling at {} vs the sweep's period 2 from {first_period_two}",
        doubling.param
    );
    let switched = switch_period_doubling(&s, &spec, doubling, &Quiet)
        .expect("switches")
        .expect("a period-2 branch");
    assert!(switched.points.iter().all(|p| p.orbit.period == 2));
    // Beyond the doubling point the period-2 orbits are genuinely period 2 and stable there.
    let next = &switched.points[switched.points.len().min(4) - 1];
    assert!(next.param > doubling.param && next.orbit.stable());
    let once = flow_of_scenario(&s.with_value(speed(), next.param).expect("valid"))
        .flow(&next.orbit.state, 1)
        .expect("integrates");
    let apart = once
        .iter()
        .zip(&next.orbit.state)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        apart > 1e-3,
        "one period maps the point onto itself: {apart}"
    );
}

#[test]
fn continue_writes_the_branch_rows_and_the_special_points() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("out/jump.csv");
    let o = geardyn(&[
        "continue",
        "--preset",
        "jump-phenomenon",
        "--from",
        "0.6",
        "--to",
        "1.3",
        "--out",
        csv.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).expect("the CSV");
    let header: Vec<&str> = text.lines().next().expect("a header").split(',').collect();
    for column in [
        "speed",
        "branch",
        "period",
        "stable",
        "max_multiplier",
        "mu1_re",
        "mu1_im",
        "mu2_re",
        "mu2_im",
        "dte_rms [b_c]",
        "dte_peak_to_peak [b_c]",
        "contact1",
        "bifurcation",
    ] {
        assert!(header.contains(&column), "{column} missing from {header:?}");
    }
    // The Poincaré state has the columns of poincare.csv.
    let run = dir.path().join("run");
    let r = geardyn(&[
        "run",
        "--preset",
        "jump-phenomenon",
        "--set",
        "lyapunov_periods=0",
        "--out",
        run.to_str().expect("utf-8"),
    ]);
    assert!(r.status.success());
    let poincare = std::fs::read_to_string(run.join("poincare.csv")).expect("poincare.csv");
    for column in poincare
        .lines()
        .next()
        .expect("a header")
        .split(',')
        .skip(2)
    {
        assert!(header.contains(&column), "{column} missing");
    }
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let last = header.len() - 1;
    assert!(rows.iter().any(|r| r[last] == "fold"));
    assert!(rows.iter().any(|r| r[3] == "true") && rows.iter().any(|r| r[3] == "false"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(csv.with_extension("json")).expect("json"))
            .expect("valid JSON");
    let specials = json["branches"][0]["special_points"]
        .as_array()
        .expect("special points");
    let fold = specials
        .iter()
        .find(|p| p["kind"] == "fold")
        .expect("a fold");
    let value = fold["value"].as_f64().expect("a value");
    assert!((0.72..0.75).contains(&value), "fold at {value}");
    // At a fold one multiplier is 1.
    let near_one = fold["multipliers"]
        .as_array()
        .expect("multipliers")
        .iter()
        .any(|m| (m[0].as_f64().unwrap_or(0.0) - 1.0).abs() < 1e-3);
    assert!(near_one, "{fold}");
    assert!(
        json["scenario"]
            .as_str()
            .is_some_and(|s| s.contains("speed"))
    );
}

#[test]
fn continue_says_when_an_orbit_has_a_neutral_direction() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("fig3.csv");
    let o = geardyn(&[
        "continue",
        "--preset",
        "paper-fig3",
        "--param",
        "paper_speed",
        "--from",
        "0.24",
        "--to",
        "0.25",
        "--max-points",
        "3",
        "--out",
        csv.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(line.contains("1 neutral direction"), "{line}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(csv.with_extension("json")).expect("json"))
            .expect("valid JSON");
    assert_eq!(json["branches"][0]["neutral_directions"], 1);
}

#[test]
fn continue_refuses_bad_input_in_one_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("x.csv");
    let out = out.to_str().expect("utf-8");
    for (args, needle) in [
        (
            vec!["--param", "coupled", "--from", "0", "--to", "1"],
            "real-valued",
        ),
        (vec!["--from", "0", "--to", "1"], "speed = 0"),
        (
            vec!["--from", "0.6", "--to", "1", "--period", "0"],
            "--period",
        ),
    ] {
        let mut all = vec!["continue", "--preset", "jump-phenomenon"];
        all.extend(args);
        all.extend(["--out", out]);
        let o = geardyn(&all);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(needle), "{needle} not in {stderr}");
    }
}
