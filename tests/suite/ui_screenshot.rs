//! The real window under Xvfb: `geardyn gui --screenshot` renders, saves a PNG that is not
//! blank, and exits 0. Needs `xvfb-run` (installed by `.ci/run`); on a machine without it the
//! test says so and passes, except in CI (`CI` set), where a missing Xvfb is a failure.

use std::process::Command;

fn xvfb_available() -> bool {
    Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn screenshot_mode_saves_a_non_blank_png_and_exits_zero() {
    if !xvfb_available() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must provide xvfb-run (see .ci/run)"
        );
        eprintln!("xvfb-run not installed: skipping the real-window screenshot");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("window.png");
    let runtime = dir.path().join("xdg");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    let output = Command::new("xvfb-run")
        .args([
            "-a",
            "-s",
            "-screen 0 1280x820x24",
            env!("CARGO_BIN_EXE_geardyn"),
            "gui",
            "--preset",
            "paper-fig4",
            "--frames",
            "30",
            "--screenshot",
        ])
        .arg(&png)
        .env("XDG_RUNTIME_DIR", &runtime)
        .output()
        .expect("xvfb-run starts");
    assert!(
        output.status.success(),
        "exit {:?}: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    let image = image::open(&png).expect("a PNG").to_rgba8();
    assert!(
        image.width() >= 800 && image.height() >= 600,
        "{}x{}",
        image.width(),
        image.height()
    );
    // Not blank: many distinct colours, and no single colour covers almost everything.
    let mut counts = std::collections::HashMap::new();
    for pixel in image.pixels() {
        *counts.entry(pixel.0).or_insert(0usize) += 1;
    }
    let total = (image.width() * image.height()) as usize;
    let dominant = counts.values().copied().max().unwrap_or(0);
    assert!(counts.len() > 50, "only {} colours", counts.len());
    assert!(
        dominant < total * 9 / 10,
        "one colour covers {dominant} of {total} pixels"
    );
}
