//! The floating-point operations of one member's step in the lane kernel, counted by running
//! the kernel's own code (`ensemble::kernel_step` and the bound's `ensemble::magnitude`, with
//! the model's structure) over [`Counted`], a number that counts what is done to it. The
//! count is what one lane does per step; with the member-steps per second of a benchmark it
//! gives the kernel's flop rate (README, "Performance").

use std::cell::Cell;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use super::{StructuredTrain, kernel_step, magnitude};
use crate::model::{GearTrain, MeshForcing, Model};
use crate::solver::PeriodicForcing;
use crate::solver::lanes::Real;
use crate::solver::rk4::StepSize;
use crate::solver::turn::Turn;

/// Operations by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Operations {
    /// Additions and subtractions.
    pub add: u64,
    /// Multiplications.
    pub mul: u64,
    /// Divisions.
    pub div: u64,
    /// Comparisons (a clamp is two, a min or max one).
    pub compare: u64,
    /// Sign operations: negations and absolute values (a bit mask each, no arithmetic).
    pub sign: u64,
}

impl Operations {
    /// Floating-point operations: additions, multiplications and divisions (the kernel fuses
    /// none: a lane's arithmetic is f64's, operation for operation).
    #[must_use]
    pub fn flops(&self) -> u64 {
        self.add + self.mul + self.div
    }
}

thread_local! {
    static COUNT: Cell<Operations> = Cell::new(Operations::default());
}

/// Counts one operation of the kind `field` selects.
fn count_one(field: impl FnOnce(&mut Operations) -> &mut u64) {
    count(|o| *field(o) += 1);
}

fn count(f: impl FnOnce(&mut Operations)) {
    COUNT.with(|c| {
        let mut ops = c.get();
        f(&mut ops);
        c.set(ops);
    });
}

/// An f64 that counts every operation done to it (on this thread).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Counted(pub f64);

macro_rules! counted_op {
    ($trait:ident, $method:ident, $op:tt, $assign:ident, $assign_method:ident, $field:ident) => {
        impl $trait for Counted {
            type Output = Self;
            fn $method(self, other: Self) -> Self {
                count_one(|o| &mut o.$field);
                Self(self.0 $op other.0)
            }
        }
        impl $assign for Counted {
            fn $assign_method(&mut self, other: Self) {
                *self = *self $op other;
            }
        }
    };
}

counted_op!(Add, add, +, AddAssign, add_assign, add);
counted_op!(Sub, sub, -, SubAssign, sub_assign, add);
counted_op!(Mul, mul, *, MulAssign, mul_assign, mul);
counted_op!(Div, div, /, DivAssign, div_assign, div);

impl Neg for Counted {
    type Output = Self;
    fn neg(self) -> Self {
        count(|o| o.sign += 1);
        Self(-self.0)
    }
}

impl Real for Counted {
    fn splat(v: f64) -> Self {
        Self(v)
    }

    fn lane(self, _k: usize) -> f64 {
        self.0
    }

    fn clamp_to(self, low: Self, high: Self) -> Self {
        count(|o| o.compare += 2);
        Self(self.0.clamp_to(low.0, high.0))
    }

    fn one_if_greater(self, other: Self) -> Self {
        count(|o| o.compare += 1);
        Self(self.0.one_if_greater(other.0))
    }

    fn abs(self) -> Self {
        count(|o| o.sign += 1);
        Self(self.0.abs())
    }

    fn min(self, other: Self) -> Self {
        count(|o| o.compare += 1);
        Self(self.0.min(other.0))
    }

    fn max(self, other: Self) -> Self {
        count(|o| o.compare += 1);
        Self(self.0.max(other.0))
    }

    /// The lanes' form (the same operations as f64's in another order).
    fn rk4_combine<const N: usize>(y: &mut [Self; N], sixth: Self, k: [&[Self; N]; 4]) {
        for i in 0..N {
            y[i] += sixth * (k[0][i] + Self(2.0) * (k[1][i] + k[2][i]) + k[3][i]);
        }
    }
}

/// The operations of one kernel step of `system` from its static equilibrium on a grid of
/// `steps` a period, the bound's |y|₁ and its comparison included; the state after it.
#[must_use]
pub fn per_step<const N: usize, const NM: usize>(
    system: &GearTrain<N, NM>,
    steps: usize,
) -> (Operations, [f64; N]) {
    let train = StructuredTrain::<Counted, N, NM>::new(|f| Counted(f(system)));
    let h = system.forcing_period() / steps.max(1) as f64;
    let turn = Turn::new(2 * steps.max(1));
    let node = |j: u64| {
        system.mesh_grid_forcing(&turn, j).map(|m| MeshForcing {
            stiffness: Counted(m.stiffness),
            error: Counted(m.error),
            error_rate: Counted(m.error_rate),
        })
    };
    let nodes = [node(0), node(1), node(2)];
    // h/2 and h/6 are computed once per run, not per step.
    let step_size = StepSize::new(Counted(h));
    let mut y = system.equilibrium.map(Counted);
    COUNT.with(|c| c.set(Operations::default()));
    kernel_step(&train, &mut y, step_size, [&nodes[0], &nodes[1], &nodes[2]]);
    let bounded = magnitude(&y).0 <= f64::MAX;
    count(|o| o.compare += 1);
    debug_assert!(bounded);
    (COUNT.with(Cell::get), y.map(|v| v.0))
}

/// [`per_step`] of whichever train `model` is.
#[must_use]
pub fn per_step_of(model: &Model, steps: usize) -> Operations {
    crate::with_model!(model, system => per_step(system, steps).0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::{Ensemble, Member};
    use crate::model::{Coefficients, Model, build};
    use crate::scenario::preset;

    #[test]
    fn the_rigid_single_pairs_step_is_its_hand_count() {
        let scenario = preset("jump-phenomenon").expect("preset");
        let Model::SingleRigid(system) = build(&Coefficients::new(&scenario.params)) else {
            panic!("the rigid single pair")
        };
        let (ops, _) = per_step(&system, 256);
        // z1'' = F̃ − F1, F1 = k f_b(δ) + c δ', δ = z1 − e, δ' = z1' − e' (N = 2):
        // a derivative adds δ, δ', f_b's x − clamp, k f_b + c δ' and F̃ − F1 (5) and
        // multiplies twice; RK4 takes four, three offsets y + c k (2 adds, 2 muls each) and
        // the combination (4 adds, 2 muls a component); the bound adds two |y_i|.
        assert_eq!(ops.add, 4 * 5 + 3 * 2 + 2 * 4 + 2);
        assert_eq!(ops.mul, 4 * 2 + 3 * 2 + 2 * 2);
        assert_eq!(ops.div, 0);
        // Two clamps (four comparisons) … per derivative, and the bound's.
        assert_eq!(ops.compare, 4 * 2 + 1);
        assert_eq!(ops.flops(), 54);
    }

    #[test]
    fn the_counted_step_is_the_kernels_step_number_for_number() {
        let scenario = preset("paper-fig4").expect("preset");
        let Model::Coupled(system) = build(&Coefficients::new(&scenario.params)) else {
            panic!("the coupled model")
        };
        let steps = 2048;
        let (ops, counted) = per_step(&system, steps);
        let member = Member {
            system: system.clone(),
            steps,
            state: system.equilibrium,
        };
        let mut ensemble = Ensemble::new(&[member], 0, 1e9).expect("a batch");
        ensemble.run(1);
        assert_eq!(ensemble.state(0), counted);
        assert!(ops.flops() > 150 && ops.flops() < 400, "{ops:?}");
    }
}
