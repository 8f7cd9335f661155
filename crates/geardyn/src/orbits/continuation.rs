//! Pseudo-arclength continuation of periodic orbits in one real scenario key, through folds
//! onto unstable branches and back, with the special points located on the branch
//! (docs/model.md §10).
//!
//! The unknowns are x = (y, p̃): the orbit's Poincaré point and the parameter scaled by
//! σ = |to − from| / 10, so a step counts state and parameter alike. From a point x_k with unit
//! tangent t_k the predictor is x_k + Δs t_k; the corrector solves, by Newton,
//! F(y, p) = Pⁿ_p(y) − y = 0 together with t_k · (x − x_pred) = 0 (and, for a neutral
//! direction u of M − I, u · (y − y_pred) = 0), with the Jacobian [M − I, ∂F/∂p̃] (the
//! parameter derivative by a forward difference). The new tangent is the null vector of that
//! Jacobian, oriented along the old one. Δs grows after quick corrections and halves after
//! failed ones.
//!
//! Special points are where a test function changes sign between two points: a fold where
//! dp/ds does (a real multiplier through +1), period doubling where det(M + I) does (a real
//! multiplier through −1), Neimark–Sacker where ∏_{i<j}(μ_i μ_j − 1) does with a complex pair
//! on the unit circle, grazing where an extreme of a mesh's deflection crosses ±b (its contact
//! regime changes). Each is located by the secant method in arclength, each trial point
//! corrected onto the branch.

use nalgebra::{Complex, DMatrix, DVector};

use crate::scenario::{Key, Scenario};
use crate::simulation::{Monitor, Stage};

use super::flow::{Flow, OrbitSample};
use super::shooting::{self, Orbit, TOLERANCE, least_squares, multipliers};
use super::{OrbitError, flow_of_scenario};

/// Most corrector iterations.
const MAX_CORRECTIONS: usize = 8;

/// Smallest step, scaled units.
const MIN_STEP: f64 = 1e-7;

/// Relative step of the parameter's forward difference.
const PARAMETER_DIFFERENCE: f64 = 1e-7;

/// Secant iterations locating a special point.
const LOCATE_ITERATIONS: usize = 6;

/// Smallest cosine between successive tangents: a sharper turn is a step too long (it could
/// jump across a fold onto another part of the branch), taken again at half the length.
const MIN_TURN_COSINE: f64 = 0.98;

/// What to continue.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationSpec {
    /// The real-valued key varied.
    pub key: Key,
    /// First value (the start orbit's).
    pub from: f64,
    /// The value the branch heads for; it ends beyond it (or at `max_points`).
    pub to: f64,
    /// Most points.
    pub max_points: usize,
    /// First step, in the key's units.
    pub step: f64,
    /// Samples per map period for the DTE and the contact regimes of each point.
    pub samples: u32,
}

/// A special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Special {
    /// A real multiplier through +1: the branch turns back (a jump of a sweep starts here).
    Fold,
    /// A real multiplier through −1: a period-2n branch starts here.
    PeriodDoubling,
    /// A complex pair through the unit circle: a torus (quasi-periodic motion) starts here.
    NeimarkSacker,
    /// An extreme deflection of mesh `mesh` (0-based) touches ±b: the contact regime changes.
    Grazing {
        /// The mesh.
        mesh: usize,
    },
}

impl Special {
    /// The word in files: `fold`, `period-doubling`, `neimark-sacker`, `grazing`.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Self::Fold => "fold",
            Self::PeriodDoubling => "period-doubling",
            Self::NeimarkSacker => "neimark-sacker",
            Self::Grazing { .. } => "grazing",
        }
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// The key's value.
    pub param: f64,
    /// The orbit.
    pub orbit: Orbit,
    /// Its DTE and contacts.
    pub sample: OrbitSample,
    /// Every observable at its Poincaré point (dimensionless, the columns of `poincare.csv`).
    pub observed: Vec<f64>,
    /// Set on a located special point.
    pub special: Option<Special>,
    /// dp/ds at this point (its sign flips at a fold).
    pub slope: f64,
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Its points in arclength order (special points in their place).
    pub points: Vec<BranchPoint>,
    /// Why it ended.
    pub end: String,
}

impl Branch {
    /// Whether the orbit with Poincaré point `state` at `param` lies on this branch (within
    /// 1e-4 of the state's size at a point within 1e-3 relative of the parameter).
    #[must_use]
    pub fn passes(&self, state: &[f64], param: f64) -> bool {
        let size = state.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        self.points.iter().any(|p| {
            (p.param - param).abs() < 1e-3 * param.abs().max(1e-9)
                && p.orbit
                    .state
                    .iter()
                    .zip(state)
                    .all(|(a, b)| (a - b).abs() < 1e-4 * size)
        })
    }
}

/// A corrected point on the branch, with what continuation needs of it.
#[derive(Clone)]
struct Point {
    /// (y, p̃).
    x: DVector<f64>,
    orbit: Orbit,
    /// Unit tangent.
    tangent: DVector<f64>,
    /// Neutral directions of M − I (unit vectors in y).
    neutral: Vec<DVector<f64>>,
}

/// The residual F, the Jacobian M − I, ∂F/∂p̃ and the monodromy M at a point.
struct Linearised {
    f: DVector<f64>,
    jacobian: DMatrix<f64>,
    f_p: DVector<f64>,
    monodromy: DMatrix<f64>,
}

/// The branch's equations for one scenario and key.
struct Problem<'a> {
    base: &'a Scenario,
    key: Key,
    period: u32,
    /// σ of p̃ = p / σ.
    scale: f64,
    dim: usize,
}

impl Problem<'_> {
    fn param(&self, x: &DVector<f64>) -> f64 {
        x[self.dim] * self.scale
    }

    fn flow(&self, p: f64) -> Result<Box<dyn Flow>, OrbitError> {
        let scenario = self
            .base
            .with_value(self.key, p)
            .map_err(crate::simulation::RunError::from)?;
        Ok(flow_of_scenario(&scenario))
    }

    /// F(x), M − I, ∂F/∂p̃ and M at x.
    fn linearise(&self, x: &DVector<f64>) -> Result<Linearised, OrbitError> {
        let n = self.dim;
        let p = self.param(x);
        let y = x.rows(0, n).into_owned();
        let (end, monodromy) = self
            .flow(p)?
            .flow_with_monodromy(y.as_slice(), self.period)
            .map_err(shooting::ShootingError::from)?;
        let f = DVector::from_column_slice(&end) - &y;
        let dp = PARAMETER_DIFFERENCE * p.abs().max(self.scale);
        let shifted = self
            .flow(p + dp)?
            .flow(y.as_slice(), self.period)
            .map_err(shooting::ShootingError::from)?;
        let f_p = (DVector::from_column_slice(&shifted) - DVector::from_column_slice(&end))
            * (self.scale / dp);
        let jacobian = &monodromy - DMatrix::identity(n, n);
        Ok(Linearised {
            f,
            jacobian,
            f_p,
            monodromy,
        })
    }

    /// The unit null vector of [J, f_p] orthogonal to the neutral directions, oriented along
    /// `along` (or towards increasing p̃ × `direction`).
    fn tangent(
        &self,
        jacobian: &DMatrix<f64>,
        f_p: &DVector<f64>,
        neutral: &[DVector<f64>],
        along: Option<&DVector<f64>>,
        direction: f64,
    ) -> DVector<f64> {
        let n = self.dim;
        let rows = n + neutral.len() + 1;
        let mut a = DMatrix::zeros(rows, n + 1);
        a.view_mut((0, 0), (n, n)).copy_from(jacobian);
        a.view_mut((0, n), (n, 1)).copy_from(f_p);
        for (k, u) in neutral.iter().enumerate() {
            a.view_mut((n + k, 0), (1, n)).copy_from(&u.transpose());
        }
        // The last row is zero: it makes the matrix at least square, so the SVD has the null
        // vector among its right singular vectors.
        let Some(mut t) = least_singular_vector(a) else {
            return DVector::zeros(n + 1);
        };
        let sign = match along {
            Some(previous) => t.dot(previous),
            None => t[n] * direction,
        };
        if sign < 0.0 {
            t = -t;
        }
        t.normalize()
    }

    /// Neutral directions (unit vectors) of the orbit's M − I.
    fn neutral(jacobian: &DMatrix<f64>) -> Vec<DVector<f64>> {
        let svd = jacobian.clone().svd(false, true);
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

    /// Corrects `predicted` onto the branch, on the hyperplane through it normal to `tangent`.
    fn correct(
        &self,
        predicted: &DVector<f64>,
        tangent: &DVector<f64>,
        neutral: &[DVector<f64>],
        direction: f64,
    ) -> Result<Option<Point>, OrbitError> {
        let n = self.dim;
        let mut x = predicted.clone();
        for iteration in 0..=MAX_CORRECTIONS {
            let Linearised {
                f,
                jacobian,
                f_p,
                monodromy,
            } = match self.linearise(&x) {
                Ok(parts) => parts,
                // A Newton step out of the key's range (a negative speed) fails as a bad
                // step does: the walk halves its step.
                Err(OrbitError::Shooting(_) | OrbitError::Run(_)) => return Ok(None),
                Err(e) => return Err(e),
            };
            let y_scale = 1.0 + x.rows(0, n).amax();
            if f.amax() <= TOLERANCE * y_scale && iteration > 0 {
                let neutral_now = Self::neutral(&jacobian);
                let orbit = Orbit {
                    state: x.rows(0, n).iter().copied().collect(),
                    period: self.period,
                    multipliers: multipliers(&monodromy),
                    neutral: neutral_now.len(),
                    monodromy,
                    residual: f.amax(),
                    iterations: iteration,
                };
                let tangent = self.tangent(&jacobian, &f_p, &neutral_now, Some(tangent), direction);
                return Ok(Some(Point {
                    x,
                    orbit,
                    tangent,
                    neutral: neutral_now,
                }));
            }
            let rows = n + 1 + neutral.len();
            let mut a = DMatrix::zeros(rows, n + 1);
            let mut b = DVector::zeros(rows);
            a.view_mut((0, 0), (n, n)).copy_from(&jacobian);
            a.view_mut((0, n), (n, 1)).copy_from(&f_p);
            b.rows_mut(0, n).copy_from(&(-&f));
            a.view_mut((n, 0), (1, n + 1))
                .copy_from(&tangent.transpose());
            b[n] = -tangent.dot(&(&x - predicted));
            for (k, u) in neutral.iter().enumerate() {
                a.view_mut((n + 1 + k, 0), (1, n)).copy_from(&u.transpose());
                b[n + 1 + k] = -u.dot(&(x.rows(0, n) - predicted.rows(0, n)));
            }
            let (step, _) = least_squares(&a, &b);
            if !step.iter().all(|v| v.is_finite()) {
                return Ok(None);
            }
            x += step;
        }
        Ok(None)
    }
}

/// Test functions of a point: dp/ds, det(M + I), ∏_{i<j}(μ_i μ_j − 1), and per mesh the
/// extremes of δ against ±b.
fn test_functions(point: &BranchPoint) -> Vec<(Special, f64)> {
    let (det_plus, bialternate) = multiplier_tests(&point.orbit.multipliers);
    let mut out = vec![
        (Special::Fold, point.slope),
        (Special::PeriodDoubling, det_plus),
        (Special::NeimarkSacker, bialternate),
    ];
    for (mesh, (low, high, b)) in point.sample.extremes.iter().enumerate() {
        for value in [high - b, low - b, high + b, low + b] {
            out.push((Special::Grazing { mesh }, value));
        }
    }
    out
}

/// The multipliers' test functions (docs/model.md §10): det(M + I) = ∏(μ_i + 1), zero when a
/// multiplier is −1 (period doubling), and ∏_{i<j}(μ_i μ_j − 1), zero when a complex pair is on
/// the unit circle (Neimark–Sacker) or when two real multipliers multiply to 1 (a neutral
/// saddle, which [`has_complex_pair_on_circle`] tells apart).
pub(super) fn multiplier_tests(mu: &[Complex<f64>]) -> (f64, f64) {
    let det_plus = mu
        .iter()
        .fold(Complex::new(1.0, 0.0), |acc, m| acc * (m + 1.0))
        .re;
    let mut bialternate = Complex::new(1.0, 0.0);
    for i in 0..mu.len() {
        for j in i + 1..mu.len() {
            bialternate *= mu[i] * mu[j] - 1.0;
        }
    }
    (det_plus, bialternate.re)
}

/// Whether a Neimark–Sacker sign change is real: a complex pair on the unit circle.
fn has_complex_pair_on_circle(orbit: &Orbit) -> bool {
    orbit
        .multipliers
        .iter()
        .any(|m| m.im.abs() > 1e-6 && (m.norm() - 1.0).abs() < 0.05)
}

/// Continues the branch through `start` (an orbit at `spec.from`) until the key passes
/// `spec.to` or `spec.max_points` points are reached; `monitor` may cancel it.
///
/// # Errors
/// An invalid scenario or key value at the start.
pub fn continue_orbits(
    base: &Scenario,
    spec: &ContinuationSpec,
    start: &Orbit,
    monitor: &dyn Monitor,
) -> Result<Branch, OrbitError> {
    let problem = Problem {
        base,
        key: spec.key,
        period: start.period,
        scale: ((spec.to - spec.from).abs() / 10.0).max(1e-12),
        dim: start.state.len(),
    };
    let direction = (spec.to - spec.from).signum();
    let x0 = DVector::from_column_slice(&start.state).push(spec.from / problem.scale);
    let Linearised { jacobian, f_p, .. } = problem.linearise(&x0)?;
    let neutral = Problem::neutral(&jacobian);
    let first = Point {
        tangent: problem.tangent(&jacobian, &f_p, &neutral, None, direction),
        x: x0,
        orbit: start.clone(),
        neutral,
    };
    walk(&problem, spec, first, direction, monitor)
}

/// Continues from a point already on the branch (also used after a branch switch).
fn walk(
    problem: &Problem<'_>,
    spec: &ContinuationSpec,
    first: Point,
    direction: f64,
    monitor: &dyn Monitor,
) -> Result<Branch, OrbitError> {
    let mut ds = (spec.step.abs() / problem.scale).max(MIN_STEP);
    let max_step = 20.0 * ds;
    let (low, high) = (spec.from.min(spec.to), spec.from.max(spec.to));
    let mut points = vec![branch_point(problem, &first, spec)?];
    let mut current = first;
    let end = loop {
        if monitor.cancelled() {
            break "cancelled".to_string();
        }
        if points.len() >= spec.max_points {
            break format!("{} points", spec.max_points);
        }
        let predicted = &current.x + &current.tangent * ds;
        let corrected =
            problem.correct(&predicted, &current.tangent, &current.neutral, direction)?;
        match corrected.filter(|next| next.tangent.dot(&current.tangent) >= MIN_TURN_COSINE) {
            Some(next) => {
                let iterations = next.orbit.iterations;
                let point = branch_point(problem, &next, spec)?;
                let previous = points.last().cloned();
                if let Some(previous) = previous {
                    for special in located(problem, spec, &current, &previous, &point)? {
                        points.push(special);
                    }
                }
                let param = point.param;
                points.push(point);
                current = next;
                ds = if iterations <= 2 {
                    (ds * 1.5).min(max_step)
                } else if iterations >= 5 {
                    ds * 0.7
                } else {
                    ds
                };
                let progress = (param - spec.from) / (spec.to - spec.from);
                monitor.progress(Stage::Record, progress.clamp(0.0, 1.0));
                if param < low || param > high {
                    let end = if (param - spec.to) * direction > 0.0 {
                        spec.to
                    } else {
                        spec.from
                    };
                    break format!(
                        "past {} = {}",
                        spec.key.name(),
                        crate::schema::short_number(end)
                    );
                }
            }
            None => {
                ds *= 0.5;
                if ds < MIN_STEP {
                    break "no corrected point at the smallest step".to_string();
                }
            }
        }
    };
    Ok(Branch { points, end })
}

/// The branch point of a corrected point: its orbit's sample and dp/ds.
fn branch_point(
    problem: &Problem<'_>,
    point: &Point,
    spec: &ContinuationSpec,
) -> Result<BranchPoint, OrbitError> {
    let param = problem.param(&point.x);
    let flow = problem.flow(param)?;
    let sample = flow
        .sample(&point.orbit.state, problem.period, spec.samples)
        .map_err(shooting::ShootingError::from)?;
    Ok(BranchPoint {
        param,
        observed: flow.observe(&point.orbit.state),
        orbit: point.orbit.clone(),
        sample,
        special: None,
        slope: point.tangent[problem.dim],
    })
}

/// The special points between `before` (the corrected point `from`) and `after`.
fn located(
    problem: &Problem<'_>,
    spec: &ContinuationSpec,
    from: &Point,
    before: &BranchPoint,
    after: &BranchPoint,
) -> Result<Vec<BranchPoint>, OrbitError> {
    let mut found = Vec::new();
    let distance = {
        let a = DVector::from_column_slice(&before.orbit.state).push(before.param / problem.scale);
        let b = DVector::from_column_slice(&after.orbit.state).push(after.param / problem.scale);
        (b - a).norm()
    };
    for (index, ((kind, g0), (_, g1))) in test_functions(before)
        .into_iter()
        .zip(test_functions(after))
        .enumerate()
    {
        if !(g0 * g1 < 0.0) {
            continue;
        }
        if kind == Special::NeimarkSacker && !has_complex_pair_on_circle(&after.orbit) {
            continue;
        }
        if found.iter().any(|p: &BranchPoint| p.special == Some(kind)) {
            continue;
        }
        if let Some(point) = locate(problem, spec, from, (kind, index), (g0, g1), distance)? {
            found.push(point);
        }
    }
    found.sort_by(|a, b| {
        let along =
            |p: &BranchPoint| (p.param - before.param) * (after.param - before.param).signum();
        along(a).total_cmp(&along(b))
    });
    Ok(found)
}

/// The point between `from` (s = 0, test value g0) and s = `distance` (g1) where test
/// function `index` (of `kind`) vanishes, by the secant method in arclength.
fn locate(
    problem: &Problem<'_>,
    spec: &ContinuationSpec,
    from: &Point,
    (kind, index): (Special, usize),
    (g0, g1): (f64, f64),
    distance: f64,
) -> Result<Option<BranchPoint>, OrbitError> {
    let (mut s0, mut s1, mut f0, mut f1) = (0.0, distance, g0, g1);
    let mut best = None;
    for _ in 0..LOCATE_ITERATIONS {
        let s = s1 - f1 * (s1 - s0) / (f1 - f0);
        if !(s > 0.0 && s < distance && s.is_finite()) {
            break;
        }
        let predicted = &from.x + &from.tangent * s;
        let Some(point) = problem.correct(&predicted, &from.tangent, &from.neutral, 1.0)? else {
            break;
        };
        let candidate = branch_point(problem, &point, spec)?;
        let value = test_functions(&candidate)
            .get(index)
            .map_or(f64::NAN, |(_, v)| *v);
        best = Some(BranchPoint {
            special: Some(kind),
            ..candidate
        });
        if value.abs() < 1e-10 {
            break;
        }
        (s0, f0, s1, f1) = (s1, f1, s, value);
    }
    Ok(best)
}

/// The period-2n branch that starts at a period-doubling point of a period-n branch: the
/// period-2n orbits leave the point along the eigenvector v of the multiplier −1, so the walk
/// starts there with the tangent (v, 0) and the monodromy of 2n periods.
///
/// # Errors
/// An invalid scenario or key value.
pub fn switch_period_doubling(
    base: &Scenario,
    spec: &ContinuationSpec,
    point: &BranchPoint,
    monitor: &dyn Monitor,
) -> Result<Option<Branch>, OrbitError> {
    let n = point.orbit.state.len();
    let problem = Problem {
        base,
        key: spec.key,
        period: 2 * point.orbit.period,
        scale: ((spec.to - spec.from).abs() / 10.0).max(1e-12),
        dim: n,
    };
    // The flip's direction: the eigenvector of the multiplier −1, the null vector of M + I.
    let plus_identity = &point.orbit.monodromy + DMatrix::identity(n, n);
    let Some(flip) = least_singular_vector(plus_identity) else {
        return Ok(None);
    };
    let v = flip.push(0.0).normalize();
    let x = DVector::from_column_slice(&point.orbit.state).push(point.param / problem.scale);
    let monodromy = problem.linearise(&x)?.monodromy;
    let orbit = Orbit {
        state: point.orbit.state.clone(),
        period: problem.period,
        multipliers: multipliers(&monodromy),
        monodromy,
        neutral: 0,
        residual: 0.0,
        iterations: 0,
    };
    let first = Point {
        x,
        orbit,
        tangent: v,
        neutral: Vec::new(),
    };
    let direction = (spec.to - spec.from).signum();
    let branch = walk(&problem, spec, first, direction, monitor)?;
    // The first point is the period-doubling point itself; a branch that found nothing more
    // did not switch.
    Ok((branch.points.len() > 1).then_some(branch))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn polar(r: f64, theta: f64) -> Complex<f64> {
        Complex::from_polar(r, theta)
    }

    #[test]
    fn a_complex_pair_through_the_unit_circle_changes_the_neimark_sacker_test_alone() {
        let real = Complex::new(0.3, 0.0);
        let [inside, outside] = [0.98, 1.02].map(|r| vec![polar(r, 1.1), polar(r, -1.1), real]);
        let (d0, ns0) = multiplier_tests(&inside);
        let (d1, ns1) = multiplier_tests(&outside);
        assert!(ns0 * ns1 < 0.0, "{ns0} {ns1}");
        assert!(d0 * d1 > 0.0, "{d0} {d1}");
        let orbit = |multipliers| Orbit {
            state: vec![0.0; 3],
            period: 1,
            monodromy: DMatrix::zeros(3, 3),
            multipliers,
            neutral: 0,
            residual: 0.0,
            iterations: 0,
        };
        assert!(has_complex_pair_on_circle(&orbit(outside)));
    }

    #[test]
    fn a_real_multiplier_through_minus_one_changes_the_period_doubling_test_alone() {
        let pair = [polar(0.5, 0.7), polar(0.5, -0.7)];
        let [before, after] = [-0.97, -1.03].map(|m| vec![Complex::new(m, 0.0), pair[0], pair[1]]);
        let (d0, ns0) = multiplier_tests(&before);
        let (d1, ns1) = multiplier_tests(&after);
        assert!(d0 * d1 < 0.0, "{d0} {d1}");
        assert!(ns0 * ns1 > 0.0, "{ns0} {ns1}");
    }

    #[test]
    fn real_multipliers_that_multiply_to_one_are_no_neimark_sacker_point() {
        // A saddle whose multipliers 2 and 1/2 multiply to 1: the test function vanishes
        // there, but no pair is on the circle.
        let [before, after] =
            [0.49, 0.51].map(|m| vec![Complex::new(2.0, 0.0), Complex::new(m, 0.0)]);
        let (_, ns0) = multiplier_tests(&before);
        let (_, ns1) = multiplier_tests(&after);
        assert!(ns0 * ns1 < 0.0);
        let orbit = Orbit {
            state: vec![0.0; 2],
            period: 1,
            monodromy: DMatrix::zeros(2, 2),
            multipliers: after,
            neutral: 0,
            residual: 0.0,
            iterations: 0,
        };
        assert!(!has_complex_pair_on_circle(&orbit));
    }
}
