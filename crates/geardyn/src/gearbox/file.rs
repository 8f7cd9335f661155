//! A gearbox file as written (TOML): its shafts, gears and pairs by name, every length in m and
//! angle in degrees (docs/model.md §14, (G11)). [`super::Gearbox::from_toml`] checks it.

use serde::Deserialize;

/// The file: `[[shaft]]`, `[[gear]]` and `[[pair]]` tables, and how the shafts bend.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearboxFile {
    /// The gears' lateral motion (docs/model.md (G14)).
    #[serde(default)]
    pub lateral: Lateral,
    /// The shafts, the input first.
    pub shaft: Vec<ShaftEntry>,
    /// The gears.
    pub gear: Vec<GearEntry>,
    /// The pairs of gears in mesh.
    pub pair: Vec<PairEntry>,
}

/// A shaft on two bearings.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftEntry {
    /// Its name, which the gears name.
    pub name: String,
    /// Distance between its bearings, m.
    pub span: f64,
    /// Flexural rigidity E I, N m² (or [`Self::stiffness`]).
    pub rigidity: Option<f64>,
    /// Lateral stiffness at its reference gear, N/m: sets E I so that 1/w(c, c) is it (M15).
    pub stiffness: Option<f64>,
    /// Terms R of the mode series for w (M15); unset: its limit, the closed form.
    pub terms: Option<u32>,
    /// Rotary inertia of the shaft itself, kg m² (its gears' are theirs).
    #[serde(default)]
    pub inertia: f64,
}

/// How the gears move across their shafts (docs/model.md (G14)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lateral {
    /// Every gear on its shaft's bending, in the shaft's modes.
    #[default]
    Modes,
    /// One coordinate a shaft, at its reference gear, the others in that load's static shape
    /// (the paper's reduction, §4).
    Shape,
    /// Rigid shafts and supports: no lateral motion.
    Rigid,
}

/// How a gear sits on its shaft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mounting {
    /// Fixed to the shaft (cut on it, or keyed).
    Fixed,
    /// A loose gear on a needle bearing, idling.
    Free,
    /// A loose gear its synchroniser locks to the shaft.
    Engaged,
}

/// A gear.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearEntry {
    /// Its name, which the pairs name.
    pub name: String,
    /// The shaft it sits on.
    pub shaft: String,
    /// Its place along the shaft, m from the first bearing.
    pub position: f64,
    /// Its teeth.
    pub teeth: u32,
    /// Fixed, free or engaged.
    pub mounting: Mounting,
    /// Its profile shift coefficient x.
    #[serde(default)]
    pub profile_shift: f64,
    /// Its mass, kg (unset: a solid steel disc of its reference diameter and face width).
    pub mass: Option<f64>,
    /// Its rotary inertia, kg m² (unset: that disc's).
    pub inertia: Option<f64>,
}

/// Two gears in mesh, with the data the drawing gives both.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairEntry {
    /// The two gears' names.
    pub gears: [String; 2],
    /// Normal module m_n, m.
    pub module: f64,
    /// Normal pressure angle α_n, degrees.
    #[serde(default = "twenty")]
    pub pressure_angle: f64,
    /// Helix angle β, degrees (0: spur).
    #[serde(default)]
    pub helix_angle: f64,
    /// Common face width b, m.
    pub face_width: f64,
    /// Mean mesh stiffness k_m, N/m (unset: ISO 6336-1's c_γα b, (G8)).
    pub stiffness: Option<f64>,
    /// Stiffness amplitudes k_1, k_2, … of the mesh harmonics, N/m (M3) (unset: (G10)'s first
    /// three).
    pub stiffness_harmonics: Option<Vec<f64>>,
    /// Mesh damping c, N s/m (M4).
    pub damping: Option<f64>,
    /// Half backlash b, m (M2).
    pub backlash: Option<f64>,
    /// Transmission-error amplitudes e_1, e_2, … of the mesh harmonics, m (M3).
    #[serde(default)]
    pub transmission_error: Vec<f64>,
}

fn twenty() -> f64 {
    20.0
}
