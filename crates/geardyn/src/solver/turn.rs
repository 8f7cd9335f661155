//! One turn in `n` equal parts: sin and cos of 2π·p/n for every integer `p`, the phases of a
//! periodic excitation on a grid of `n` points a period ([`super::rk4::Rk4Grid`]'s half
//! steps), shared by every speed and every harmonic on that grid.
//!
//! A harmonic's phase on the grid is an integer fraction of the turn, reduced exactly in
//! integers (p mod n), so no rounding of Ω·τ enters it; each value is computed in the first
//! octant and reflected, so the table has the circle's symmetries exactly: sin 0 = sin π = 0,
//! cos π = −1, sin(2π − x) = −sin x and cos(2π − x) = cos x bit for bit.

use std::f64::consts::{FRAC_1_SQRT_2, TAU};

/// sin and cos of 2π·p/n, p = 0 .. n.
#[derive(Debug, Clone, PartialEq)]
pub struct Turn {
    /// (sin, cos) of 2π·p/n at index p.
    sin_cos: Vec<(f64, f64)>,
}

impl Turn {
    /// The turn in `n` parts (`n` is clamped to at least 1).
    #[must_use]
    pub fn new(n: usize) -> Self {
        let n = n.max(1) as u64;
        // Each reduced point's sin and cos computed once (an eighth of the turn when 8 | n).
        let mut base: Vec<Option<(f64, f64)>> = vec![None; n as usize / 2 + 1];
        let mut sin_cos = |q: u64| *base[q as usize].get_or_insert_with(|| direct(q, n));
        Self {
            sin_cos: (0..n).map(|p| reduced(p, n, &mut sin_cos)).collect(),
        }
    }

    /// Number of parts.
    #[must_use]
    pub fn parts(&self) -> usize {
        self.sin_cos.len()
    }

    /// (sin, cos) of 2π·p/n, for any `p` (taken mod n; no division for p < n).
    #[inline]
    #[must_use]
    pub fn at(&self, p: u64) -> (f64, f64) {
        let n = self.sin_cos.len() as u64;
        self.sin_cos[(if p < n { p } else { p % n }) as usize]
    }
}

/// (sin, cos) of 2π·p/n for 0 ≤ p < n, by the reflections of the circle into its first octant
/// where `n` allows them exactly (a half turn needs `n` even, a quarter turn 4 | n, an octant
/// 8 | n), the reduced point's values from `base` (of a point q ≤ n/2).
fn reduced(p: u64, n: u64, base: &mut impl FnMut(u64) -> (f64, f64)) -> (f64, f64) {
    // 2π − x: sin changes sign.
    if 2 * p > n {
        let (s, c) = reduced(n - p, n, base);
        return (-s, c);
    }
    // π − x (p ≤ n/2 here): cos changes sign.
    if n.is_multiple_of(2) && 4 * p > n {
        let (s, c) = reduced(n / 2 - p, n, base);
        return (s, -c);
    }
    // π/2 − x (p ≤ n/4 here): sin and cos swap.
    if n.is_multiple_of(4) && 8 * p > n {
        let (s, c) = reduced(n / 4 - p, n, base);
        return (c, s);
    }
    base(p)
}

/// (sin, cos) of 2π·q/n at a reduced point q, exact at 0 and at the octant's bisector.
fn direct(q: u64, n: u64) -> (f64, f64) {
    if q == 0 {
        return (0.0, 1.0);
    }
    // The octant's bisector: sin = cos exactly.
    if 8 * q == n {
        return (FRAC_1_SQRT_2, FRAC_1_SQRT_2);
    }
    (TAU * q as f64 / n as f64).sin_cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_circles_symmetries_hold_bit_for_bit() {
        for n in [1, 2, 3, 4, 6, 7, 8, 12, 255, 256, 512, 1000] {
            let turn = Turn::new(n);
            for p in 0..n as u64 {
                let (s, c) = turn.at(p);
                let (ms, mc) = turn.at(n as u64 - p);
                assert_eq!((s, c), (-ms + 0.0, mc), "2π − x, n = {n}, p = {p}");
                if n % 2 == 0 {
                    let (hs, hc) = turn.at(n as u64 / 2 + p);
                    assert_eq!((hs, hc), (-s + 0.0, -c + 0.0), "π + x, n = {n}, p = {p}");
                }
                if n % 4 == 0 {
                    assert_eq!(turn.at(n as u64 / 4 + p), (c, -s + 0.0), "π/2 + x, n = {n}");
                }
            }
        }
    }

    #[test]
    fn its_values_are_sin_and_cos_and_exact_at_the_quarters() {
        let n = 512_u64;
        let turn = Turn::new(n as usize);
        for p in 0..3 * n {
            let x = TAU * (p % n) as f64 / n as f64;
            let (s, c) = turn.at(p);
            // The direct evaluation rounds 2πp/n (an ulp of 2π is 8.9e-16).
            assert!((s - x.sin()).abs() <= 1e-15, "sin at p = {p}");
            assert!((c - x.cos()).abs() <= 1e-15, "cos at p = {p}");
        }
        let quarters: Vec<_> = (0..4).map(|q| turn.at(q * n / 4)).collect();
        assert_eq!(quarters, [(0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0)]);
        // sin 2π/8 = cos 2π/8 exactly, where the direct evaluation differs by an ulp.
        let (s, c) = turn.at(n / 8);
        assert_eq!(s, c);
    }
}
