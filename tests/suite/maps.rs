//! Regime maps (`geardyn map`): cells are `geardyn run`'s numbers, an interrupted map resumes
//! to the same file, and bad planes are refused by name.

use std::path::Path;
use std::process::{Command, Output, Stdio};

use crate::command::{geardyn, text};

/// The period-doubling preset over speed × input torque: period 1, 2, 4 and chaos in a few
/// seconds' worth of cells, shortened here.
const PLANE: &[&str] = &[
    "--preset",
    "period-doubling",
    "--x",
    "speed",
    "--x-from",
    "0.55",
    "--x-to",
    "0.7",
    "--y",
    "input_torque",
    "--y-from",
    "20",
    "--y-to",
    "60",
    "--transient",
    "150",
    "--record",
    "32",
];

fn map(out: &Path, steps: (usize, usize), extra: &[&str]) -> Output {
    let (nx, ny) = (steps.0.to_string(), steps.1.to_string());
    let mut args = vec!["map"];
    args.extend_from_slice(PLANE);
    args.extend_from_slice(&["--x-steps", &nx, "--y-steps", &ny]);
    args.extend_from_slice(&["--out", out.to_str().expect("utf-8")]);
    args.extend_from_slice(extra);
    geardyn(&args)
}

fn rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .expect("csv")
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn sampled_cells_are_what_geardyn_run_finds_for_their_parameters() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("map.csv");
    let o = map(&out, (6, 5), &["--lyapunov", "100"]);
    assert!(o.status.success(), "{}", text(&o));
    let rows = rows(&out);
    assert_eq!(
        rows[0][..6],
        [
            "speed",
            "input_torque",
            "classification",
            "period",
            "lyapunov_per_period",
            "lyapunov_error"
        ]
    );
    assert_eq!(rows.len(), 1 + 30);
    let dte = rows[0]
        .iter()
        .position(|h| h == "dte_rms [b_c]")
        .expect("dte column");
    let mut kinds = std::collections::BTreeSet::new();
    for row in [&rows[1], &rows[8], &rows[17], &rows[23], &rows[30]] {
        let run_dir = dir.path().join(format!("run-{}-{}", row[0], row[1]));
        let speed = format!("speed={}", row[0]);
        let torque = format!("input_torque={}", row[1]);
        let o = geardyn(&[
            "run",
            "--preset",
            "period-doubling",
            "--set",
            &speed,
            "--set",
            &torque,
            "--set",
            "transient_periods=150",
            "--set",
            "record_periods=32",
            "--set",
            "lyapunov_periods=100",
            "--out",
            run_dir.to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(run_dir.join("summary.json")).expect("summary"),
        )
        .expect("json");
        assert_eq!(summary["classification"], row[2].as_str(), "{row:?}");
        let period = summary["period"]
            .as_u64()
            .map(|p| p.to_string())
            .unwrap_or_default();
        assert_eq!(period, row[3], "{row:?}");
        let want = summary["dte_rms"].as_f64().expect("dte_rms");
        let got: f64 = row[dte].parse().expect("number");
        assert!((got - want).abs() <= 1e-9 * want.abs(), "{got} vs {want}");
        let lambda: f64 = row[4].parse().expect("λ");
        let want = summary["lyapunov_per_period"].as_f64().expect("λ");
        assert!(
            (lambda - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{lambda} vs {want}"
        );
        kinds.insert(row[2].clone());
    }
    assert!(
        kinds.len() >= 2,
        "the samples cover more than one regime: {kinds:?}"
    );
}

#[test]
fn a_killed_map_resumes_to_the_file_an_uninterrupted_run_writes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let whole = dir.path().join("whole.csv");
    let o = map(&whole, (24, 16), &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        !dir.path().join("whole.csv.journal").exists(),
        "the journal goes once written"
    );

    let out = dir.path().join("resumed.csv");
    let journal = dir.path().join("resumed.csv.journal");
    let mut args = vec!["map".to_string()];
    args.extend(PLANE.iter().map(|s| (*s).to_string()));
    args.extend(
        [
            "--x-steps",
            "24",
            "--y-steps",
            "16",
            "--out",
            out.to_str().expect("utf-8"),
        ]
        .map(String::from),
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(&args)
        .stdout(Stdio::null())
        .spawn()
        .expect("spawns");
    // Kill it once some batches are in the journal, long before the 384 cells are done.
    let lines = |p: &Path| std::fs::read_to_string(p).map_or(0, |t| t.lines().count());
    let started = std::time::Instant::now();
    while lines(&journal) < 20 && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().expect("kills");
    child.wait().expect("waits");
    let kept = lines(&journal);
    assert!(
        (20..385).contains(&kept),
        "{kept} journal lines at the kill"
    );
    assert!(!out.exists(), "a killed map writes no partial output");
    // A torn last line (the kill mid-write) is dropped on resume.
    let mut torn = std::fs::read(&journal).expect("journal");
    torn.extend_from_slice(b"17,0.55,20,peri");
    std::fs::write(&journal, torn).expect("writes");

    let o = map(&out, (24, 16), &["--resume"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("from the journal"), "{}", text(&o));
    assert_eq!(
        std::fs::read(&out).expect("resumed"),
        std::fs::read(&whole).expect("whole"),
        "the resumed map equals the uninterrupted one byte for byte"
    );
    assert!(!journal.exists());
}

#[test]
fn a_journal_of_another_map_is_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("map.csv");
    std::fs::write(
        dir.path().join("map.csv.journal"),
        "# geardyn map journal 0123456789abcdef\n",
    )
    .expect("writes");
    let o = map(&out, (4, 4), &["--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("journal of another map"), "{}", text(&o));
    let o = map(&dir.path().join("none.csv"), (4, 4), &["--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("cannot open the journal"), "{}", text(&o));
}

#[test]
fn bad_planes_exit_2_naming_the_problem() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("map.csv");
    let out = out.to_str().expect("utf-8");
    let base = |x: &str, from: &str, to: &str, steps: &str, y: &str| {
        vec![
            "map".to_string(),
            "--preset".into(),
            "period-doubling".into(),
            "--x".into(),
            x.into(),
            "--x-from".into(),
            from.into(),
            "--x-to".into(),
            to.into(),
            "--x-steps".into(),
            steps.into(),
            "--y".into(),
            y.into(),
            "--y-from".into(),
            "20".into(),
            "--y-to".into(),
            "60".into(),
            "--out".into(),
            out.into(),
        ]
    };
    let cases = [
        (base("sped", "0.5", "0.7", "10", "input_torque"), "sped"),
        (
            base("input_torque", "0.5", "0.7", "10", "input_torque"),
            "both `input_torque`",
        ),
        (
            base("speed", "0.5", "0.5", "10", "input_torque"),
            "empty range",
        ),
        (
            base("speed", "0.5", "0.7", "0", "input_torque"),
            "--x-steps = 0",
        ),
        (
            base("speed", "0.5", "0.7", "-3", "input_torque"),
            "--x-steps = -3 is outside the allowed range [2, 8388608]",
        ),
        (
            base("speed", "0.5", "0.7", "100000", "input_torque"),
            "cells is more than",
        ),
        (
            base("speed", "-1", "0.7", "10", "input_torque"),
            "speed = -1",
        ),
        (
            base("coupled", "0", "1", "10", "input_torque"),
            "real-valued",
        ),
    ];
    for (args, needle) in cases {
        let mut args = args;
        if needle == "cells is more than" {
            let at = args.iter().position(|a| a == "--y-to").expect("flag");
            args.splice(at..at, ["--y-steps".to_string(), "100000".to_string()]);
        }
        let o = geardyn(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let message = text(&o);
        assert_eq!(o.status.code(), Some(2), "{needle}: {message}");
        assert!(message.contains(needle), "{needle}: {message}");
        assert_eq!(message.trim().lines().count(), 1, "one line: {message}");
    }
}

#[test]
fn the_regime_map_preset_shows_the_cascade_chaos_and_every_impact_regime() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("regime.csv");
    let o = geardyn(&[
        "map",
        "--preset",
        "regime-map",
        "--x-steps",
        "20",
        "--y-steps",
        "14",
        "--lyapunov",
        "200",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let rows = rows(&out);
    assert_eq!(rows[0][..2], ["speed", "input_torque"]);
    let has = |column: usize, value: &str| rows.iter().skip(1).any(|r| r[column] == value);
    for period in ["1", "2", "4"] {
        assert!(has(3, period), "period {period}");
    }
    assert!(has(2, "chaotic"));
    for regime in ["no impact", "single-sided impact", "double-sided impact"] {
        assert!(has(6, regime), "{regime}");
    }
}

#[test]
fn continuation_walks_each_row_as_an_up_sweep_does_so_hysteresis_shows() {
    let dir = tempfile::tempdir().expect("temp dir");
    let plane = [
        "--preset",
        "coexisting-attractors",
        "--x",
        "speed",
        "--x-from",
        "0.6",
        "--x-to",
        "0.8",
        "--x-steps",
        "11",
        "--y",
        "mesh_damping",
        "--y-from",
        "650",
        "--y-to",
        "700",
        "--y-steps",
        "2",
    ];
    let walked = dir.path().join("walked.csv");
    let fresh = dir.path().join("fresh.csv");
    for (out, start) in [(&walked, "continuation"), (&fresh, "equilibrium")] {
        let mut args = vec!["map"];
        args.extend_from_slice(&plane);
        args.extend_from_slice(&["--start", start, "--out", out.to_str().expect("utf-8")]);
        let o = geardyn(&args);
        assert!(o.status.success(), "{}", text(&o));
    }
    let sweep = dir.path().join("sweep.csv");
    let o = geardyn(&[
        "sweep",
        "--preset",
        "coexisting-attractors",
        "--param",
        "speed",
        "--from",
        "0.6",
        "--to",
        "0.8",
        "--steps",
        "11",
        "--set",
        "mesh_damping=650",
        "--out",
        sweep.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // The sweep's DTE RMS per value (column 4), one row per Poincaré point.
    let mut swept: Vec<f64> = Vec::new();
    for row in rows(&sweep).iter().skip(1).filter(|r| r[2] == "0") {
        swept.push(row[4].parse().expect("number"));
    }
    let walked = rows(&walked);
    let dte = walked[0]
        .iter()
        .position(|h| h == "dte_rms [b_c]")
        .expect("column");
    let first_row: Vec<f64> = walked[1..12]
        .iter()
        .map(|r| r[dte].parse().expect("number"))
        .collect();
    for (map, sweep) in first_row.iter().zip(&swept) {
        // The sweep's CSV keeps 11 significant digits.
        assert!(
            (map - sweep).abs() <= 1e-9 * sweep.abs(),
            "{map} vs {sweep}"
        );
    }
    let fresh = rows(&fresh);
    let differs = (1..23).filter(|&k| {
        let a: f64 = walked[k][dte].parse().expect("number");
        let b: f64 = fresh[k][dte].parse().expect("number");
        (a - b).abs() > 0.1 * b.abs()
    });
    assert!(
        differs.count() >= 1,
        "inside the loop a walked row stays on the other branch"
    );
}
