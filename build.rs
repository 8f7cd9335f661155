//! Records the git commit the `geardyn` binary is built from, for `geardyn --version`
//! (`GEARDYN_COMMIT`: the short hash, with `-modified` when tracked files differ from it;
//! `unknown` outside a git checkout, as from a source archive).

use std::process::Command;

fn main() {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let commit = git(&["rev-parse", "--short=10", "HEAD"]).unwrap_or_else(|| "unknown".into());
    // Without optional locks `git status` does not write the index: on a fresh clone it would
    // (its entries are racily clean), which reruns this script at the next cargo command and
    // builds the binary again (`cargo test --release` after `cargo build --release`: 16 CPU-s).
    let modified = git(&[
        "--no-optional-locks",
        "status",
        "--porcelain",
        "--untracked-files=no",
    ])
    .is_some_and(|changes| !changes.is_empty());
    let suffix = if modified { "-modified" } else { "" };
    println!("cargo:rustc-env=GEARDYN_COMMIT={commit}{suffix}");
    // Again when HEAD moves (a commit, a checkout) or the index changes (a file staged).
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        for file in ["HEAD", "index", "packed-refs"] {
            println!("cargo:rerun-if-changed={dir}/{file}");
        }
        if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo:rerun-if-changed={dir}/{head}");
        }
    }
}
