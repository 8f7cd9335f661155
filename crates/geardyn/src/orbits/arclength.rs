//! The pseudo-arclength walker that every continuation of geardyn goes by (docs/model.md §10):
//! the branches of orbits in one key ([`super::continuation`]) and the curves of special points
//! in two ([`super::curves`]) are each an extended [`System`] H(X) = 0 of m equations in m + 1
//! scaled unknowns, X's first n entries the orbit's Poincaré point.
//!
//! From a point X_k with unit tangent t_k the predictor is X_k + Δs t_k; the corrector solves,
//! by Newton, H(X) = 0 together with t_k · (X − X_pred) = 0 (and, for each neutral direction u
//! of the orbit, u · (y − y_pred) = 0), the step of least norm (singular values below
//! [`shooting::NEUTRAL`] · σ_max cut). The new tangent is the null vector of ∂H/∂X, oriented
//! along the old one. Δs grows after quick corrections, shrinks after slow ones and halves
//! after failed ones or after a turn sharper than the system allows.

use nalgebra::{DMatrix, DVector};

use crate::scenario::{Key, Scenario};
use crate::simulation::{Monitor, RunError};

use super::flow::Flow;
use super::shooting::{self, Orbit, least_squares, multipliers};
use super::{OrbitError, flow_of_scenario};

/// What a system gives of a point X.
pub(super) struct Linear {
    /// H(X): m values.
    pub residual: DVector<f64>,
    /// ∂H/∂X: m × (m + 1).
    pub jacobian: DMatrix<f64>,
    /// The orbit's monodromy M (n × n).
    pub monodromy: DMatrix<f64>,
}

/// An extended system of orbits: m equations in m + 1 unknowns, whose solutions make a curve.
pub(super) trait System {
    /// n, the orbit's state dimension (X's first n entries), and its period in excitation
    /// periods.
    fn shape(&self) -> (usize, u32);

    /// H, ∂H/∂X and M at X.
    ///
    /// # Errors
    /// A key value out of its range, or a flow that failed.
    fn linearise(&self, x: &DVector<f64>) -> Result<Linear, OrbitError>;

    /// Whether the residual at X is zero to the system's tolerances.
    fn converged(&self, x: &DVector<f64>, linear: &Linear) -> bool;

    /// The directions in y along which the orbit is neutral (multiplier +1 for every value:
    /// a symmetry), held by the corrector; none by default.
    fn neutral(&self, _linear: &Linear) -> Vec<DVector<f64>> {
        Vec::new()
    }
}

/// A corrected point with what the walk needs of it.
#[derive(Clone)]
pub(super) struct Point {
    /// The scaled unknowns X.
    pub x: DVector<f64>,
    /// The orbit there.
    pub orbit: Orbit,
    /// Unit tangent.
    pub tangent: DVector<f64>,
    /// Neutral directions (unit vectors in y).
    pub neutral: Vec<DVector<f64>>,
}

/// The step control of a walk, in scaled units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Steps {
    /// First step.
    pub first: f64,
    /// Largest step.
    pub largest: f64,
    /// Smallest step: a walk that cannot go on at this step ends.
    pub smallest: f64,
    /// Most Newton iterations of a correction.
    pub corrections: usize,
    /// A correction in at most this many iterations grows the step by `growth`.
    pub quick: usize,
    /// A correction in at least this many iterations shrinks the step by 0.7.
    pub slow: usize,
    /// Growth factor after a quick correction.
    pub growth: f64,
    /// Smallest cosine between successive tangents: a sharper turn is a step too long (it could
    /// jump across a fold onto another part of the curve), taken again at half the length.
    pub turn_cosine: f64,
}

impl Steps {
    /// The step after a correction in `iterations` Newton iterations.
    fn after(&self, ds: f64, iterations: usize) -> f64 {
        if iterations <= self.quick {
            (ds * self.growth).min(self.largest)
        } else if iterations >= self.slow {
            ds * 0.7
        } else {
            ds
        }
    }
}

/// The unit null vector of `jacobian` orthogonal to the `neutral` directions (in its first
/// entries), oriented along `along`.
pub(super) fn tangent(
    jacobian: &DMatrix<f64>,
    neutral: &[DVector<f64>],
    along: &DVector<f64>,
) -> DVector<f64> {
    let (rows, columns) = jacobian.shape();
    // One zero row more than constraints makes the matrix at least square, so the SVD has the
    // null vector among its right singular vectors.
    let mut a = DMatrix::zeros(rows + neutral.len() + 1, columns);
    a.view_mut((0, 0), (rows, columns)).copy_from(jacobian);
    for (k, u) in neutral.iter().enumerate() {
        a.view_mut((rows + k, 0), (1, u.len()))
            .copy_from(&u.transpose());
    }
    let Some(mut t) = least_singular_vector(a) else {
        return DVector::zeros(columns);
    };
    if t.dot(along) < 0.0 {
        t = -t;
    }
    t.normalize()
}

/// Corrects `predicted` onto the system's curve, on the hyperplane through it normal to
/// `normal`, holding the `neutral` directions; the new tangent is oriented along `normal`.
/// `None` where Newton fails: too many iterations, a residual that grows, a non-finite step, or
/// a key out of its range (a negative speed), as a step too long does.
///
/// # Errors
/// Other failures of the system.
pub(super) fn correct(
    system: &impl System,
    steps: &Steps,
    predicted: &DVector<f64>,
    normal: &DVector<f64>,
    neutral: &[DVector<f64>],
) -> Result<Option<Point>, OrbitError> {
    let (n, period) = system.shape();
    let mut x = predicted.clone();
    let mut last_residual = f64::INFINITY;
    for iteration in 0..=steps.corrections {
        let linear = match system.linearise(&x) {
            Ok(linear) => linear,
            Err(OrbitError::Shooting(_) | OrbitError::Run(_)) => return Ok(None),
            Err(e) => return Err(e),
        };
        let residual = linear.residual.amax();
        if iteration >= 2 && residual > 2.0 * last_residual {
            return Ok(None);
        }
        last_residual = residual;
        if iteration > 0 && system.converged(&x, &linear) {
            let neutral_now = system.neutral(&linear);
            let tangent = tangent(&linear.jacobian, &neutral_now, normal);
            let orbit = Orbit {
                state: x.rows(0, n).iter().copied().collect(),
                period,
                multipliers: multipliers(&linear.monodromy),
                neutral: neutral_now.len(),
                residual: linear.residual.rows(0, n).amax(),
                monodromy: linear.monodromy,
                iterations: iteration,
            };
            return Ok(Some(Point {
                x,
                orbit,
                tangent,
                neutral: neutral_now,
            }));
        }
        let m = linear.residual.len();
        let mut a = DMatrix::zeros(m + 1 + neutral.len(), m + 1);
        let mut b = DVector::zeros(m + 1 + neutral.len());
        a.view_mut((0, 0), (m, m + 1)).copy_from(&linear.jacobian);
        b.rows_mut(0, m).copy_from(&(-&linear.residual));
        a.view_mut((m, 0), (1, m + 1))
            .copy_from(&normal.transpose());
        b[m] = -normal.dot(&(&x - predicted));
        for (k, u) in neutral.iter().enumerate() {
            a.view_mut((m + 1 + k, 0), (1, n)).copy_from(&u.transpose());
            b[m + 1 + k] = -u.dot(&(x.rows(0, n) - predicted.rows(0, n)));
        }
        let (step, _) = least_squares(&a, &b);
        if !step.iter().all(|v| v.is_finite()) {
            return Ok(None);
        }
        x += step;
    }
    Ok(None)
}

/// Walks the system's curve from `first` along its tangent until `accept` ends it, the
/// `monitor` cancels or no point corrects at the smallest step; returns why it ended.
/// `accept(from, next, ds)` takes each new point `next`, reached from `from` by a step `ds`,
/// and says whether the walk ends there (and why).
///
/// # Errors
/// What the system or `accept` fail with.
pub(super) fn walk(
    system: &impl System,
    steps: &Steps,
    first: Point,
    monitor: &dyn Monitor,
    mut accept: impl FnMut(&Point, &Point, f64) -> Result<Option<String>, OrbitError>,
) -> Result<String, OrbitError> {
    let mut ds = steps.first;
    let mut current = first;
    loop {
        if monitor.cancelled() {
            return Ok("cancelled".to_string());
        }
        let predicted = &current.x + &current.tangent * ds;
        let corrected = correct(
            system,
            steps,
            &predicted,
            &current.tangent,
            &current.neutral,
        )?;
        match corrected.filter(|next| next.tangent.dot(&current.tangent) >= steps.turn_cosine) {
            Some(next) => {
                let end = accept(&current, &next, ds)?;
                ds = steps.after(ds, next.orbit.iterations);
                current = next;
                if let Some(end) = end {
                    return Ok(end);
                }
            }
            None => {
                ds *= 0.5;
                if ds < steps.smallest {
                    return Ok("no corrected point at the smallest step".to_string());
                }
            }
        }
    }
}

/// The stroboscopic map of `base` with each key set to its value.
///
/// # Errors
/// A value out of its key's range.
pub(super) fn flow_at(base: &Scenario, values: &[(Key, f64)]) -> Result<Box<dyn Flow>, OrbitError> {
    let mut scenario = base.clone();
    for &(key, value) in values {
        scenario = scenario.with_value(key, value).map_err(RunError::from)?;
    }
    Ok(flow_of_scenario(&scenario))
}

/// The unit vector along entry `index` of `dim` entries, times `sign`.
pub(super) fn axis(dim: usize, index: usize, sign: f64) -> DVector<f64> {
    let mut e = DVector::zeros(dim);
    e[index] = sign;
    e
}

/// The right singular vector of `a`'s smallest singular value (its null vector when `a` is
/// singular and at least square).
pub(super) fn least_singular_vector(a: DMatrix<f64>) -> Option<DVector<f64>> {
    let svd = a.svd(false, true);
    let v_t = svd.v_t?;
    let smallest = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i);
    Some(v_t.row(smallest).transpose())
}

/// Neutral directions (unit vectors) of a square `matrix` M − I: its right singular vectors of
/// singular values below [`shooting::NEUTRAL`] · σ_max.
pub(super) fn neutral_directions(matrix: &DMatrix<f64>) -> Vec<DVector<f64>> {
    let svd = matrix.clone().svd(false, true);
    let largest = svd.singular_values.max();
    let Some(v_t) = svd.v_t else {
        return Vec::new();
    };
    svd.singular_values
        .iter()
        .enumerate()
        .filter(|(_, s)| **s <= shooting::NEUTRAL * largest)
        .map(|(i, _)| v_t.row(i).transpose())
        .collect()
}
