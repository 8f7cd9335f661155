//! Classical fourth-order Runge–Kutta with a fixed step, written once ([`step`]).
//!
//! Every RK4 path goes through [`step`]: the plain one on any [`OdeSystem`] ([`rk4_step`]),
//! the fast path for periodically forced systems ([`Rk4Grid`], whose step is an integer
//! fraction of the forcing period, so the excitation at every stage time repeats each period
//! and is tabulated once; Poincaré samples then fall exactly on steps), and the variational
//! paths that carry a tangent vector beside the state ([`WithTangent`]) or a whole frame of them
//! ([`WithTangents`]).

use super::lanes::Real;
use super::turn::Turn;
use super::{LinearizedForcing, OdeSystem, PeriodicForcing, SolverError, check_bounded};

/// Where in a step a stage evaluates the derivative: `t`, `t + h/2` (stages 2 and 3) or
/// `t + h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    /// The step's start.
    Start,
    /// Its midpoint.
    Middle,
    /// Its end.
    End,
}

impl Node {
    /// Offset of the node in steps (0, ½, 1).
    #[inline(always)]
    #[must_use]
    pub fn fraction(self) -> f64 {
        match self {
            Self::Start => 0.0,
            Self::Middle => 0.5,
            Self::End => 1.0,
        }
    }
}

/// A state RK4 can advance: a vector space with `y + c·k`.
pub trait Rk4State: Copy {
    /// The step size's type: `f64`, or one per lane for an ensemble.
    type Step: Real;
    /// The zero vector.
    fn zero() -> Self;
    /// `out = self + c·k`.
    fn offset(&self, c: Self::Step, k: &Self, out: &mut Self);
    /// `self += h/6·(k1 + 2 k2 + 2 k3 + k4)` (the classical weights), given h/6.
    fn combine(&mut self, sixth: Self::Step, k: [&Self; 4]);
}

impl<S: Real, const N: usize> Rk4State for [S; N] {
    type Step = S;

    #[inline(always)]
    fn zero() -> Self {
        [S::splat(0.0); N]
    }

    #[inline(always)]
    fn offset(&self, c: S, k: &Self, out: &mut Self) {
        for i in 0..N {
            out[i] = self[i] + c * k[i];
        }
    }

    #[inline(always)]
    fn combine(&mut self, sixth: S, k: [&Self; 4]) {
        S::rk4_combine(self, sixth, k);
    }
}

/// A state `y` with a tangent vector `v` beside it, advanced together by the variational
/// equations `y' = f(t, y)`, `v' = J(t, y)·v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithTangent<const N: usize> {
    /// The state.
    pub y: [f64; N],
    /// The tangent vector.
    pub v: [f64; N],
}

impl<const N: usize> Rk4State for WithTangent<N> {
    type Step = f64;

    #[inline(always)]
    fn zero() -> Self {
        Self {
            y: [0.0; N],
            v: [0.0; N],
        }
    }

    #[inline(always)]
    fn offset(&self, c: f64, k: &Self, out: &mut Self) {
        self.y.offset(c, &k.y, &mut out.y);
        self.v.offset(c, &k.v, &mut out.v);
    }

    #[inline(always)]
    fn combine(&mut self, sixth: f64, k: [&Self; 4]) {
        self.y.combine(sixth, [&k[0].y, &k[1].y, &k[2].y, &k[3].y]);
        self.v.combine(sixth, [&k[0].v, &k[1].v, &k[2].v, &k[3].v]);
    }
}

/// A state `y` with N tangent vectors `v[j]` beside it (the whole Lyapunov spectrum,
/// docs/model.md (L1)), advanced together by `y' = f(t, y)`, `v_j' = J(t, y)·v_j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithTangents<const N: usize> {
    /// The state.
    pub y: [f64; N],
    /// The tangent vectors, one a row.
    pub v: [[f64; N]; N],
}

impl<const N: usize> Rk4State for WithTangents<N> {
    type Step = f64;

    #[inline(always)]
    fn zero() -> Self {
        Self {
            y: [0.0; N],
            v: [[0.0; N]; N],
        }
    }

    #[inline(always)]
    fn offset(&self, c: f64, k: &Self, out: &mut Self) {
        self.y.offset(c, &k.y, &mut out.y);
        for j in 0..N {
            self.v[j].offset(c, &k.v[j], &mut out.v[j]);
        }
    }

    #[inline(always)]
    fn combine(&mut self, sixth: f64, k: [&Self; 4]) {
        self.y.combine(sixth, k.map(|s| &s.y));
        for j in 0..N {
            self.v[j].combine(sixth, k.map(|s| &s.v[j]));
        }
    }
}

/// A step size h with the h/2 and h/6 of an RK4 step, computed once for a run of steps
/// (for lanes, a division a step in the loop turned into eight scalar ones, and LLVM then
/// vectorised the step across the state's components, with gathers and scatters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSize<S> {
    h: S,
    half: S,
    sixth: S,
}

impl<S: Real> StepSize<S> {
    /// The fractions of `h`.
    #[inline(always)]
    pub fn new(h: S) -> Self {
        Self {
            h,
            half: S::splat(0.5) * h,
            sixth: h / S::splat(6.0),
        }
    }

    /// h.
    #[inline(always)]
    pub fn h(&self) -> S {
        self.h
    }
}

/// One classical RK4 step of size `h`, in place. `derivative(node, x, dx)` writes the
/// derivative at `x` for the stage at `node` (the caller knows the time, or the tabulated
/// excitation, of each node).
#[inline(always)]
pub fn step<S: Rk4State>(
    y: &mut S,
    h: StepSize<S::Step>,
    mut derivative: impl FnMut(Node, &S, &mut S),
) {
    let (mut k1, mut k2, mut k3, mut k4) = (S::zero(), S::zero(), S::zero(), S::zero());
    let mut stage = S::zero();
    derivative(Node::Start, y, &mut k1);
    y.offset(h.half, &k1, &mut stage);
    derivative(Node::Middle, &stage, &mut k2);
    y.offset(h.half, &k2, &mut stage);
    derivative(Node::Middle, &stage, &mut k3);
    y.offset(h.h, &k3, &mut stage);
    derivative(Node::End, &stage, &mut k4);
    y.combine(h.sixth, [&k1, &k2, &k3, &k4]);
}

/// One classical RK4 step of size `h` from `(t, y)` of any system, in place.
pub fn rk4_step<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    t: f64,
    y: &mut [f64; N],
    h: f64,
) {
    step(y, StepSize::new(h), |node, x, dx| {
        sys.rhs(t + node.fraction() * h, x, dx)
    });
}

/// Integrates `n` fixed RK4 steps of size `h` from `(t0, y)`.
pub fn rk4_integrate<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    t0: f64,
    y: &mut [f64; N],
    h: f64,
    n: usize,
) {
    for k in 0..n {
        rk4_step(sys, t0 + k as f64 * h, y, h);
    }
}

/// Fixed-step RK4 on the grid `t_n = n·h`, `h = T / steps_per_period`, with the excitation of a
/// [`PeriodicForcing`] system tabulated at every half step of one excitation period `T`.
pub struct Rk4Grid<const N: usize, S: PeriodicForcing<N>> {
    system: S,
    /// Excitation at `t = j·h/2`, `j = 0 .. 2·steps_per_period` (one period, wrapping; its
    /// phases exact, [`PeriodicForcing::grid_forcing`]).
    table: Vec<S::Forcing>,
    steps_per_period: usize,
    step: f64,
}

impl<const N: usize, S: PeriodicForcing<N>> Rk4Grid<N, S> {
    /// Tabulates the excitation of `system` for `steps_per_period` steps per forcing period.
    ///
    /// `steps_per_period` is clamped to at least 1.
    #[must_use]
    pub fn new(system: S, steps_per_period: usize) -> Self {
        let steps_per_period = steps_per_period.max(1);
        let step = system.forcing_period() / steps_per_period as f64;
        let turn = Turn::new(2 * steps_per_period);
        let table = (0..turn.parts() as u64)
            .map(|j| system.grid_forcing(&turn, j))
            .collect();
        Self {
            system,
            table,
            steps_per_period,
            step,
        }
    }

    /// The system.
    #[must_use]
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The step size `h`.
    #[must_use]
    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// Steps per forcing period.
    #[must_use]
    pub fn steps_per_period(&self) -> usize {
        self.steps_per_period
    }

    /// Time of grid point `n`.
    #[must_use]
    pub fn time(&self, n: u64) -> f64 {
        n as f64 * self.step
    }

    /// The tabulated excitation at grid point `n`.
    #[must_use]
    pub fn forcing_at(&self, n: u64) -> &S::Forcing {
        &self.table[self.half_step_index(n)]
    }

    /// Index into the table of grid point `n`.
    #[inline(always)]
    fn half_step_index(&self, n: u64) -> usize {
        (2 * (n % self.steps_per_period as u64)) as usize
    }

    /// The tabulated excitation at the start, middle and end of the step from grid point
    /// `n`, by [`Node`].
    #[inline(always)]
    fn nodes<'a>(&'a self, n: u64) -> impl Fn(Node) -> &'a S::Forcing + 'a {
        let j = self.half_step_index(n);
        let (start, middle, end) = (
            &self.table[j],
            &self.table[j + 1],
            &self.table[(j + 2) % self.table.len()],
        );
        move |node| match node {
            Node::Start => start,
            Node::Middle => middle,
            Node::End => end,
        }
    }

    /// One step from grid point `n` to `n + 1`, in place.
    #[inline]
    pub fn step(&self, n: u64, y: &mut [f64; N]) {
        let forcing = self.nodes(n);
        let sys = &self.system;
        step(y, StepSize::new(self.step), |node, x, dx| {
            sys.rhs_forced(x, forcing(node), dx)
        });
    }

    /// Steps from grid point `n0` for `count` steps, calling `visit(n, &y)` after each step with
    /// the new grid index. Stops with an error when `|y|` exceeds `bound` (checked every step).
    ///
    /// # Errors
    /// [`SolverError::Diverged`] when the state leaves the bound.
    pub fn run(
        &self,
        n0: u64,
        count: u64,
        y: &mut [f64; N],
        bound: f64,
        mut visit: impl FnMut(u64, &[f64; N]),
    ) -> Result<(), SolverError> {
        for n in n0..n0 + count {
            self.step(n, y);
            check_bounded(self.time(n + 1), y, bound)?;
            visit(n + 1, y);
        }
        Ok(())
    }
}

impl<const N: usize, S: LinearizedForcing<N>> Rk4Grid<N, S> {
    /// One step of the state and its tangent from grid point `n`, in place (the variational
    /// equations with the tabulated excitation).
    #[inline]
    pub fn step_with_tangent(&self, n: u64, x: &mut WithTangent<N>) {
        let forcing = self.nodes(n);
        let sys = &self.system;
        step(x, StepSize::new(self.step), |node, s, ds| {
            let forcing = forcing(node);
            sys.rhs_forced(&s.y, forcing, &mut ds.y);
            sys.tangent_forced(&s.y, &s.v, forcing, &mut ds.v);
        });
    }

    /// One step of the state and N tangents from grid point `n`, in place (the excitation
    /// read once a stage for all of them).
    #[inline]
    pub fn step_with_tangents(&self, n: u64, x: &mut WithTangents<N>) {
        let forcing = self.nodes(n);
        let sys = &self.system;
        step(x, StepSize::new(self.step), |node, s, ds| {
            let forcing = forcing(node);
            sys.rhs_forced(&s.y, forcing, &mut ds.y);
            for j in 0..N {
                sys.tangent_forced(&s.y, &s.v[j], forcing, &mut ds.v[j]);
            }
        });
    }
}
