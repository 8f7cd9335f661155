//! The linear gear models (b = 0, ε = 0) and their closed-form harmonic steady state: the
//! reference of the solver and the orbit tests.

use geardyn::model::{GearTrain, Params};
use geardyn::solver::{Linearized, OdeSystem};
use nalgebra::{Complex, DMatrix, DVector};

/// `params` made linear: no backlash, no stiffness variation, a damping that keeps the
/// transients short.
pub fn linear(params: Params) -> Params {
    Params {
        backlash: 0.0,
        stiffness_amplitude: 0.0,
        mesh_damping: 1625.0,
        speed: Some(0.5),
        paper_speed: None,
        ..params
    }
}

/// Static part and per-mesh (Ω_i, u_i, w_i) of a linear train's forcing: the right-hand side
/// at y = 0 is c + Σ_i (u_i sin Ω_iτ + w_i cos Ω_iτ).
type Forcing = (DVector<f64>, Vec<(f64, DVector<f64>, DVector<f64>)>);

/// Constant Jacobian J and forcing of a linear train (each mesh's share found with the other
/// meshes' error switched off).
fn linear_parts<const N: usize, const NM: usize>(
    sys: &GearTrain<N, NM>,
) -> (DMatrix<f64>, Forcing) {
    let jacobian = DMatrix::from_fn(N, N, |i, j| {
        let mut v = [0.0; N];
        v[j] = 1.0;
        let mut dv = [0.0; N];
        sys.tangent(0.0, &sys.equilibrium, &v, &mut dv);
        dv[i]
    });
    let rhs_at = |system: &GearTrain<N, NM>, tau: f64| {
        let mut dy = [0.0; N];
        system.rhs(tau, &[0.0; N], &mut dy);
        DVector::from_column_slice(&dy)
    };
    let mut unexcited = sys.clone();
    unexcited
        .meshes
        .iter_mut()
        .for_each(|m| m.error_harmonics = [].into());
    let constant = rhs_at(&unexcited, 0.0);
    let harmonics = (0..NM)
        .map(|i| {
            let mut alone = sys.clone();
            for (k, mesh) in alone.meshes.iter_mut().enumerate() {
                if k != i {
                    mesh.error_harmonics = [].into();
                }
            }
            let omega = alone.meshes[i].frequency;
            let quarter = 0.5 * std::f64::consts::PI / omega;
            let (r0, r_quarter, r_half) = (
                rhs_at(&alone, 0.0),
                rhs_at(&alone, quarter),
                rhs_at(&alone, 2.0 * quarter),
            );
            let cosine = (&r0 - &r_half) * 0.5;
            let sine = &r_quarter - (&r0 + &r_half) * 0.5;
            (omega, sine, cosine)
        })
        .collect();
    (jacobian, (constant, harmonics))
}

/// The closed-form periodic solution of a linear train: its Jacobian J, the state at τ, and
/// the largest harmonic amplitude (the scale of relative errors).
pub struct Steady {
    /// The constant Jacobian.
    pub jacobian: DMatrix<f64>,
    mean: DVector<f64>,
    responses: Vec<(f64, DVector<Complex<f64>>)>,
}

impl Steady {
    /// The steady state of `sys`.
    pub fn of<const N: usize, const NM: usize>(sys: &GearTrain<N, NM>) -> Self {
        let (jacobian, (constant, harmonics)) = linear_parts(sys);
        let mean = -jacobian
            .clone()
            .lu()
            .solve(&constant)
            .expect("J is invertible");
        // (iΩ − J) Y = w − i u, so that u sin + w cos = Re[(w − iu) e^{iΩτ}]; one Y per mesh.
        let responses = harmonics
            .iter()
            .map(|(omega, sine, cosine)| {
                let lhs = DMatrix::<Complex<f64>>::from_fn(N, N, |i, j| {
                    Complex::new(-jacobian[(i, j)], if i == j { *omega } else { 0.0 })
                });
                let rhs =
                    DVector::<Complex<f64>>::from_fn(N, |i, _| Complex::new(cosine[i], -sine[i]));
                (*omega, lhs.lu().solve(&rhs).expect("not at resonance"))
            })
            .collect();
        Self {
            jacobian,
            mean,
            responses,
        }
    }

    /// The periodic solution at τ.
    pub fn at(&self, tau: f64) -> Vec<f64> {
        (0..self.mean.len())
            .map(|i| {
                self.mean[i]
                    + self
                        .responses
                        .iter()
                        .map(|(w, y)| (y[i] * Complex::new(0.0, w * tau).exp()).re)
                        .sum::<f64>()
            })
            .collect()
    }

    /// The largest harmonic amplitude.
    pub fn scale(&self) -> f64 {
        self.responses
            .iter()
            .flat_map(|(_, y)| y.iter().map(|a| a.norm()))
            .fold(0.0, f64::max)
    }
}
