//! The request of the curves of special points in a plane of two keys (`geardyn curves`).

use crate::model::Coefficients;
use crate::orbits::{CurveSpec, SpecialKind};
use crate::scenario::Scenario;

use super::studies::MAX_ORBIT_PERIOD;
use super::{Plane, RequestError, Whole, count, real_key, within};

/// Seeds when a request gives no number.
pub const SEEDS: usize = 5;
/// Most points per curve when a request gives no number.
pub const CURVE_POINTS: usize = 400;
/// Largest step along a curve, as a fraction of each key's range, when a request gives none.
pub const CURVE_STEP: f64 = 0.025;

crate::choice! {
    /// Which special points to follow.
    pub enum CurveKinds {
        /// Folds (the jump's edges).
        #[default]
        Fold = "fold" / "folds",
        /// Period doublings.
        PeriodDoubling = "period-doubling" / "period doublings",
        /// Neimark–Sacker points.
        NeimarkSacker = "neimark-sacker" / "Neimark–Sacker points",
        /// Grazings (a contact regime changes).
        Grazing = "grazing" / "grazings",
        /// Every kind.
        All = "all" / "every kind",
    }
}

impl CurveKinds {
    /// The kinds it names.
    #[must_use]
    pub fn kinds(self) -> Vec<SpecialKind> {
        match self {
            Self::Fold => vec![SpecialKind::Fold],
            Self::PeriodDoubling => vec![SpecialKind::PeriodDoubling],
            Self::NeimarkSacker => vec![SpecialKind::NeimarkSacker],
            Self::Grazing => vec![SpecialKind::Grazing],
            Self::All => <SpecialKind as crate::schema::Choice>::VARIANTS.to_vec(),
        }
    }
}

/// Curves of special points through a plane of two real keys.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct CurvesRequest {
    /// What varies along x, the one-parameter continuations' key (default: the scenario's
    /// plane_x).
    #[cfg_attr(feature = "clap", arg(long))]
    pub x: Option<String>,
    /// First x value (default: the scenario's plane_x_from).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub x_from: Option<f64>,
    /// Last x value (default: the scenario's plane_x_to).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub x_to: Option<f64>,
    /// What varies along y, the seeds' key (default: the scenario's plane_y).
    #[cfg_attr(feature = "clap", arg(long))]
    pub y: Option<String>,
    /// First y value (default: the scenario's plane_y_from).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub y_from: Option<f64>,
    /// Last y value (default: the scenario's plane_y_to).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub y_to: Option<f64>,
    /// The special points followed.
    #[cfg_attr(feature = "clap", arg(long, default_value = "fold", value_parser = crate::schema::choice_parser::<CurveKinds>()))]
    pub kind: CurveKinds,
    /// Values of y, from y-from to y-to, whose continuations in x give the curves' seeds.
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true,
        default_value_t = SEEDS as Whole))]
    pub seeds: Whole,
    /// Period of the seeds' start orbits, in excitation periods.
    #[cfg_attr(
        feature = "clap",
        arg(long, allow_negative_numbers = true, default_value_t = 1)
    )]
    pub period: Whole,
    /// Most points per curve.
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true,
        default_value_t = CURVE_POINTS as Whole))]
    pub max_points: Whole,
    /// Largest step along a curve, as a fraction of each key's range (smaller: more points,
    /// finer curves).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = CURVE_STEP))]
    pub step: f64,
}

impl Default for CurvesRequest {
    fn default() -> Self {
        Self {
            x: None,
            x_from: None,
            x_to: None,
            y: None,
            y_from: None,
            y_to: None,
            kind: CurveKinds::Fold,
            seeds: SEEDS as Whole,
            period: 1,
            max_points: CURVE_POINTS as Whole,
            step: CURVE_STEP,
        }
    }
}

impl CurvesRequest {
    /// The checked curves: the plane (what the request leaves out from the scenario's plane
    /// keys) and the rest.
    ///
    /// # Errors
    /// An axis given by neither, a key that is not real, the same key twice, an empty range,
    /// an end outside its key's range, a count outside its range.
    pub fn prepare(&self, scenario: &Scenario) -> Result<CurveSpec, RequestError> {
        let plane = Plane {
            x: self.x.clone(),
            x_from: self.x_from,
            x_to: self.x_to,
            x_steps: 2,
            y: self.y.clone(),
            y_from: self.y_from,
            y_to: self.y_to,
            y_steps: 2,
        };
        let grid = plane.grid(scenario)?;
        let why = "a curve varies real keys";
        let x = real_key("--x", &grid.x.name, why)?;
        let y = real_key("--y", &grid.y.name, why)?;
        for (key, value) in [
            (x, grid.x.from),
            (x, grid.x.to),
            (y, grid.y.from),
            (y, grid.y.to),
        ] {
            scenario.with_value(key, value).map_err(RequestError::of)?;
        }
        let seeds = count("--seeds", self.seeds, 1..=100)?;
        let period = count("--period", self.period, 1..=MAX_ORBIT_PERIOD)?;
        let max_points = count("--max-points", self.max_points, 10..=20_000)?;
        let step = within("--step", self.step, 1e-4..=0.1)?;
        let coefficients = Coefficients::new(&scenario.params);
        Ok(CurveSpec {
            x: (x, grid.x.from, grid.x.to),
            y: (y, grid.y.from, grid.y.to),
            kinds: self.kind.kinds(),
            seeds,
            period,
            max_points,
            step,
            samples: scenario.run.steps_per_period * coefficients.common_period_meshes,
        })
    }
}
