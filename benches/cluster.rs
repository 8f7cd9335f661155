//! A map on the local Slurm cluster against the same map on one machine, in the same run:
//! `geardyn slurm map --shards 4 --cpus-per-task 1 --submit` (a job array of four shards on
//! the node's two CPUs, then the merge job after it), timed from submission until the merged
//! file is there, against `geardyn map` on both cores. The difference is the scheduler's
//! overhead (job starts, the dependency, the merge). paper-fig4 over paper_speed × backlash,
//! `GEARDYN_BENCH_CLUSTER_SIDE` cells a side (default 120: about fifteen seconds a map on this
//! machine, a map worth a cluster; at 80, seven seconds since the lanes' RK4 got faster, the
//! scheduler's fixed two seconds are a third of it).
//!
//! Needs a cluster (`sudo scripts/slurm-local.sh start`); without one it says so and measures
//! nothing.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};

const GEARDYN: &str = env!("CARGO_BIN_EXE_geardyn");

fn cluster_up() -> bool {
    Command::new("sinfo")
        .args(["-h", "-o", "%T"])
        .output()
        .is_ok_and(|o| o.status.success() && String::from_utf8_lossy(&o.stdout).contains("idle"))
}

fn map_arguments(side: &str) -> Vec<String> {
    [
        "map",
        "--preset",
        "paper-fig4",
        "--x",
        "paper_speed",
        "--x-from",
        "2",
        "--x-to",
        "8",
        "--y",
        "backlash",
        "--y-from",
        "20e-6",
        "--y-to",
        "100e-6",
        "--x-steps",
        side,
        "--y-steps",
        side,
    ]
    .map(str::to_string)
    .to_vec()
}

fn geardyn(args: &[String]) {
    let o = Command::new(GEARDYN)
        .args(args)
        .output()
        .expect("geardyn runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Submits the sharded map and waits until the merge job has written `out`.
fn on_the_cluster(arguments: &[String], out: &Path) {
    let _ = std::fs::remove_file(out);
    let _ = std::fs::remove_file(out.with_extension("json"));
    let mut args = vec!["slurm".to_string()];
    args.extend_from_slice(arguments);
    args.extend(["--shards", "4", "--cpus-per-task", "1", "--submit", "--out"].map(str::to_string));
    args.push(out.display().to_string());
    geardyn(&args);
    let started = Instant::now();
    while !out.with_extension("json").exists() {
        assert!(
            started.elapsed() < Duration::from_secs(1800),
            "the cluster map did not finish"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn cluster(c: &mut Criterion) {
    if !cluster_up() {
        eprintln!(
            "cluster: no Slurm cluster answers (sinfo); start one with `sudo scripts/slurm-local.sh start`"
        );
        return;
    }
    let side = std::env::var("GEARDYN_BENCH_CLUSTER_SIDE").unwrap_or_else(|_| "120".to_string());
    let dir = tempfile::tempdir().expect("temp dir");
    let arguments = map_arguments(&side);
    let mut group = c.benchmark_group("cluster");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(100));
    group.bench_function(
        format!("paper_fig4_{side}x{side}_one_machine_both_cores"),
        |b| {
            let out = dir.path().join("single.csv");
            let mut args = arguments.clone();
            args.extend(["--out".to_string(), out.display().to_string()]);
            b.iter(|| geardyn(&args));
        },
    );
    group.bench_function(
        format!("paper_fig4_{side}x{side}_slurm_4_shards_2_cpus"),
        |b| {
            let out = dir.path().join("cluster.csv");
            b.iter(|| on_the_cluster(&arguments, &out));
        },
    );
    group.finish();
}

criterion_group!(benches, cluster);
criterion_main!(benches);
