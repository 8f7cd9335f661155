//! The gear models of docs/model.md: parameters, derived quantities, the equations of motion and
//! their linearisation.
//!
//! [`Params`] (SI) → [`Coefficients`] (dimensionless, docs/model.md §2) → [`Model`] (one of four
//! [`GearTrain`] shapes). Generic code runs on a concrete train through [`crate::with_model!`].

pub mod coupling;
pub(crate) mod derived;
pub(crate) mod modal;
pub(crate) mod observables;
pub(crate) mod params;
pub(crate) mod train;

pub use derived::{Coefficients, Geometry, MeshCoefficients, ModelKind, gcd, speed_from_paper};
pub use modal::Mode;
pub use observables::{
    Dimension, Observable, ObservableName, Quantity, Scales, UnitSystem, phase_pair,
};
pub use params::{CouplingForm, Pair2, Params, Supports};
pub use train::{Entry, GearTrain, Mesh, MeshForcing, Structure, backlash};

/// A gear model of any of the four shapes, ready to integrate.
#[derive(Debug, Clone, PartialEq)]
pub enum Model {
    /// Uncoupled pair, elastic supports: y1p, y1g, z1.
    Single(GearTrain<6, 1>),
    /// Uncoupled pair, rigid supports: z1 (the classic one-degree-of-freedom gear pair).
    SingleRigid(GearTrain<2, 1>),
    /// Coupled AMT, elastic supports: y1p, y1g, z1, z2.
    Coupled(GearTrain<8, 2>),
    /// Coupled AMT, rigid supports: z1, z2.
    CoupledRigid(GearTrain<4, 2>),
}

/// Runs `$body` with `$sys` bound to the concrete [`GearTrain`] inside a [`Model`].
#[macro_export]
macro_rules! with_model {
    ($model:expr, $sys:ident => $body:expr) => {
        match $model {
            $crate::model::Model::Single($sys) => $body,
            $crate::model::Model::SingleRigid($sys) => $body,
            $crate::model::Model::Coupled($sys) => $body,
            $crate::model::Model::CoupledRigid($sys) => $body,
        }
    };
}

fn mesh(c: &MeshCoefficients, excitation_period: f64) -> Mesh {
    Mesh {
        frequency: c.frequency,
        // Ω_i T / 2π: an integer by the choice of T (pair 1's period times
        // common_period_meshes), up to the rounding of Ω_i and T.
        cycles: (c.frequency * excitation_period / std::f64::consts::TAU).round() as u32,
        stiffness: c.stiffness,
        stiffness_harmonics: c
            .stiffness_harmonics
            .iter()
            .map(|eps| eps * c.stiffness)
            .collect(),
        error_harmonics: c.error_harmonics.iter().copied().collect(),
        damping: 2.0 * c.damping_ratio,
        backlash: c.backlash,
    }
}

/// Inverse of a 2×2 matrix.
fn invert2(m: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    [
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ]
}

/// Acceleration maps of the torsional coordinates (z1, z2): `z'' = load − B F`.
struct Torsion {
    force_map: [[f64; 2]; 2],
    load: [f64; 2],
}

impl Torsion {
    /// Lagrange form: M_z z'' = [F̃ − F1, −F2] (docs/model.md (M6)).
    fn lagrange(mz: [[f64; 2]; 2], fm: f64) -> Self {
        let inv = invert2(mz);
        Self {
            force_map: inv,
            load: [inv[0][0] * fm, inv[1][0] * fm],
        }
    }

    /// Paper form: z1'' = a_p − a_g, z2'' = −F2/m_c − β a_g with a_p = (F̃ − F1)/m_a,
    /// a_g = (F1 − F̃)/m_b (docs/model.md (M7), eq. 11 as printed).
    fn paper(c: &Coefficients) -> Self {
        let relative = 1.0 / c.ma + 1.0 / c.mb;
        Self {
            force_map: [[relative, 0.0], [c.beta / c.mb, 1.0 / c.mc]],
            load: [relative * c.fm, c.beta * c.fm / c.mb],
        }
    }
}

/// The structural zeros and ±1 of the coefficients [`build`] writes for the shape with
/// `coordinates` coordinates and `meshes` meshes (each of the four shapes has its own
/// count), whatever the parameters: the B of the coupled models stays dense (the paper's
/// form has zeros there, the Lagrange form none).
#[must_use]
pub const fn structure(coordinates: usize, meshes: usize) -> Structure {
    use Entry::{Any, MinusOne, One, Zero};
    let unused = [Any; 4];
    match (coordinates, meshes) {
        // y1p, y1g, z1: δ1 = y1p − y1g + z1; z1'' = F̃ − F1.
        (3, 1) => Structure {
            gap_map: [[One, MinusOne, One, Any], unused],
            force_map: [[Any, Any], [Any, Any], [One, Any], [Any, Any]],
            support: [Any, Any, Zero, Any],
            load: [Zero, Zero, Any, Any],
        },
        // z1.
        (1, 1) => Structure {
            gap_map: [[One, Any, Any, Any], unused],
            force_map: [[One, Any], [Any, Any], [Any, Any], [Any, Any]],
            support: [Zero, Any, Any, Any],
            load: [Any; 4],
        },
        // y1p, y1g, z1, z2: δ1 = y1p − y1g + z1, δ2 = α(y1p − y1g) + z2.
        (4, 2) => Structure {
            gap_map: [[One, MinusOne, One, Zero], [Any, Any, Zero, One]],
            force_map: [[Any; 2]; 4],
            support: [Any, Any, Zero, Zero],
            load: [Zero, Zero, Any, Any],
        },
        // z1, z2.
        (2, 2) => Structure {
            gap_map: [[One, Zero, Any, Any], [Zero, One, Any, Any]],
            force_map: [[Any; 2]; 4],
            support: [Zero, Zero, Any, Any],
            load: [Any; 4],
        },
        _ => Structure::DENSE,
    }
}

/// Builds the model of docs/model.md §3 selected by `c.model`, with its static-equilibrium start.
#[must_use]
pub fn build(c: &Coefficients) -> Model {
    let elastic = c.model.supports == Supports::Elastic;
    let excitation_period = c.mesh_period() * f64::from(c.common_period_meshes);
    let mesh1 = mesh(&c.meshes[0], excitation_period);
    // Static equilibrium (docs/model.md §3, "Initial state"): F1 = F̃ at mean stiffness, δ2 = 0, at rest.
    let (y1p, y1g) = if elastic {
        (-c.fm / c.ks, c.fm / c.ks)
    } else {
        (0.0, 0.0)
    };
    let z1 = c.fm / mesh1.stiffness + mesh1.backlash - (y1p - y1g);
    let z2 = -c.alpha * (y1p - y1g);
    let support = [c.ks / c.m1, c.ks / c.m2, 0.0, 0.0];
    if !c.model.coupled {
        return if elastic {
            Model::Single(GearTrain {
                coordinates: c.model.coordinates(),
                support,
                force_map: [[1.0 / c.m1], [-1.0 / c.m2], [1.0], [0.0]],
                gap_map: [[1.0, -1.0, 1.0, 0.0]],
                load: [0.0, 0.0, c.fm, 0.0],
                meshes: [mesh1],
                excitation_period,
                excitation_meshes: c.common_period_meshes,
                equilibrium: [y1p, y1g, z1, 0.0, 0.0, 0.0],
            })
        } else {
            Model::SingleRigid(GearTrain {
                coordinates: c.model.coordinates(),
                support: [0.0; 4],
                force_map: [[1.0], [0.0], [0.0], [0.0]],
                gap_map: [[1.0, 0.0, 0.0, 0.0]],
                load: [c.fm, 0.0, 0.0, 0.0],
                meshes: [mesh1],
                excitation_period,
                excitation_meshes: c.common_period_meshes,
                equilibrium: [z1, 0.0],
            })
        };
    }
    let mesh2 = mesh(&c.meshes[1], excitation_period);
    let (torsion, shafts_feel_idle_mesh) = match (c.model.form, c.mz) {
        (CouplingForm::Lagrange, Some(mz)) => (Torsion::lagrange(mz, c.fm), 1.0),
        _ => (Torsion::paper(c), 0.0),
    };
    let [[b11, b12], [b21, b22]] = torsion.force_map;
    if elastic {
        let back = shafts_feel_idle_mesh * c.alpha;
        Model::Coupled(GearTrain {
            coordinates: c.model.coordinates(),
            support,
            force_map: [
                [1.0 / c.m1, back / c.m1],
                [-1.0 / c.m2, -back / c.m2],
                [b11, b12],
                [b21, b22],
            ],
            gap_map: [[1.0, -1.0, 1.0, 0.0], [c.alpha, -c.alpha, 0.0, 1.0]],
            load: [0.0, 0.0, torsion.load[0], torsion.load[1]],
            meshes: [mesh1, mesh2],
            excitation_period,
            excitation_meshes: c.common_period_meshes,
            equilibrium: [y1p, y1g, z1, z2, 0.0, 0.0, 0.0, 0.0],
        })
    } else {
        Model::CoupledRigid(GearTrain {
            coordinates: c.model.coordinates(),
            support: [0.0; 4],
            force_map: [[b11, b12], [b21, b22], [0.0, 0.0], [0.0, 0.0]],
            gap_map: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]],
            load: [torsion.load[0], torsion.load[1], 0.0, 0.0],
            meshes: [mesh1, mesh2],
            excitation_period,
            excitation_meshes: c.common_period_meshes,
            equilibrium: [z1, z2, 0.0, 0.0],
        })
    }
}

impl Model {
    /// Coordinate names.
    #[must_use]
    pub fn coordinates(&self) -> &'static [&'static str] {
        with_model!(self, sys => sys.coordinates)
    }

    /// Number of meshes (1 or 2).
    #[must_use]
    pub fn mesh_count(&self) -> usize {
        with_model!(self, sys => sys.meshes.len())
    }

    /// Static-equilibrium state (docs/model.md §3, "Initial state").
    #[must_use]
    pub fn equilibrium(&self) -> Vec<f64> {
        with_model!(self, sys => sys.equilibrium.to_vec())
    }

    /// Period of the complete excitation, τ.
    #[must_use]
    pub fn excitation_period(&self) -> f64 {
        with_model!(self, sys => sys.excitation_period)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{PRESETS, preset};
    use std::f64::consts::TAU;

    /// Every shape the builder makes, in both coupling forms and at every preset's
    /// parameters (and some others), has the coefficients [`structure`] declares, and each
    /// mesh the whole number of periods in the excitation's period its `cycles` says.
    #[test]
    fn every_built_model_has_its_declared_structure() {
        let mut shapes = std::collections::BTreeSet::new();
        for (name, _) in PRESETS {
            for model in [
                "coupled=false supports=elastic",
                "coupled=false supports=rigid",
                "coupled=true supports=elastic coupling_form=lagrange",
                "coupled=true supports=elastic coupling_form=paper",
                "coupled=true supports=rigid coupling_form=lagrange",
                "coupled=true supports=rigid coupling_form=paper",
            ] {
                for extra in ["", "transmission_error=0", "backlash=1e-4 input_torque=7"] {
                    // An observable every shape has (idle-rattle's δ2 is pair 2's).
                    let assignments: Vec<&str> = model
                        .split(' ')
                        .chain(extra.split_whitespace())
                        .chain(["observable=delta1"])
                        .collect();
                    let scenario = preset(name)
                        .and_then(|s| s.with_assignments(&assignments))
                        .expect("scenario");
                    let built = build(&Coefficients::new(&scenario.params));
                    let admitted = crate::with_model!(&built, train => {
                        shapes.insert(train.coordinates.len() * 10 + train.meshes.len());
                        for mesh in &train.meshes {
                            let cycles = mesh.frequency * train.excitation_period / TAU;
                            assert!((cycles - f64::from(mesh.cycles)).abs() < 1e-9, "{name}");
                        }
                        structure(train.coordinates.len(), train.meshes.len()).admits(train)
                    });
                    assert!(admitted, "{name} {model} {extra}");
                }
            }
        }
        assert_eq!(shapes.len(), 4, "{shapes:?}");
    }

    /// Every shape's observables are named ([`ObservableName`]): 2n + 3·meshes + 1 of them,
    /// as many as a train observes.
    #[test]
    fn every_shape_names_all_its_observables() {
        for (coupled, supports) in [
            (false, Supports::Elastic),
            (false, Supports::Rigid),
            (true, Supports::Elastic),
            (true, Supports::Rigid),
        ] {
            let kind = ModelKind {
                coupled,
                supports,
                ..ModelKind::default()
            };
            let n = kind.coordinates().len();
            assert_eq!(
                kind.observables().len(),
                2 * n + 3 * kind.meshes() + 1,
                "{kind:?}"
            );
        }
    }

    /// A coefficient other than the structure says is noticed.
    #[test]
    fn a_coefficient_off_its_structure_is_not_admitted() {
        let scenario = preset("paper-fig4").expect("preset");
        let Model::Coupled(mut train) = build(&Coefficients::new(&scenario.params)) else {
            panic!("coupled");
        };
        assert!(structure(4, 2).admits(&train));
        train.gap_map[1][3] = 0.5;
        assert!(!structure(4, 2).admits(&train));
        assert!(Structure::DENSE.admits(&train));
    }
}
