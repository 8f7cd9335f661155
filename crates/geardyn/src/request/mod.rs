//! What a client asks a study for, and its check against a scenario: the command line's flags
//! and the Python package's keyword arguments are these fields (with the `clap` feature, each
//! request is also a set of `clap` arguments, its doc comments their help). A request leaves
//! out what the scenario says (`study_key`, `plane_x`, the stage lengths); its `prepare` gives
//! the scenario with the request's stage lengths and the checked specification of the study,
//! or a [`RequestError`] naming the field, the value and what it takes.
//!
//! Messages name the fields as the command line spells them (`--x-from`); the Python package
//! words them as its keywords.

mod curves;
mod plane;
mod studies;

pub use curves::{CURVE_POINTS, CURVE_STEP, CurveKinds, CurvesRequest, SEEDS};
pub use plane::{CellLengths, Plane};
pub use studies::{
    BRANCH_POINTS, BasinsRequest, ContinuationRequest, MapRequest, SweepRequest, map_spec,
};

use crate::scenario::{Key, Scenario};
use crate::schema::{Shape, Value};

/// A whole number as a client gives it (a flag's digits, a Python int): signed, so that a
/// negative count reaches its request's range check and is reported with the allowed range,
/// not as a parse error of an unsigned type.
pub type Whole = i64;

/// A request that does not fit the scenario or its own ranges, in one line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct RequestError(pub String);

impl RequestError {
    /// The error of a check further down (the scenario's, a grid's), as its message.
    pub fn of(e: impl std::fmt::Display) -> Self {
        Self(e.to_string())
    }
}

/// The range a sweep or a continuation covers; what it leaves out comes from the scenario's
/// `study_key`, `study_from` and `study_to`.
#[derive(Debug, Clone, Default, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct StudyRange {
    /// Scenario key to vary (speed, paper_speed, backlash, mesh_damping, ...; default: the
    /// scenario's study_key).
    #[cfg_attr(feature = "clap", arg(long))]
    pub param: Option<String>,
    /// Start of the range (default: the scenario's study_from).
    #[cfg_attr(feature = "clap", arg(long))]
    pub from: Option<f64>,
    /// End of the range (default: the scenario's study_to).
    #[cfg_attr(feature = "clap", arg(long))]
    pub to: Option<f64>,
}

impl StudyRange {
    /// The key and the range: the request's, else the scenario's study range.
    ///
    /// # Errors
    /// No range given by either, or a key that is not real-valued.
    pub fn resolve(&self, scenario: &Scenario) -> Result<(Key, f64, f64), RequestError> {
        let run = &scenario.run;
        let key = match self.param.as_deref() {
            Some(name) => real_key("--param", name, "only real-valued keys can be swept")?,
            None => run.study_key,
        };
        let same_key = key == run.study_key;
        let end = |given: Option<f64>, preset: Option<f64>, flag: &str, name: &str| {
            given.or(preset.filter(|_| same_key)).ok_or_else(|| {
                RequestError(format!(
                    "no {flag}: give it, or set {name} in the scenario (with study_key = {})",
                    key.name()
                ))
            })
        };
        Ok((
            key,
            end(self.from, run.study_from, "--from", "study_from")?,
            end(self.to, run.study_to, "--to", "study_to")?,
        ))
    }
}

/// The key `name` given on `flag`: a real-valued one (`why` says why it must be).
///
/// # Errors
/// An unknown key, or one that is not real-valued.
pub fn real_key(flag: &str, name: &str, why: &str) -> Result<Key, RequestError> {
    let key = Key::named(name).map_err(|e| RequestError(format!("{flag}: {e}")))?;
    if key.shape() != Shape::Real {
        return Err(RequestError(format!(
            "{flag} {name}: {why} ({name} takes {})",
            key.expected()
        )));
    }
    Ok(key)
}

/// A scenario with the stage lengths a request gives (`None`: the scenario's).
///
/// # Errors
/// A length outside its key's range.
pub fn with_periods(
    scenario: &Scenario,
    lengths: &[(Key, Option<Whole>)],
) -> Result<Scenario, RequestError> {
    let assignments: Vec<(Key, Value)> = lengths
        .iter()
        .filter_map(|(key, periods)| periods.map(|p| (*key, Value::Integer(p))))
        .collect();
    scenario.with(&assignments).map_err(RequestError::of)
}

/// `value` of `flag`, checked to lie in `range`.
///
/// # Errors
/// A value outside the range, with it.
fn within<T: PartialOrd + std::fmt::Display + Copy>(
    flag: &str,
    value: T,
    range: std::ops::RangeInclusive<T>,
) -> Result<T, RequestError> {
    if range.contains(&value) {
        Ok(value)
    } else {
        Err(outside(flag, value, &range))
    }
}

/// The count `value` of `flag` as a `T`, checked to lie in `range`.
///
/// # Errors
/// A value outside the range (a negative one among them), with it.
fn count<T>(flag: &str, value: Whole, range: std::ops::RangeInclusive<T>) -> Result<T, RequestError>
where
    T: PartialOrd + std::fmt::Display + TryFrom<Whole>,
{
    match T::try_from(value) {
        Ok(count) if range.contains(&count) => Ok(count),
        _ => Err(outside(flag, value, &range)),
    }
}

/// The error of `value` of `flag` outside `range`.
fn outside<T: std::fmt::Display>(
    flag: &str,
    value: impl std::fmt::Display,
    range: &std::ops::RangeInclusive<T>,
) -> RequestError {
    RequestError(format!(
        "{flag} = {value} is outside the allowed range [{}, {}]",
        range.start(),
        range.end()
    ))
}
