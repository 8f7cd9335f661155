//! The requests of the four studies: a sweep, a continuation of periodic orbits, a regime
//! map and a basin picture.

use crate::maps::{BasinSpec, Grid, MapSpec};
use crate::model::Coefficients;
use crate::orbits::{Branch, ContinuationSpec, OrbitError, continue_range};
use crate::scenario::{Key, Scenario};
use crate::schema::short_number;
use crate::simulation::Monitor;
use crate::sweep::{Direction, Start, SweepSpec};

use super::{CellLengths, Plane, RequestError, StudyRange, Whole, count, real_key, with_periods};

/// Values of a sweep when a request gives no number.
pub const SWEEP_STEPS: usize = 200;
/// Most values of one sweep.
pub const MAX_SWEEP_STEPS: usize = 100_000;
/// Most points per branch when a request gives no number.
pub const BRANCH_POINTS: usize = 300;
/// Most points per branch a request may ask for.
pub const MAX_BRANCH_POINTS: usize = 100_000;
/// Longest period of a start orbit, in excitation periods.
pub const MAX_ORBIT_PERIOD: u32 = 64;

/// A sweep of one parameter: Poincaré points and the frequency response at each value.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct SweepRequest {
    /// The key and its range.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub range: StudyRange,
    /// Number of values.
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true,
        default_value_t = SWEEP_STEPS as Whole))]
    pub steps: Whole,
    /// Transient mesh periods per value (default: the scenario's).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub transient: Option<Whole>,
    /// Recorded mesh periods per value (default: the scenario's).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub record: Option<Whole>,
    /// Sweep direction: up, down or both.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = Direction::Up,
        value_parser = crate::schema::choice_parser::<Direction>()))]
    pub direction: Direction,
    /// Start of each value: continuation from the previous one, or equilibrium (parallel).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = Start::Continuation,
        value_parser = crate::schema::choice_parser::<Start>()))]
    pub start: Start,
}

impl Default for SweepRequest {
    fn default() -> Self {
        Self {
            range: StudyRange::default(),
            steps: SWEEP_STEPS as Whole,
            transient: None,
            record: None,
            direction: Direction::Up,
            start: Start::Continuation,
        }
    }
}

impl SweepRequest {
    /// The scenario with the values' stage lengths and the checked sweep; `sharded` when it
    /// will run in shards (which needs values from the equilibrium).
    ///
    /// # Errors
    /// No range, a key that is not real-valued, too few or too many values, a stage length
    /// outside its range, shards of a sweep by continuation.
    pub fn prepare(
        &self,
        scenario: &Scenario,
        sharded: bool,
    ) -> Result<(Scenario, SweepSpec), RequestError> {
        let (key, from, to) = self.range.resolve(scenario)?;
        let steps = count("--steps", self.steps, 2..=MAX_SWEEP_STEPS)?;
        if sharded && self.start != Start::Equilibrium {
            return Err(RequestError(
                "--shard: a sweep by continuation walks its values in order; shard it with --start equilibrium"
                    .to_string(),
            ));
        }
        let scenario = with_periods(
            scenario,
            &[
                (Key::TRANSIENT_PERIODS, self.transient),
                (Key::RECORD_PERIODS, self.record),
            ],
        )?;
        let spec = SweepSpec {
            key,
            from,
            to,
            steps,
            direction: self.direction,
            start: self.start,
        };
        Ok((scenario, spec))
    }
}

/// Periodic orbits followed in one parameter from the orbits a run settles on at either end.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct ContinuationRequest {
    /// The key and its range: the branches start from the orbits a run settles on at either
    /// end.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub range: StudyRange,
    /// Period of the start orbit, in excitation periods.
    #[cfg_attr(
        feature = "clap",
        arg(long, allow_negative_numbers = true, default_value_t = 1)
    )]
    pub period: Whole,
    /// Most points per branch.
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true,
        default_value_t = BRANCH_POINTS as Whole))]
    pub max_points: Whole,
    /// First step, in the key's units (default: 1/100 of the range).
    #[cfg_attr(feature = "clap", arg(long))]
    pub step: Option<f64>,
}

impl Default for ContinuationRequest {
    fn default() -> Self {
        Self {
            range: StudyRange::default(),
            period: 1,
            max_points: BRANCH_POINTS as Whole,
            step: None,
        }
    }
}

impl ContinuationRequest {
    /// The scenario at the range's start (whose coefficients and units the branches' table
    /// takes) and the checked continuation.
    ///
    /// # Errors
    /// No range, a key that is not real-valued, an end outside the key's range, too few or
    /// too many points, a period outside [1, 64].
    pub fn prepare(
        &self,
        scenario: &Scenario,
    ) -> Result<(Scenario, ContinuationSpec), RequestError> {
        let (key, from, to) = self.range.resolve(scenario)?;
        let max_points = count("--max-points", self.max_points, 2..=MAX_BRANCH_POINTS)?;
        self.period()?;
        let base = scenario.with_value(key, from).map_err(RequestError::of)?;
        scenario.with_value(key, to).map_err(RequestError::of)?;
        let coefficients = Coefficients::new(&base.params);
        let spec = ContinuationSpec {
            key,
            from,
            to,
            max_points,
            step: self.step.unwrap_or((to - from).abs() / 100.0),
            samples: base.run.steps_per_period * coefficients.common_period_meshes,
        };
        Ok((base, spec))
    }

    /// Prepares the continuation and runs it: the scenario at the range's start, the
    /// continuation and its branches.
    ///
    /// # Errors
    /// A bad request ([`Self::prepare`]), no orbit where a run settles at the start.
    pub fn run(
        &self,
        scenario: &Scenario,
        monitor: &dyn Monitor,
    ) -> Result<(Scenario, ContinuationSpec, Vec<Branch>), RequestError> {
        let (base, spec) = self.prepare(scenario)?;
        let period = self.period()?;
        let branches = continue_range(scenario, &spec, period, monitor).map_err(|e| match e {
            OrbitError::Run(e) => RequestError::of(e),
            e => RequestError(format!(
                "no period-{period} orbit where a run settles at {} = {}: {e}",
                spec.key.name(),
                short_number(spec.from)
            )),
        })?;
        Ok((base, spec, branches))
    }

    /// The start orbit's period, checked.
    fn period(&self) -> Result<u32, RequestError> {
        count("--period", self.period, 1..=MAX_ORBIT_PERIOD)
    }
}

/// A regime map over a plane of two scenario keys.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct MapRequest {
    /// The plane: two real scenario keys and their ranges.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub plane: Plane,
    /// Stage lengths of each cell.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub lengths: CellLengths,
    /// Start of each cell: the static equilibrium (cells in parallel), or continuation along
    /// each row from its left neighbour (rows in parallel), so hysteresis shows.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = Start::Equilibrium,
        value_parser = crate::schema::choice_parser::<Start>()))]
    pub start: Start,
}

impl Default for MapRequest {
    fn default() -> Self {
        Self {
            plane: Plane::default(),
            lengths: CellLengths::default(),
            start: Start::Equilibrium,
        }
    }
}

impl MapRequest {
    /// The scenario with the cells' stage lengths and the checked map.
    ///
    /// # Errors
    /// An axis given by neither the request nor the scenario, a key that is not real-valued,
    /// a bad grid, a corner outside a key's range, a stage length outside its range.
    pub fn prepare(&self, scenario: &Scenario) -> Result<(Scenario, MapSpec), RequestError> {
        let spec = map_spec(self.plane.grid(scenario)?, self.start)?;
        let base = self.lengths.apply(scenario)?;
        spec.check(&base).map_err(RequestError::of)?;
        Ok((base, spec))
    }
}

/// The map over `grid` (whose axes name real-valued scenario keys), its cells started so.
///
/// # Errors
/// An axis that is not a real-valued key.
pub fn map_spec(grid: Grid, start: Start) -> Result<MapSpec, RequestError> {
    let why = "a map varies real-valued keys";
    Ok(MapSpec {
        x: real_key("--x", &grid.x.name, why)?,
        y: real_key("--y", &grid.y.name, why)?,
        grid,
        start,
    })
}

/// A basin picture: a grid of initial conditions on the Poincaré section over two state
/// coordinates (the others at the static equilibrium), the attractor each settles on.
#[derive(Debug, Clone, Default, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct BasinsRequest {
    /// The plane: two state coordinates (e.g. z1 and z1_dot; dimensionless, b_c and b_c per
    /// unit τ) and their ranges; the others start at the static equilibrium.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub plane: Plane,
    /// Stage lengths of each cell.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub lengths: CellLengths,
}

impl BasinsRequest {
    /// The scenario with the cells' stage lengths and the checked picture.
    ///
    /// # Errors
    /// An axis given by neither the request nor the scenario, a name that is not a state
    /// coordinate, a bad grid, a stage length outside its range.
    pub fn prepare(&self, scenario: &Scenario) -> Result<(Scenario, BasinSpec), RequestError> {
        let grid = self.plane.grid(scenario)?;
        let base = self.lengths.apply(scenario)?;
        let spec = BasinSpec::new(&base, grid).map_err(RequestError::of)?;
        Ok((base, spec))
    }
}
