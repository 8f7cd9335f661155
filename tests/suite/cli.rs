//! The command-line contract: files, headers, summary keys, exit codes and messages.

use std::path::Path;
use std::process::{Command, Output};

fn geardyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs")
}

/// `geardyn run --preset PRESET --set S... --out OUT`.
fn run_preset(preset: &str, sets: &[&str], out: &Path) -> Output {
    let mut args = vec!["run", "--preset", preset];
    for set in sets {
        args.extend(["--set", set]);
    }
    args.extend(["--out", out.to_str().expect("utf-8")]);
    geardyn(&args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn header(path: &Path) -> String {
    std::fs::read_to_string(path)
        .expect("file")
        .lines()
        .next()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn run_writes_the_four_files_with_units_in_headers() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("run");
    let o = run_preset("paper-fig4", &["record_periods=50"], &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let history = header(&out.join("history.csv"));
    assert!(
        history.starts_with("tau,")
            && history.contains("y1g [b_c]")
            && history.contains("delta1 [b_c]"),
        "{history}"
    );
    assert!(header(&out.join("poincare.csv")).contains("y1g [b_c]"));
    assert!(header(&out.join("spectrum.csv")).contains("frequency [Hz]"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    for key in [
        "classification",
        "period",
        "lyapunov_per_period",
        "lyapunov_error",
        "contact",
        "amplitude",
        "dominant_frequencies",
        "elapsed_s",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(summary["classification"], "chaotic");
    assert!(summary["amplitude"]["y1g"].as_f64().expect("number") > 1.0);
}

/// Asked for, the spectrum's line follows the run's and summary.json holds its numbers: as many
/// as the state has, largest first, summing to the trace.
#[test]
fn run_with_the_spectrum_prints_its_line_and_writes_its_numbers() {
    let dir = tempfile::tempdir().expect("temp dir");
    let sets = [
        "record_periods=20",
        "lyapunov_periods=200",
        "lyapunov_spectrum=true",
    ];
    let o = run_preset("paper-fig4", &sets, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout).to_string();
    let line = printed.lines().nth(1).unwrap_or_default();
    assert!(
        line.starts_with("Lyapunov spectrum per strobe period (8 mesh periods): ")
            && line.contains("; sum -")
            && line.contains("Kaplan–Yorke dimension"),
        "{printed}"
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("summary.json")).expect("summary"),
    )
    .expect("json");
    let spectrum = &summary["lyapunov_spectrum"];
    let exponents: Vec<f64> = spectrum["per_period"]
        .as_array()
        .expect("per_period")
        .iter()
        .filter_map(serde_json::Value::as_f64)
        .collect();
    assert_eq!(exponents.len(), 8);
    assert!(exponents.windows(2).all(|w| w[0] >= w[1]), "{exponents:?}");
    let trace = spectrum["trace_per_period"].as_f64().expect("trace");
    assert!(
        (exponents.iter().sum::<f64>() / trace - 1.0).abs() < 1e-4,
        "{spectrum}"
    );
}

#[test]
fn physical_units_are_labelled() {
    let dir = tempfile::tempdir().expect("temp dir");
    let o = run_preset(
        "paper-fig4",
        &["units=physical", "lyapunov_periods=0"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let history = header(&dir.path().join("history.csv"));
    assert!(
        history.starts_with("t [s],") && history.contains("y1g [um]") && history.contains("F1 [N]"),
        "{history}"
    );
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_problem() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().to_str().expect("utf-8");
    let malformed = dir.path().join("bad.toml");
    std::fs::write(&malformed, "backlash = [").expect("write");
    for (args, needle) in [
        (vec!["run", "--set", "mass_1p=-1", "--out", out], "mass_1p"),
        (
            vec!["run", "--set", "backlash=nan", "--out", out],
            "backlash",
        ),
        (vec!["run", "--set", "speed=0", "--out", out], "speed"),
        (
            vec!["run", "--set", "backlsh=1e-5", "--out", out],
            "backlash",
        ),
        (
            vec!["run", "--preset", "nope", "--out", out],
            "unknown preset",
        ),
        (
            vec!["run", "--params", "/no/such/file.toml", "--out", out],
            "/no/such/file.toml",
        ),
        (
            vec![
                "run",
                "--params",
                malformed.to_str().expect("utf-8"),
                "--out",
                out,
            ],
            "not valid TOML",
        ),
        (
            vec![
                "run",
                "--set",
                "steps_per_period=65536",
                "--set",
                "record_periods=1000000",
                "--out",
                out,
            ],
            "exceeds the limit",
        ),
        (vec!["info", "--set", "mesh_stiffness=-5"], "mesh_stiffness"),
    ] {
        let o = geardyn(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let message = stderr(&o);
        assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains(needle), "{args:?}: {message}");
    }
    assert!(
        !dir.path().join("history.csv").exists(),
        "no output for bad input"
    );
}

#[test]
fn a_diverging_run_says_so_and_writes_no_nan() {
    // Parametric resonance of the linear single pair (b = 0, no damping, Ω = 2·ω): unbounded.
    let dir = tempfile::tempdir().expect("temp dir");
    let o = geardyn(&[
        "run",
        "--set",
        "coupled=false",
        "--set",
        "supports=rigid",
        "--set",
        "observable=delta1",
        "--set",
        "backlash=0",
        "--set",
        "mesh_damping=0",
        "--set",
        "stiffness_amplitude=3e8",
        "--set",
        "speed=2",
        "--set",
        "transient_periods=0",
        "--set",
        "record_periods=20000",
        "--out",
        dir.path().to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("diverged"), "{}", stderr(&o));
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("summary.json")).expect("summary"),
    )
    .expect("json");
    assert_eq!(summary["classification"], "diverged");
    let amplitudes = summary["amplitude"].as_object().expect("amplitudes");
    assert!(
        amplitudes
            .values()
            .all(|v| v.as_f64().is_some_and(f64::is_finite)),
        "{amplitudes:?}"
    );
    for file in ["history.csv", "poincare.csv", "spectrum.csv"] {
        let text = std::fs::read_to_string(dir.path().join(file)).expect("file");
        let values: Vec<f64> = text
            .lines()
            .skip(1)
            .flat_map(|l| l.split(',').map(|v| v.parse::<f64>().expect("number")))
            .collect();
        assert!(
            values.iter().all(|v| v.is_finite()),
            "{file} has non-finite values"
        );
    }
}

#[test]
fn info_json_uses_model_symbols() {
    let o = geardyn(&["info", "--json"]);
    assert!(o.status.success());
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    for key in [
        "omega_n", "zeta", "eps", "ks", "b", "e", "Fm", "M1", "M2", "Mz", "ma", "mb", "mc",
        "alpha", "beta", "rho", "speed",
    ] {
        assert!(json.get(key).is_some(), "info --json lacks {key}");
    }
    let text = String::from_utf8_lossy(&geardyn(&["info"]).stdout).to_string();
    assert!(
        text.contains("r = 4") && text.contains("0.739988"),
        "{text}"
    );
}

#[test]
fn sweep_writes_bifurcation_and_response_columns() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("sweep.csv");
    let o = geardyn(&[
        "sweep",
        "--preset",
        "jump-phenomenon",
        "--param",
        "speed",
        "--from",
        "0.6",
        "--to",
        "0.8",
        "--steps",
        "5",
        "--transient",
        "50",
        "--record",
        "10",
        "--direction",
        "both",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).expect("csv");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("speed,direction,point,delta1 [b_c],dte_rms [b_c],dte_peak_to_peak [b_c],diverged")
    );
    assert_eq!(lines.count(), 2 * 5 * 10);
    assert!(text.contains(",down,"));
}

#[test]
fn presets_lists_every_preset_with_a_description() {
    let text = String::from_utf8_lossy(&geardyn(&["presets"]).stdout).to_string();
    for (name, _) in geardyn::scenario::PRESETS {
        assert!(text.contains(name), "{name} missing");
    }
}

/// The window without a display, or a build without the window (`--no-default-features`):
/// one line naming the headless commands, exit 2.
#[test]
fn without_a_display_the_window_says_so_and_names_the_headless_commands() {
    let why = if cfg!(feature = "gui") {
        "no display"
    } else {
        "built without the window"
    };
    for args in [vec![], vec!["gui"], vec!["gui", "--preset", "paper-fig4"]] {
        let o = geardyn(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let message = stderr(&o);
        assert_eq!(message.trim_end().lines().count(), 1, "{message}");
        assert!(
            message.contains(why) && message.contains("geardyn run"),
            "{message}"
        );
    }
}

/// `run --out DIR` writes the scenario beside its files; `run --params DIR/scenario.toml`
/// makes the same files again, number for number (issue 12, point 7).
#[test]
fn the_scenario_a_run_writes_reproduces_the_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (first, second) = (dir.path().join("first"), dir.path().join("second"));
    let o = geardyn(&[
        "run",
        "--preset",
        "paper-fig4",
        "--set",
        "transient_periods=40",
        "--set",
        "record_periods=40",
        "--set",
        "lyapunov_periods=80",
        "--set",
        "speed=0.83",
        "--out",
        first.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sidecar = first.join("scenario.toml");
    let o = geardyn(&[
        "run",
        "--params",
        sidecar.to_str().expect("utf-8"),
        "--out",
        second.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in [
        "history.csv",
        "poincare.csv",
        "spectrum.csv",
        "scenario.toml",
    ] {
        let (a, b) = (
            std::fs::read(first.join(name)),
            std::fs::read(second.join(name)),
        );
        assert!(a.expect(name) == b.expect(name), "{name} differs");
    }
    let summary = |d: &Path| {
        let mut json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).expect("json"))
                .expect("summary");
        json.as_object_mut().expect("an object").remove("elapsed_s");
        json
    };
    assert_eq!(summary(&first), summary(&second));
    assert!(summary(&first)["lyapunov_per_period"].is_number());
}

/// A misspelt observable is an input error at once (exit 2, one line naming it and the
/// choices), not a failure when the run starts.
#[test]
fn a_misspelt_observable_is_exit_2_naming_the_choices() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("run");
    let o = geardyn(&[
        "run",
        "--preset",
        "paper-fig4",
        "--set",
        "observable=dleta1",
        "--out",
        out.to_str().expect("path"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let message = stderr(&o);
    assert_eq!(message.trim_end().lines().count(), 1, "{message}");
    assert!(
        message.contains("observable") && message.contains("dleta1") && message.contains("delta1"),
        "{message}"
    );
    assert!(!out.exists(), "nothing written");
}

/// `geardyn --version` names the version and the commit the binary was built from (the
/// checkout's HEAD, `-modified` when tracked files differed).
#[test]
fn the_version_names_the_commit_it_was_built_from() {
    let o = geardyn(&["--version"]);
    assert!(o.status.success());
    let said = String::from_utf8_lossy(&o.stdout).trim().to_string();
    let version = env!("CARGO_PKG_VERSION");
    let commit = said
        .strip_prefix(&format!("geardyn {version} ("))
        .and_then(|rest| rest.strip_suffix(')'))
        .unwrap_or_else(|| panic!("`{said}`: not `geardyn {version} (COMMIT)`"));
    let head = Command::new("git")
        .args(["rev-parse", "--short=10", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    match head {
        Some(head) => assert_eq!(commit.trim_end_matches("-modified"), head, "{said}"),
        None => assert_eq!(commit, "unknown", "{said}"),
    }
}

/// What bash's completion of `words` offers, through the script `geardyn completions bash`
/// prints (as bash-completion would call it).
fn bash_completes(words: &[&str]) -> Vec<String> {
    let dir = tempfile::tempdir().expect("temp dir");
    let script = dir.path().join("geardyn.bash");
    let o = geardyn(&["completions", "bash"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(&script, &o.stdout).expect("written");
    let line = words.join(" ");
    let probe = format!(
        "source {}; COMP_WORDS=({line}); COMP_CWORD={}; COMP_LINE='{line}'; COMP_POINT=${{#COMP_LINE}}; \
         _geardyn geardyn '{}' '{}'; printf '%s\\n' \"${{COMPREPLY[@]}}\"",
        script.display(),
        words.len() - 1,
        words[words.len() - 1],
        words[words.len() - 2],
    );
    let o = Command::new("bash")
        .args(["-c", &probe])
        .output()
        .expect("bash runs");
    assert!(o.status.success(), "{}", stderr(&o));
    String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .map(str::to_string)
        .collect()
}

#[test]
fn bash_completes_subcommands_flags_and_preset_names() {
    assert_eq!(bash_completes(&["geardyn", "ru"]), ["run"]);
    assert!(bash_completes(&["geardyn", "sweep", "--dir"]).contains(&"--direction".to_string()));
    let presets = bash_completes(&["geardyn", "run", "--preset", "paper-f"]);
    let shipped: Vec<&str> = geardyn::scenario::PRESETS
        .iter()
        .map(|(name, _)| *name)
        .filter(|name| name.starts_with("paper-f"))
        .collect();
    assert!(shipped.len() >= 2);
    assert_eq!(presets, shipped);
    // The preset that runs is checked by geardyn, as before: its own message, exit 2.
    let o = geardyn(&["run", "--preset", "paper-fig5", "--out", "/nonexistent"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown preset"), "{}", stderr(&o));
}

#[test]
fn the_manual_has_a_page_per_subcommand() {
    let dir = tempfile::tempdir().expect("temp dir");
    let o = geardyn(&["man", "--out", dir.path().to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", stderr(&o));
    for page in [
        "geardyn",
        "geardyn-run",
        "geardyn-sweep",
        "geardyn-map",
        "geardyn-basins",
    ] {
        let text = std::fs::read_to_string(dir.path().join(format!("{page}.1"))).expect(page);
        assert!(
            text.contains(&format!(".TH {page} 1")),
            "{page}: {}",
            &text[..200]
        );
        assert!(text.contains(".SH OPTIONS") || page == "geardyn", "{page}");
    }
    let run = std::fs::read_to_string(dir.path().join("geardyn-run.1")).expect("run page");
    assert!(run.contains("paper\\-fig4"), "the presets are listed");
    let top = String::from_utf8_lossy(&geardyn(&["man"]).stdout).to_string();
    assert!(top.contains(".SH SUBCOMMANDS") && top.contains("geardyn\\-sweep"));
}

/// `geardyn gui FILE` reads the file before it looks for a display: a file that does not read
/// is one line naming it (exit 2); a file and a preset at once are refused.
#[test]
fn the_window_is_given_a_scenario_file_that_must_read() {
    if !cfg!(feature = "gui") {
        return;
    }
    let o = geardyn(&["gui", "/no/such/scenario.toml"]);
    assert_eq!(o.status.code(), Some(2));
    let message = stderr(&o);
    assert_eq!(message.trim_end().lines().count(), 1, "{message}");
    assert!(message.contains("/no/such/scenario.toml"), "{message}");
    let o = geardyn(&["gui", "/tmp/a.toml", "--preset", "paper-fig4"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}

/// λ reads as what it is: paper-fig3's coupled estimate is −2·10⁻⁶ (four decimals used to
/// print it as "-0.0000 ± 0.0000"), and the idle gear floating in its backlash is why.
#[test]
fn a_zero_exponent_of_a_floating_gear_is_said_in_words_with_its_digits() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("run");
    let o = run_preset("paper-fig3", &["record_periods=64"], &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(!line.contains("0.0000 ± 0.0000"), "{line}");
    assert!(line.contains(")e-"), "a power of ten: {line}");
    assert!(
        line.contains("zero: mesh 2 never touches, its gear floats in the backlash"),
        "{line}"
    );
    let o = run_preset("paper-fig4", &["record_periods=50"], &out);
    let line = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        line.contains("chaotic, λ = ") && !line.contains("floats"),
        "{line}"
    );
}
