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
//! over the renormalisations kept after an alignment transient ([`DISCARD_FRACTION`] of them).
//! The kept part is cut into [`BLOCKS`] equal blocks; the error estimate is the standard error of
//! the block exponents, `σ_b / sqrt(blocks)`. For a gear mesh the backlash Jacobian is piecewise
//! constant (0 in the gap, k(τ) in contact), so the tangent map is exact between kinks.

use crate::solver::rk4::{self, WithTangent};
use crate::solver::{Linearized, SolverError, check_bounded};

/// Fraction of the renormalisations discarded while the tangent aligns with the most
/// unstable direction.
pub const DISCARD_FRACTION: f64 = 0.2;

/// Blocks of the error estimate.
pub const BLOCKS: usize = 10;

/// Settings of [`largest_lyapunov`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovSettings {
    /// RK4 step (system time units).
    pub step: f64,
    /// Steps between renormalisations.
    pub steps_per_renormalisation: usize,
    /// Number of renormalisations in all.
    pub renormalisations: usize,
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

/// A tangent vector and the logarithms of its growth between renormalisations (Benettin's
/// bookkeeping, shared by [`largest_lyapunov`] and the runs that carry a tangent).
#[derive(Debug, Clone, PartialEq)]
pub struct Renormaliser<const N: usize> {
    /// The tangent vector (unit length after each renormalisation).
    pub tangent: [f64; N],
    /// Time between renormalisations.
    interval: f64,
    /// ln of each growth factor.
    logs: Vec<f64>,
}

impl<const N: usize> Renormaliser<N> {
    /// A fixed, generic unit tangent (not aligned with any coordinate), renormalised every
    /// `interval` units of time.
    #[must_use]
    pub fn new(interval: f64) -> Self {
        Self {
            tangent: initial_tangent(),
            interval,
            logs: Vec::new(),
        }
    }

    /// Renormalises the tangent and records ln of its growth since the last time.
    pub fn renormalise(&mut self) {
        let norm = self.tangent.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            // The tangent collapsed onto an invariant zero direction: restart it.
            self.tangent = initial_tangent();
            self.logs.push(f64::MIN_POSITIVE.ln());
        } else {
            self.tangent.iter_mut().for_each(|x| *x /= norm);
            self.logs.push(norm.ln());
        }
    }

    /// Renormalisations so far.
    #[must_use]
    pub fn count(&self) -> usize {
        self.logs.len()
    }

    /// λ and its block error over the renormalisations so far.
    #[must_use]
    pub fn estimate(&self) -> LyapunovEstimate {
        let mut total = 0.0;
        let convergence = self
            .logs
            .iter()
            .enumerate()
            .map(|(k, log)| {
                total += log;
                let time = (k + 1) as f64 * self.interval;
                (time, total / time)
            })
            .collect();
        summarise(&self.logs, self.interval, convergence)
    }
}

/// A fixed, generic initial tangent direction (not aligned with any coordinate).
fn initial_tangent<const N: usize>() -> [f64; N] {
    let v: [f64; N] =
        std::array::from_fn(|i| if i % 2 == 0 { 1.0 } else { -0.7 } / (1.0 + i as f64).sqrt());
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.map(|x| x / norm)
}

/// Largest Lyapunov exponent of `sys` from `(t0, y0)`, with the variational equations
/// integrated by RK4 (`rk4::step`). `cancelled` is polled at every renormalisation; a
/// cancelled run returns the estimate so far.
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
    let h = settings.step;
    let mut tangents = Renormaliser::new(h * settings.steps_per_renormalisation as f64);
    let mut x = WithTangent {
        y: y0,
        v: tangents.tangent,
    };
    let mut steps = 0u64;
    for _ in 0..settings.renormalisations {
        if cancelled() {
            break;
        }
        for _ in 0..settings.steps_per_renormalisation {
            let t = t0 + steps as f64 * h;
            rk4::step(&mut x, rk4::StepSize::new(h), |node, s, ds| {
                let at = t + node.fraction() * h;
                sys.rhs(at, &s.y, &mut ds.y);
                sys.tangent(at, &s.y, &s.v, &mut ds.v);
            });
            steps += 1;
        }
        check_bounded(t0 + steps as f64 * h, &x.y, settings.bound)?;
        tangents.tangent = x.v;
        tangents.renormalise();
        x.v = tangents.tangent;
    }
    Ok(tangents.estimate())
}

/// λ and its block error from the logs of the growth factors.
pub(super) fn summarise(
    logs: &[f64],
    interval: f64,
    convergence: Vec<(f64, f64)>,
) -> LyapunovEstimate {
    let skip = ((logs.len() as f64 * DISCARD_FRACTION) as usize).min(logs.len().saturating_sub(1));
    let kept = &logs[skip..];
    if kept.is_empty() {
        return LyapunovEstimate {
            convergence,
            ..LyapunovEstimate::default()
        };
    }
    let duration = kept.len() as f64 * interval;
    let exponent = kept.iter().sum::<f64>() / duration;
    let blocks = BLOCKS.clamp(2, kept.len().max(2));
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
