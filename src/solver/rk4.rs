//! Classical fourth-order Runge–Kutta with a fixed step.
//!
//! [`rk4_step`] works on any [`OdeSystem`]. [`Rk4Grid`] is the fast path for periodically forced
//! systems: the step is an integer fraction of the forcing period, so the excitation at every
//! stage time (the grid points and their midpoints) repeats each period and is tabulated once.
//! Poincaré samples then fall exactly on steps.

use super::{OdeSystem, PeriodicForcing, SolverError, check_bounded};

/// `y += h·Σ b_i k_i` for the classical tableau (b = 1/6, 1/3, 1/3, 1/6).
#[inline(always)]
fn combine<const N: usize>(y: &mut [f64; N], h: f64, k: [&[f64; N]; 4]) {
    let h6 = h / 6.0;
    for i in 0..N {
        y[i] += h6 * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]);
    }
}

/// `out = y + c·k`.
#[inline(always)]
fn offset<const N: usize>(out: &mut [f64; N], y: &[f64; N], c: f64, k: &[f64; N]) {
    for i in 0..N {
        out[i] = y[i] + c * k[i];
    }
}

/// One classical RK4 step of size `h` from `(t, y)`, in place.
pub fn rk4_step<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    t: f64,
    y: &mut [f64; N],
    h: f64,
) {
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut tmp = [0.0; N];
    sys.rhs(t, y, &mut k1);
    offset(&mut tmp, y, 0.5 * h, &k1);
    sys.rhs(t + 0.5 * h, &tmp, &mut k2);
    offset(&mut tmp, y, 0.5 * h, &k2);
    sys.rhs(t + 0.5 * h, &tmp, &mut k3);
    offset(&mut tmp, y, h, &k3);
    sys.rhs(t + h, &tmp, &mut k4);
    combine(y, h, [&k1, &k2, &k3, &k4]);
}

/// Integrates `n` fixed RK4 steps of size `h` from `(t0, y)`.
pub fn rk4_integrate<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    t0: f64,
    y: &mut [f64; N],
    h: f64,
    n: usize,
) {
    for step in 0..n {
        rk4_step(sys, t0 + step as f64 * h, y, h);
    }
}

/// Fixed-step RK4 on the grid `t_n = n·h`, `h = T / steps_per_period`, with the excitation of a
/// [`PeriodicForcing`] system tabulated at every half step of one excitation period `T`.
pub struct Rk4Grid<const N: usize, S: PeriodicForcing<N>> {
    system: S,
    /// Excitation at `t = j·h/2`, `j = 0 .. 2·steps_per_period` (one period, wrapping).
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
        let table = (0..2 * steps_per_period)
            .map(|j| system.forcing(j as f64 * 0.5 * step))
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
        &self.table[(2 * (n % self.steps_per_period as u64)) as usize]
    }

    /// One step from grid point `n` to `n + 1`, in place.
    #[inline]
    pub fn step(&self, n: u64, y: &mut [f64; N]) {
        let len = self.table.len();
        let j = (2 * (n % self.steps_per_period as u64)) as usize;
        let (f0, f_mid, f1) = (
            &self.table[j],
            &self.table[j + 1],
            &self.table[(j + 2) % len],
        );
        let h = self.step;
        let sys = &self.system;
        let mut k1 = [0.0; N];
        let mut k2 = [0.0; N];
        let mut k3 = [0.0; N];
        let mut k4 = [0.0; N];
        let mut tmp = [0.0; N];
        sys.rhs_forced(y, f0, &mut k1);
        offset(&mut tmp, y, 0.5 * h, &k1);
        sys.rhs_forced(&tmp, f_mid, &mut k2);
        offset(&mut tmp, y, 0.5 * h, &k2);
        sys.rhs_forced(&tmp, f_mid, &mut k3);
        offset(&mut tmp, y, h, &k3);
        sys.rhs_forced(&tmp, f1, &mut k4);
        combine(y, h, [&k1, &k2, &k3, &k4]);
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
