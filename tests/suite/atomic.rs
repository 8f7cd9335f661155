//! Files are written whole or not at all, even when the writing process is killed half-way:
//! a child process writes through `files::write_atomic_with` (the one path of every file
//! geardyn writes: exports, scenario files, the window's settings, PNGs) and is killed
//! mid-write; the old file must be intact.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// Where the child writes (set only in the child).
const TARGET: &str = "GEARDYN_TEST_SLOW_WRITE_TARGET";

/// The child: writes forever into `$GEARDYN_TEST_SLOW_WRITE_TARGET`, a kilobyte at a time.
#[test]
#[ignore = "run by slow_writer_killed_mid_write_leaves_the_old_file_intact"]
fn child_writes_forever() {
    let Some(target) = std::env::var_os(TARGET) else {
        return;
    };
    let _ = geardyn::files::write_atomic_with(Path::new(&target), |out| {
        loop {
            out.write_all(&[b'n'; 1024])?;
            out.flush()?;
            std::thread::sleep(Duration::from_millis(1));
        }
    });
}

/// Temporary files geardyn left in `dir`, with their sizes.
fn temporaries(dir: &Path) -> Vec<(PathBuf, u64)> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .filter(|e| e.file_name().to_string_lossy().starts_with(".geardyn-"))
                .map(|e| (e.path(), e.metadata().map_or(0, |m| m.len())))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn slow_writer_killed_mid_write_leaves_the_old_file_intact() {
    let dir = tempfile::tempdir().expect("temp dir");
    let target = dir.path().join("settings.json");
    let old = b"{\"the\": \"old settings\"}".to_vec();
    std::fs::write(&target, &old).expect("old file");
    let mut child = Command::new(std::env::current_exe().expect("this test binary"))
        .args([
            "--exact",
            "atomic::child_writes_forever",
            "--ignored",
            "--nocapture",
        ])
        .env(TARGET, &target)
        .stdout(std::process::Stdio::null())
        .spawn()
        .expect("child starts");
    // Wait until the child has written into its temporary file (the deadline guards a failure).
    let deadline = Instant::now() + Duration::from_secs(30);
    while !temporaries(dir.path()).iter().any(|(_, len)| *len >= 4096) {
        assert!(Instant::now() < deadline, "the child never wrote");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("killed");
    let _ = child.wait();
    assert_eq!(
        std::fs::read(&target).expect("target"),
        old,
        "the old file changed"
    );
}
