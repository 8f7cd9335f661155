//! The gears' lateral motion on their shafts (docs/model.md (G14)), as coordinates each with
//! a mass and a stiffness and the share of it each gear moves by: one a shaft in the paper's
//! static shape, or the shaft's modes.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::{Gearbox, Lateral, reference_gear};

/// One lateral coordinate: y_g = shape_g · η for each gear g it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralCoordinate {
    /// Its name: `y<shaft>` for a shaft's shape, `y<shaft>_<mode>` for a mode (from 1).
    pub name: String,
    /// Its mass over m_e.
    pub mass: f64,
    /// Its stiffness over k_m.
    pub stiffness: f64,
    /// (gear, shape): how far each gear on the shaft moves per unit of it.
    pub shape: Vec<(usize, f64)>,
}

/// Gears closer than this along a shaft (m) are one point of its bending.
const SAME_POSITION: f64 = 1e-9;

/// The lateral coordinates of `gearbox`, masses in `reference_mass` (kg) and stiffnesses in
/// `reference_stiffness` (N/m).
#[must_use]
pub fn coordinates(
    gearbox: &Gearbox,
    reference_mass: f64,
    reference_stiffness: f64,
) -> Vec<LateralCoordinate> {
    let mut out = Vec::new();
    for (s, shaft) in gearbox.shafts.iter().enumerate() {
        let (Some(bending), Some(reference)) = (
            shaft.bending,
            reference_gear(s, &gearbox.gears, &gearbox.pairs),
        ) else {
            continue;
        };
        let on_shaft: Vec<usize> = (0..gearbox.gears.len())
            .filter(|&g| gearbox.gears[g].shaft == s)
            .collect();
        let w = |x: f64, c: f64| bending.influence(x, c, shaft.terms);
        match gearbox.lateral {
            Lateral::Rigid => {}
            Lateral::Shape => {
                // y_g = α_g y_s, α_g = w(x_g, c_s)/w(c_s, c_s); M_s = Σ α_g² m_g, K_s = 1/w(c_s, c_s).
                let c = gearbox.gears[reference].position;
                let shape: Vec<(usize, f64)> = on_shaft
                    .iter()
                    .map(|&g| (g, w(gearbox.gears[g].position, c) / w(c, c)))
                    .collect();
                let mass = shape
                    .iter()
                    .map(|&(g, a)| a * a * gearbox.gears[g].mass)
                    .sum::<f64>();
                out.push(LateralCoordinate {
                    name: format!("y{}", s + 1),
                    mass: mass / reference_mass,
                    stiffness: 1.0 / w(c, c) / reference_stiffness,
                    shape,
                });
            }
            Lateral::Modes => out.extend(modes(
                gearbox,
                s,
                &on_shaft,
                &w,
                reference_mass,
                reference_stiffness,
            )),
        }
    }
    out
}

/// Shaft `s`'s modes: its gears' distinct positions x_p with their masses m_p, the
/// generalised eigenproblem K Φ = M Φ Λ of K = W⁻¹ (M15), solved as the symmetric
/// M^½ W M^½ = Q diag(1/λ) Qᵀ, Φ = M^−½ Q mass-normalised (ΦᵀMΦ = I), lowest first.
fn modes(
    gearbox: &Gearbox,
    s: usize,
    on_shaft: &[usize],
    w: &dyn Fn(f64, f64) -> f64,
    reference_mass: f64,
    reference_stiffness: f64,
) -> Vec<LateralCoordinate> {
    let mut points: Vec<(f64, f64)> = Vec::new();
    let mut point_of = Vec::new();
    for &g in on_shaft {
        let gear = &gearbox.gears[g];
        let p = match points
            .iter()
            .position(|(x, _)| (x - gear.position).abs() < SAME_POSITION)
        {
            Some(p) => p,
            None => {
                points.push((gear.position, 0.0));
                points.len() - 1
            }
        };
        points[p].1 += gear.mass / reference_mass;
        point_of.push(p);
    }
    let n = points.len();
    let root_mass = DVector::from_iterator(n, points.iter().map(|(_, m)| m.sqrt()));
    let scaled = DMatrix::from_fn(n, n, |i, j| {
        root_mass[i] * w(points[i].0, points[j].0) * reference_stiffness * root_mass[j]
    });
    let eigen = SymmetricEigen::new(scaled);
    let mut order: Vec<usize> = (0..n).collect();
    // The stiffest compliance first is the lowest frequency.
    order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
    order
        .iter()
        .enumerate()
        .map(|(k, &m)| {
            let mut phi: Vec<f64> = (0..n)
                .map(|p| eigen.eigenvectors[(p, m)] / root_mass[p])
                .collect();
            // A mode's sign: its largest deflection positive.
            let largest = phi
                .iter()
                .copied()
                .fold(0.0, |a: f64, v| if v.abs() > a.abs() { v } else { a });
            if largest < 0.0 {
                phi.iter_mut().for_each(|v| *v = -*v);
            }
            LateralCoordinate {
                name: format!("y{}_{}", s + 1, k + 1),
                mass: 1.0,
                stiffness: 1.0 / eigen.eigenvalues[m],
                shape: on_shaft
                    .iter()
                    .zip(&point_of)
                    .map(|(&g, &p)| (g, phi[p]))
                    .collect(),
            }
        })
        .collect()
}
