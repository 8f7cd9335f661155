//! The plane of a map or a basin picture and the stage lengths of its cells, as a request
//! gives them.

use crate::maps::{Axis, Grid, MAX_AXIS_STEPS};
use crate::scenario::{Key, PlaneAxis, Scenario};

use super::{RequestError, Whole, count, with_periods};

/// Values along an axis when a request gives no number.
pub const DEFAULT_STEPS: Whole = 100;

/// A plane of two axes; what it leaves out comes from the scenario's `plane_*` keys.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Plane {
    /// What varies along x (default: the scenario's plane_x).
    #[cfg_attr(feature = "clap", arg(long))]
    pub x: Option<String>,
    /// First x value (default: the scenario's plane_x_from).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub x_from: Option<f64>,
    /// Last x value (default: the scenario's plane_x_to).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub x_to: Option<f64>,
    /// Number of x values.
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true,
        default_value_t = DEFAULT_STEPS))]
    pub x_steps: Whole,
    /// What varies along y (default: the scenario's plane_y).
    #[cfg_attr(feature = "clap", arg(long))]
    pub y: Option<String>,
    /// First y value (default: the scenario's plane_y_from).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub y_from: Option<f64>,
    /// Last y value (default: the scenario's plane_y_to).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub y_to: Option<f64>,
    /// Number of y values.
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true,
        default_value_t = DEFAULT_STEPS))]
    pub y_steps: Whole,
}

impl Default for Plane {
    fn default() -> Self {
        Self {
            x: None,
            x_from: None,
            x_to: None,
            x_steps: DEFAULT_STEPS,
            y: None,
            y_from: None,
            y_to: None,
            y_steps: DEFAULT_STEPS,
        }
    }
}

/// One axis as a request gives it: name, ends, steps.
type Given<'a> = (&'a Option<String>, Option<f64>, Option<f64>, Whole);

/// One axis as the scenario's plane keys give it: name, ends.
type Preset = (Option<PlaneAxis>, Option<f64>, Option<f64>);

impl Plane {
    /// The checked grid: the request's axes, else the scenario's plane.
    ///
    /// # Errors
    /// An axis given by neither, the same axis twice, too few steps, an empty range, too many
    /// cells.
    pub fn grid(&self, scenario: &Scenario) -> Result<Grid, RequestError> {
        let run = &scenario.run;
        let x = axis(
            "x",
            (&self.x, self.x_from, self.x_to, self.x_steps),
            (run.plane_x, run.plane_x_from, run.plane_x_to),
        )?;
        let y = axis(
            "y",
            (&self.y, self.y_from, self.y_to, self.y_steps),
            (run.plane_y, run.plane_y_from, run.plane_y_to),
        )?;
        Grid::new(x, y).map_err(RequestError::of)
    }
}

/// The axis `flag` (x or y): what the request gives, the rest from the scenario's plane.
fn axis(
    flag: &str,
    (name, from, to, steps): Given<'_>,
    (preset, preset_from, preset_to): Preset,
) -> Result<Axis, RequestError> {
    let preset = preset.map_or("", PlaneAxis::name);
    let Some(name) = name.as_deref().or(Some(preset).filter(|p| !p.is_empty())) else {
        return Err(RequestError(format!(
            "no --{flag}: give it, or set plane_{flag} in the scenario"
        )));
    };
    let same = name == preset;
    let end = |given: Option<f64>, preset: Option<f64>, end: &str| {
        given.or(preset.filter(|_| same)).ok_or_else(|| {
            RequestError(format!(
                "no --{flag}-{end}: give it, or set plane_{flag}_{end} in the scenario (with plane_{flag} = {name})"
            ))
        })
    };
    Ok(Axis {
        from: end(from, preset_from, "from")?,
        to: end(to, preset_to, "to")?,
        name: name.to_string(),
        steps: count(&format!("--{flag}-steps"), steps, 2..=MAX_AXIS_STEPS)?,
    })
}

/// The stages of each cell of a map or a basin picture.
#[derive(Debug, Clone, Default, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct CellLengths {
    /// Transient mesh periods per cell (default: the scenario's; a basin cell stops early once
    /// it is on an attractor already found).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub transient: Option<Whole>,
    /// Recorded mesh periods per cell (default: the scenario's).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true))]
    pub record: Option<Whole>,
    /// Mesh periods of the Lyapunov stretch per cell (0: not computed, and a cell that is not
    /// periodic cannot be told chaotic: "aperiodic" in a map, "unsettled" in basins). It
    /// costs: a λ period takes about seven plain ones where cells run in SIMD lanes, about one
    /// on the scalar path of `--start continuation`.
    #[cfg_attr(
        feature = "clap",
        arg(long, allow_negative_numbers = true, default_value_t = 0)
    )]
    pub lyapunov: Whole,
}

impl CellLengths {
    /// `scenario` with these lengths.
    ///
    /// # Errors
    /// A length outside its key's range.
    pub fn apply(&self, scenario: &Scenario) -> Result<Scenario, RequestError> {
        with_periods(
            scenario,
            &[
                (Key::TRANSIENT_PERIODS, self.transient),
                (Key::RECORD_PERIODS, self.record),
                (Key::LYAPUNOV_PERIODS, Some(self.lyapunov)),
            ],
        )
    }
}
