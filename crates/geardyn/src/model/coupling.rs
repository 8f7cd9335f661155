//! Shaft coupling ratio α by mode superposition (docs/model.md §4, paper eqs. 5–10), and the
//! influence coefficients between any two positions on a shaft that a gearbox's shafts are
//! built from (docs/model.md (M15)).
//!
//! A simply supported shaft of span L loaded at x = c_1 deflects at x as
//! `y(x) ∝ Σ_r sin(rπc_1/L) sin(rπx/L) / r⁴` (paper eq. 8). The ratio of the deflection at the
//! idle pair (x = a_2) to that at the loaded pair (x = c_1) is α; it is independent of time and of
//! the (low) excitation frequency.

/// Mode `mode`'s share of the deflection at `x` from a load at `c` on a span `span`:
/// sin(rπc/L)·sin(rπx/L)/r⁴ (paper eq. 8).
fn mode_term(span: f64, x: f64, c: f64, mode: u32) -> f64 {
    let r = f64::from(mode);
    let shape = |at: f64| (r * std::f64::consts::PI * at / span).sin();
    shape(c) * shape(x) / r.powi(4)
}

/// One term of the α series: `r`, its numerator and denominator contributions, and α so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesTerm {
    /// Mode number r.
    pub mode: u32,
    /// sin(rπc_1/L)·sin(rπa_2/L)/r⁴.
    pub cross: f64,
    /// sin²(rπc_1/L)/r⁴.
    pub direct: f64,
    /// α with modes 1..=r.
    pub partial_ratio: f64,
}

/// The α series term by term for `terms` modes (docs/model.md §4).
#[must_use]
pub fn alpha_series(
    span: f64,
    loaded_position: f64,
    other_position: f64,
    terms: u32,
) -> Vec<SeriesTerm> {
    let mut cross_sum = 0.0;
    let mut direct_sum = 0.0;
    (1..=terms)
        .map(|mode| {
            let cross = mode_term(span, other_position, loaded_position, mode);
            let direct = mode_term(span, loaded_position, loaded_position, mode);
            cross_sum += cross;
            direct_sum += direct;
            SeriesTerm {
                mode,
                cross,
                direct,
                partial_ratio: cross_sum / direct_sum,
            }
        })
        .collect()
}

/// α with `terms` modes (docs/model.md §4).
#[must_use]
pub fn alpha(span: f64, loaded_position: f64, other_position: f64, terms: u32) -> f64 {
    alpha_series(span, loaded_position, other_position, terms)
        .last()
        .map_or(f64::NAN, |t| t.partial_ratio)
}

/// The exact influence ratio of a simply supported beam (the series' limit R → ∞):
/// [`Shaft::influence`]`(x, c)` over `influence(c, c)`, exactly.
#[must_use]
pub fn beam_influence_ratio(span: f64, loaded_position: f64, other_position: f64) -> f64 {
    let shaft = Shaft {
        span,
        rigidity: 1.0,
    };
    shaft.influence(other_position, loaded_position, None)
        / shaft.influence(loaded_position, loaded_position, None)
}

/// A shaft on two simple supports (bearings) `span` m apart, of flexural rigidity `rigidity`
/// = E I (N m²), in bending (docs/model.md (M15)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shaft {
    /// Distance between the bearings, m.
    pub span: f64,
    /// Flexural rigidity E I, N m².
    pub rigidity: f64,
}

impl Shaft {
    /// The influence coefficient w(x, c) (m/N): the deflection at `x` (m from the first
    /// bearing) from a unit load at `c` (M15). `terms` modes of the series
    /// w = 2L³/(π⁴EI) Σ_{r≤R} sin(rπc/L) sin(rπx/L)/r⁴; `None` its limit, the closed form of an
    /// Euler–Bernoulli beam, w = x(L−c)(2Lc − c² − x²)/(6EIL) for x ≤ c and its mirror image
    /// for x > c (Roark's Formulas, Table 8.1, case 1e).
    #[must_use]
    pub fn influence(&self, x: f64, c: f64, terms: Option<u32>) -> f64 {
        let (l, ei) = (self.span, self.rigidity);
        match terms {
            Some(terms) => {
                let sum: f64 = (1..=terms).map(|r| mode_term(l, x, c, r)).sum();
                2.0 * l.powi(3) / (std::f64::consts::PI.powi(4) * ei) * sum
            }
            None => {
                let (near, far) = if x <= c { (x, c) } else { (c, x) };
                near * (l - far) * (2.0 * l * far - far * far - near * near) / (6.0 * ei * l)
            }
        }
    }

    /// The influence matrix W_ij = w(x_i, x_j) of gears at `positions` (m/N): symmetric
    /// (Maxwell–Betti), positive definite for distinct positions inside the span (M15).
    #[must_use]
    pub fn influence_matrix(
        &self,
        positions: &[f64],
        terms: Option<u32>,
    ) -> nalgebra::DMatrix<f64> {
        let n = positions.len();
        nalgebra::DMatrix::from_fn(n, n, |i, j| {
            self.influence(positions[i], positions[j], terms)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_terms_give_the_papers_074() {
        let a = alpha(0.200, 0.060, 0.14853, 4);
        assert!((a - 0.7400).abs() < 5e-5, "alpha = {a}");
    }

    #[test]
    fn series_converges_to_the_exact_beam_ratio() {
        let exact = beam_influence_ratio(0.200, 0.060, 0.14853);
        assert!((exact - 0.7386).abs() < 5e-5, "exact = {exact}");
        let many = alpha(0.200, 0.060, 0.14853, 2000);
        assert!(
            (many - exact).abs() < 1e-8,
            "series {many} vs exact {exact}"
        );
    }

    /// The series of (M15) converges to the closed form at every pair of positions: its
    /// error within the tail's bound 2L³/(π⁴EI)·1/(3R³) (|sin · sin| ≤ 1, Σ_{r>R} r⁻⁴ < 1/(3R³)),
    /// and on the diagonal (sin² ≥ 0, no cancelling) falling as R⁻³: doubling R divides it by 8.
    /// The matrix is symmetric and positive definite; a load at mid-span deflects it by
    /// L³/(48EI).
    #[test]
    fn influence_coefficients_converge_to_the_closed_form_beam() {
        let shaft = Shaft {
            span: 0.31,
            rigidity: 2.1e11 * std::f64::consts::PI * 0.035_f64.powi(4) / 64.0,
        };
        let mid = shaft.influence(0.155, 0.155, None);
        let textbook = 0.31_f64.powi(3) / (48.0 * shaft.rigidity);
        assert!((mid / textbook - 1.0).abs() < 1e-14, "{mid} vs {textbook}");
        let scale = 2.0 * 0.31_f64.powi(3) / (std::f64::consts::PI.powi(4) * shaft.rigidity);
        let positions = [0.02, 0.071, 0.13, 0.2, 0.29];
        for &x in &positions {
            for &c in &positions {
                let exact = shaft.influence(x, c, None);
                let error = |r: u32| (shaft.influence(x, c, Some(r)) - exact).abs();
                for r in [4, 16, 64, 256, 1024] {
                    let bound = scale / (3.0 * f64::from(r).powi(3));
                    assert!(
                        error(r) < bound,
                        "({x}, {c}), R = {r}: {} > {bound}",
                        error(r)
                    );
                }
                if x == c {
                    for r in [64, 128, 256] {
                        let order = (error(r) / error(2 * r)).log2();
                        assert!(
                            (order - 3.0).abs() < 0.1,
                            "({x}, {x}), R = {r}: order {order}"
                        );
                    }
                }
            }
        }
        let w = shaft.influence_matrix(&positions, None);
        assert!((&w - w.transpose()).amax() < 1e-15 * w.amax());
        assert!(w.clone().cholesky().is_some(), "positive definite");
    }

    #[test]
    fn ratio_is_one_at_the_loaded_point() {
        assert!((alpha(1.0, 0.3, 0.3, 7) - 1.0).abs() < 1e-15);
    }
}
