//! Shaft coupling ratio α by mode superposition (docs/model.md §4, paper eqs. 5–10).
//!
//! A simply supported shaft of span L loaded at x = c_1 deflects at x as
//! `y(x) ∝ Σ_r sin(rπc_1/L) sin(rπx/L) / r⁴` (paper eq. 8). The ratio of the deflection at the
//! idle pair (x = a_2) to that at the loaded pair (x = c_1) is α; it is independent of time and of
//! the (low) excitation frequency.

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
            let r = f64::from(mode);
            let shape = |x: f64| (r * std::f64::consts::PI * x / span).sin();
            let cross = shape(loaded_position) * shape(other_position) / r.powi(4);
            let direct = shape(loaded_position).powi(2) / r.powi(4);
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

/// The exact influence ratio of a simply supported beam (the series' limit R → ∞): the
/// deflection at `x` from a point load at `c` is ∝ `x(L−c)(2Lc − c² − x²)` for `x ≤ c` and the
/// mirror image for `x > c` (Euler–Bernoulli beam, e.g. Roark's Formulas, Table 8.1, case 1e).
#[must_use]
pub fn beam_influence_ratio(span: f64, loaded_position: f64, other_position: f64) -> f64 {
    let deflection = |x: f64, c: f64| {
        if x <= c {
            x * (span - c) * (2.0 * span * c - c * c - x * x)
        } else {
            c * (span - x) * (2.0 * span * x - x * x - c * c)
        }
    };
    deflection(other_position, loaded_position) / deflection(loaded_position, loaded_position)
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

    #[test]
    fn ratio_is_one_at_the_loaded_point() {
        assert!((alpha(1.0, 0.3, 0.3, 7) - 1.0).abs() < 1e-15);
    }
}
