//! What `geardyn info --gearbox` says of a gearbox, typed (and serialised with these names for
//! `--json`): each mesh's geometry (G1)–(G4) and stiffness (G6)–(G10), and each rotor's speed
//! (G12). SI units, as the field names say.

use serde::Serialize;

use super::{Gearbox, Rotors, System};
use crate::gears::{MeshStiffness, Stiffness};

/// Harmonics of a mesh's stiffness the report lists.
pub const LISTED_HARMONICS: usize = 3;

/// The report of a gearbox.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// Each pair in mesh, in the file's order.
    pub meshes: Vec<MeshReport>,
    /// Each rotor (a shaft with its fixed and engaged gears, or a free gear).
    pub rotors: Vec<RotorReport>,
    /// The equations' coordinates (G14): lateral `y…`, then the meshes' `z1`, `z2`, …
    pub coordinates: Vec<String>,
    /// The whole gearbox's linear modes (M9), lowest first.
    pub modes: Vec<ModeReport>,
}

/// A linear mode of the whole gearbox (M9).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeReport {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Its shape over [`Report::coordinates`], the largest entry +1.
    pub shape: Vec<f64>,
}

impl ModeReport {
    /// The coordinate that moves most in it (its index in [`Report::coordinates`]).
    #[must_use]
    pub fn dominant(&self) -> usize {
        (0..self.shape.len())
            .max_by(|&a, &b| self.shape[a].abs().total_cmp(&self.shape[b].abs()))
            .unwrap_or(0)
    }
}

/// A pair in mesh: its gears and the numbers of §13, the pinion first in each pair of numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshReport {
    /// The gears' names, pinion first.
    pub gears: [String; 2],
    /// Their teeth.
    pub teeth: [u32; 2],
    /// Reference diameters d, m.
    pub reference_diameter_m: [f64; 2],
    /// Base diameters d_b, m.
    pub base_diameter_m: [f64; 2],
    /// Tip diameters d_a, m.
    pub tip_diameter_m: [f64; 2],
    /// Working centre distance a_w, m.
    pub centre_distance_m: f64,
    /// Transverse contact ratio ε_α.
    pub transverse_contact_ratio: f64,
    /// Overlap ratio ε_β.
    pub overlap_ratio: f64,
    /// Single stiffness c′, N/(mm µm) (G7).
    pub single_stiffness: f64,
    /// Mesh stiffness c_γα, N/(mm µm) (G8).
    pub mesh_stiffness: f64,
    /// Mean mesh stiffness k_m = c_γα b, N/m (G8).
    pub mean_stiffness_n_per_m: f64,
    /// Its first harmonics' amplitudes k_h, N/m (G10).
    pub stiffness_harmonics_n_per_m: Vec<f64>,
    /// Whether the pair is inside the fit of (G6) (x1 ≥ x2, −0.5 ≤ x1 + x2 ≤ 2).
    pub in_fit: bool,
}

/// A rotor and its speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RotorReport {
    /// Its shaft's name, or its free gear's.
    pub name: String,
    /// Its speed per unit speed of the input shaft (a magnitude).
    pub speed_ratio: f64,
}

impl Report {
    /// The report of `gearbox` (its stiffness without a line-load correction).
    #[must_use]
    pub fn of(gearbox: &Gearbox, rotors: &Rotors) -> Self {
        let meshes = gearbox
            .pairs
            .iter()
            .map(|p| {
                let stiffness = Stiffness::of(&p.pair, &p.geometry, None);
                let mesh = MeshStiffness::of(&p.pair, &p.geometry, &stiffness);
                let [a, b] = p.gears.map(|g| &gearbox.gears[g]);
                let (pinion, wheel) = if a.teeth <= b.teeth { (a, b) } else { (b, a) };
                let g = &p.geometry;
                MeshReport {
                    gears: [pinion.name.clone(), wheel.name.clone()],
                    teeth: p.pair.teeth,
                    reference_diameter_m: g.reference_diameter,
                    base_diameter_m: g.base_diameter,
                    tip_diameter_m: g.tip_diameter,
                    centre_distance_m: g.centre_distance,
                    transverse_contact_ratio: g.transverse_contact_ratio,
                    overlap_ratio: g.overlap_ratio,
                    single_stiffness: stiffness.single,
                    mesh_stiffness: stiffness.mesh,
                    mean_stiffness_n_per_m: mesh.mean(),
                    stiffness_harmonics_n_per_m: mesh.harmonics(LISTED_HARMONICS),
                    in_fit: stiffness.in_fit,
                }
            })
            .collect();
        let rotors = rotors
            .names
            .iter()
            .zip(&rotors.speed)
            .map(|(name, &speed_ratio)| RotorReport {
                name: name.clone(),
                speed_ratio,
            })
            .collect();
        let system = System::linear(gearbox);
        let (coordinates, modes) = system.map_or_else(Default::default, |system| {
            let hz = system.omega_n / std::f64::consts::TAU;
            let modes = (system.modes().into_iter())
                .map(|m| ModeReport {
                    frequency_hz: m.frequency * hz,
                    shape: m.shape,
                })
                .collect();
            (system.coordinates, modes)
        });
        Self {
            meshes,
            rotors,
            coordinates,
            modes,
        }
    }
}
