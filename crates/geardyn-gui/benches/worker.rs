//! Latency of a restart: from a changed scenario (what a slider move sends) to the first chunk
//! of new samples from the background worker. The window shows them on its next frame, so a
//! slider move reaches the screen within this latency plus one frame interval.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use geardyn::scenario::preset;
use geardyn_gui::worker::{Event, StartFrom, Worker};

fn restart_to_first_chunk(c: &mut Criterion) {
    let mut worker = Worker::spawn(|| {});
    let mut group = c.benchmark_group("worker");
    for name in [
        "paper-fig4",
        "paper-fig4-uncoupled",
        "paper-fig3",
        "jump-phenomenon",
    ] {
        let base = preset(name).expect("preset");
        let mut speed = 0.80;
        group.bench_function(format!("slider_move_to_first_chunk/{name}"), |b| {
            b.iter(|| {
                // A new speed each time, as a slider drag sends.
                speed = if speed > 0.9 { 0.80 } else { speed + 0.001 };
                let scenario = base
                    .with_assignments(&[format!("speed={speed}")])
                    .expect("valid");
                let generation = worker.start(&scenario, false, StartFrom::Equilibrium);
                loop {
                    match worker.recv_timeout(Duration::from_secs(10)) {
                        Some(Event::Chunk {
                            generation: g,
                            chunk,
                            ..
                        }) if g == generation => break black_box(chunk.tau.len()),
                        Some(_) => {}
                        None => panic!("no chunk within 10 s"),
                    }
                }
            });
        });
    }
    group.finish();
}

criterion_group!(benches, restart_to_first_chunk);
criterion_main!(benches);
