//! A gearbox file as written (TOML): its shafts, gears and pairs by name, every length in m and
//! angle in degrees (docs/model.md §14, (G11)). [`super::Gearbox::from_toml`] checks it.

use serde::Deserialize;

/// The file: `[[shaft]]`, `[[gear]]` and `[[pair]]` tables.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearboxFile {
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
    /// Flexural rigidity E I, N m².
    pub rigidity: f64,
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
}

fn twenty() -> f64 {
    20.0
}
