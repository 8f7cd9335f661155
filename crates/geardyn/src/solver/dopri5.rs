//! Adaptive Dormand–Prince 5(4) with error control, dense output and event location.
//!
//! Coefficients from Dormand & Prince (1980) as tabulated in Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I*, §II.5, Table 5.2; the continuous extension of
//! order 4 is the one of Hairer's `DOPRI5` code (`CONTD5`). The step controller is the standard
//! `h_new = h·min(5, max(0.2, 0.9·err^{-1/5}))` with the mixed error norm
//! `err = sqrt(mean((Δy_i / (atol + rtol·max(|y_i|, |y_new,i|)))²))`.
//!
//! **Events.** If the system has switching functions ([`OdeSystem::events`]), every accepted step
//! is checked for a sign change; the earliest zero is located on the dense output (Illinois
//! regula falsi) and the step is redone to end exactly there. Each kink of the right-hand side
//! (a gear tooth entering or leaving contact) is therefore stepped on, not over, and the
//! integrator keeps its order on both sides of it.

use super::{OdeSystem, SolverError, Stats, check_bounded};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Relative and absolute error tolerances per component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (in the state's units).
    pub atol: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-9,
        }
    }
}

/// Result of one trial step of size `h`.
struct Trial<const N: usize> {
    y_new: [f64; N],
    /// `f(t + h, y_new)`: the next step's first stage (FSAL).
    f_new: [f64; N],
    /// Scaled error norm; the step is acceptable when `<= 1`.
    error: f64,
    /// Coefficients of the continuous extension over the step.
    dense: [[f64; N]; 5],
}

/// One explicit Dormand–Prince step from `(t, y)` with `f0 = f(t, y)`.
fn trial_step<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    h: f64,
    tol: Tolerances,
) -> Trial<N> {
    let k1 = f0;
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut k5 = [0.0; N];
    let mut k6 = [0.0; N];
    let mut k7 = [0.0; N];
    let stage =
        |coef: &dyn Fn(usize) -> f64| -> [f64; N] { std::array::from_fn(|i| y[i] + h * coef(i)) };
    sys.rhs(t + C2 * h, &stage(&|i| A21 * k1[i]), &mut k2);
    sys.rhs(t + C3 * h, &stage(&|i| A31 * k1[i] + A32 * k2[i]), &mut k3);
    sys.rhs(
        t + C4 * h,
        &stage(&|i| A41 * k1[i] + A42 * k2[i] + A43 * k3[i]),
        &mut k4,
    );
    sys.rhs(
        t + C5 * h,
        &stage(&|i| A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]),
        &mut k5,
    );
    sys.rhs(
        t + h,
        &stage(&|i| A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]),
        &mut k6,
    );
    let y_new = stage(&|i| A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    sys.rhs(t + h, &y_new, &mut k7);

    let mut sum = 0.0;
    for i in 0..N {
        let local =
            h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let scale = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
        sum += (local / scale).powi(2);
    }
    let error = (sum / N.max(1) as f64).sqrt();

    let mut dense = [[0.0; N]; 5];
    for i in 0..N {
        let diff = y_new[i] - y[i];
        let slope_gap = h * k1[i] - diff;
        dense[0][i] = y[i];
        dense[1][i] = diff;
        dense[2][i] = slope_gap;
        dense[3][i] = diff - h * k7[i] - slope_gap;
        dense[4][i] =
            h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
    Trial {
        y_new,
        f_new: k7,
        error,
        dense,
    }
}

/// One Dormand–Prince step of fixed size `h` without error control (for convergence studies).
#[must_use]
pub fn fixed_step<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let mut f0 = [0.0; N];
    sys.rhs(t, y, &mut f0);
    trial_step(sys, t, y, &f0, h, Tolerances::default()).y_new
}

/// Evaluates the continuous extension at `theta ∈ [0, 1]` of a step.
fn interpolate<const N: usize>(dense: &[[f64; N]; 5], theta: f64) -> [f64; N] {
    let theta1 = 1.0 - theta;
    std::array::from_fn(|i| {
        dense[0][i]
            + theta
                * (dense[1][i]
                    + theta1 * (dense[2][i] + theta * (dense[3][i] + theta1 * dense[4][i])))
    })
}

/// Zero of `g` on `[0, 1]` given `g(0) = g0`, `g(1) = g1` of opposite signs (Illinois method).
fn locate_zero(mut g: impl FnMut(f64) -> f64, g0: f64, g1: f64) -> f64 {
    let (mut a, mut b, mut ga, mut gb) = (0.0, 1.0, g0, g1);
    let mut side = 0;
    for _ in 0..60 {
        let c = (a * gb - b * ga) / (gb - ga);
        let gc = g(c);
        if gc == 0.0 || (b - a) < 1e-14 {
            return c;
        }
        if gc.signum() == gb.signum() {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}

/// Adaptive Dormand–Prince 5(4) integrator state.
pub struct Dopri5<const N: usize> {
    t: f64,
    y: [f64; N],
    f: [f64; N],
    h: f64,
    tol: Tolerances,
    max_step: f64,
    stats: Stats,
    /// Last accepted step: start time, size and dense coefficients.
    last_t: f64,
    last_h: f64,
    last_dense: [[f64; N]; 5],
    /// Switching functions at the current `(t, y)`; an entry is 0 right after landing on it.
    events_now: Vec<f64>,
    events_new: Vec<f64>,
}

impl<const N: usize> Dopri5<N> {
    /// Starts at `(t0, y0)` with tolerances `tol` and steps no longer than `max_step`.
    pub fn new<S: OdeSystem<N> + ?Sized>(
        sys: &S,
        t0: f64,
        y0: [f64; N],
        tol: Tolerances,
        max_step: f64,
    ) -> Self {
        let mut f = [0.0; N];
        sys.rhs(t0, &y0, &mut f);
        let mut events_now = vec![0.0; sys.event_count()];
        sys.events(t0, &y0, &mut events_now);
        let h = initial_step(sys, t0, &y0, &f, tol).min(max_step);
        Self {
            t: t0,
            y: y0,
            f,
            h,
            tol,
            max_step,
            stats: Stats {
                evaluations: 1,
                ..Stats::default()
            },
            last_t: t0,
            last_h: 0.0,
            last_dense: [y0, [0.0; N], [0.0; N], [0.0; N], [0.0; N]],
            events_new: events_now.clone(),
            events_now,
        }
    }

    /// Current time.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Current state.
    #[must_use]
    pub fn state(&self) -> &[f64; N] {
        &self.y
    }

    /// Counters so far.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// State at `t` inside the last accepted step (`t` is clamped to it).
    #[must_use]
    pub fn dense(&self, t: f64) -> [f64; N] {
        if self.last_h == 0.0 {
            return self.y;
        }
        let theta = ((t - self.last_t) / self.last_h).clamp(0.0, 1.0);
        interpolate(&self.last_dense, theta)
    }

    /// Takes one accepted step (shortened to land on the earliest switching-function zero).
    ///
    /// # Errors
    /// Step-size underflow.
    pub fn step<S: OdeSystem<N> + ?Sized>(&mut self, sys: &S) -> Result<(), SolverError> {
        let mut h = self.h.min(self.max_step);
        let mut landing = false;
        loop {
            if h <= 1e-14 * self.t.abs().max(1.0) {
                return Err(SolverError::StepSizeUnderflow { t: self.t, h });
            }
            let trial = trial_step(sys, self.t, &self.y, &self.f, h, self.tol);
            self.stats.evaluations += 6;
            let growth = (0.9 * trial.error.powf(-0.2)).clamp(0.2, 5.0);
            if !(trial.error <= 1.0) {
                self.stats.rejected += 1;
                h *= if trial.error.is_finite() { growth } else { 0.2 };
                landing = false;
                continue;
            }
            sys.events(self.t + h, &trial.y_new, &mut self.events_new);
            if !landing && let Some(theta) = self.earliest_zero(sys, h, &trial.dense) {
                self.stats.events += 1;
                h *= theta;
                landing = true;
                continue;
            }
            self.last_t = self.t;
            self.last_h = h;
            self.last_dense = trial.dense;
            self.t += h;
            self.y = trial.y_new;
            self.f = trial.f_new;
            self.stats.accepted += 1;
            std::mem::swap(&mut self.events_now, &mut self.events_new);
            if landing {
                // The step ends on the zero: its sign there is undecided, so mark it as zero.
                if let Some((j, _)) = self
                    .events_now
                    .iter()
                    .enumerate()
                    .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                {
                    self.events_now[j] = 0.0;
                }
            } else {
                self.h = (h * growth).min(self.max_step);
            }
            return Ok(());
        }
    }

    /// Fraction of the trial step `h` at which the earliest switching function changes sign, if
    /// that is not at the very start.
    fn earliest_zero<S: OdeSystem<N> + ?Sized>(
        &self,
        sys: &S,
        h: f64,
        dense: &[[f64; N]; 5],
    ) -> Option<f64> {
        let mut earliest: Option<f64> = None;
        let mut values = vec![0.0; self.events_now.len()];
        for (j, (&g0, &g1)) in self.events_now.iter().zip(&self.events_new).enumerate() {
            if g0 == 0.0 || g0.signum() == g1.signum() || g1 == 0.0 {
                continue;
            }
            let theta = locate_zero(
                |theta| {
                    sys.events(self.t + theta * h, &interpolate(dense, theta), &mut values);
                    values[j]
                },
                g0,
                g1,
            );
            if theta > 1e-9 && theta < 1.0 - 1e-9 && earliest.is_none_or(|e| theta < e) {
                earliest = Some(theta);
            }
        }
        earliest
    }

    /// Steps until the current time reaches `t_target` and returns the state there (from the
    /// dense output, so the step sequence does not depend on the output times).
    ///
    /// # Errors
    /// Step-size underflow, more than `max_steps` steps, or divergence past `bound`.
    pub fn advance_to<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &S,
        t_target: f64,
        bound: f64,
        max_steps: usize,
    ) -> Result<[f64; N], SolverError> {
        let mut steps = 0;
        while self.t < t_target {
            self.step(sys)?;
            check_bounded(self.t, &self.y, bound)?;
            steps += 1;
            if steps > max_steps {
                return Err(SolverError::TooManySteps {
                    t: self.t,
                    max_steps,
                });
            }
        }
        Ok(if self.t == t_target {
            self.y
        } else {
            self.dense(t_target)
        })
    }
}

/// Initial step guess (Hairer, Nørsett & Wanner, §II.4, "Starting step size").
fn initial_step<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    tol: Tolerances,
) -> f64 {
    let scaled_norm = |v: &[f64; N]| {
        let sum: f64 = (0..N)
            .map(|i| (v[i] / (tol.atol + tol.rtol * y0[i].abs())).powi(2))
            .sum();
        (sum / N.max(1) as f64).sqrt()
    };
    let d0 = scaled_norm(y0);
    let d1 = scaled_norm(f0);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let y1: [f64; N] = std::array::from_fn(|i| y0[i] + h0 * f0[i]);
    let mut f1 = [0.0; N];
    sys.rhs(t0 + h0, &y1, &mut f1);
    let df: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
    let d2 = scaled_norm(&df) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(0.2)
    };
    (100.0 * h0).min(h1)
}
