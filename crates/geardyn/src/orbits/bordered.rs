//! The bordered test function of a nearly singular matrix (docs/model.md §10, M14): for
//! A = M − I (a fold) or A = M + I (a period doubling) and bordering vectors b, c,
//!
//!   [A  b] [w]   [0]
//!   [cᵀ 0] [g] = [1],
//!
//! g vanishes exactly where A is singular, smoothly and with a sign, while the bordered matrix
//! stays regular. With b and c the left and right singular vectors of A's smallest singular
//! value σ at a reference point, g = −σ there: g is scaled as that singular value is, not as
//! det A = ∏(μ_i ∓ 1) is (the product of every multiplier's distance from ±1).

use nalgebra::{DMatrix, DVector};

/// The bordering vectors of A at a reference point.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Border {
    /// The left singular vector of A's smallest singular value.
    b: DVector<f64>,
    /// The right singular vector.
    c: DVector<f64>,
}

impl Border {
    /// The border of `a` (square): its singular vectors of the smallest singular value.
    pub(super) fn of(a: &DMatrix<f64>) -> Option<Self> {
        let svd = a.clone().svd(true, true);
        let smallest = svd
            .singular_values
            .iter()
            .enumerate()
            .min_by(|p, q| p.1.total_cmp(q.1))
            .map(|(i, _)| i)?;
        Some(Self {
            b: svd.u?.column(smallest).into_owned(),
            c: svd.v_t?.row(smallest).transpose(),
        })
    }

    /// g of `a` (NaN where the bordered matrix is singular too).
    pub(super) fn test(&self, a: &DMatrix<f64>) -> f64 {
        let n = a.nrows();
        let mut bordered = DMatrix::zeros(n + 1, n + 1);
        bordered.view_mut((0, 0), (n, n)).copy_from(a);
        bordered.view_mut((0, n), (n, 1)).copy_from(&self.b);
        bordered
            .view_mut((n, 0), (1, n))
            .copy_from(&self.c.transpose());
        let mut rhs = DVector::zeros(n + 1);
        rhs[n] = 1.0;
        bordered.lu().solve(&rhs).map_or(f64::NAN, |s| s[n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// M = R diag(μ) R⁻¹ with a fixed non-orthogonal R: multipliers `mu`.
    fn monodromy(mu: &[f64]) -> DMatrix<f64> {
        let n = mu.len();
        let r = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                1.0
            } else {
                0.3 / (1 + i + j) as f64
            }
        });
        let inverse = r.clone().try_inverse().expect("regular");
        r * DMatrix::from_diagonal(&DVector::from_column_slice(mu)) * inverse
    }

    fn minus_identity(m: &DMatrix<f64>) -> DMatrix<f64> {
        m - DMatrix::identity(m.nrows(), m.nrows())
    }

    #[test]
    fn at_its_reference_g_is_minus_the_smallest_singular_value() {
        let a = minus_identity(&monodromy(&[0.97, 0.4, -0.2, 0.05]));
        let border = Border::of(&a).expect("a border");
        let smallest = a.clone().svd(false, false).singular_values.min();
        assert!((border.test(&a) + smallest).abs() < 1e-12 * smallest.max(1.0));
    }

    #[test]
    fn g_changes_sign_where_a_multiplier_crosses_one_and_only_there() {
        let border = Border::of(&minus_identity(&monodromy(&[0.98, 0.4, -0.2]))).expect("a border");
        let g = |mu: f64| border.test(&minus_identity(&monodromy(&[mu, 0.4, -0.2])));
        assert!(g(0.99) * g(1.01) < 0.0);
        assert!(g(1.0).abs() < 1e-12, "{}", g(1.0));
        assert!(g(0.95) * g(0.99) > 0.0 && g(1.01) * g(1.05) > 0.0);
        // Linear in the multiplier's distance from 1 near the crossing, not scaled by the others.
        let slope = (g(1.001) - g(0.999)) / 0.002;
        assert!(((g(0.999) - g(1.0)) / -0.001 - slope).abs() < 1e-3 * slope.abs());
    }
}
