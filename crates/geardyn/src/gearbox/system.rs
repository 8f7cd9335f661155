//! A gearbox's equations as docs/model.md (M8) writes every model, built as (G15)–(G16):
//! q'' = c − diag(s) q − B F, δ = G q − e(τ), with q = (η, z) its lateral coordinates (G14)
//! and mesh coordinates (G12),
//! dimensionless as §2 (lengths in b_c, masses in the first pair's m_e, stiffnesses in its
//! k_m, time in its ω_n).

use nalgebra::{DMatrix, DVector};

use super::lateral::{self, LateralCoordinate};
use super::torsion::Torsion;
use super::{Gearbox, GearboxError, Rotors};
use crate::model::modal::{Mode, modes_of};
use crate::model::{MeshCoefficients, gcd};

/// The operating point: what a scenario gives of a gearbox's run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Operating {
    /// Ω, the first pair's mesh frequency over ω_n (docs/model.md §5).
    pub speed: f64,
    /// Input torque T_in on the input shaft, N m.
    pub input_torque: f64,
    /// Reference length b_c, m.
    pub reference_length: f64,
}

/// A gearbox's (M8) coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// The coordinates' names: lateral (`y…`) first, then the meshes' `z1`, `z2`, …
    pub coordinates: Vec<String>,
    /// s_j, stiffness over mass.
    pub support: DVector<f64>,
    /// B (coordinates × meshes): q''_j −= B_ji F_i.
    pub force_map: DMatrix<f64>,
    /// G (meshes × coordinates): δ_i = Σ_j G_ij q_j − e_i.
    pub gap_map: DMatrix<f64>,
    /// c_j, the static load over mass.
    pub load: DVector<f64>,
    /// Each pair's mesh, dimensionless (§2).
    pub meshes: Vec<MeshCoefficients>,
    /// Each mesh's periods in one period of the whole excitation (integers: the common period).
    pub cycles: Vec<u32>,
    /// The whole excitation's period, τ.
    pub excitation_period: f64,
    /// ω_n = sqrt(k_m/m_e) of the first pair, rad/s.
    pub omega_n: f64,
    /// m_e of the first pair: m_a m_b/(m_a + m_b) of its gears' J/r², kg.
    pub reference_mass: f64,
    /// The static equilibrium [q, q'] at mean stiffness without error, at rest (§3).
    pub equilibrium: Vec<f64>,
}

impl System {
    /// The equations of `gearbox` at `operating`.
    ///
    /// # Errors
    /// A pair whose damping or backlash the file does not give.
    pub fn of(gearbox: &Gearbox, operating: &Operating) -> Result<Self, GearboxError> {
        let rotors = Rotors::of(gearbox)?;
        let torsion = Torsion::of(gearbox, &rotors);
        let first = &gearbox.pairs[0];
        let torsional_mass = |side: usize| {
            let r = first.base_radius(side, &gearbox.gears);
            gearbox.gears[first.gears[side]].inertia / (r * r)
        };
        let (ma, mb) = (torsional_mass(0), torsional_mass(1));
        let me = ma * mb / (ma + mb);
        let km = first.mesh.stiffness;
        let bc = operating.reference_length;
        let lateral = lateral::coordinates(gearbox, me, km);
        let (nl, nm) = (lateral.len(), gearbox.pairs.len());
        let n = nl + nm;
        let mz = torsion.mass() / me;
        let mz_inverse = mz.try_inverse().unwrap_or_else(|| DMatrix::zeros(nm, nm));
        let output = gearbox.shafts.len() - 1;
        let generalised =
            torsion.forces(&torsion.balanced_torques(operating.input_torque, output)) / (km * bc);

        let mut gap_map = DMatrix::zeros(nm, n);
        for (j, coordinate) in lateral.iter().enumerate() {
            for (i, pair) in gearbox.pairs.iter().enumerate() {
                gap_map[(i, j)] = lateral_share(coordinate, pair.gears);
            }
        }
        let mut force_map = DMatrix::zeros(n, nm);
        let mut support = DVector::zeros(n);
        for (j, coordinate) in lateral.iter().enumerate() {
            support[j] = coordinate.stiffness / coordinate.mass;
            for i in 0..nm {
                force_map[(j, i)] = gap_map[(i, j)] / coordinate.mass;
            }
        }
        for i in 0..nm {
            gap_map[(i, nl + i)] = 1.0;
        }
        force_map.view_mut((nl, 0), (nm, nm)).copy_from(&mz_inverse);
        let mut load = DVector::zeros(n);
        load.rows_mut(nl, nm)
            .copy_from(&(&mz_inverse * &generalised));

        let meshes = mesh_coefficients(gearbox, &rotors, operating, km, me)?;
        let cycles = common_period(gearbox, &rotors);
        let excitation_period = f64::from(cycles[0]) * std::f64::consts::TAU / operating.speed;
        let equilibrium = equilibrium(&lateral, &gap_map, &meshes, &generalised, n);
        let mut coordinates: Vec<String> = lateral.into_iter().map(|c| c.name).collect();
        coordinates.extend((1..=nm).map(|i| format!("z{i}")));
        Ok(Self {
            coordinates,
            support,
            force_map,
            gap_map,
            load,
            meshes,
            cycles,
            excitation_period,
            omega_n: (km / me).sqrt(),
            reference_mass: me,
            equilibrium,
        })
    }
}

impl System {
    /// The linear equations of `gearbox` alone, for its natural frequencies (M9): b = 0 and no
    /// damping there, so a pair's damping and backlash, the speed and the torque do not enter
    /// and need not be given.
    #[must_use]
    pub fn linear(gearbox: &Gearbox) -> Option<Self> {
        let mut gearbox = gearbox.clone();
        for pair in &mut gearbox.pairs {
            pair.mesh.damping.get_or_insert(0.0);
            pair.mesh.backlash.get_or_insert(0.0);
        }
        let operating = Operating {
            speed: 1.0,
            input_torque: 0.0,
            reference_length: 1.0,
        };
        Self::of(&gearbox, &operating).ok()
    }

    /// D = diag(s) + B diag(κ) G (M9).
    #[must_use]
    pub fn linear_operator(&self) -> DMatrix<f64> {
        let stiffness =
            DVector::from_iterator(self.meshes.len(), self.meshes.iter().map(|m| m.stiffness));
        DMatrix::from_diagonal(&self.support)
            + &self.force_map * DMatrix::from_diagonal(&stiffness) * &self.gap_map
    }

    /// The linear modes (M9), frequencies over ω_n, lowest first.
    #[must_use]
    pub fn modes(&self) -> Vec<Mode> {
        modes_of(&self.linear_operator())
    }
}

/// How far mesh `[a, b]`'s deflection moves per unit of `coordinate`: y_a − y_b (G14).
fn lateral_share(coordinate: &LateralCoordinate, [a, b]: [usize; 2]) -> f64 {
    let of = |gear: usize| {
        coordinate
            .shape
            .iter()
            .find(|(g, _)| *g == gear)
            .map_or(0.0, |(_, s)| *s)
    };
    of(a) - of(b)
}

/// Each pair's mesh coefficients (§2): κ = k/k_m, ε_h = k_h/k, ζ = c/(2 sqrt(k_m m_e)),
/// b̃ = b/b_c, ẽ_h = e_h/b_c, and Ω_i = Ω n_i/n_0 with n_i the teeth of the pair's first gear
/// times its rotor's speed.
fn mesh_coefficients(
    gearbox: &Gearbox,
    rotors: &Rotors,
    operating: &Operating,
    km: f64,
    me: f64,
) -> Result<Vec<MeshCoefficients>, GearboxError> {
    let passes = |pair: &super::Pair| {
        let g = pair.gears[0];
        f64::from(gearbox.gears[g].teeth) * rotors.speed[rotors.of_gear[g]]
    };
    let reference_passes = passes(&gearbox.pairs[0]);
    let bc = operating.reference_length;
    (gearbox.pairs.iter().enumerate())
        .map(|(k, pair)| {
            let m = &pair.mesh;
            let missing = |key: &str, meaning| GearboxError::Missing {
                field: format!("pair[{k}].{key}"),
                meaning,
            };
            let damping = m
                .damping
                .ok_or_else(|| missing("damping", "mesh damping c, N s/m"))?;
            let backlash = m
                .backlash
                .ok_or_else(|| missing("backlash", "half backlash b, m"))?;
            Ok(MeshCoefficients {
                frequency: operating.speed * passes(pair) / reference_passes,
                stiffness: m.stiffness / km,
                stiffness_harmonics: (m.stiffness_harmonics.iter())
                    .map(|kh| kh / m.stiffness)
                    .collect(),
                error_harmonics: m.transmission_error.iter().map(|e| e / bc).collect(),
                damping_ratio: damping / (2.0 * (km * me).sqrt()),
                backlash: backlash / bc,
            })
        })
        .collect()
}

/// Each mesh's periods in the common period of all: with n_i = p_i/q_i tooth passes per input
/// turn, L = lcm q_i and a_i = n_i L, the common period is L/gcd(a) turns, a_i/gcd(a) periods
/// of mesh i.
fn common_period(gearbox: &Gearbox, rotors: &Rotors) -> Vec<u32> {
    let passes: Vec<(u64, u64)> = (gearbox.pairs.iter())
        .map(|pair| {
            let g = pair.gears[0];
            let (n, d) = rotors.speed_fraction[rotors.of_gear[g]];
            let n = n * u64::from(gearbox.gears[g].teeth);
            let common = gcd(n, d);
            (n / common, d / common)
        })
        .collect();
    let lcm = passes.iter().fold(1, |l, &(_, d)| l / gcd(l, d) * d);
    let turns: Vec<u64> = passes.iter().map(|&(n, d)| n * (lcm / d)).collect();
    let common = turns.iter().copied().fold(0, gcd);
    turns
        .iter()
        .map(|&a| u32::try_from(a / common).unwrap_or(u32::MAX))
        .collect()
}

/// The static equilibrium (§3): each mesh carries its generalised load F_i (the idle ones
/// none, δ_i = 0), δ_i = F_i/κ_i ± b̃_i; the lateral coordinates η_j = −Σ_i G_ij F_i / K_j;
/// z_i = δ_i − Σ_j G_ij η_j; at rest.
fn equilibrium(
    lateral: &[LateralCoordinate],
    gap_map: &DMatrix<f64>,
    meshes: &[MeshCoefficients],
    forces: &DVector<f64>,
    n: usize,
) -> Vec<f64> {
    let nl = lateral.len();
    let mut state = vec![0.0; 2 * n];
    for (j, coordinate) in lateral.iter().enumerate() {
        let load: f64 = (0..meshes.len()).map(|i| gap_map[(i, j)] * forces[i]).sum();
        state[j] = -load / coordinate.stiffness;
    }
    for (i, mesh) in meshes.iter().enumerate() {
        let f = forces[i];
        let deflection = if f == 0.0 {
            0.0
        } else {
            f / mesh.stiffness + mesh.backlash.copysign(f)
        };
        let lateral_part: f64 = (0..nl).map(|j| gap_map[(i, j)] * state[j]).sum();
        state[nl + i] = deflection - lateral_part;
    }
    state
}
