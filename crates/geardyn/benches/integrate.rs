//! Throughput of the integrators on the coupled model, the sweep, and plot decimation.
//!
//! `rk4_grid` (the engine's tabulated RK4 on the generic `GearTrain<8, 2>`) is compared in the
//! same run with `hand_written`, a plain scalar RK4 of the same equations with the excitation
//! tabulated per step grid (the shape of the C reference), and with `rk4_sin_cos`, the generic
//! RK4 that evaluates sin/cos at every stage. Criterion reports steps per second for each.
//! `record` is what the live view streams: a session's chunk with every observable at every
//! step, against `advance` (the same steps with nothing recorded) in the same run.
//! `spectrum` is the window's live spectrum (every 250 ms) and a run's: records of a power of
//! two, of whole periods (2⁵·3·5³) and of a prime length, against one plain pass over the same
//! samples in the same run. `lyapunov` is the whole spectrum against λ over the same steps.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use geardyn::analysis::per_column;
use geardyn::analysis::{Window, amplitude_spectrum, zero_one_test};
use geardyn::model::{Coefficients, GearTrain, Model, Params, build};
use geardyn::scenario::{Key, preset};
use geardyn::simulation::{Integration, Quiet, Session, Staged};
use geardyn::solver::{Rk4Grid, rk4_step};
use geardyn::sweep::{Direction, Start, SweepSpec, sweep};
use rayon::prelude::*;

const STEPS: u64 = 256 * 8 * 50;

fn coupled() -> GearTrain<8, 2> {
    let params = Params {
        paper_speed: Some(5.0),
        transmission_error: 20e-6,
        input_torque: 50.0,
        ..Params::default()
    };
    match build(&Coefficients::new(&params)) {
        Model::Coupled(sys) => sys,
        _ => unreachable!("default model is coupled and elastic"),
    }
}

/// The coupled Lagrange equations written out by hand, excitation tabulated: the baseline.
struct HandWritten {
    table: Vec<[f64; 6]>,
    s: [f64; 2],
    b: [[f64; 2]; 4],
    alpha: f64,
    load: [f64; 2],
    damping: [f64; 2],
    backlash: [f64; 2],
    h: f64,
}

impl HandWritten {
    fn new(sys: &GearTrain<8, 2>, steps_per_period: usize) -> Self {
        let h = sys.excitation_period / steps_per_period as f64;
        let table = (0..2 * steps_per_period)
            .map(|j| {
                let f = sys.mesh_forcing(j as f64 * 0.5 * h);
                [
                    f[0].stiffness,
                    f[0].error,
                    f[0].error_rate,
                    f[1].stiffness,
                    f[1].error,
                    f[1].error_rate,
                ]
            })
            .collect();
        Self {
            table,
            s: [sys.support[0], sys.support[1]],
            b: [
                [sys.force_map[0][0], sys.force_map[0][1]],
                [sys.force_map[1][0], sys.force_map[1][1]],
                [sys.force_map[2][0], sys.force_map[2][1]],
                [sys.force_map[3][0], sys.force_map[3][1]],
            ],
            alpha: sys.gap_map[1][0],
            load: [sys.load[2], sys.load[3]],
            damping: [sys.meshes[0].damping, sys.meshes[1].damping],
            backlash: [sys.meshes[0].backlash, sys.meshes[1].backlash],
            h,
        }
    }

    #[inline(always)]
    fn rhs(&self, y: &[f64; 8], f: &[f64; 6], dy: &mut [f64; 8]) {
        let fb = geardyn::model::backlash;
        let d1 = y[2] + y[0] - y[1] - f[1];
        let v1 = y[6] + y[4] - y[5] - f[2];
        let d2 = y[3] + self.alpha * (y[0] - y[1]) - f[4];
        let v2 = y[7] + self.alpha * (y[4] - y[5]) - f[5];
        let f1 = f[0] * fb(d1, self.backlash[0]) + self.damping[0] * v1;
        let f2 = f[3] * fb(d2, self.backlash[1]) + self.damping[1] * v2;
        dy[0] = y[4];
        dy[1] = y[5];
        dy[2] = y[6];
        dy[3] = y[7];
        dy[4] = -self.s[0] * y[0] - self.b[0][0] * f1 - self.b[0][1] * f2;
        dy[5] = -self.s[1] * y[1] - self.b[1][0] * f1 - self.b[1][1] * f2;
        dy[6] = self.load[0] - self.b[2][0] * f1 - self.b[2][1] * f2;
        dy[7] = self.load[1] - self.b[3][0] * f1 - self.b[3][1] * f2;
    }

    fn run(&self, y: &mut [f64; 8], steps: u64) {
        let len = self.table.len();
        let h = self.h;
        for n in 0..steps as usize {
            let j = (2 * n) % len;
            let (f0, fm, f1) = (
                &self.table[j],
                &self.table[j + 1],
                &self.table[(j + 2) % len],
            );
            let (mut k1, mut k2, mut k3, mut k4, mut t) =
                ([0.0; 8], [0.0; 8], [0.0; 8], [0.0; 8], [0.0; 8]);
            self.rhs(y, f0, &mut k1);
            for i in 0..8 {
                t[i] = y[i] + 0.5 * h * k1[i];
            }
            self.rhs(&t, fm, &mut k2);
            for i in 0..8 {
                t[i] = y[i] + 0.5 * h * k2[i];
            }
            self.rhs(&t, fm, &mut k3);
            for i in 0..8 {
                t[i] = y[i] + h * k3[i];
            }
            self.rhs(&t, f1, &mut k4);
            for i in 0..8 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
    }
}

fn rk4(c: &mut Criterion) {
    let sys = coupled();
    let steps_per_period = 256 * 8;
    let mut group = c.benchmark_group("rk4_coupled");
    group.throughput(Throughput::Elements(STEPS));
    let grid = Rk4Grid::new(sys.clone(), steps_per_period);
    group.bench_function("rk4_grid", |b| {
        b.iter(|| {
            let mut y = sys.equilibrium;
            let _ = grid.run(0, STEPS, &mut y, 1e9, |_, _| {});
            black_box(y)
        });
    });
    let plain = HandWritten::new(&sys, steps_per_period);
    group.bench_function("hand_written", |b| {
        b.iter(|| {
            let mut y = sys.equilibrium;
            plain.run(&mut y, STEPS);
            black_box(y)
        });
    });
    let h = grid.step_size();
    group.bench_function("rk4_sin_cos", |b| {
        b.iter(|| {
            let mut y = sys.equilibrium;
            for n in 0..STEPS {
                rk4_step(&sys, n as f64 * h, &mut y, h);
            }
            black_box(y)
        });
    });
    group.finish();
}

fn speed_sweep(c: &mut Criterion) {
    let scenario = preset("paper-fig4")
        .expect("preset")
        .with_assignments(&[
            "transient_periods=500",
            "record_periods=200",
            "steps_per_period=256",
        ])
        .expect("valid");
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    for start in [Start::Equilibrium, Start::Continuation] {
        let spec = SweepSpec {
            key: Key::PAPER_SPEED,
            from: 0.5,
            to: 8.0,
            steps: 400,
            direction: Direction::Up,
            start,
        };
        group.bench_with_input(
            BenchmarkId::new("400_speeds", format!("{start:?}")),
            &spec,
            |b, spec| {
                b.iter(|| black_box(sweep(&scenario, spec, &Quiet).expect("sweeps").len()));
            },
        );
    }
    // A continuation sweep both ways (its passes in parallel) against its two passes in
    // turn, what it cost before: 200 values each way.
    let each_way = |direction| SweepSpec {
        key: Key::PAPER_SPEED,
        from: 0.5,
        to: 8.0,
        steps: 200,
        direction,
        start: Start::Continuation,
    };
    group.bench_function("200_speeds_both_ways/PassesInTurn", |b| {
        b.iter(|| {
            let up = sweep(&scenario, &each_way(Direction::Up), &Quiet).expect("sweeps");
            let down = sweep(&scenario, &each_way(Direction::Down), &Quiet).expect("sweeps");
            black_box(up.len() + down.len())
        });
    });
    group.bench_function("200_speeds_both_ways/PassesInParallel", |b| {
        b.iter(|| {
            let both = sweep(&scenario, &each_way(Direction::Both), &Quiet).expect("sweeps");
            black_box(both.len())
        });
    });
    // The scalar parallel sweep the ensemble replaced: each value on its own through the
    // engine's Integration (what `sweep` did per value before), the values in parallel.
    let key = Key::PAPER_SPEED;
    let values: Vec<_> = (0..400)
        .map(|k| {
            scenario
                .with_value(key, 0.5 + 7.5 * k as f64 / 399.0)
                .expect("a value")
        })
        .collect();
    group.bench_function("400_speeds/ScalarParallel", |b| {
        b.iter(|| {
            let points: Vec<f64> = values
                .par_iter()
                .map(|s| {
                    let Model::Coupled(system) = build(&Coefficients::new(&s.params)) else {
                        unreachable!("paper-fig4 is coupled")
                    };
                    let mut run = Integration::new(system.clone(), &s.run, system.equilibrium, 0);
                    let _ = run.advance(256 * 500, |_, _| {});
                    let mut dte = geardyn::analysis::RunningStats::default();
                    let _ = run.advance_forced(256 * 200, |_, y, forcing| {
                        dte.push(system.mesh_state(0, y, &forcing[0]).deflection);
                    });
                    dte.rms_fluctuation()
                })
                .collect();
            black_box(points)
        });
    });
    group.finish();
}

fn decimate(c: &mut Criterion) {
    let x: Vec<f64> = (0..500_000).map(|i| i as f64 * 0.01).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|v| (v * 1.3).sin() + 0.1 * (v * 17.0).cos())
        .collect();
    let mut group = c.benchmark_group("decimate");
    group.throughput(Throughput::Elements(x.len() as u64));
    group.bench_function("500k_to_1000_columns", |b| {
        b.iter(|| black_box(per_column(&x, &y, 0.0, 5000.0, 1000)))
    });
    // Baseline: one plain pass for the minimum and maximum of the same samples.
    group.bench_function("baseline_one_min_max_pass", |b| {
        b.iter(|| {
            black_box(
                y.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                        (if v < lo { v } else { lo }, if v > hi { v } else { hi })
                    }),
            )
        })
    });
    group.finish();
}

fn spectrum(c: &mut Criterion) {
    let mut group = c.benchmark_group("spectrum");
    for len in [16_384, 12_000, 10_007] {
        let y: Vec<f64> = (0..len)
            .map(|i| (i as f64 * 0.013).sin() + 0.1 * (i as f64 * 0.17).cos())
            .collect();
        group.throughput(Throughput::Elements(len as u64));
        group.bench_function(BenchmarkId::new("hann", len), |b| {
            b.iter(|| black_box(amplitude_spectrum(&y, 0.01, Window::Hann, true)))
        });
        // Baseline: one plain pass over the same samples (their sum).
        group.bench_function(BenchmarkId::new("baseline_one_pass", len), |b| {
            b.iter(|| black_box(y.iter().sum::<f64>()))
        });
    }
    group.finish();
}

fn record(c: &mut Criterion) {
    const CHUNK: u64 = 256 * 8;
    let scenario = preset("paper-fig4").expect("preset");
    let mut group = c.benchmark_group("session_chunk");
    group.throughput(Throughput::Elements(CHUNK));
    let mut session = Session::new(&scenario).expect("session");
    group.bench_function("record", |b| {
        b.iter(|| black_box(session.record(CHUNK, 1).tau.len()))
    });
    let mut session = Session::new(&scenario).expect("session");
    group.bench_function("advance", |b| {
        b.iter(|| black_box(session.advance(CHUNK).is_ok()))
    });
    group.finish();
}

/// The whole Lyapunov spectrum (8 tangents, QR every mesh period) against λ (one tangent) over
/// the same 400 mesh periods of paper-fig4's coupled model: docs/model.md (L1) says the
/// spectrum costs at most N = 8 times λ.
fn lyapunov(c: &mut Criterion) {
    const PERIODS: u64 = 400;
    let scenario = preset("paper-fig4").expect("preset");
    let system = coupled();
    let per_period = u64::from(scenario.run.steps_per_period);
    let steps = PERIODS * per_period;
    let mut group = c.benchmark_group("lyapunov");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(10);
    group.bench_function("largest", |b| {
        b.iter(|| {
            let mut run = Integration::new(system.clone(), &scenario.run, system.equilibrium, 0);
            run.begin_tangent(per_period);
            let _ = run.advance(steps, |_, _| {});
            black_box(run.end_tangent().map(|t| t.estimate()))
        });
    });
    group.bench_function("spectrum", |b| {
        b.iter(|| {
            let run = Integration::new(system.clone(), &scenario.run, system.equilibrium, 0);
            black_box(run.lyapunov_spectrum(PERIODS as usize, per_period, &|| false))
        });
    });
    group.finish();
}

/// The 0–1 test (docs/model.md (L2)) on paper-fig4's series against the run that makes it
/// (1200 mesh periods: its record and Lyapunov stretch), in the same run: the test should cost
/// under 5 % of the run.
fn zero_one(c: &mut Criterion) {
    let scenario = preset("paper-fig4").expect("preset");
    let mut staged = Staged::new(Session::new(&scenario).expect("session"));
    staged.drive(&Quiet);
    let series = staged.session().zero_one_series().to_vec();
    assert_eq!(series.len(), 1200);
    let mut group = c.benchmark_group("zero_one");
    group.sample_size(10);
    group.bench_function("run", |b| {
        b.iter(|| black_box(geardyn::simulation::run(&scenario, &Quiet).expect("run")));
    });
    group.bench_function("test", |b| {
        b.iter(|| black_box(zero_one_test(black_box(&series))));
    });
    group.finish();
}

criterion_group!(
    benches,
    rk4,
    speed_sweep,
    decimate,
    spectrum,
    record,
    lyapunov,
    zero_one
);
criterion_main!(benches);
