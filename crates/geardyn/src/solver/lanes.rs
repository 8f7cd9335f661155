//! Numbers the equations are written over: `f64` for one system, [`Lanes`] for `L` systems
//! side by side, one per SIMD lane. The arithmetic of a lane is that of `f64`, operation for
//! operation (no fused multiply-add, no reassociation), so a lane gives exactly what the
//! scalar path gives for the same member.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A number the equations can be written over.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// The value `v` (in every lane).
    fn splat(v: f64) -> Self;
    /// Lane `k`'s value (an `f64` is its only lane).
    fn lane(self, k: usize) -> f64;
    /// `self` held to `[low, high]` (`low ≤ high`): `high` above it, `low` below it.
    fn clamp_to(self, low: Self, high: Self) -> Self;
    /// 1 where `self > other`, 0 elsewhere (a count's increment).
    fn one_if_greater(self, other: Self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// The smaller of the two: `other` where it is below `self`, else `self`: x86's `minpd`,
    /// one instruction a lane register, where `f64::min` adds two to check for NaN (with the
    /// record window's sixteen a step, a tallied ensemble step cost 1.47 × a plain one in a
    /// sweep's profile, 1.35 × with this). A NaN `other` leaves `self`, as in `f64::min`;
    /// the tally, the one user, never sees one (a member stops before its state is
    /// tallied).
    fn min(self, other: Self) -> Self;
    /// The larger of the two: `other` where it is above `self`, else `self` (as [`Self::min`]).
    fn max(self, other: Self) -> Self;
    /// RK4's combination `y += h/6·((k1 + 2·(k2 + k3)) + k4)` of a state, given h/6: the
    /// same operations in the same order for every number type, in the loop form that
    /// compiles best for it.
    fn rk4_combine<const N: usize>(y: &mut [Self; N], sixth: Self, k: [&[Self; N]; 4]);
}

impl Real for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }

    #[inline(always)]
    fn lane(self, _k: usize) -> f64 {
        self
    }

    /// With branches: one train's contact changes over a few of a mesh period's hundreds of
    /// steps, so the predictor takes them, and the value is ready a subtraction after `self`
    /// (two dependent selects cost the scalar RK4 8 %). The same value as [`Lanes`]' selects.
    #[inline(always)]
    fn clamp_to(self, low: Self, high: Self) -> Self {
        if self > high {
            high
        } else if self < low {
            low
        } else {
            self
        }
    }

    #[inline(always)]
    fn one_if_greater(self, other: Self) -> Self {
        if self > other { 1.0 } else { 0.0 }
    }

    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        if other < self { other } else { self }
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        if other > self { other } else { self }
    }

    /// One loop of the whole expression (12 % faster than [`Lanes`]' form for one system).
    #[inline(always)]
    fn rk4_combine<const N: usize>(y: &mut [Self; N], sixth: Self, k: [&[Self; N]; 4]) {
        for i in 0..N {
            y[i] += sixth * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]);
        }
    }
}

/// `L` numbers, one per SIMD lane, operated on lane by lane. Aligned to 32 bytes, an AVX2
/// register: four lanes are then 32 bytes, not padded to 64 (an ensemble's half batch runs
/// 1.17 × as fast on AVX2 with its excitation table half the size); arrays of eight-lane
/// values that must not straddle cache lines align themselves.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// The lanes of `f(k)`.
    #[inline(always)]
    #[must_use]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(std::array::from_fn(f))
    }

    /// `f` lane by lane: a plain loop over the lanes, which LLVM turns into vector
    /// instructions of the enabled width.
    #[inline(always)]
    fn map2(mut self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        for k in 0..L {
            self.0[k] = f(self.0[k], other.0[k]);
        }
        self
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt, $assign:ident, $assign_method:ident) => {
        impl<const L: usize> $trait for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.map2(other, #[inline(always)] |a, b| a $op b)
            }
        }
        impl<const L: usize> $assign for Lanes<L> {
            #[inline(always)]
            fn $assign_method(&mut self, other: Self) {
                *self = *self $op other;
            }
        }
    };
}

lane_op!(Add, add, +, AddAssign, add_assign);
lane_op!(Sub, sub, -, SubAssign, sub_assign);

impl<const L: usize> Mul for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, other: Self) -> Self {
        self.map2(
            other,
            #[inline(always)]
            |a, b| a * b,
        )
    }
}

impl<const L: usize> Div for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, other: Self) -> Self {
        self.map2(
            other,
            #[inline(always)]
            |a, b| a / b,
        )
    }
}

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(mut self) -> Self {
        for v in &mut self.0 {
            *v = -*v;
        }
        self
    }
}

impl<const L: usize> Real for Lanes<L> {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self([v; L])
    }

    #[inline(always)]
    fn lane(self, k: usize) -> f64 {
        self.0[k]
    }

    /// Branch-free, lane by lane: `low` where the lane is not above it, then `high` where
    /// that is not below it: comparisons and selects, which vectorise. For finite values the
    /// same as `f64`'s branches.
    #[inline(always)]
    fn clamp_to(mut self, low: Self, high: Self) -> Self {
        for k in 0..L {
            let above = if self.0[k] > low.0[k] {
                self.0[k]
            } else {
                low.0[k]
            };
            self.0[k] = if above < high.0[k] { above } else { high.0[k] };
        }
        self
    }

    #[inline(always)]
    fn one_if_greater(self, other: Self) -> Self {
        self.map2(other, f64::one_if_greater)
    }

    #[inline(always)]
    fn abs(mut self) -> Self {
        for v in &mut self.0 {
            *v = v.abs();
        }
        self
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.map2(other, <f64 as Real>::min)
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.map2(other, <f64 as Real>::max)
    }

    /// In loops of one or two operations, which LLVM unrolls whole: one loop of the whole
    /// expression (f64's form) was vectorised across the state's components instead of
    /// across the lanes, with gathers and scatters, and took most of the ensemble's time.
    #[inline(always)]
    fn rk4_combine<const N: usize>(y: &mut [Self; N], sixth: Self, k: [&[Self; N]; 4]) {
        let two = Self::splat(2.0);
        let mut sum = [Self::splat(0.0); N];
        for i in 0..N {
            sum[i] = k[1][i] + k[2][i];
        }
        for i in 0..N {
            sum[i] = k[0][i] + two * sum[i];
        }
        for i in 0..N {
            sum[i] = sixth * (sum[i] + k[3][i]);
        }
        for i in 0..N {
            y[i] += sum[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f_b as the paper states it (eq. 4), piece by piece.
    fn piecewise(x: f64, b: f64) -> f64 {
        if x > b {
            x - b
        } else if x < -b {
            x + b
        } else {
            0.0
        }
    }

    #[test]
    fn the_backlash_law_in_lanes_and_in_f64_is_the_papers_piecewise_law() {
        let xs = [
            -7.5, -5.0, -4.999, -0.0, 0.0, 1e-300, 2.5, 5.0, 5.000_001, 1e6,
        ];
        for b in [0.0, 1e-9, 5.0] {
            let lanes = crate::model::backlash(Lanes::<10>(xs), Lanes::splat(b));
            for (x, got) in xs.iter().zip(lanes.0) {
                let want = piecewise(*x, b);
                assert_eq!(got, want, "x = {x}, b = {b}");
                let scalar = crate::model::backlash(*x, b);
                // Bit for bit but for the sign of an exact zero.
                assert!(got.to_bits() == scalar.to_bits() || got == 0.0 && scalar == 0.0);
                assert_eq!(
                    got.is_sign_negative() && got != 0.0,
                    want.is_sign_negative() && want != 0.0
                );
            }
        }
    }

    #[test]
    fn a_count_goes_up_by_one_where_the_value_is_greater() {
        let x = Lanes([1.0, 2.0, 3.0, f64::NAN]);
        assert_eq!(x.one_if_greater(Lanes::splat(2.0)).0, [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(2.5_f64.one_if_greater(2.0), 1.0);
    }

    /// `min` and `max` are `f64`'s for numbers (infinities among them), in lanes as in `f64`,
    /// and a NaN value leaves the accumulator, as `f64::min` does.
    #[test]
    fn min_and_max_are_f64s_for_numbers_and_pass_over_nan() {
        let values = [-f64::INFINITY, -2.5, -1e-300, 0.5, 3.0, f64::INFINITY];
        for a in values {
            for b in values {
                assert_eq!(Real::min(a, b), f64::min(a, b), "min({a}, {b})");
                assert_eq!(Real::max(a, b), f64::max(a, b), "max({a}, {b})");
                let (la, lb) = (Lanes([a, b]), Lanes([b, a]));
                assert_eq!(la.min(lb).0, [f64::min(a, b); 2]);
                assert_eq!(la.max(lb).0, [f64::max(a, b); 2]);
            }
            assert_eq!(Real::min(a, f64::NAN), a);
            assert_eq!(Real::max(a, f64::NAN), a);
        }
    }
}
