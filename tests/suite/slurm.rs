//! A map through a real Slurm: a one-node cluster on localhost (`scripts/slurm-local.sh`,
//! which `.ci/run` starts before the tests), `geardyn slurm map --submit` as a 4-shard job
//! array and its merge job, compared byte for byte with the map on one machine. In CI the
//! cluster must be up (the test fails otherwise); elsewhere the test says why it skips.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use crate::command::{geardyn, text};

/// Whether a Slurm controller answers and has a usable node.
fn cluster_up() -> bool {
    Command::new("sinfo")
        .args(["-h", "-o", "%T"])
        .output()
        .is_ok_and(|o| {
            o.status.success()
                && String::from_utf8_lossy(&o.stdout)
                    .lines()
                    .any(|s| ["idle", "mixed", "allocated"].contains(&s.trim()))
        })
}

/// Whether any of `jobs` is still queued or running.
fn pending(jobs: &[&str]) -> bool {
    Command::new("squeue")
        .args(["-h", "-o", "%i", "-j", &jobs.join(",")])
        .output()
        .is_ok_and(|o| !String::from_utf8_lossy(&o.stdout).trim().is_empty())
}

const MAP: &[&str] = &[
    "map",
    "--preset",
    "regime-map",
    "--x-steps",
    "16",
    "--y-steps",
    "12",
    "--transient",
    "60",
    "--record",
    "24",
];

#[test]
fn a_map_on_a_local_slurm_cluster_is_the_map_on_one_machine() {
    if !cluster_up() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI: no Slurm cluster answers (sinfo); .ci/run starts one with scripts/slurm-local.sh"
        );
        eprintln!(
            "skipped: no Slurm cluster answers (sinfo); start one with `sudo scripts/slurm-local.sh start`"
        );
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let single = dir.path().join("single.csv");
    let mut args = MAP.to_vec();
    args.extend_from_slice(&["--out", single.to_str().expect("utf-8")]);
    let o = geardyn(&args);
    assert!(o.status.success(), "{}", text(&o));

    let cluster = dir.path().join("cluster.csv");
    let mut args = vec!["slurm"];
    args.extend_from_slice(MAP);
    args.extend_from_slice(&[
        "--shards",
        "4",
        "--time",
        "00:10:00",
        "--submit",
        "--out",
        cluster.to_str().expect("utf-8"),
    ]);
    let o = geardyn(&args);
    assert!(o.status.success(), "{}", text(&o));
    let said = text(&o);
    let ids: Vec<&str> = said
        .split(|c: char| !c.is_ascii_digit())
        .filter(|w| !w.is_empty())
        .take(3)
        .collect();
    let (array, merge) = (ids[0], ids[2]);
    assert!(
        said.contains(&format!(
            "job array {array} (4 shards) and merge job {merge}"
        )),
        "{said}"
    );
    let started = Instant::now();
    while pending(&[array, merge]) || !cluster.exists() {
        assert!(
            started.elapsed() < Duration::from_secs(600),
            "the jobs did not finish in 10 minutes: {}",
            logs(&dir.path().join("cluster.shards"))
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    for (a, b) in [
        (&single, &cluster),
        (
            &single.with_extension("json"),
            &cluster.with_extension("json"),
        ),
    ] {
        let (x, y) = (
            std::fs::read(a).expect("single"),
            std::fs::read(b).expect("cluster"),
        );
        assert!(x == y, "{} and {} differ", a.display(), b.display());
    }
    for i in 1..=4 {
        let shard = dir
            .path()
            .join("cluster.shards")
            .join(format!("shard-{i}.shard"));
        assert!(shard.exists(), "task {i} wrote its shard");
    }
}

/// The jobs' logs, for a failure message.
fn logs(dir: &Path) -> String {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "log"))
                .map(|e| {
                    format!(
                        "{}: {}",
                        e.path().display(),
                        std::fs::read_to_string(e.path()).unwrap_or_default()
                    )
                })
                .collect::<Vec<_>>()
                .join("\n")
        })
        .unwrap_or_default()
}
