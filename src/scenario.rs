//! A scenario: the model's [`Params`] plus the [`RunSettings`] of a run, as one flat TOML table
//! (a preset file). Every key is listed once in [`KEYS`] with its kind, unit, allowed range and
//! meaning; loading checks each key against it, so an unknown key, a wrong type or an
//! out-of-range value is an error that names the key, the value and the range.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::analysis::{Strobe, Window};
use crate::model::{Params, UnitSystem};

/// Which integrator a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// Fixed-step RK4 on the excitation grid (Poincaré samples fall on steps).
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with event location at the backlash boundaries.
    Dopri5,
}

/// How a run integrates and analyses (the non-physical part of a scenario).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunSettings {
    /// Integrator.
    pub integrator: Integrator,
    /// Steps per mesh period of pair 1 (RK4 step; output grid for DOPRI5).
    pub steps_per_period: u32,
    /// DOPRI5 relative tolerance.
    pub rtol: f64,
    /// DOPRI5 absolute tolerance (in b_c).
    pub atol: f64,
    /// Mesh periods discarded before recording.
    pub transient_periods: u32,
    /// Mesh periods recorded.
    pub record_periods: u32,
    /// Poincaré strobe.
    pub strobe: Strobe,
    /// Observable of the Poincaré map, spectrum and bifurcation diagram.
    pub observable: String,
    /// FFT window.
    pub window: Window,
    /// Mesh periods of the Lyapunov-exponent integration (0: none).
    pub lyapunov_periods: u32,
    /// Units of the exported files.
    pub units: UnitSystem,
    /// Longest period n the classifier looks for (in strobes).
    pub max_period: u32,
    /// A run whose |y|₁ exceeds this (in b_c) has diverged.
    pub divergence_bound: f64,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            integrator: Integrator::Rk4,
            steps_per_period: 256,
            rtol: 1e-9,
            atol: 1e-9,
            transient_periods: 500,
            record_periods: 200,
            strobe: Strobe::Common,
            observable: "y1g".to_string(),
            window: Window::Hann,
            lyapunov_periods: 1000,
            units: UnitSystem::Dimensionless,
            max_period: 32,
            divergence_bound: 1e6,
        }
    }
}

/// A complete scenario: what a preset file holds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scenario {
    /// One line saying what the scenario shows.
    pub description: String,
    /// The model.
    pub params: Params,
    /// The run.
    pub run: RunSettings,
}

/// What a key holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A real number in a range.
    Number(Range),
    /// A list of real numbers, each in a range.
    List(Range),
    /// A whole number in a range.
    Integer(Range),
    /// true or false.
    Bool,
    /// One of these words.
    Choice(&'static [&'static str]),
    /// Free text.
    Text,
}

/// An interval of allowed values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Whether the lower bound itself is excluded.
    pub min_open: bool,
    /// Whether the upper bound itself is excluded.
    pub max_open: bool,
}

impl Range {
    const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_open: false,
            max_open: false,
        }
    }

    const fn positive(max: f64) -> Self {
        Self {
            min: 0.0,
            max,
            min_open: true,
            max_open: false,
        }
    }

    /// Whether `v` is inside (NaN never is).
    #[must_use]
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.min_open {
            v > self.min
        } else {
            v >= self.min
        };
        let below = if self.max_open {
            v < self.max
        } else {
            v <= self.max
        };
        above && below
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.min_open { '(' } else { '[' };
        let close = if self.max_open { ')' } else { ']' };
        write!(f, "{open}{}, {}{close}", self.min, self.max)
    }
}

/// Which part of a scenario a key belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// [`Scenario::description`].
    Meta,
    /// [`Params`].
    Model,
    /// [`RunSettings`].
    Run,
}

/// One key of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeySpec {
    /// The key.
    pub key: &'static str,
    /// Where it goes.
    pub group: Group,
    /// What it holds.
    pub kind: Kind,
    /// Unit (SI) or "" for none.
    pub unit: &'static str,
    /// Meaning, with the MODEL.md symbol.
    pub doc: &'static str,
}

const fn spec(
    key: &'static str,
    group: Group,
    kind: Kind,
    unit: &'static str,
    doc: &'static str,
) -> KeySpec {
    KeySpec {
        key,
        group,
        kind,
        unit,
        doc,
    }
}

use Group::{Meta, Model as M, Run as R};
use Kind::{Bool, Choice, Integer, List, Number, Text};

const TEETH: Kind = Integer(Range::closed(5.0, 500.0));
const MASS: Kind = Number(Range::positive(1e3));
const INERTIA: Kind = Number(Range::positive(100.0));
const STIFFNESS: Kind = Number(Range::positive(1e12));
const AMPLITUDE: Kind = Number(Range::closed(0.0, 1e12));
const DAMPING: Kind = Number(Range::closed(0.0, 1e6));
const LENGTH_SMALL: Kind = Number(Range::closed(0.0, 0.01));
const POSITION: Kind = Number(Range {
    min: 0.0,
    max: 10.0,
    min_open: true,
    max_open: true,
});

/// Every key of a scenario file.
pub const KEYS: &[KeySpec] = &[
    spec(
        "description",
        Meta,
        Text,
        "",
        "one line saying what the scenario shows",
    ),
    spec(
        "coupled",
        M,
        Bool,
        "",
        "coupled AMT model (both pairs) instead of pair 1 alone",
    ),
    spec(
        "coupling_form",
        M,
        Choice(&["lagrange", "paper"]),
        "",
        "coupled equations: energy-consistent Lagrange form or the paper's eq. (11) as printed",
    ),
    spec(
        "supports",
        M,
        Choice(&["elastic", "rigid"]),
        "",
        "elastic shaft supports (y1p, y1g) or rigid ones",
    ),
    spec(
        "speed",
        M,
        Number(Range::positive(50.0)),
        "",
        "Ω: pair 1's mesh frequency over ω_n",
    ),
    spec(
        "paper_speed",
        M,
        Number(Range::positive(500.0)),
        "",
        "ω: the paper's dimensionless speed, ω_out = 100·ω rad/s",
    ),
    spec("teeth_1p", M, TEETH, "", "z1p: teeth of pinion 1p"),
    spec("teeth_1g", M, TEETH, "", "z1g: teeth of gear 1g"),
    spec("teeth_2p", M, TEETH, "", "z2p: teeth of idle pinion 2p"),
    spec("teeth_2g", M, TEETH, "", "z2g: teeth of gear 2g"),
    spec("mass_1p", M, MASS, "kg", "m1p: lumped mass of 1p"),
    spec("mass_1g", M, MASS, "kg", "m1g: lumped mass of 1g"),
    spec("mass_2p", M, MASS, "kg", "m2p: lumped mass of 2p"),
    spec("mass_2g", M, MASS, "kg", "m2g: lumped mass of 2g"),
    spec(
        "inertia_1p",
        M,
        INERTIA,
        "kg m^2",
        "I1p: rotary inertia of 1p",
    ),
    spec(
        "inertia_1g",
        M,
        INERTIA,
        "kg m^2",
        "I1g: rotary inertia of 1g",
    ),
    spec(
        "inertia_2p",
        M,
        INERTIA,
        "kg m^2",
        "I2p: rotary inertia of 2p",
    ),
    spec(
        "inertia_2g",
        M,
        INERTIA,
        "kg m^2",
        "I2g: rotary inertia of 2g",
    ),
    spec(
        "normal_module",
        M,
        Number(Range::positive(0.1)),
        "m",
        "m_n: normal module",
    ),
    spec(
        "helix_angle",
        M,
        Number(Range {
            min: 0.0,
            max: 45.0,
            min_open: false,
            max_open: true,
        }),
        "deg",
        "β_h: helix angle",
    ),
    spec(
        "pressure_angle",
        M,
        Number(Range::closed(10.0, 35.0)),
        "deg",
        "α_n: normal pressure angle",
    ),
    spec(
        "mesh_stiffness",
        M,
        STIFFNESS,
        "N/m",
        "k_m: mean mesh stiffness",
    ),
    spec(
        "stiffness_amplitude",
        M,
        AMPLITUDE,
        "N/m",
        "k_a: first-harmonic amplitude of the mesh stiffness (ε = k_a/k_m)",
    ),
    spec(
        "mesh_damping",
        M,
        DAMPING,
        "N s/m",
        "c: mesh damping (ζ = c/(2 sqrt(k_m m_e)))",
    ),
    spec("backlash", M, LENGTH_SMALL, "m", "b: half backlash"),
    spec(
        "transmission_error",
        M,
        LENGTH_SMALL,
        "m",
        "e: static transmission error amplitude",
    ),
    spec(
        "stiffness_harmonics",
        M,
        List(Range::closed(0.0, 1e12)),
        "N/m",
        "amplitudes of the 2nd, 3rd, … stiffness harmonics",
    ),
    spec(
        "error_harmonics",
        M,
        List(Range::closed(0.0, 0.01)),
        "m",
        "amplitudes of the 2nd, 3rd, … transmission-error harmonics",
    ),
    spec(
        "pair2_mesh_stiffness",
        M,
        STIFFNESS,
        "N/m",
        "pair 2's own k_m (default: pair 1's)",
    ),
    spec(
        "pair2_stiffness_amplitude",
        M,
        AMPLITUDE,
        "N/m",
        "pair 2's own k_a",
    ),
    spec("pair2_mesh_damping", M, DAMPING, "N s/m", "pair 2's own c"),
    spec("pair2_backlash", M, LENGTH_SMALL, "m", "pair 2's own b"),
    spec(
        "pair2_transmission_error",
        M,
        LENGTH_SMALL,
        "m",
        "pair 2's own e",
    ),
    spec(
        "support_stiffness",
        M,
        Number(Range::positive(1e13)),
        "N/m",
        "k_s: support stiffness of each shaft",
    ),
    spec(
        "input_torque",
        M,
        Number(Range::closed(0.0, 1e5)),
        "N m",
        "T_in: input torque on 1p (F_m = T_in/r1p)",
    ),
    spec(
        "reference_length",
        M,
        Number(Range::positive(1.0)),
        "m",
        "b_c: length unit of the dimensionless displacements",
    ),
    spec(
        "bearing_span",
        M,
        Number(Range::positive(10.0)),
        "m",
        "L: bearing span of the shafts",
    ),
    spec(
        "pair1_position",
        M,
        POSITION,
        "m",
        "c_1: axial position of pair 1",
    ),
    spec(
        "pair2_position",
        M,
        POSITION,
        "m",
        "a_2: axial position of pair 2",
    ),
    spec(
        "series_terms",
        M,
        Integer(Range::closed(1.0, 100_000.0)),
        "",
        "R: terms of the mode-superposition series for α",
    ),
    spec(
        "alpha",
        M,
        Number(Range::closed(-2.0, 2.0)),
        "",
        "α typed in directly (instead of the series)",
    ),
    spec(
        "integrator",
        R,
        Choice(&["rk4", "dopri5"]),
        "",
        "fixed-step RK4 or adaptive Dormand-Prince 5(4) with event location",
    ),
    spec(
        "steps_per_period",
        R,
        Integer(Range::closed(16.0, 65_536.0)),
        "",
        "steps per mesh period (RK4 step, DOPRI5 output grid)",
    ),
    spec(
        "rtol",
        R,
        Number(Range::closed(1e-14, 1e-2)),
        "",
        "DOPRI5 relative tolerance",
    ),
    spec(
        "atol",
        R,
        Number(Range::closed(1e-15, 1.0)),
        "b_c",
        "DOPRI5 absolute tolerance",
    ),
    spec(
        "transient_periods",
        R,
        Integer(Range::closed(0.0, 1e6)),
        "",
        "mesh periods discarded before recording",
    ),
    spec(
        "record_periods",
        R,
        Integer(Range::closed(1.0, 1e6)),
        "",
        "mesh periods recorded",
    ),
    spec(
        "strobe",
        R,
        Choice(&["mesh", "common"]),
        "",
        "Poincaré strobe: pair 1's mesh period or the common period of both meshes",
    ),
    spec(
        "observable",
        R,
        Text,
        "",
        "observable of the Poincaré map, spectrum and sweeps (e.g. y1g, delta1, F2)",
    ),
    spec(
        "window",
        R,
        Choice(&["rectangular", "hann", "hamming", "blackman"]),
        "",
        "FFT window",
    ),
    spec(
        "lyapunov_periods",
        R,
        Integer(Range::closed(0.0, 1e6)),
        "",
        "mesh periods of the Lyapunov integration (0: skip)",
    ),
    spec(
        "units",
        R,
        Choice(&["dimensionless", "physical"]),
        "",
        "units of exported files",
    ),
    spec(
        "max_period",
        R,
        Integer(Range::closed(1.0, 1024.0)),
        "",
        "longest period n the classifier looks for",
    ),
    spec(
        "divergence_bound",
        R,
        Number(Range::positive(1e12)),
        "b_c",
        "|y|₁ beyond which a run has diverged",
    ),
];

/// Most integration steps one run may take (about ten minutes on one core).
pub const MAX_TOTAL_STEPS: f64 = 1e10;

/// Looks up a key.
#[must_use]
pub fn key_spec(key: &str) -> Option<&'static KeySpec> {
    KEYS.iter().find(|s| s.key == key)
}

/// Why a scenario could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// The file is not valid TOML.
    #[error("{source_name}: not valid TOML: {message}")]
    Syntax {
        source_name: String,
        message: String,
    },
    /// A key that no scenario has.
    #[error("unknown key `{key}`{}", suggestion.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default())]
    UnknownKey {
        key: String,
        suggestion: Option<String>,
    },
    /// A value of the wrong type.
    #[error("{key} = {value}: expected {expected}")]
    WrongType {
        key: String,
        value: String,
        expected: String,
    },
    /// A value outside its allowed range.
    #[error("{key} = {value} is outside the allowed range {range}{unit} ({doc})")]
    OutOfRange {
        key: String,
        value: String,
        range: String,
        unit: String,
        doc: String,
    },
    /// Values that contradict each other.
    #[error("{0}")]
    Conflict(String),
    /// `--set` without `=`.
    #[error("`{0}`: expected KEY=VALUE")]
    Assignment(String),
    /// A preset name that does not exist.
    #[error("unknown preset `{name}` (available: {available})")]
    UnknownPreset { name: String, available: String },
    /// A file that cannot be read.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
}

fn expected(kind: &Kind) -> String {
    match kind {
        Number(r) => format!("a number in {r}"),
        List(r) => format!("a list of numbers in {r}, e.g. [1e6, 2e6]"),
        Integer(r) => format!("a whole number in {r}"),
        Bool => "true or false".to_string(),
        Choice(words) => format!("one of {}", words.join(", ")),
        Text => "text".to_string(),
    }
}

fn out_of_range(spec: &KeySpec, range: &Range, value: &toml::Value) -> ScenarioError {
    ScenarioError::OutOfRange {
        key: spec.key.to_string(),
        value: value.to_string(),
        range: range.to_string(),
        unit: if spec.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", spec.unit)
        },
        doc: spec.doc.to_string(),
    }
}

/// Checks `value` against `spec` and returns it in the form serde expects (integers for
/// real-valued keys become floats).
fn check_value(spec: &KeySpec, value: toml::Value) -> Result<toml::Value, ScenarioError> {
    use toml::Value as V;
    let wrong = |value: &V| ScenarioError::WrongType {
        key: spec.key.to_string(),
        value: value.to_string(),
        expected: expected(&spec.kind),
    };
    let number = |range: &Range, value: &V| -> Result<f64, ScenarioError> {
        let x = match value {
            V::Float(x) => *x,
            V::Integer(i) => *i as f64,
            _ => return Err(wrong(value)),
        };
        if range.contains(x) {
            Ok(x)
        } else {
            Err(out_of_range(spec, range, value))
        }
    };
    match (&spec.kind, &value) {
        (Number(r), _) => Ok(V::Float(number(r, &value)?)),
        (List(r), V::Array(items)) => {
            let checked: Result<Vec<V>, _> =
                items.iter().map(|v| number(r, v).map(V::Float)).collect();
            Ok(V::Array(checked?))
        }
        (Integer(r), V::Integer(i)) if r.contains(*i as f64) => Ok(value),
        (Integer(r), V::Integer(_)) => Err(out_of_range(spec, r, &value)),
        (Bool, V::Boolean(_)) | (Text, V::String(_)) => Ok(value),
        (Choice(words), V::String(s)) if words.contains(&s.as_str()) => Ok(value),
        _ => Err(wrong(&value)),
    }
}

fn unknown_key(key: &str) -> ScenarioError {
    let suggestion = KEYS
        .iter()
        .map(|s| (strsim::jaro_winkler(key, s.key), s.key))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k.to_string());
    ScenarioError::UnknownKey {
        key: key.to_string(),
        suggestion,
    }
}

/// Parses `text` (a scenario file's contents; `source_name` for messages) into a checked table.
fn parse_table(text: &str, source_name: &str) -> Result<toml::Table, ScenarioError> {
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| ScenarioError::Syntax {
            source_name: source_name.to_string(),
            message: e.message().to_string(),
        })?;
    table
        .into_iter()
        .map(|(key, value)| {
            let spec = key_spec(&key).ok_or_else(|| unknown_key(&key))?;
            Ok((key, check_value(spec, value)?))
        })
        .collect()
}

/// Parses the VALUE of a `KEY=VALUE` assignment: a TOML value, or else a bare word.
fn parse_value(text: &str) -> toml::Value {
    format!("v = {text}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

impl Scenario {
    /// Reads a scenario from TOML text.
    ///
    /// # Errors
    /// Syntax, unknown keys, wrong types, out-of-range values, contradictions.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        Self::from_table(parse_table(text, source_name)?)
    }

    /// Reads a scenario file.
    ///
    /// # Errors
    /// As [`Scenario::from_toml`], or the file cannot be read.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// The scenario as one flat table (the form of a preset file).
    #[must_use]
    pub fn to_table(&self) -> toml::Table {
        let mut table = toml::Table::new();
        table.insert(
            "description".into(),
            toml::Value::String(self.description.clone()),
        );
        for part in [
            toml::Table::try_from(&self.params),
            toml::Table::try_from(&self.run),
        ] {
            // Both are plain structs of numbers, words and lists: serialising cannot fail.
            table.extend(part.unwrap_or_default());
        }
        table
    }

    /// The scenario as a preset file, with a header comment.
    #[must_use]
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(&self.to_table()).unwrap_or_default();
        format!("# geardyn scenario (keys: see `geardyn info --keys` or docs/model.md)\n{body}")
    }

    fn from_table(table: toml::Table) -> Result<Self, ScenarioError> {
        let mut model = toml::Table::new();
        let mut run = toml::Table::new();
        let mut description = String::new();
        for (key, value) in table {
            match key_spec(&key).map(|s| s.group) {
                Some(Group::Meta) => description = value.as_str().unwrap_or_default().to_string(),
                Some(Group::Model) => {
                    model.insert(key, value);
                }
                Some(Group::Run) => {
                    run.insert(key, value);
                }
                None => return Err(unknown_key(&key)),
            }
        }
        let conflict = |e: toml::de::Error| ScenarioError::Conflict(e.message().to_string());
        // A file that gives `speed` alone must not inherit the default `paper_speed`.
        let speed_only = model.contains_key("speed") && !model.contains_key("paper_speed");
        let mut params: Params = toml::Value::Table(model).try_into().map_err(conflict)?;
        if speed_only {
            params.paper_speed = None;
        }
        let scenario = Self {
            description,
            params,
            run: toml::Value::Table(run).try_into().map_err(conflict)?,
        };
        scenario.check_consistency()?;
        Ok(scenario)
    }

    /// Applies `KEY=VALUE` assignments (as `--set`): `speed` and `paper_speed` replace each other.
    ///
    /// # Errors
    /// As [`Scenario::from_toml`], or an assignment without `=`.
    pub fn with_assignments<S: AsRef<str>>(
        &self,
        assignments: &[S],
    ) -> Result<Self, ScenarioError> {
        let mut table = self.to_table();
        for assignment in assignments {
            let assignment = assignment.as_ref();
            let (key, value) = assignment
                .split_once('=')
                .ok_or_else(|| ScenarioError::Assignment(assignment.to_string()))?;
            let key = key.trim();
            let spec = key_spec(key).ok_or_else(|| unknown_key(key))?;
            let value = check_value(spec, parse_value(value.trim()))?;
            match key {
                "speed" => table.remove("paper_speed"),
                "paper_speed" => table.remove("speed"),
                _ => None,
            };
            table.insert(key.to_string(), value);
        }
        Self::from_table(table)
    }

    /// Sets one real-valued key (used by sweeps).
    ///
    /// # Errors
    /// As [`Scenario::with_assignments`].
    pub fn with_value(&self, key: &str, value: f64) -> Result<Self, ScenarioError> {
        self.with_assignments(&[format!("{key}={value:e}")])
    }

    /// Checks what single keys cannot: one speed, positive stiffness, positions on the shaft,
    /// a bounded number of steps.
    fn check_consistency(&self) -> Result<(), ScenarioError> {
        let p = &self.params;
        let conflict = |message: String| Err(ScenarioError::Conflict(message));
        match (p.speed, p.paper_speed) {
            (Some(_), Some(_)) => {
                return conflict("give either speed (Ω) or paper_speed (ω), not both".into());
            }
            (None, None) => return conflict("no speed: set speed (Ω) or paper_speed (ω)".into()),
            _ => {}
        }
        let harmonics: f64 = p.stiffness_harmonics.iter().sum();
        for (key, mean, amplitude) in [
            (
                "stiffness_amplitude",
                p.mesh_stiffness,
                p.stiffness_amplitude,
            ),
            (
                "pair2_stiffness_amplitude",
                p.pair2_mesh_stiffness.unwrap_or(p.mesh_stiffness),
                p.pair2_stiffness_amplitude.unwrap_or(p.stiffness_amplitude),
            ),
        ] {
            if amplitude + harmonics >= mean {
                return conflict(format!(
                    "{key} = {amplitude:e} N/m plus the harmonics ({harmonics:e} N/m) must stay below the mean stiffness {mean:e} N/m, or the mesh stiffness turns negative"
                ));
            }
        }
        for (key, x) in [
            ("pair1_position", p.pair1_position),
            ("pair2_position", p.pair2_position),
        ] {
            if x >= p.bearing_span {
                return conflict(format!(
                    "{key} = {x} m must lie inside the bearing span (0, {}) m",
                    p.bearing_span
                ));
            }
        }
        let r = &self.run;
        let steps = f64::from(r.steps_per_period)
            * (f64::from(r.transient_periods)
                + f64::from(r.record_periods)
                + f64::from(r.lyapunov_periods));
        if steps > MAX_TOTAL_STEPS {
            return conflict(format!(
                "steps_per_period × (transient_periods + record_periods + lyapunov_periods) = {steps:e} steps exceeds the limit {MAX_TOTAL_STEPS:e}"
            ));
        }
        Ok(())
    }
}

/// The presets shipped with geardyn (the files in `presets/`, compiled in).
pub const PRESETS: &[(&str, &str)] = &[
    ("paper-fig3", include_str!("../presets/paper-fig3.toml")),
    (
        "paper-fig3-uncoupled",
        include_str!("../presets/paper-fig3-uncoupled.toml"),
    ),
    ("paper-fig4", include_str!("../presets/paper-fig4.toml")),
    (
        "paper-fig4-uncoupled",
        include_str!("../presets/paper-fig4-uncoupled.toml"),
    ),
    (
        "linear-resonance",
        include_str!("../presets/linear-resonance.toml"),
    ),
    (
        "jump-phenomenon",
        include_str!("../presets/jump-phenomenon.toml"),
    ),
    (
        "period-doubling",
        include_str!("../presets/period-doubling.toml"),
    ),
    ("idle-rattle", include_str!("../presets/idle-rattle.toml")),
];

/// Loads a shipped preset by name.
///
/// # Errors
/// Unknown name, or a malformed preset (a bug caught by the tests).
pub fn preset(name: &str) -> Result<Scenario, ScenarioError> {
    let (_, text) =
        PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| ScenarioError::UnknownPreset {
                name: name.to_string(),
                available: PRESETS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
    Scenario::from_toml(text, &format!("preset {name}"))
}
