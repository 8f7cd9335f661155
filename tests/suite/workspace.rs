//! The workspace's shape (docs/developing.md): the engine crate depends on no window, no
//! image stack and no command-line parser; the command line's flags are the engine's requests.

use std::process::Command;

/// Crates the engine must not pull in, however deep.
const NOT_IN_THE_ENGINE: &[&str] = &[
    "clap",
    "eframe",
    "egui",
    "egui_plot",
    "egui-winit",
    "egui_glow",
    "winit",
    "rfd",
    "image",
    "tiny-skia",
    "wgpu",
    "pyo3",
];

/// The packages of `cargo tree -p PACKAGE -e normal` (without the root itself).
fn normal_dependencies(package: &str, features: &[&str]) -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let mut command = Command::new(cargo);
    command.current_dir(env!("CARGO_MANIFEST_DIR")).args([
        "tree",
        "-p",
        package,
        "-e",
        "normal",
        "--prefix",
        "none",
        "--offline",
    ]);
    if !features.is_empty() {
        command.args(["--features", &features.join(",")]);
    }
    let out = command.output().expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree -p {package}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .skip(1)
        .filter_map(|line| line.split_whitespace().next().map(str::to_string))
        .collect()
}

#[test]
fn the_engine_depends_on_no_window_image_stack_or_parser() {
    let engine = normal_dependencies("geardyn", &[]);
    assert!(
        engine.iter().any(|p| p == "nalgebra"),
        "the tree was read: {engine:?}"
    );
    let found: Vec<&String> = engine
        .iter()
        .filter(|p| NOT_IN_THE_ENGINE.contains(&p.as_str()))
        .collect();
    assert!(found.is_empty(), "the engine pulls in {found:?}");
    // The command line's requests are the engine's, with clap only behind its feature; the
    // check would see clap there.
    let with_clap = normal_dependencies("geardyn", &["clap"]);
    assert!(with_clap.iter().any(|p| p == "clap"));
}
