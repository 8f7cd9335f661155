//! Basins of attraction (`geardyn basins`): one attractor for a linear pair, the two branches
//! of the jump phenomenon where they coexist, the same picture on any number of threads.

use std::path::Path;
use std::process::Output;

use crate::command::{self, geardyn_with, text};

fn geardyn(args: &[&str], threads: Option<&str>) -> Output {
    match threads {
        Some(n) => geardyn_with(args, &[("RAYON_NUM_THREADS", n)]),
        None => command::geardyn(args),
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("json")).expect("parses")
}

/// The coexisting-attractors preset: the jump phenomenon's hysteresis loop at Ω = 0.7 over
/// its plane (z1, z1') ∈ [1, 10] × [−5, 4].
fn jump_basins(out: &Path, steps: &str, threads: Option<&str>) -> Output {
    geardyn(
        &[
            "basins",
            "--preset",
            "coexisting-attractors",
            "--x-steps",
            steps,
            "--y-steps",
            steps,
            "--out",
            out.to_str().expect("utf-8"),
        ],
        threads,
    )
}

/// The Poincaré point (δ1 = z1 for the rigid pair) a sweep reaches at Ω = 0.7.
fn sweep_point(dir: &Path, from: &str, to: &str, direction: &str, steps: &str) -> f64 {
    let out = dir.join(format!("sweep-{direction}.csv"));
    let o = geardyn(
        &[
            "sweep",
            "--preset",
            "jump-phenomenon",
            "--param",
            "speed",
            "--from",
            from,
            "--to",
            to,
            "--steps",
            steps,
            "--direction",
            direction,
            "--out",
            out.to_str().expect("utf-8"),
        ],
        None,
    );
    assert!(o.status.success(), "{}", text(&o));
    let pass = if direction == "up" { "up" } else { "down" };
    std::fs::read_to_string(&out)
        .expect("csv")
        .lines()
        .find(|l| l.starts_with(&format!("7.0000000000e-1,{pass},")))
        .and_then(|l| l.split(',').nth(3)?.parse().ok())
        .expect("a point at 0.7")
}

#[test]
fn the_jump_phenomenons_basins_hold_the_up_and_the_down_sweeps_orbits() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("basins.csv");
    let o = jump_basins(&out, "30", None);
    assert!(o.status.success(), "{}", text(&o));
    let summary = json(&out.with_extension("json"));
    let attractors = summary["attractors"].as_array().expect("attractors");
    assert_eq!(attractors.len(), 2, "{attractors:?}");
    let fractions: f64 = attractors
        .iter()
        .map(|a| a["basin_fraction"].as_f64().expect("fraction"))
        .sum::<f64>()
        + summary["diverged_fraction"].as_f64().expect("f")
        + summary["unsettled_fraction"].as_f64().expect("f");
    assert!((fractions - 1.0).abs() < 1e-12, "{fractions}");
    for a in attractors {
        assert_eq!(a["period"], 1);
        assert!(a["basin_fraction"].as_f64().expect("f") > 0.02, "{a}");
    }
    // Up from 0.6 the sweep stays on the small branch; down from 1.3 on the impacting one.
    let up = sweep_point(dir.path(), "0.6", "0.7", "up", "11");
    let down = sweep_point(dir.path(), "0.7", "1.3", "both", "61");
    assert!(
        (up - down).abs() > 1.0,
        "the two sweeps end on different branches"
    );
    for (name, z1) in [("up", up), ("down", down)] {
        let nearest = attractors
            .iter()
            .map(|a| (a["point"]["z1"].as_f64().expect("z1") - z1).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 1e-6 * z1.abs(),
            "{name} sweep's {z1} is {nearest} from an attractor"
        );
    }
    // Every row names one of the two attractors.
    let rows = std::fs::read_to_string(&out).expect("csv");
    assert_eq!(
        rows.lines().next(),
        Some("z1 [b_c],z1_dot [b_c],attractor,classification,period")
    );
    assert_eq!(rows.lines().count(), 1 + 900);
    assert!(rows.lines().skip(1).all(|l| {
        let id = l.split(',').nth(2).unwrap_or_default();
        id == "1" || id == "2"
    }));
}

#[test]
fn the_picture_is_the_same_on_one_thread_and_on_two() {
    let dir = tempfile::tempdir().expect("temp dir");
    let one = dir.path().join("one.csv");
    let two = dir.path().join("two.csv");
    assert!(jump_basins(&one, "20", Some("1")).status.success());
    assert!(jump_basins(&two, "20", Some("2")).status.success());
    assert_eq!(
        std::fs::read(&one).expect("one"),
        std::fs::read(&two).expect("two")
    );
}

#[test]
fn a_linear_pair_has_one_attractor_with_every_start_in_its_basin() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("linear.csv");
    let o = geardyn(
        &[
            "basins",
            "--preset",
            "linear-resonance",
            "--x",
            "z1",
            "--x-from",
            "-3",
            "--x-to",
            "3",
            "--x-steps",
            "5",
            "--y",
            "z1_dot",
            "--y-from",
            "-3",
            "--y-to",
            "3",
            "--y-steps",
            "5",
            "--out",
            out.to_str().expect("utf-8"),
        ],
        None,
    );
    assert!(o.status.success(), "{}", text(&o));
    let summary = json(&out.with_extension("json"));
    let attractors = summary["attractors"].as_array().expect("attractors");
    assert_eq!(attractors.len(), 1, "{attractors:?}");
    assert_eq!(attractors[0]["basin_fraction"], 1.0);
    assert_eq!(attractors[0]["period"], 1);
}

#[test]
fn unknown_state_names_exit_2_with_the_names_there_are() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("b.csv");
    let o = geardyn(
        &[
            "basins",
            "--preset",
            "jump-phenomenon",
            "--x",
            "delta9",
            "--x-from",
            "0",
            "--x-to",
            "1",
            "--y",
            "z1_dot",
            "--y-from",
            "0",
            "--y-to",
            "1",
            "--out",
            out.to_str().expect("utf-8"),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o)
            .contains("--x delta9: not a state coordinate of this model (available: z1, z1_dot)"),
        "{}",
        text(&o)
    );
}
