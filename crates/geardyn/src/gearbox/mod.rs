//! A gearbox as its drawing gives it: shafts on two bearings, gears fixed, free or engaged on
//! them, pairs in mesh (docs/model.md §14, (G11)); read from its file ([`GearboxFile`]), checked with
//! one line naming the key for each fault, and joined into rotors on a mesh tree ([`Rotors`],
//! (G12)); [`Report`] is what `geardyn info --gearbox` says of it. Each pair's geometry and
//! stiffness are [`crate::gears`]'.

pub mod file;
mod lateral;
mod parts;
mod report;
mod system;
mod torsion;
mod tree;

pub use file::{GearEntry, GearboxFile, Lateral, Mounting, PairEntry, ShaftEntry};
pub use parts::{
    AMPLITUDE, BACKLASH, DAMPING, ERROR, INERTIA, ISO_HARMONICS, LATERAL_STIFFNESS, MASS,
    MESH_STIFFNESS, RIGIDITY, SPAN, STEEL_DENSITY, TERMS,
};
pub use report::{LISTED_HARMONICS, MeshReport, ModeReport, Report, RotorReport};
pub use system::{Operating, System};
pub use tree::Rotors;

use crate::gears::{GearError, GearPair, Geometry};
use crate::model::coupling::Shaft;
use crate::schema::{Range, short_number};

/// A checked gearbox: every name resolved, every pair a gear pair with its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Gearbox {
    /// How the gears move across their shafts (G14).
    pub lateral: Lateral,
    /// The shafts, the input first and the output last.
    pub shafts: Vec<GearboxShaft>,
    /// The gears, as the file gives them.
    pub gears: Vec<Gear>,
    /// The pairs in mesh.
    pub pairs: Vec<Pair>,
}

/// A shaft on two bearings.
#[derive(Debug, Clone, PartialEq)]
pub struct GearboxShaft {
    /// Its name.
    pub name: String,
    /// Its bending (M15): span and E I (none when the shafts are rigid, [`Lateral::Rigid`]).
    pub bending: Option<Shaft>,
    /// Terms R of the mode series for its influence coefficients; `None` the closed form.
    pub terms: Option<u32>,
    /// Its own rotary inertia, kg m².
    pub inertia: f64,
}

/// A gear on its shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// Its name.
    pub name: String,
    /// Index of its shaft in [`Gearbox::shafts`].
    pub shaft: usize,
    /// Its place along the shaft, m from the first bearing.
    pub position: f64,
    /// Its teeth.
    pub teeth: u32,
    /// Fixed, free or engaged.
    pub mounting: Mounting,
    /// Its mass, kg.
    pub mass: f64,
    /// Its rotary inertia, kg m².
    pub inertia: f64,
}

/// Two gears in mesh: the gears' indices in [`Gearbox::gears`] as the file names them, and the
/// pair as a gear pair (the pinion, the fewer teeth, first) with its geometry (G1)–(G5).
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    /// The two gears.
    pub gears: [usize; 2],
    /// As a gear pair, pinion first.
    pub pair: GearPair,
    /// Its geometry.
    pub geometry: Geometry,
    /// Its mesh: stiffness, damping, backlash and error (M2)–(M4).
    pub mesh: PairMesh,
}

/// A pair's mesh in SI units (M2)–(M4); damping and backlash as the file gives them (the
/// dynamics need both, [`System::of`] says which is missing).
#[derive(Debug, Clone, PartialEq)]
pub struct PairMesh {
    /// Mean stiffness k_m, N/m.
    pub stiffness: f64,
    /// Stiffness amplitudes k_h of harmonics h = 1, 2, …, N/m.
    pub stiffness_harmonics: Vec<f64>,
    /// Damping c, N s/m.
    pub damping: Option<f64>,
    /// Half backlash b, m.
    pub backlash: Option<f64>,
    /// Transmission-error amplitudes e_h of harmonics h = 1, 2, …, m.
    pub transmission_error: Vec<f64>,
}

impl Pair {
    /// Which of the pair's gears, 0 or 1 in [`Pair::gears`], is its gear pair's pinion.
    #[must_use]
    pub fn pinion_side(&self, gearbox_gears: &[Gear]) -> usize {
        let [a, b] = self.gears.map(|g| gearbox_gears[g].teeth);
        usize::from(a > b)
    }

    /// Base radius of the pair's gear on `side` (0 or 1 in [`Pair::gears`]), m (G2).
    #[must_use]
    pub fn base_radius(&self, side: usize, gearbox_gears: &[Gear]) -> f64 {
        let pinion = self.pinion_side(gearbox_gears);
        self.geometry.base_diameter[usize::from(side != pinion)] / 2.0
    }
}

/// Why a gearbox file is not a gearbox: each names the table and key (`gear[2].shaft`), the
/// value and what it may be.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GearboxError {
    /// Not TOML of a gearbox's tables.
    #[error("line {line}: {message}")]
    Syntax {
        /// Its line, from 1.
        line: usize,
        /// What is wrong, as the TOML reader says it.
        message: String,
    },
    /// A value outside its range.
    #[error("{field} = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The table and key.
        field: String,
        /// The value.
        value: String,
        /// What it may be.
        range: Range,
    },
    /// A name that no shaft or gear has, or one given twice.
    #[error("{field} = \"{name}\": {problem}")]
    Name {
        /// The table and key.
        field: String,
        /// The name given.
        name: String,
        /// What is wrong with it, and the names there are.
        problem: String,
    },
    /// Two gears of one pair on one shaft.
    #[error("pair[{pair}].gears: \"{}\" and \"{}\" are both on the shaft \"{shaft}\"; a pair meshes gears of two shafts", .gears[0], .gears[1])]
    SameShaft {
        /// The pair.
        pair: usize,
        /// Its gears' names.
        gears: [String; 2],
        /// Their shaft.
        shaft: String,
    },
    /// Two engaged gears on one shaft: the gearbox would lock.
    #[error(
        "gear[{gear}].mounting = \"engaged\": \"{name}\" and \"{other}\" are both engaged on the shaft \"{shaft}\", which locks the gearbox; engage one"
    )]
    TwoEngaged {
        /// The second engaged gear.
        gear: usize,
        /// Its name.
        name: String,
        /// The first.
        other: String,
        /// Their shaft.
        shaft: String,
    },
    /// A gear in no pair.
    #[error("gear[{gear}] \"{name}\" meshes with no gear: name it in a pair or leave it out")]
    Unmeshed {
        /// The gear.
        gear: usize,
        /// Its name.
        name: String,
    },
    /// A pair that is no gear pair (teeth, face width, undercut, contact ratio, …).
    #[error("pair[{pair}] (\"{}\", \"{}\"): {source}", .gears[0], .gears[1])]
    Pair {
        /// The pair.
        pair: usize,
        /// Its gears' names.
        gears: [String; 2],
        /// What is wrong with it.
        source: GearError,
    },
    /// Meshes that close a loop of rotors (G12).
    #[error(
        "pair[{pair}] closes a loop of meshes: its gears turn together already through other pairs, so the gearbox would lock"
    )]
    Loop {
        /// The pair that closes it.
        pair: usize,
    },
    /// A shaft's bending given twice or not at all.
    #[error("shaft[{shaft}] {problem}")]
    Bending {
        /// The shaft.
        shaft: usize,
        /// What is wrong.
        problem: String,
    },
    /// A value the dynamics need that the file does not give.
    #[error("{field} is not given: the dynamics need it ({meaning})")]
    Missing {
        /// The table and key.
        field: String,
        /// What it is, with its unit.
        meaning: &'static str,
    },
    /// Rotors the input does not drive.
    #[error(
        "\"{name}\" is not driven from the input shaft \"{input}\": no chain of pairs joins them"
    )]
    Apart {
        /// A rotor the input does not reach (its shaft's or its gear's name).
        name: String,
        /// The input shaft.
        input: String,
    },
}

fn within(field: String, value: f64, range: Range) -> Result<f64, GearboxError> {
    if range.contains(value) {
        Ok(value)
    } else {
        Err(GearboxError::OutOfRange {
            field,
            value: short_number(value),
            range,
        })
    }
}

/// The index of `name` among `names`, or the error naming `field` and the names there are.
fn find(field: String, name: &str, names: &[&str], what: &str) -> Result<usize, GearboxError> {
    names.iter().position(|n| *n == name).ok_or_else(|| {
        let known = names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>();
        GearboxError::Name {
            field,
            name: name.to_string(),
            problem: format!(
                "no {what} has that name; the {what}s are {}",
                known.join(", ")
            ),
        }
    })
}

/// The first name given twice among `names`, as an error of `table[k].name`.
fn unique(table: &str, names: &[&str]) -> Result<(), GearboxError> {
    for (k, name) in names.iter().enumerate() {
        if names[..k].contains(name) {
            return Err(GearboxError::Name {
                field: format!("{table}[{k}].name"),
                name: (*name).to_string(),
                problem: format!("another {table} has that name"),
            });
        }
    }
    Ok(())
}

impl Gearbox {
    /// The gearbox of a file's text.
    ///
    /// # Errors
    /// The first fault, naming its table and key: TOML that is not a gearbox's, a value out of
    /// range, an unknown or repeated name, a pair on one shaft, two engaged gears on a shaft, a
    /// gear in no pair, a pair that is no gear pair ([`GearError`]), a loop of meshes, a rotor
    /// the input does not drive.
    pub fn from_toml(text: &str) -> Result<Self, GearboxError> {
        let file: GearboxFile = toml::from_str(text).map_err(|e| GearboxError::Syntax {
            line: e
                .span()
                .map_or(1, |s| text[..s.start].matches('\n').count() + 1),
            message: e.message().to_string(),
        })?;
        Self::of(&file)
    }

    /// The gearbox `file` describes.
    ///
    /// # Errors
    /// As [`Gearbox::from_toml`], but for the syntax.
    pub fn of(file: &GearboxFile) -> Result<Self, GearboxError> {
        let shaft_names: Vec<&str> = file.shaft.iter().map(|s| s.name.as_str()).collect();
        let gear_names: Vec<&str> = file.gear.iter().map(|g| g.name.as_str()).collect();
        unique("shaft", &shaft_names)?;
        unique("gear", &gear_names)?;
        let mut shafts = (file.shaft.iter().enumerate())
            .map(|(k, s)| parts::shaft(k, s, file.lateral))
            .collect::<Result<Vec<_>, _>>()?;
        let mut gears: Vec<Gear> = Vec::new();
        for (k, g) in file.gear.iter().enumerate() {
            let shaft = find(format!("gear[{k}].shaft"), &g.shaft, &shaft_names, "shaft")?;
            let span = file.shaft[shaft].span;
            let position = within(
                format!("gear[{k}].position"),
                g.position,
                Range::open(0.0, span),
            )?;
            if g.mounting == Mounting::Engaged
                && let Some(other) = gears
                    .iter()
                    .find(|o| o.shaft == shaft && o.mounting == Mounting::Engaged)
            {
                return Err(GearboxError::TwoEngaged {
                    gear: k,
                    name: g.name.clone(),
                    other: other.name.clone(),
                    shaft: g.shaft.clone(),
                });
            }
            gears.push(Gear {
                name: g.name.clone(),
                shaft,
                position,
                teeth: g.teeth,
                mounting: g.mounting,
                mass: 0.0,
                inertia: 0.0,
            });
        }
        let mut pairs = Vec::new();
        for (k, p) in file.pair.iter().enumerate() {
            let [a, b] =
                [0, 1].map(|i| find(format!("pair[{k}].gears"), &p.gears[i], &gear_names, "gear"));
            let gears_of = [a?, b?];
            if gears[gears_of[0]].shaft == gears[gears_of[1]].shaft {
                return Err(GearboxError::SameShaft {
                    pair: k,
                    gears: p.gears.clone(),
                    shaft: file.gear[gears_of[0]].shaft.clone(),
                });
            }
            let pair = gear_pair(p, gears_of.map(|g| &file.gear[g]));
            let geometry = Geometry::of(&pair).map_err(|source| GearboxError::Pair {
                pair: k,
                gears: p.gears.clone(),
                source,
            })?;
            let mesh = parts::pair_mesh(k, p, &pair, &geometry)?;
            pairs.push(Pair {
                gears: gears_of,
                pair,
                geometry,
                mesh,
            });
        }
        if let Some(k) = (0..gears.len()).find(|&g| pairs.iter().all(|p| !p.gears.contains(&g))) {
            return Err(GearboxError::Unmeshed {
                gear: k,
                name: gears[k].name.clone(),
            });
        }
        let sizes = parts::gear_sizes(&gears, &pairs);
        for (k, (gear, (diameter, width))) in gears.iter_mut().zip(sizes).enumerate() {
            let entry = &file.gear[k];
            (gear.mass, gear.inertia) =
                parts::mass_and_inertia(k, entry.mass, entry.inertia, diameter, width)?;
        }
        for (k, shaft) in shafts.iter_mut().enumerate() {
            if let (Some(stiffness), Some(reference)) =
                (file.shaft[k].stiffness, reference_gear(k, &gears, &pairs))
            {
                parts::scale_to_stiffness(shaft, stiffness, gears[reference].position);
            }
        }
        let gearbox = Self {
            lateral: file.lateral,
            shafts,
            gears,
            pairs,
        };
        Rotors::of(&gearbox)?;
        Ok(gearbox)
    }
}

/// The reference gear of shaft `shaft` (G14): its gear in the first pair, in the file's
/// order, with a gear on it.
#[must_use]
pub fn reference_gear(shaft: usize, gears: &[Gear], pairs: &[Pair]) -> Option<usize> {
    pairs
        .iter()
        .flat_map(|p| p.gears)
        .find(|&g| gears[g].shaft == shaft)
}

/// `entry` of the gears `[a, b]` as a gear pair, the pinion (the fewer teeth) first.
fn gear_pair(entry: &PairEntry, [a, b]: [&GearEntry; 2]) -> GearPair {
    let (pinion, wheel) = if a.teeth <= b.teeth { (a, b) } else { (b, a) };
    let mut pair = GearPair::new(entry.module, [pinion.teeth, wheel.teeth], entry.face_width);
    pair.pressure_angle = entry.pressure_angle;
    pair.helix_angle = entry.helix_angle;
    pair.profile_shift = [pinion.profile_shift, wheel.profile_shift];
    pair
}
