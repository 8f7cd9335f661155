//! Running the geardyn binary from a test.

use std::process::{Command, Output};

/// Runs `geardyn ARGS` with `env` set.
pub fn geardyn_with(args: &[&str], env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_geardyn"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("runs")
}

/// Runs `geardyn ARGS`.
pub fn geardyn(args: &[&str]) -> Output {
    geardyn_with(args, &[])
}

/// What it printed, stdout then stderr.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}
