//! The 0–1 test for chaos (Gottwald and Melbourne, Proc. R. Soc. A 460, 603, 2004), by the
//! correlation method with the median over frequencies (Gottwald and Melbourne, SIAM J. Appl.
//! Dyn. Syst. 8, 129, 2009): docs/model.md (L2). It needs no tangent dynamics, only a scalar
//! series: K near 0 for a regular (periodic or quasi-periodic) response, near 1 for a chaotic
//! one.
//!
//! For a series φ_j, j = 1 … N, and a frequency c: the translation variables
//! p_c(n) = Σ_{j≤n} φ_j cos jc, q_c(n) = Σ_{j≤n} φ_j sin jc; their mean square displacement
//! M_c(n) = mean_j [(p_c(j+n) − p_c(j))² + (q_c(j+n) − q_c(j))²] for n ≤ n_cut = N/10; the
//! modified D_c(n) = M_c(n) − (Eφ)² (1 − cos nc)/(1 − cos c); K_c the correlation of D_c(n)
//! with n; K the median of K_c over [`FREQUENCIES`] frequencies in (π/5, 4π/5), the
//! frequencies on rayon's threads (each its own FFT plans).

use std::sync::Arc;

use rayon::prelude::*;
use rustfft::{Fft, FftPlanner, num_complex::Complex};
use serde::Serialize;

/// How many frequencies c the median is taken over (Gottwald and Melbourne 2009: 100).
pub const FREQUENCIES: usize = 100;

/// Fewest samples the test is run on.
pub const MIN_SAMPLES: usize = 100;

/// Most samples it takes (the last ones): the cost grows as N², and 2000 samples decide.
pub const MAX_SAMPLES: usize = 2000;

/// The 0–1 test's result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ZeroOne {
    /// K, the median of K_c: near 0 regular, near 1 chaotic.
    pub k: f64,
    /// Samples of the series it used.
    pub samples: usize,
}

impl ZeroOne {
    /// Whether K says chaotic (K > 1/2).
    #[must_use]
    pub fn chaotic(&self) -> bool {
        self.k > 0.5
    }
}

/// The frequencies c_k = π/5 + (3π/5)·frac(k g), g = (√5 − 1)/2, k = 1 … [`FREQUENCIES`]: the
/// golden-ratio sequence spreads them over (π/5, 4π/5) as evenly as random draws would, the
/// same every run (a result is reproducible).
#[must_use]
pub fn frequencies() -> Vec<f64> {
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    (1..=FREQUENCIES)
        .map(|k| {
            let u = (k as f64 * golden).fract();
            std::f64::consts::PI * (0.2 + 0.6 * u)
        })
        .collect()
}

/// The 0–1 test of `series` (its last `MAX_SAMPLES`, 2000); `None` with fewer than
/// `MIN_SAMPLES` (100) or a non-finite value.
#[must_use]
pub fn zero_one_test(series: &[f64]) -> Option<ZeroOne> {
    let phi = &series[series.len().saturating_sub(MAX_SAMPLES)..];
    if phi.len() < MIN_SAMPLES || phi.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let mut k: Vec<f64> = frequencies()
        .into_par_iter()
        .map_init(
            || Displacement::new(phi.len()),
            |displacement, c| correlation_k(phi, c, displacement),
        )
        .collect();
    k.sort_by(f64::total_cmp);
    let m = k.len() / 2;
    Some(ZeroOne {
        k: if k.len().is_multiple_of(2) {
            0.5 * (k[m - 1] + k[m])
        } else {
            k[m]
        },
        samples: phi.len(),
    })
}

/// K_c of `phi` at frequency `c`: the correlation of D_c(n) with n, n = 1 … N/10.
fn correlation_k(phi: &[f64], c: f64, displacement: &mut Displacement) -> f64 {
    let n_total = phi.len();
    let mut z = Vec::with_capacity(n_total);
    let (mut p, mut q) = (0.0, 0.0);
    // cos jc and sin jc by rotation, exact again every ANCHOR steps (round-off stays ~1e-14).
    const ANCHOR: usize = 64;
    let (step_sin, step_cos) = c.sin_cos();
    let (mut sin, mut cos) = (0.0, 1.0);
    for (j, x) in phi.iter().enumerate() {
        (sin, cos) = if (j + 1) % ANCHOR == 0 {
            ((j + 1) as f64 * c).sin_cos()
        } else {
            (
                sin * step_cos + cos * step_sin,
                cos * step_cos - sin * step_sin,
            )
        };
        p += x * cos;
        q += x * sin;
        z.push(Complex::new(p, q));
    }
    let mean = phi.iter().sum::<f64>() / n_total as f64;
    let n_cut = n_total / 10;
    let m = displacement.mean_square(&z, n_cut);
    let d: Vec<f64> = (1..=n_cut)
        .map(|n| m[n - 1] - mean * mean * (1.0 - (n as f64 * c).cos()) / (1.0 - c.cos()))
        .collect();
    let xi: Vec<f64> = (1..=n_cut).map(|n| n as f64).collect();
    pearson(&xi, &d)
}

/// The mean square displacement of z = p + iq at lags 1 … n_cut, all lags at once:
/// Σ_{j<N−n} |z_{j+n} − z_j|² = Σ_{j≥n} |z_j|² + Σ_{j<N−n} |z_j|² − 2 Re r(n), the sums of |z|²
/// from prefix sums and the autocorrelation r(n) = Σ_j conj(z_j) z_{j+n} by FFT (rustfft,
/// zero-padded past N + n_cut so no lag wraps): O(N log N) where lag by lag is O(N²/10).
struct Displacement {
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    buffer: Vec<Complex<f64>>,
}

impl Displacement {
    /// For series of `len` samples (lags up to len/10).
    fn new(len: usize) -> Self {
        let padded = smooth_at_least(len + len / 10 + 1);
        let mut planner = FftPlanner::new();
        Self {
            forward: planner.plan_fft_forward(padded),
            inverse: planner.plan_fft_inverse(padded),
            buffer: vec![Complex::default(); padded],
        }
    }

    /// M(n), n = 1 … `n_cut`.
    fn mean_square(&mut self, z: &[Complex<f64>], n_cut: usize) -> Vec<f64> {
        let (len, padded) = (z.len(), self.buffer.len());
        // Displacements do not see a shift of z: taking out its mean keeps the sums small.
        let centre = z.iter().sum::<Complex<f64>>() / len as f64;
        let mut prefix = Vec::with_capacity(len + 1);
        prefix.push(0.0);
        for (b, w) in self.buffer.iter_mut().zip(z) {
            *b = w - centre;
            prefix.push(prefix[prefix.len() - 1] + b.norm_sqr());
        }
        self.buffer[len..].fill(Complex::default());
        self.forward.process(&mut self.buffer);
        for b in &mut self.buffer {
            *b = Complex::new(b.norm_sqr(), 0.0);
        }
        self.inverse.process(&mut self.buffer);
        (1..=n_cut)
            .map(|n| {
                let r = self.buffer[n].re / padded as f64;
                (prefix[len] - prefix[n] + prefix[len - n] - 2.0 * r) / (len - n) as f64
            })
            .collect()
    }
}

/// The least n ≥ `target` with no prime factor above 5: FFT sizes rustfft does fast, a third
/// less than the next power of two on average.
fn smooth_at_least(target: usize) -> usize {
    (target.max(1)..)
        .find(|&n| {
            let mut m = n;
            for p in [2, 3, 5] {
                while m % p == 0 {
                    m /= p;
                }
            }
            m == 1
        })
        .unwrap_or(target)
}

/// The correlation coefficient of `x` and `y` (0 when either is constant).
fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx == 0.0 || syy == 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn logistic(r: f64, n: usize) -> Vec<f64> {
        let mut x = 0.3;
        for _ in 0..1000 {
            x = r * x * (1.0 - x);
        }
        (0..n)
            .map(|_| {
                x = r * x * (1.0 - x);
                x
            })
            .collect()
    }

    /// The logistic map of Gottwald and Melbourne's examples: chaotic at r = 3.97 (K ≈ 1),
    /// periodic at r = 3.55 (period 8, K ≈ 0); a quasi-periodic series of two incommensurate
    /// frequencies reads regular; too short a series is no test.
    #[test]
    fn chaos_reads_one_and_regular_motion_zero() {
        let chaotic = zero_one_test(&logistic(3.97, 2000)).expect("long enough");
        assert!(chaotic.k > 0.95 && chaotic.chaotic(), "{chaotic:?}");
        let periodic = zero_one_test(&logistic(3.55, 2000)).expect("long enough");
        assert!(
            periodic.k.abs() < 0.1 && !periodic.chaotic(),
            "{periodic:?}"
        );
        let two = 2f64.sqrt();
        let quasi: Vec<f64> = (0..2000)
            .map(|j| (j as f64).sin() + 0.5 * (two * j as f64).cos())
            .collect();
        let quasi = zero_one_test(&quasi).expect("long enough");
        assert!(quasi.k.abs() < 0.1, "{quasi:?}");
        assert_eq!(zero_one_test(&logistic(3.97, MIN_SAMPLES - 1)), None);
        assert_eq!(zero_one_test(&[f64::NAN; 200]), None);
        let long = zero_one_test(&logistic(3.97, 5000)).expect("long enough");
        assert_eq!(long.samples, MAX_SAMPLES);
    }

    /// The FFT's mean square displacement is the lag-by-lag sum's, to the round-off of the
    /// sums of |z|² it subtracts (a drifting z, the hard case: ~1e-16 of Σ|z|² / M).
    #[test]
    fn the_displacement_by_fft_is_the_direct_sum() {
        let phi = logistic(3.97, 1234);
        let z: Vec<Complex<f64>> = phi
            .iter()
            .scan(Complex::default(), |s, x| {
                *s += Complex::new(*x, 0.3 * x * x);
                Some(*s)
            })
            .collect();
        let m = Displacement::new(z.len()).mean_square(&z, 123);
        for n in [1, 2, 60, 123] {
            let direct = (0..z.len() - n)
                .map(|j| (z[j + n] - z[j]).norm_sqr())
                .sum::<f64>()
                / (z.len() - n) as f64;
            assert!(
                (m[n - 1] / direct - 1.0).abs() < 1e-9,
                "lag {n}: {} vs {direct}",
                m[n - 1]
            );
        }
    }

    /// FFT sizes: 5-smooth, the least at or above the target.
    #[test]
    fn fft_sizes_are_the_least_smooth_numbers() {
        assert_eq!(smooth_at_least(1321), 1350);
        assert_eq!(smooth_at_least(1024), 1024);
        assert_eq!(smooth_at_least(7), 8);
        assert_eq!(smooth_at_least(121), 125);
    }

    /// The frequencies lie in (π/5, 4π/5), all different.
    #[test]
    fn the_frequencies_fill_the_open_interval() {
        let c = frequencies();
        assert_eq!(c.len(), FREQUENCIES);
        let pi = std::f64::consts::PI;
        assert!(c.iter().all(|c| *c > pi / 5.0 && *c < 0.8 * pi));
        let mut sorted = c.clone();
        sorted.sort_by(f64::total_cmp);
        assert!(sorted.windows(2).all(|w| w[1] - w[0] > 1e-3));
    }
}
