//! Pseudo-arclength continuation of periodic orbits in one real scenario key, through folds
//! onto unstable branches and back, with the special points located on the branch
//! (docs/model.md §10).
//!
//! The unknowns are x = (y, p̃): the orbit's Poincaré point and the parameter scaled by
//! σ = |to − from| / 10, so a step counts state and parameter alike. The branch is the
//! extended system F(y, p) = Pⁿ_p(y) − y = 0 with the Jacobian [M − I, ∂F/∂p̃] (the parameter
//! derivative by a forward difference), walked by pseudo-arclength (`arclength.rs`, the
//! walker the curves of special points go by too); a neutral direction u of M − I is held by
//! u · (y − y_pred) = 0.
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

use super::OrbitError;
use super::arclength::{
    Linear, Point, Steps, System, axis, correct, flow_at, least_singular_vector,
    neutral_directions, tangent, walk,
};
use super::flow::{Flow, OrbitSample};
use super::shooting::{self, Orbit, TOLERANCE, multipliers};

/// Smallest step, scaled units.
const MIN_STEP: f64 = 1e-7;

/// Relative step of the parameter's forward difference.
const PARAMETER_DIFFERENCE: f64 = 1e-7;

/// Secant iterations locating a special point.
const LOCATE_ITERATIONS: usize = 6;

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

/// The branch's equations for one scenario and key: F(y, p̃) = Pⁿ_p(y) − y = 0, n equations in
/// the n + 1 unknowns (y, p̃).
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
        flow_at(self.base, &[(self.key, p)])
    }

    /// The step control of a walk whose first step is `step` in the key's units.
    fn steps(&self, step: f64) -> Steps {
        let first = (step.abs() / self.scale).max(MIN_STEP);
        Steps {
            first,
            largest: 20.0 * first,
            smallest: MIN_STEP,
            corrections: 8,
            quick: 2,
            slow: 5,
            growth: 1.5,
            turn_cosine: 0.98,
        }
    }

    /// The first point of a walk from the orbit `orbit` at X = `x`, heading for increasing p̃
    /// × `direction`.
    fn first_point(
        &self,
        x: DVector<f64>,
        orbit: Orbit,
        direction: f64,
    ) -> Result<Point, OrbitError> {
        let linear = self.linearise(&x)?;
        let neutral = self.neutral(&linear);
        let along = axis(self.dim + 1, self.dim, direction);
        Ok(Point {
            tangent: tangent(&linear.jacobian, &neutral, &along),
            x,
            orbit,
            neutral,
        })
    }
}

impl System for Problem<'_> {
    fn shape(&self) -> (usize, u32) {
        (self.dim, self.period)
    }

    /// F, [M − I, ∂F/∂p̃] (the parameter derivative by a forward difference) and M.
    fn linearise(&self, x: &DVector<f64>) -> Result<Linear, OrbitError> {
        let n = self.dim;
        let p = self.param(x);
        let y = x.rows(0, n).into_owned();
        let (end, monodromy) = self
            .flow(p)?
            .flow_with_monodromy(y.as_slice(), self.period)
            .map_err(shooting::ShootingError::from)?;
        let dp = PARAMETER_DIFFERENCE * p.abs().max(self.scale);
        let shifted = self
            .flow(p + dp)?
            .flow(y.as_slice(), self.period)
            .map_err(shooting::ShootingError::from)?;
        let end = DVector::from_column_slice(&end);
        let f_p = (DVector::from_column_slice(&shifted) - &end) * (self.scale / dp);
        let mut jacobian = DMatrix::zeros(n, n + 1);
        jacobian
            .view_mut((0, 0), (n, n))
            .copy_from(&(&monodromy - DMatrix::identity(n, n)));
        jacobian.view_mut((0, n), (n, 1)).copy_from(&f_p);
        Ok(Linear {
            residual: end - y,
            jacobian,
            monodromy,
        })
    }

    fn converged(&self, x: &DVector<f64>, linear: &Linear) -> bool {
        linear.residual.amax() <= TOLERANCE * (1.0 + x.rows(0, self.dim).amax())
    }

    fn neutral(&self, linear: &Linear) -> Vec<DVector<f64>> {
        neutral_directions(&linear.jacobian.columns(0, self.dim).into_owned())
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
    let first = problem.first_point(x0, start.clone(), direction)?;
    walk_branch(&problem, spec, first, monitor)
}

/// Continues from a point already on the branch (also used after a branch switch), locating
/// the special points between successive points.
fn walk_branch(
    problem: &Problem<'_>,
    spec: &ContinuationSpec,
    first: Point,
    monitor: &dyn Monitor,
) -> Result<Branch, OrbitError> {
    let direction = (spec.to - spec.from).signum();
    let (low, high) = (spec.from.min(spec.to), spec.from.max(spec.to));
    let mut points = vec![branch_point(problem, &first, spec)?];
    if points.len() >= spec.max_points {
        let end = format!("{} points", spec.max_points);
        return Ok(Branch { points, end });
    }
    let steps = problem.steps(spec.step);
    let end = walk(problem, &steps, first, monitor, |current, next, _| {
        let point = branch_point(problem, next, spec)?;
        if let Some(previous) = points.last().cloned() {
            points.extend(located(problem, spec, current, &previous, &point)?);
        }
        let param = point.param;
        points.push(point);
        let progress = (param - spec.from) / (spec.to - spec.from);
        monitor.progress(Stage::Record, progress.clamp(0.0, 1.0));
        Ok(if param < low || param > high {
            let end = if (param - spec.to) * direction > 0.0 {
                spec.to
            } else {
                spec.from
            };
            Some(format!(
                "past {} = {}",
                spec.key.name(),
                crate::schema::short_number(end)
            ))
        } else if points.len() >= spec.max_points {
            Some(format!("{} points", spec.max_points))
        } else {
            None
        })
    })?;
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
        let steps = problem.steps(spec.step);
        let Some(point) = correct(problem, &steps, &predicted, &from.tangent, &from.neutral)?
        else {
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
    let monodromy = System::linearise(&problem, &x)?.monodromy;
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
    let branch = walk_branch(&problem, spec, first, monitor)?;
    // The first point is the period-doubling point itself; a branch that found nothing more
    // did not switch.
    Ok((branch.points.len() > 1).then_some(branch))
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
