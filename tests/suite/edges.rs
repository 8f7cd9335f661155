//! Hardened edges of the command line: closed pipes, endless and huge input files, output
//! paths that cannot be created, file modes, short numbers in messages.

use std::io::Read;
use std::os::unix::fs::PermissionsExt;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn geardyn() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_geardyn"));
    command.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
    command
}

fn output(args: &[&str]) -> Output {
    geardyn().args(args).output().expect("runs")
}

/// One line on stderr and exit code 2, with all of `needles` in the line.
fn assert_input_error(o: &Output, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "`{needle}` not in: {stderr}");
    }
}

#[test]
fn a_closed_pipe_ends_every_printing_command_quietly() {
    for args in [
        &["info", "--keys"][..],
        &["info", "--preset", "paper-fig4"],
        &["presets"],
    ] {
        let mut child = geardyn()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("starts");
        // Read one byte, then close the pipe as `head -c1` would.
        let mut stdout = child.stdout.take().expect("stdout");
        let mut first = [0u8; 1];
        stdout.read_exact(&mut first).expect("some output");
        drop(stdout);
        let o = child.wait_with_output().expect("ends");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?} says: {stderr}");
        assert_eq!(o.status.code(), Some(0), "{args:?}");
    }
}

#[test]
fn info_keys_into_head_prints_one_line_and_no_error() {
    let shell = format!("{} info --keys | head -1", env!("CARGO_BIN_EXE_geardyn"));
    let o = Command::new("sh")
        .args(["-c", &shell])
        .output()
        .expect("sh runs");
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 1);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn a_device_as_the_scenario_file_is_refused_at_once() {
    let started = Instant::now();
    let o = output(&[
        "run",
        "--params",
        "/dev/zero",
        "--out",
        "/tmp/geardyn-never",
    ]);
    assert_input_error(&o, &["/dev/zero", "larger than"]);
    assert!(started.elapsed() < Duration::from_secs(5));
}

#[test]
fn a_pipe_nobody_writes_times_out_with_a_message() {
    let dir = tempfile::tempdir().expect("temp dir");
    let fifo = dir.path().join("scenario.toml");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    let started = Instant::now();
    let o = output(&["info", "--params", fifo.to_str().expect("utf-8")]);
    assert_input_error(&o, &["scenario.toml", "no end of file"]);
    assert!(started.elapsed() < Duration::from_secs(20));
}

#[test]
fn an_output_path_that_cannot_be_created_is_bad_input() {
    let o = output(&["run", "--preset", "paper-fig4", "--out", "/proc/x"]);
    assert_input_error(&o, &["/proc/x"]);
    let o = output(&[
        "sweep",
        "--preset",
        "period-doubling",
        "--from",
        "0.6",
        "--to",
        "0.61",
        "--steps",
        "2",
        "--out",
        "/proc/x/sweep.csv",
    ]);
    assert_input_error(&o, &["/proc/x"]);
}

#[test]
fn run_writes_files_with_ordinary_permissions() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("run");
    let o = output(&[
        "run",
        "--preset",
        "paper-fig4",
        "--set",
        "record_periods=20",
        "--set",
        "lyapunov_periods=0",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // What any new file gets here (0666 less the umask).
    let reference = dir.path().join("reference");
    std::fs::File::create(&reference).expect("creates");
    let mode =
        |p: &std::path::Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o777;
    for name in [
        "history.csv",
        "poincare.csv",
        "spectrum.csv",
        "summary.json",
    ] {
        assert_eq!(mode(&out.join(name)), mode(&reference), "{name}");
    }
}

#[test]
fn numbers_in_messages_are_short() {
    let o = output(&["info", "--set", "speed=1e308"]);
    assert_input_error(&o, &["speed = 1e308", "(0, 50]"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.len() < 160, "{stderr}");
}
