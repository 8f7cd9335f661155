//! The whole Lyapunov spectrum (Benettin, Galgani, Giorgilli and Strelcyn 1980; Shimada and
//! Nagashima 1979): docs/model.md §8, (L1).
//!
//! k tangent vectors are carried beside the state (the variational equations, as for the
//! largest exponent, [`super::lyapunov`]); at each renormalisation the matrix of them is
//! factored V = QR (nalgebra's Householder QR), ln|R_jj| accumulated for exponent j and V
//! replaced by Q. With the logs kept after the alignment transient, λ_j = Σ ln|R_jj| / t, each
//! with the block error of [`super::lyapunov`]; sorted largest first. Their sum is the
//! phase-space contraction rate, the Jacobian's trace for these models (Liouville), which
//! tests check. The Kaplan–Yorke dimension D = j + Σ_{i≤j} λ_i / |λ_{j+1}|, j the largest with
//! Σ_{i≤j} λ_i ≥ 0.

use nalgebra::DMatrix;
use serde::Serialize;

use super::lyapunov::{LyapunovSettings, summarise};
use crate::solver::rk4::{self, WithTangents};
use crate::solver::{Linearized, SolverError, check_bounded};

/// Every exponent with its error, and the Kaplan–Yorke dimension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LyapunovSpectrum {
    /// λ_1 ≥ λ_2 ≥ …, per unit of system time.
    pub exponents: Vec<f64>,
    /// Their block standard errors.
    pub errors: Vec<f64>,
    /// The Kaplan–Yorke (Lyapunov) dimension.
    pub kaplan_yorke_dimension: f64,
}

/// k orthonormal tangent vectors and the logs of their growth (the QR bookkeeping, the same
/// for a flow and for a map).
#[derive(Debug, Clone, PartialEq)]
pub struct Orthonormaliser {
    /// The tangents, one a column (dimension × k).
    pub tangents: DMatrix<f64>,
    /// Time between renormalisations.
    interval: f64,
    /// ln |R_jj| of each renormalisation, a row of k.
    logs: Vec<Vec<f64>>,
}

impl Orthonormaliser {
    /// `count` tangents of a `dimension`-dimensional system, renormalised every `interval`:
    /// the first columns of a generic orthonormal matrix (no coordinate direction favoured).
    #[must_use]
    pub fn new(dimension: usize, count: usize, interval: f64) -> Self {
        let generic = DMatrix::from_fn(dimension, count, |i, j| {
            ((1 + i) as f64 * 0.731 + (1 + j) as f64 * 1.377).sin() + if i == j { 2.0 } else { 0.0 }
        });
        Self {
            tangents: generic.qr().q(),
            interval,
            logs: Vec::new(),
        }
    }

    /// V = QR: records ln|R_jj| and keeps Q.
    pub fn renormalise(&mut self) {
        let qr = self.tangents.clone().qr();
        let r = qr.r();
        self.logs.push(
            (0..r.ncols())
                .map(|j| r[(j, j)].abs().max(f64::MIN_POSITIVE).ln())
                .collect(),
        );
        self.tangents = qr.q();
    }

    /// The spectrum over the renormalisations so far.
    #[must_use]
    pub fn spectrum(&self) -> LyapunovSpectrum {
        let k = self.tangents.ncols();
        let mut pairs: Vec<(f64, f64)> = (0..k)
            .map(|j| {
                let logs: Vec<f64> = self.logs.iter().map(|row| row[j]).collect();
                let e = summarise(&logs, self.interval, Vec::new());
                (e.exponent, e.error)
            })
            .collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let exponents: Vec<f64> = pairs.iter().map(|p| p.0).collect();
        LyapunovSpectrum {
            kaplan_yorke_dimension: kaplan_yorke(&exponents),
            errors: pairs.iter().map(|p| p.1).collect(),
            exponents,
        }
    }
}

/// D = j + Σ_{i≤j} λ_i / |λ_{j+1}| of exponents sorted largest first (their number when
/// every partial sum is ≥ 0, 0 when λ_1 < 0).
#[must_use]
pub fn kaplan_yorke(exponents: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (j, &lambda) in exponents.iter().enumerate() {
        if sum + lambda < 0.0 {
            return j as f64 + sum / lambda.abs();
        }
        sum += lambda;
    }
    exponents.len() as f64
}

/// All N exponents of `sys` from `(t0, y0)`, the variational equations integrated by RK4 as
/// for [`super::largest_lyapunov`] (the same step, renormalisations and error). `cancelled`
/// is polled at every renormalisation.
///
/// # Errors
/// [`SolverError::Diverged`] when the trajectory leaves the bound.
pub fn lyapunov_spectrum<const N: usize, S: Linearized<N> + ?Sized>(
    sys: &S,
    t0: f64,
    y0: [f64; N],
    settings: &LyapunovSettings,
    cancelled: &dyn Fn() -> bool,
) -> Result<LyapunovSpectrum, SolverError> {
    let h = settings.step;
    spectrum_along(t0, y0, settings, cancelled, |k, x| {
        let t = t0 + k as f64 * h;
        rk4::step(x, rk4::StepSize::new(h), |node, s, ds| {
            let at = t + node.fraction() * h;
            sys.rhs(at, &s.y, &mut ds.y);
            for j in 0..N {
                sys.tangent(at, &s.y, &s.v[j], &mut ds.v[j]);
            }
        });
    })
}

/// The spectrum of a trajectory from `(t0, y0)` whose state and N tangents `step(k, x)`
/// advances by step k (k = 0, 1, …, of `settings.step`): the renormalisations, the bound and
/// the cancellation of every caller, written once.
///
/// # Errors
/// [`SolverError::Diverged`] when the trajectory leaves the bound.
pub fn spectrum_along<const N: usize>(
    t0: f64,
    y0: [f64; N],
    settings: &LyapunovSettings,
    cancelled: &dyn Fn() -> bool,
    mut step: impl FnMut(u64, &mut WithTangents<N>),
) -> Result<LyapunovSpectrum, SolverError> {
    let h = settings.step;
    let mut frame = Orthonormaliser::new(N, N, h * settings.steps_per_renormalisation as f64);
    let rows = |m: &DMatrix<f64>| -> [[f64; N]; N] {
        std::array::from_fn(|j| std::array::from_fn(|i| m[(i, j)]))
    };
    let mut x = WithTangents {
        y: y0,
        v: rows(&frame.tangents),
    };
    let mut k = 0u64;
    for _ in 0..settings.renormalisations {
        if cancelled() {
            break;
        }
        for _ in 0..settings.steps_per_renormalisation {
            step(k, &mut x);
            k += 1;
        }
        check_bounded(t0 + k as f64 * h, &x.y, settings.bound)?;
        frame.tangents = DMatrix::from_fn(N, N, |i, j| x.v[j][i]);
        frame.renormalise();
        x.v = rows(&frame.tangents);
    }
    Ok(frame.spectrum())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Hénon map (a = 1.4, b = 0.3) through the same bookkeeping: its exponents 0.4192 and
    /// −1.6232 (Sprott, Chaos and Time-Series Analysis, 2003, table) to 1 %, their sum ln b
    /// (the map's constant Jacobian determinant −b) to 1e-12, and D = 1.258.
    #[test]
    fn the_henon_maps_exponents_are_the_published_ones() {
        let (a, b) = (1.4, 0.3);
        let (mut x, mut y) = (0.1, 0.1);
        for _ in 0..1000 {
            (x, y) = (1.0 - a * x * x + y, b * x);
        }
        let mut frame = Orthonormaliser::new(2, 2, 1.0);
        for _ in 0..200_000 {
            let jacobian = DMatrix::from_row_slice(2, 2, &[-2.0 * a * x, 1.0, b, 0.0]);
            frame.tangents = &jacobian * &frame.tangents;
            frame.renormalise();
            (x, y) = (1.0 - a * x * x + y, b * x);
        }
        let s = frame.spectrum();
        assert!((s.exponents[0] / 0.4192 - 1.0).abs() < 0.01, "{s:?}");
        assert!((s.exponents[1] / -1.6232 - 1.0).abs() < 0.01, "{s:?}");
        assert!(
            (s.exponents.iter().sum::<f64>() - b.ln()).abs() < 1e-12,
            "{s:?}"
        );
        assert!((s.kaplan_yorke_dimension - 1.258).abs() < 0.005, "{s:?}");
        assert!(s.errors.iter().all(|e| *e > 0.0 && *e < 0.01), "{s:?}");
    }

    /// D of a few spectra by hand.
    #[test]
    fn the_kaplan_yorke_dimension_by_hand() {
        assert_eq!(kaplan_yorke(&[-0.1, -1.0]), 0.0);
        assert_eq!(kaplan_yorke(&[0.0, -1.0]), 1.0);
        assert!((kaplan_yorke(&[0.9, 0.0, -14.5]) - (2.0 + 0.9 / 14.5)).abs() < 1e-15);
        assert_eq!(kaplan_yorke(&[0.5, 0.1]), 2.0);
    }
}
