//! Largest Lyapunov exponent against published and exact values.

use geardyn::analysis::{LyapunovSettings, largest_lyapunov, lyapunov_spectrum};
use geardyn::model::{Coefficients, Model, Params, build};
use geardyn::solver::rk4_integrate;
use geardyn::solver::{Linearized, OdeSystem};
use nalgebra::DMatrix;

/// Lorenz (1963) with σ = 10, ρ = 28, β = 8/3.
struct Lorenz;
impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, y: &[f64; 3], dy: &mut [f64; 3]) {
        dy[0] = 10.0 * (y[1] - y[0]);
        dy[1] = y[0] * (28.0 - y[2]) - y[1];
        dy[2] = y[0] * y[1] - 8.0 / 3.0 * y[2];
    }
}
impl Linearized<3> for Lorenz {
    fn tangent(&self, _t: f64, y: &[f64; 3], v: &[f64; 3], dv: &mut [f64; 3]) {
        dv[0] = 10.0 * (v[1] - v[0]);
        dv[1] = (28.0 - y[2]) * v[0] - v[1] - y[0] * v[2];
        dv[2] = y[1] * v[0] + y[0] * v[1] - 8.0 / 3.0 * v[2];
    }
}

/// x'' + 2ζω x' + ω² x = 0: both exponents are −ζω when underdamped.
struct DampedOscillator {
    zeta: f64,
    omega: f64,
}
impl OdeSystem<2> for DampedOscillator {
    fn rhs(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        dy[0] = y[1];
        dy[1] = -2.0 * self.zeta * self.omega * y[1] - self.omega * self.omega * y[0];
    }
}
impl Linearized<2> for DampedOscillator {
    fn tangent(&self, t: f64, _y: &[f64; 2], v: &[f64; 2], dv: &mut [f64; 2]) {
        self.rhs(t, v, dv);
    }
}

fn settings(
    step: f64,
    steps_per_renormalisation: usize,
    renormalisations: usize,
) -> LyapunovSettings {
    LyapunovSettings {
        step,
        steps_per_renormalisation,
        renormalisations,
        bound: 1e9,
    }
}

#[test]
fn lorenz_exponent_is_0_906() {
    let mut y = [1.0, 1.0, 1.0];
    rk4_integrate(&Lorenz, 0.0, &mut y, 0.01, 10_000);
    let estimate =
        largest_lyapunov(&Lorenz, 0.0, y, &settings(0.01, 10, 30_000), &|| false).expect("bounded");
    assert!(
        (estimate.exponent - 0.9056).abs() < 0.02,
        "λ = {} ± {}",
        estimate.exponent,
        estimate.error
    );
    assert!(
        estimate.error < 0.02 && estimate.error > 0.0,
        "error estimate {}",
        estimate.error
    );
}

#[test]
fn damped_oscillator_exponent_is_minus_zeta_omega() {
    let sys = DampedOscillator {
        zeta: 0.1,
        omega: 2.0,
    };
    let estimate = largest_lyapunov(&sys, 0.0, [1.0, 0.0], &settings(0.005, 100, 2_000), &|| {
        false
    })
    .expect("bounded");
    assert!(
        (estimate.exponent + 0.2).abs() < 2e-3,
        "λ = {}",
        estimate.exponent
    );
}

#[test]
fn linear_gear_exponent_is_the_slowest_decay_rate() {
    let params = Params {
        coupled: false,
        backlash: 0.0,
        stiffness_amplitude: 0.0,
        mesh_damping: 1625.0,
        speed: Some(0.5),
        paper_speed: None,
        ..Params::default()
    };
    let Model::Single(sys) = build(&Coefficients::new(&params)) else {
        panic!("uncoupled elastic")
    };
    let jacobian = DMatrix::from_fn(6, 6, |i, j| {
        let mut v = [0.0; 6];
        v[j] = 1.0;
        let mut dv = [0.0; 6];
        sys.tangent(0.0, &sys.equilibrium, &v, &mut dv);
        dv[i]
    });
    let exact = jacobian
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let step = std::f64::consts::TAU / 0.5 / 256.0;
    let estimate = largest_lyapunov(
        &sys,
        0.0,
        sys.equilibrium,
        &settings(step, 256, 3_000),
        &|| false,
    )
    .expect("bounded");
    assert!(
        (estimate.exponent - exact).abs() < 0.02 * exact.abs(),
        "λ = {} vs exact {exact}",
        estimate.exponent
    );
}

#[test]
fn cancelling_stops_early_and_keeps_the_estimate_so_far() {
    let calls = std::cell::Cell::new(0);
    let cancel = || {
        calls.set(calls.get() + 1);
        calls.get() > 50
    };
    let estimate = largest_lyapunov(
        &Lorenz,
        0.0,
        [1.0, 1.0, 20.0],
        &settings(0.01, 10, 100_000),
        &cancel,
    )
    .expect("bounded");
    assert_eq!(estimate.convergence.len(), 50);
}

/// The whole spectrum of Lorenz through the engine's code: (0.9056, 0, −14.5723) (Sprott,
/// Chaos and Time-Series Analysis, 2003) to 1 % (the zero exponent within 1 % of λ_1), their
/// sum the constant trace −(σ + 1 + β) (Liouville), and the largest the largest_lyapunov one
/// within their errors.
#[test]
fn lorenz_spectrum_is_the_published_one() {
    let mut y = [1.0, 1.0, 1.0];
    rk4_integrate(&Lorenz, 0.0, &mut y, 0.01, 10_000);
    let run = settings(0.01, 10, 200_000);
    let s = lyapunov_spectrum(&Lorenz, 0.0, y, &run, &|| false).expect("bounded");
    let [l1, l2, l3] = [s.exponents[0], s.exponents[1], s.exponents[2]];
    assert!((l1 / 0.9056 - 1.0).abs() < 0.01, "{s:?}");
    assert!(l2.abs() < 0.01 * 0.9056, "{s:?}");
    assert!((l3 / -14.5723 - 1.0).abs() < 0.01, "{s:?}");
    let trace = -(10.0 + 1.0 + 8.0 / 3.0);
    assert!(((l1 + l2 + l3) / trace - 1.0).abs() < 1e-4, "{s:?}");
    assert!((s.kaplan_yorke_dimension - (2.0 + (l1 + l2) / l3.abs())).abs() < 1e-12);
    let largest = largest_lyapunov(&Lorenz, 0.0, y, &run, &|| false).expect("bounded");
    assert!(
        (largest.exponent - l1).abs() < 3.0 * (largest.error + s.errors[0]),
        "{largest:?} against {s:?}"
    );
}

/// Every preset with its whole spectrum: the exponents sum to the Jacobian's trace, the same
/// in and out of contact (docs/model.md (M4), (L1)), to 1e-4 relative at 4096 steps a mesh
/// period; the miss is RK4's and shrinks at least 16-fold (order 4) from 2048 steps; at the
/// preset's own settings the largest exponent is the run's λ within their errors.
#[test]
fn every_presets_spectrum_sums_to_the_trace_and_leads_with_lambda() {
    let miss = |name: &str, steps: u32| {
        let scenario = geardyn::scenario::preset(name)
            .and_then(|s| {
                s.with_assignments(&[
                    "lyapunov_spectrum=true",
                    &format!("steps_per_period={steps}"),
                    "transient_periods=20",
                    "record_periods=10",
                    "lyapunov_periods=100",
                ])
            })
            .expect("scenario");
        let report = geardyn::simulation::run(&scenario, &geardyn::simulation::Quiet).expect("run");
        let spectrum = report.lyapunov_spectrum.expect("asked for");
        let sum: f64 = spectrum.exponents.iter().sum();
        (sum / report.jacobian_trace - 1.0).abs()
    };
    for (name, _) in geardyn::scenario::PRESETS {
        let (coarse, fine) = (miss(name, 2048), miss(name, 4096));
        assert!(fine < 1e-4, "{name}: the sum misses the trace by {fine:e}");
        assert!(
            fine <= (coarse / 16.0).max(1e-9),
            "{name}: {coarse:e} at 2048 steps, {fine:e} at 4096"
        );

        let scenario = geardyn::scenario::preset(name)
            .and_then(|s| s.with_assignments(&["lyapunov_spectrum=true"]))
            .expect("scenario");
        let report = geardyn::simulation::run(&scenario, &geardyn::simulation::Quiet).expect("run");
        let lambda = report.lyapunov().expect("λ").clone();
        let spectrum = report.lyapunov_spectrum.as_ref().expect("asked for");
        let dimension = report.observables.len() - 3 * report.contact().len() - 1;
        assert_eq!(spectrum.exponents.len(), dimension, "{name}");
        assert!(
            (spectrum.exponents[0] - lambda.exponent).abs()
                < 3.0 * (lambda.error + spectrum.errors[0]),
            "{name}: λ = {lambda:?}, the spectrum's largest {spectrum:?}"
        );
    }
}
