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

/// Runs `geardyn gui ARGS --screenshot FILE` under Xvfb on a `screen` (`WxH`) and returns the
/// PNG; `None` (after saying so) without Xvfb, which fails in CI.
fn screenshot(screen: &str, args: &[&str]) -> Option<image::RgbaImage> {
    if !xvfb_available() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must provide xvfb-run (see .ci/run)"
        );
        eprintln!("xvfb-run not installed: skipping the real-window screenshot");
        return None;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("window.png");
    let runtime = dir.path().join("xdg");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    let output = Command::new("xvfb-run")
        .args(["-a", "-s", &format!("-screen 0 {screen}x24")])
        .arg(env!("CARGO_BIN_EXE_geardyn"))
        .arg("gui")
        .args(args)
        .arg("--screenshot")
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
    Some(image::open(&png).expect("a PNG").to_rgba8())
}

#[test]
fn screenshot_mode_saves_a_non_blank_png_and_exits_zero() {
    let Some(image) = screenshot("1280x820", &["--preset", "paper-fig4", "--frames", "30"]) else {
        return;
    };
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

/// Presentation mode on a 1920 × 1080 projector with a lesson open: the real window renders
/// at that size, whatever size the last window had (issue 12, point 9; the text sizes are
/// `ui_app::presentation_mode_keeps_every_text_legible`'s).
#[test]
fn presentation_mode_renders_at_1920_by_1080_with_a_lesson() {
    let args = [
        "--size",
        "1920x1080",
        "--presentation",
        "--lesson",
        "coupling",
        "--frames",
        "30",
    ];
    if let Some(image) = screenshot("1920x1080", &args) {
        assert_eq!((image.width(), image.height()), (1920, 1080));
    }
}
