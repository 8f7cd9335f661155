//! Periodic-orbit continuation against the brute-force sweep it replaces, in the same run:
//! the jump-phenomenon branch (rigid single pair) over Ω = 0.6 … 1.3.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use geardyn::orbits::{ContinuationSpec, continue_range};
use geardyn::scenario::{Key, preset};
use geardyn::simulation::Quiet;
use geardyn::sweep::{Direction, Start, SweepSpec, sweep};

const POINTS: usize = 300;

fn continuation(c: &mut Criterion) {
    let speed = Key::SPEED;
    let base = preset("jump-phenomenon")
        .and_then(|s| s.with_value(speed, 0.6))
        .expect("the preset");
    let spec = ContinuationSpec {
        key: speed,
        from: 0.6,
        to: 1.3,
        max_points: POINTS,
        // The step that gives the two branches (either side of the jump) 300 points in all.
        step: 0.00025,
        samples: 256,
    };
    let branches = continue_range(&base, &spec, 1, &Quiet).expect("continues");
    let points: usize = branches.iter().map(|b| b.points.len()).sum();
    eprintln!("continuation: {} branches, {points} points", branches.len());
    let mut group = c.benchmark_group("continuation");
    group.sample_size(10);
    group.bench_function("jump_phenomenon_300_points", |b| {
        b.iter(|| black_box(continue_range(&base, &spec, 1, &Quiet)))
    });
    // The same range at the same resolution by brute force: 300 values up and 300 down, each
    // by continuation from the previous value's end, with the preset's transient and record.
    let brute = SweepSpec {
        key: speed,
        from: 0.6,
        to: 1.3,
        steps: POINTS,
        direction: Direction::Both,
        start: Start::Continuation,
    };
    group.bench_function("brute_force_up_down_sweep_300_values", |b| {
        b.iter(|| black_box(sweep(&base, &brute, &Quiet)))
    });
    group.finish();
}

criterion_group!(benches, continuation);
criterion_main!(benches);
