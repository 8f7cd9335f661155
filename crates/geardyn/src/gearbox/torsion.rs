//! The rotors' rotation in mesh coordinates and its reduction (docs/model.md (G12)–(G13)):
//! θ = A z + ρ φ, the rigid rotation φ removed with zero momentum about it, leaving
//! M_z = AᵀJA − AᵀJρ ρᵀJA / (ρᵀJρ) and the torques' generalised forces Aᵀτ.

use nalgebra::{DMatrix, DVector};

use super::{Gearbox, Mounting, Rotors};

/// The torsion of a gearbox in its mesh coordinates z_i = r_a θ_A − r_b θ_B (m), every rotor's
/// angle θ (rad) counted in the sense of its rigid rotation.
#[derive(Debug, Clone, PartialEq)]
pub struct Torsion {
    /// A (rotors × meshes, 1/m): θ = A z + ρ φ with the input's angle φ.
    pub angles: DMatrix<f64>,
    /// ρ: each rotor's speed per unit input speed.
    pub rigid: DVector<f64>,
    /// J: each rotor's inertia, kg m² (its shaft's and its fixed and engaged gears', or its
    /// free gear's).
    pub inertia: DVector<f64>,
}

impl Torsion {
    /// The torsion of `gearbox` on its rotors' tree `rotors`.
    #[must_use]
    pub fn of(gearbox: &Gearbox, rotors: &Rotors) -> Self {
        let n = rotors.names.len();
        let mut inertia = DVector::zeros(n);
        for (r, shaft) in gearbox.shafts.iter().enumerate() {
            inertia[r] = shaft.inertia;
        }
        for (g, gear) in gearbox.gears.iter().enumerate() {
            debug_assert!(gear.mounting == Mounting::Free || rotors.of_gear[g] == gear.shaft);
            inertia[rotors.of_gear[g]] += gear.inertia;
        }
        let meshes = gearbox.pairs.len();
        let mut angles = DMatrix::zeros(n, meshes);
        let mut reached = vec![false; n];
        reached[0] = true;
        // Outward from the input along the tree: mesh i fixes the angle of the rotor it
        // reaches, θ_B = (r_a θ_A − z_i)/r_b or θ_A = (z_i + r_b θ_B)/r_a.
        while reached.iter().any(|r| !r) {
            for (i, pair) in gearbox.pairs.iter().enumerate() {
                let [a, b] = pair.gears.map(|g| rotors.of_gear[g]);
                let [ra, rb] = [0, 1].map(|side| pair.base_radius(side, &gearbox.gears));
                let (from, to, scale, sign) = match (reached[a], reached[b]) {
                    (true, false) => (a, b, ra / rb, -1.0 / rb),
                    (false, true) => (b, a, rb / ra, 1.0 / ra),
                    _ => continue,
                };
                let row = angles.row(from) * scale;
                angles.set_row(to, &row);
                angles[(to, i)] += sign;
                reached[to] = true;
            }
        }
        Self {
            angles,
            rigid: DVector::from_vec(rotors.speed.clone()),
            inertia,
        }
    }

    /// M_z (kg) of (G13): the kinetic energy ½ θ'ᵀ J θ' of θ = A z + ρ φ at zero momentum
    /// ρᵀJθ' = 0.
    #[must_use]
    pub fn mass(&self) -> DMatrix<f64> {
        let j = DMatrix::from_diagonal(&self.inertia);
        let a = &self.angles;
        let ja = &j * a;
        let jr = &j * &self.rigid;
        let rigid_inertia = self.rigid.dot(&jr);
        let coupling = a.transpose() * &jr;
        a.transpose() * ja - &coupling * coupling.transpose() / rigid_inertia
    }

    /// The generalised forces Aᵀτ (N) on the mesh coordinates of rotor torques `torque` (N m)
    /// whose mean balances, ρᵀτ = 0.
    #[must_use]
    pub fn forces(&self, torque: &DVector<f64>) -> DVector<f64> {
        self.angles.transpose() * torque
    }

    /// The torques of input torque `input` (N m) on rotor 0 and the load on rotor `output`
    /// that balances it, −input ρ_0/ρ_out (G15).
    #[must_use]
    pub fn balanced_torques(&self, input: f64, output: usize) -> DVector<f64> {
        let mut torque = DVector::zeros(self.inertia.len());
        torque[0] = input;
        torque[output] -= input * self.rigid[0] / self.rigid[output];
        torque
    }
}
