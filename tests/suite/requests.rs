//! The studies' one way in (`geardyn::request`): every request's fields are named once, as
//! its JSON fields, its flags and its checks say them; a bad field is one line naming it in
//! each client's words (the command line's here, the Python package's in python/tests, the
//! window's in ui_app).

use std::process::Command;

use clap::Args;
use geardyn::request::{
    self, BasinsRequest, ContinuationRequest, CurvesRequest, Field, Given, MapRequest, Names,
    RequestError, Study, SweepRequest,
};
use geardyn::scenario::preset;

/// The names of a request's fields as its JSON holds them.
fn json_fields<S: Study>() -> Vec<String> {
    let value = serde_json::to_value(S::default()).expect("a request serialises");
    let mut names: Vec<String> = value
        .as_object()
        .expect("an object")
        .keys()
        .cloned()
        .collect();
    names.sort();
    names
}

/// The long flags of a request's arguments.
fn flags<S: Study + Args>() -> Vec<String> {
    let command = S::augment_args(clap::Command::new("study"));
    let mut flags: Vec<String> = command
        .get_arguments()
        .filter_map(|a| a.get_long().map(str::to_string))
        .collect();
    flags.sort();
    flags
}

/// `S`'s fields, by their names and by their flags.
fn named<S: Study>() -> (Vec<String>, Vec<String>) {
    let mut names: Vec<String> = S::fields()
        .iter()
        .map(|(f, _)| f.name().to_string())
        .collect();
    names.sort();
    let mut flags: Vec<String> = names.iter().map(|n| n.replace('_', "-")).collect();
    flags.sort();
    (names, flags)
}

fn fields_agree<S: Study + Args>() {
    let (names, kebab) = named::<S>();
    assert_eq!(json_fields::<S>(), names, "{}: JSON fields", S::KIND);
    assert_eq!(flags::<S>(), kebab, "{}: flags", S::KIND);
}

#[test]
fn every_requests_fields_are_its_json_fields_and_its_flags() {
    fields_agree::<SweepRequest>();
    fields_agree::<ContinuationRequest>();
    fields_agree::<CurvesRequest>();
    fields_agree::<MapRequest>();
    fields_agree::<BasinsRequest>();
}

#[test]
fn a_request_given_by_name_is_checked_as_its_field_takes_it() {
    let map: MapRequest = request::from_fields(&[
        ("x_steps", Given::Whole(12)),
        ("x", Given::Text("backlash")),
    ])
    .expect("a map");
    assert_eq!(map.plane.x_steps, 12);
    assert_eq!(map.plane.x.map(|k| k.name()), Some("backlash"));
    let refused = request::from_fields::<MapRequest>(&[("x_steps", Given::Whole(-3))]);
    assert_eq!(
        refused.map_err(|e| e.worded(&Names)),
        Err("x_steps = -3 is outside the allowed range [2, 8388608]".to_string())
    );
    let unknown = request::from_fields::<SweepRequest>(&[("stpes", Given::Whole(3))]);
    assert!(matches!(unknown, Err(RequestError::Other(m)) if m.contains("steps")));
    let key = request::from_fields::<SweepRequest>(&[("param", Given::Text("sped"))]);
    assert!(matches!(
        key,
        Err(RequestError::Unknown {
            field: Field::Param,
            ..
        })
    ));
}

#[test]
fn a_checked_request_names_the_field_at_fault() {
    let scenario = preset("regime-map").expect("preset");
    let cases: Vec<(RequestError, Field, &str)> = vec![
        (
            SweepRequest {
                steps: 1,
                ..SweepRequest::default()
            }
            .plan(&scenario)
            .expect_err("too few"),
            Field::Steps,
            "steps = 1 is outside the allowed range [2, 100000]",
        ),
        (
            MapRequest {
                plane: request::Plane {
                    x_from: Some(0.6),
                    x_to: Some(0.6),
                    ..request::Plane::default()
                },
                ..MapRequest::default()
            }
            .plan(&scenario)
            .expect_err("empty"),
            Field::XFrom,
            "x_from = 0.6 and x_to = 0.6 make an empty range",
        ),
    ];
    for (error, field, words) in cases {
        assert_eq!(error.field(), Some(field), "{error}");
        assert!(error.to_string().starts_with(words), "{error}");
    }
}

/// Runs `geardyn ARGS`; its exit code and standard error.
fn geardyn(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(args)
        .output()
        .expect("runs");
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

#[test]
fn a_bad_field_of_every_study_is_one_line_naming_its_flag() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("never.csv");
    let out = out.to_str().expect("utf-8");
    let cases: [(&[&str], &str); 9] = [
        (
            &["sweep", "--from", "0.5", "--to", "1", "--steps", "1"],
            "error: --steps = 1 is outside the allowed range [2, 100000]",
        ),
        (
            &[
                "sweep",
                "--preset",
                "paper-fig4",
                "--param",
                "backlash",
                "--to",
                "1e-4",
            ],
            "error: no --from: give it, or set study_from in the scenario (with study_key = backlash)",
        ),
        (
            &["continue", "--from", "0.5", "--to", "1", "--period", "0"],
            "error: --period = 0 is outside the allowed range [1, 64]",
        ),
        (
            &["continue", "--from", "-1", "--to", "1"],
            "error: --from: speed = -1 is outside",
        ),
        (
            &["curves", "--preset", "regime-map", "--max-points", "5"],
            "error: --max-points = 5 is outside the allowed range [10, 20000]",
        ),
        (
            &[
                "map",
                "--preset",
                "regime-map",
                "--x-from",
                "0.6",
                "--x-to",
                "0.6",
            ],
            "error: --x-from = 0.6 and --x-to = 0.6 make an empty range",
        ),
        (
            &[
                "map",
                "--preset",
                "regime-map",
                "--y",
                "speed",
                "--y-from",
                "0.5",
                "--y-to",
                "0.7",
            ],
            "error: --x and --y are both `speed`",
        ),
        (
            &[
                "basins",
                "--preset",
                "coexisting-attractors",
                "--lyapunov",
                "-2",
            ],
            "error: --lyapunov: lyapunov_periods = -2 is outside",
        ),
        (
            &["sweep", "--from", "0.5", "--to", "1", "--shard", "1/2"],
            "error: --shard: a sweep by continuation walks its values in order; use it with --start equilibrium",
        ),
    ];
    for (args, words) in cases {
        let mut args = args.to_vec();
        args.extend(["--out", out]);
        let (code, stderr) = geardyn(&args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with(words), "{args:?}: {stderr}");
    }
    assert!(!std::path::Path::new(out).exists());
}

#[test]
fn the_help_of_each_study_is_its_requests_doc_comments() {
    let help = geardyn_cli_help("map");
    assert!(help.contains("--x-steps"), "{help}");
    assert!(help.contains("Number of x values"), "{help}");
}

/// `geardyn SUBCOMMAND --help`.
fn geardyn_cli_help(subcommand: &str) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args([subcommand, "--help"])
        .output()
        .expect("runs");
    String::from_utf8_lossy(&o.stdout).to_string()
}

/// Cancels once `after` progress reports have come.
struct CancelAfter {
    reports: std::sync::atomic::AtomicUsize,
    after: usize,
}

impl geardyn::simulation::Monitor for CancelAfter {
    fn cancelled(&self) -> bool {
        self.reports.load(std::sync::atomic::Ordering::Relaxed) >= self.after
    }
    fn progress(&self, _: geardyn::simulation::Stage, _: f64) {
        self.reports
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}

/// A run of `request` cancelled part way resumes from its journal to the table of the run
/// that was never cancelled, byte for byte.
fn resumes_to_the_whole_run<S: Study>(request: S, preset_name: &str) {
    use geardyn::request::Plan;
    use geardyn::request::sharded;
    let plan = request
        .plan(&preset(preset_name).expect("preset"))
        .expect("plan");
    let units = plan.units().expect("in units");
    let dir = tempfile::tempdir().expect("temp dir");
    let journal = dir.path().join("study.journal");
    let csv = |found: &<S::Plan as Plan>::Found| {
        let mut bytes = Vec::new();
        plan.write_table(found, &mut bytes).expect("writes");
        bytes
    };
    let kind = S::KIND;
    let quiet = &geardyn::simulation::Quiet;
    let whole = sharded::whole((kind, units), &journal, false, quiet)
        .expect("runs")
        .expect("not cancelled");
    let expected = csv(&whole.found);
    whole.journal.remove().expect("removes");
    let cancel = CancelAfter {
        reports: 0.into(),
        after: 2,
    };
    let cancelled = sharded::whole((kind, units), &journal, false, &cancel).expect("runs");
    assert!(cancelled.is_none(), "{kind}: cancelled");
    let resumed = sharded::whole((kind, units), &journal, true, quiet)
        .expect("resumes")
        .expect("not cancelled");
    assert!(
        (1..units.count()).contains(&resumed.from_journal),
        "{kind}: {} of {} units from the journal",
        resumed.from_journal,
        units.count()
    );
    assert_eq!(csv(&resumed.found), expected, "{kind}: the resumed table");
}

#[test]
fn every_study_in_units_resumes_to_the_whole_runs_table() {
    use geardyn::sweep::Start;
    resumes_to_the_whole_run(
        SweepRequest {
            start: Start::Equilibrium,
            steps: 400,
            transient: Some(40),
            record: Some(10),
            ..SweepRequest::default()
        },
        "jump-phenomenon",
    );
    let plane = request::Plane {
        x_steps: 24,
        y_steps: 12,
        ..request::Plane::default()
    };
    let lengths = request::CellLengths {
        transient: Some(60),
        record: Some(20),
        lyapunov: 0,
    };
    for start in [Start::Equilibrium, Start::Continuation] {
        resumes_to_the_whole_run(
            MapRequest {
                plane: plane.clone(),
                lengths: lengths.clone(),
                start,
            },
            "regime-map",
        );
    }
    resumes_to_the_whole_run(
        BasinsRequest {
            plane: request::Plane {
                x_steps: 48,
                y_steps: 48,
                ..request::Plane::default()
            },
            lengths: request::CellLengths::default(),
            entropy_box: None,
        },
        "coexisting-attractors",
    );
}
