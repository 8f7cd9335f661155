//! The input of `benches/c/coupled_sweep.c`, the hand-written C baseline (`benches/c.sh`):
//! the coupled Lagrange model with elastic supports (paper-fig4) at `STEPS` evenly spaced
//! paper speeds from `FROM` to `TO`, each value's coefficients on one line (docs/model.md §3).
//!
//!   cargo run --release -p geardyn --example c_sweep_input -- [FROM TO STEPS]   (default 0.5 8 400)
//!
//! Line 1: grid steps an excitation period, transient steps, record steps (the stages
//! `geardyn sweep` runs). Then a line a value: the value, the step h, the supports s_j (y1p,
//! y1g), the force map B (4 × 2, row by row), δ2's coefficients of y1p and y1g, the loads
//! (z1, z2), the mesh dampings and half backlashes, each mesh's κ, κε_1, ẽ_1 and Ω, and the static
//! equilibrium.

use geardyn::model::{Coefficients, Model, build};
use geardyn::scenario::{Key, preset};
use geardyn::simulation::grid_steps;

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("FROM TO STEPS are numbers"))
        .collect();
    let (from, to, steps) = match args[..] {
        [from, to, steps] => (from, to, steps as usize),
        _ => (0.5, 8.0, 400),
    };
    let base = preset("paper-fig4").expect("the preset");
    let run = &base.run;
    let per_period = u64::from(run.steps_per_period);
    for k in 0..steps {
        let value = from + (to - from) * k as f64 / (steps - 1).max(1) as f64;
        let scenario = base.with_value(Key::PAPER_SPEED, value).expect("a speed");
        let Model::Coupled(sys) = build(&Coefficients::new(&scenario.params)) else {
            unreachable!("paper-fig4 is the coupled elastic model")
        };
        let grid = grid_steps(&sys, run);
        if k == 0 {
            let [transient, record] =
                [run.transient_periods, run.record_periods].map(|p| per_period * u64::from(p));
            println!("{grid} {transient} {record}");
        }
        let mut line = vec![value, sys.excitation_period / grid as f64];
        line.extend([sys.support[0], sys.support[1]]);
        line.extend(sys.force_map.iter().flat_map(|row| [row[0], row[1]]));
        line.extend([
            sys.gap_map[1][0],
            sys.gap_map[1][1],
            sys.load[2],
            sys.load[3],
        ]);
        line.extend(sys.meshes.iter().map(|m| m.damping));
        line.extend(sys.meshes.iter().map(|m| m.backlash));
        for m in &sys.meshes {
            assert!(m.harmonics() <= 1, "the C baseline has one harmonic");
            let first = m.harmonic(1);
            line.extend([m.stiffness, first.stiffness, first.error, m.frequency]);
        }
        line.extend(sys.equilibrium);
        let words: Vec<String> = line.iter().map(|v| format!("{v:e}")).collect();
        println!("{}", words.join(" "));
    }
}
