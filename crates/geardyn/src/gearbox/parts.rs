//! The dynamic data of a gearbox file's tables, checked and completed (docs/model.md §14): a
//! shaft's bending from its rigidity or its stiffness, a gear's mass and inertia (a steel disc
//! unless given), a pair's mesh stiffness (ISO 6336-1 unless given).

use super::{Gear, GearboxError, GearboxShaft, Lateral, PairEntry, PairMesh, ShaftEntry, within};
use crate::gears::{GearPair, Geometry, MeshStiffness, Stiffness};
use crate::model::coupling::Shaft;
use crate::schema::Range;

/// A shaft's span, m.
pub const SPAN: Range = Range::positive(10.0);
/// A shaft's flexural rigidity E I, N m².
pub const RIGIDITY: Range = Range::positive(1e9);
/// A shaft's lateral stiffness at its reference gear, N/m.
pub const LATERAL_STIFFNESS: Range = Range::positive(1e13);
/// Terms of a shaft's mode series.
pub const TERMS: Range = Range::closed(1.0, 100_000.0);
/// A shaft's or a gear's rotary inertia, kg m².
pub const INERTIA: Range = Range::closed(0.0, 100.0);
/// A gear's mass, kg.
pub const MASS: Range = Range::positive(1000.0);
/// A mean mesh stiffness, N/m.
pub const MESH_STIFFNESS: Range = Range::positive(1e11);
/// A harmonic's stiffness amplitude, N/m (of either sign: (G10)'s may be negative).
pub const AMPLITUDE: Range = Range::closed(-1e11, 1e11);
/// Mesh damping, N s/m.
pub const DAMPING: Range = Range::closed(0.0, 1e6);
/// Half backlash, m.
pub const BACKLASH: Range = Range::closed(0.0, 0.01);
/// A transmission-error amplitude, m.
pub const ERROR: Range = Range::closed(-0.01, 0.01);
/// Harmonics of (G10) a pair's stiffness takes when the file gives none.
pub const ISO_HARMONICS: usize = 3;
/// Density of steel, kg/m³, for the disc a gear is taken as when its file gives no mass.
pub const STEEL_DENSITY: f64 = 7850.0;

/// Shaft `k` of the file as read, its bending still to be scaled when the file gives its
/// lateral stiffness ([`scale_to_stiffness`]).
pub fn shaft(k: usize, entry: &ShaftEntry, lateral: Lateral) -> Result<GearboxShaft, GearboxError> {
    let span = within(format!("shaft[{k}].span"), entry.span, SPAN)?;
    let rigidity = match (entry.rigidity, entry.stiffness) {
        (Some(_), Some(_)) => return Err(both(k)),
        (Some(ei), None) => Some(within(format!("shaft[{k}].rigidity"), ei, RIGIDITY)?),
        (None, Some(stiffness)) => {
            within(
                format!("shaft[{k}].stiffness"),
                stiffness,
                LATERAL_STIFFNESS,
            )?;
            // Rigidity 1 for now: scaled once the reference gear is known.
            Some(1.0)
        }
        (None, None) if lateral == Lateral::Rigid => None,
        (None, None) => return Err(neither(k)),
    };
    if let Some(terms) = entry.terms {
        within(format!("shaft[{k}].terms"), f64::from(terms), TERMS)?;
    }
    Ok(GearboxShaft {
        name: entry.name.clone(),
        bending: rigidity.map(|rigidity| Shaft { span, rigidity }),
        terms: entry.terms,
        inertia: within(format!("shaft[{k}].inertia"), entry.inertia, INERTIA)?,
    })
}

fn both(k: usize) -> GearboxError {
    GearboxError::Bending {
        shaft: k,
        problem: "gives both rigidity and stiffness; give one".to_string(),
    }
}

fn neither(k: usize) -> GearboxError {
    GearboxError::Bending {
        shaft: k,
        problem: "gives neither rigidity (E I, N m²) nor stiffness (N/m at its reference gear); \
                  give one, or set lateral = \"rigid\""
            .to_string(),
    }
}

/// A shaft whose file gives its lateral stiffness k at its reference gear at `reference` (m):
/// E I such that 1/w(c, c) = k (M15), its influence coefficients scaling as 1/E I.
pub fn scale_to_stiffness(shaft: &mut GearboxShaft, stiffness: f64, reference: f64) {
    if let Some(bending) = &mut shaft.bending {
        bending.rigidity = stiffness * bending.influence(reference, reference, shaft.terms);
    }
}

/// Pair `k`'s mesh: the file's values checked, the stiffness ISO 6336-1's (G8), (G10) where
/// the file gives none.
pub fn pair_mesh(
    k: usize,
    entry: &PairEntry,
    pair: &GearPair,
    geometry: &Geometry,
) -> Result<PairMesh, GearboxError> {
    let iso = MeshStiffness::of(pair, geometry, &Stiffness::of(pair, geometry, None));
    let field = |key: &str| format!("pair[{k}].{key}");
    let stiffness = match entry.stiffness {
        Some(s) => within(field("stiffness"), s, MESH_STIFFNESS)?,
        None => iso.mean(),
    };
    let stiffness_harmonics = match &entry.stiffness_harmonics {
        Some(list) => every(&field("stiffness_harmonics"), list, AMPLITUDE)?,
        None => iso.harmonics(ISO_HARMONICS),
    };
    Ok(PairMesh {
        stiffness,
        stiffness_harmonics,
        damping: entry
            .damping
            .map(|c| within(field("damping"), c, DAMPING))
            .transpose()?,
        backlash: entry
            .backlash
            .map(|b| within(field("backlash"), b, BACKLASH))
            .transpose()?,
        transmission_error: every(
            &field("transmission_error"),
            &entry.transmission_error,
            ERROR,
        )?,
    })
}

fn every(field: &str, values: &[f64], range: Range) -> Result<Vec<f64>, GearboxError> {
    values
        .iter()
        .enumerate()
        .map(|(h, &v)| within(format!("{field}[{h}]"), v, range))
        .collect()
}

/// A gear's mass and inertia, kg and kg m²: the file's, or those of a solid steel disc of its
/// reference diameter d and the face width b of its widest pair, m = ρ π d² b / 4 and
/// J = m d² / 8.
pub fn mass_and_inertia(
    k: usize,
    mass: Option<f64>,
    inertia: Option<f64>,
    diameter: f64,
    face_width: f64,
) -> Result<(f64, f64), GearboxError> {
    let disc = STEEL_DENSITY * std::f64::consts::PI * diameter * diameter * face_width / 4.0;
    let mass = match mass {
        Some(m) => within(format!("gear[{k}].mass"), m, MASS)?,
        None => disc,
    };
    let inertia = match inertia {
        Some(j) => within(format!("gear[{k}].inertia"), j, INERTIA)?,
        None => disc * diameter * diameter / 8.0,
    };
    Ok((mass, inertia))
}

/// The reference diameter and widest face width of each gear over the pairs it is in.
pub fn gear_sizes(gears: &[Gear], pairs: &[super::Pair]) -> Vec<(f64, f64)> {
    let mut sizes = vec![(0.0, 0.0); gears.len()];
    for pair in pairs {
        let pinion = pair.pinion_side(gears);
        for (side, &g) in pair.gears.iter().enumerate() {
            let diameter = pair.geometry.reference_diameter[usize::from(side != pinion)];
            let (d, b) = &mut sizes[g];
            if *d == 0.0 {
                *d = diameter;
            }
            *b = f64::max(*b, pair.pair.face_width);
        }
    }
    sizes
}
