//! Largest Lyapunov exponent from the variational equations (Benettin et al. 1980).
//!
//! The state `y` and a tangent vector `v` are integrated together with classical RK4,
//! `y' = f(t, y)`, `v' = J(t, y)·v` ([`Linearized::tangent`]); every `m` steps `v` is renormalised
//! and `ln|v|` accumulated. With `t_k` the renormalisation times,
//!
//! ```text
//! λ = Σ_k ln|v(t_k)| / (t_K − t_0)
//! ```
//!
//! over the renormalisations kept after an alignment transient (`discard_fraction` of them).
//! The kept part is cut into `blocks` equal blocks; the error estimate is the standard error of
//! the block exponents, `σ_b / sqrt(blocks)`. For a gear mesh the backlash Jacobian is piecewise
//! constant (0 in the gap, k(τ) in contact), so the tangent map is exact between kinks.

use crate::solver::{Linearized, SolverError, check_bounded};

/// Settings of [`largest_lyapunov`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovSettings {
    /// RK4 step (system time units).
    pub step: f64,
    /// Steps between renormalisations.
    pub steps_per_renormalisation: usize,
    /// Number of renormalisations in all.
    pub renormalisations: usize,
    /// Fraction of the renormalisations discarded while `v` aligns (default 0.2).
    pub discard_fraction: f64,
    /// Blocks for the error estimate (default 10).
    pub blocks: usize,
    /// Divergence bound on `|y|₁`.
    pub bound: f64,
}

/// The estimate and how it converged.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LyapunovEstimate {
    /// λ, per unit of system time.
    pub exponent: f64,
    /// Standard error of λ from the block exponents.
    pub error: f64,
    /// Time span the estimate averages over.
    pub duration: f64,
    /// Running estimate after each renormalisation: (time since start, λ so far).
    pub convergence: Vec<(f64, f64)>,
}

/// RK4 step of the state and its tangent together.
fn rk4_with_tangent<const N: usize, S: Linearized<N> + ?Sized>(
    sys: &S,
    t: f64,
    y: &mut [f64; N],
    v: &mut [f64; N],
    h: f64,
) {
    let eval = |t: f64, y: &[f64; N], v: &[f64; N]| {
        let (mut dy, mut dv) = ([0.0; N], [0.0; N]);
        sys.rhs(t, y, &mut dy);
        sys.tangent(t, y, v, &mut dv);
        (dy, dv)
    };
    let shift = |x: &[f64; N], c: f64, k: &[f64; N]| -> [f64; N] {
        std::array::from_fn(|i| x[i] + c * k[i])
    };
    let (k1, l1) = eval(t, y, v);
    let (k2, l2) = eval(
        t + 0.5 * h,
        &shift(y, 0.5 * h, &k1),
        &shift(v, 0.5 * h, &l1),
    );
    let (k3, l3) = eval(
        t + 0.5 * h,
        &shift(y, 0.5 * h, &k2),
        &shift(v, 0.5 * h, &l2),
    );
    let (k4, l4) = eval(t + h, &shift(y, h, &k3), &shift(v, h, &l3));
    for i in 0..N {
        y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        v[i] += h / 6.0 * (l1[i] + 2.0 * (l2[i] + l3[i]) + l4[i]);
    }
}

/// A fixed, generic initial tangent direction (not aligned with any coordinate).
fn initial_tangent<const N: usize>() -> [f64; N] {
    let v: [f64; N] =
        std::array::from_fn(|i| if i % 2 == 0 { 1.0 } else { -0.7 } / (1.0 + i as f64).sqrt());
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.map(|x| x / norm)
}

/// Largest Lyapunov exponent of `sys` from `(t0, y0)`. `cancelled` is polled at every
/// renormalisation; a cancelled run returns the estimate so far.
///
/// # Errors
/// [`SolverError::Diverged`] when the trajectory leaves the bound.
pub fn largest_lyapunov<const N: usize, S: Linearized<N> + ?Sized>(
    sys: &S,
    t0: f64,
    y0: [f64; N],
    settings: &LyapunovSettings,
    cancelled: &dyn Fn() -> bool,
) -> Result<LyapunovEstimate, SolverError> {
    let (mut y, mut v) = (y0, initial_tangent::<N>());
    let h = settings.step;
    let interval = h * settings.steps_per_renormalisation as f64;
    let mut logs = Vec::with_capacity(settings.renormalisations);
    let mut convergence = Vec::with_capacity(settings.renormalisations);
    let mut total = 0.0;
    let mut step = 0u64;
    for k in 0..settings.renormalisations {
        if cancelled() {
            break;
        }
        for _ in 0..settings.steps_per_renormalisation {
            rk4_with_tangent(sys, t0 + step as f64 * h, &mut y, &mut v, h);
            step += 1;
        }
        check_bounded(t0 + step as f64 * h, &y, settings.bound)?;
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            // The tangent collapsed onto an invariant zero direction: restart it.
            v = initial_tangent::<N>();
            logs.push(f64::MIN_POSITIVE.ln());
        } else {
            v.iter_mut().for_each(|x| *x /= norm);
            logs.push(norm.ln());
        }
        total += logs[k];
        convergence.push((
            (k + 1) as f64 * interval,
            total / ((k + 1) as f64 * interval),
        ));
    }
    Ok(summarise(&logs, interval, settings, convergence))
}

/// λ and its block error from the logs of the growth factors.
fn summarise(
    logs: &[f64],
    interval: f64,
    settings: &LyapunovSettings,
    convergence: Vec<(f64, f64)>,
) -> LyapunovEstimate {
    let skip = ((logs.len() as f64 * settings.discard_fraction) as usize)
        .min(logs.len().saturating_sub(1));
    let kept = &logs[skip..];
    if kept.is_empty() {
        return LyapunovEstimate {
            convergence,
            ..LyapunovEstimate::default()
        };
    }
    let duration = kept.len() as f64 * interval;
    let exponent = kept.iter().sum::<f64>() / duration;
    let blocks = settings.blocks.clamp(2, kept.len().max(2));
    let block_len = kept.len() / blocks;
    let error = if block_len == 0 {
        f64::INFINITY
    } else {
        let block: Vec<f64> = kept
            .chunks_exact(block_len)
            .take(blocks)
            .map(|c| c.iter().sum::<f64>() / (c.len() as f64 * interval))
            .collect();
        let mean = block.iter().sum::<f64>() / block.len() as f64;
        let variance =
            block.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (block.len() - 1) as f64;
        (variance / block.len() as f64).sqrt()
    };
    LyapunovEstimate {
        exponent,
        error,
        duration,
        convergence,
    }
}
