//! Poincaré sections by stroboscopic sampling and the period of a periodic response.

crate::choice! {
    /// When to strobe a forced response.
    pub enum Strobe {
        /// Every mesh period of pair 1, 2π/Ω.
        Mesh = "mesh" / "mesh period",
        /// Every period of the whole excitation (both meshes): 8 mesh periods for ρ = 7/8.
        #[default]
        Common = "common" / "common period",
    }
}

/// Smallest `n ≤ max_period` such that every point equals the one `n` strobes later within
/// `tolerance` (max norm), or `None` (not periodic within the window). Needs at least
/// `2·n` points to call period `n`.
#[must_use]
pub fn detect_period(points: &[Vec<f64>], max_period: usize, tolerance: f64) -> Option<usize> {
    (1..=max_period)
        .take_while(|n| 2 * n <= points.len())
        .find(|&n| {
            points.windows(n + 1).all(|w| {
                w[0].iter()
                    .zip(&w[n])
                    .all(|(a, b)| (a - b).abs() <= tolerance)
            })
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn orbit(cycle: &[f64], len: usize) -> Vec<Vec<f64>> {
        (0..len)
            .map(|k| vec![cycle[k % cycle.len()], 1.0])
            .collect()
    }

    #[test]
    fn period1_orbit_gives_period_one() {
        assert_eq!(detect_period(&orbit(&[0.3], 20), 16, 1e-9), Some(1));
    }

    #[test]
    fn period3_orbit_gives_period_three() {
        assert_eq!(
            detect_period(&orbit(&[0.3, 0.5, 0.1], 30), 16, 1e-9),
            Some(3)
        );
    }

    #[test]
    fn aperiodic_sequence_has_no_period() {
        let points: Vec<Vec<f64>> = (0..64)
            .map(|k| vec![(k as f64 * 2f64.sqrt()).fract()])
            .collect();
        assert_eq!(detect_period(&points, 16, 1e-6), None);
    }

    #[test]
    fn too_few_points_cannot_show_a_period() {
        assert_eq!(detect_period(&orbit(&[0.3, 0.5, 0.1], 5), 16, 1e-9), None);
    }
}
