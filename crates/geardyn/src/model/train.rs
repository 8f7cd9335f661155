//! The one system behind every gear model: a linear structure with nonlinear mesh forces.
//!
//! All models of docs/model.md §3 (uncoupled, coupled Lagrange, coupled paper form; elastic or rigid
//! supports) have the form, with coordinates `q` (y1p, y1g, z1, z2 or a subset), meshes `i`:
//!
//! ```text
//! q'' = c − diag(s)·q − B·F,        F_i = k_i(τ) f_b(δ_i) + 2ζ_i δ_i',
//! δ   = G·q − e(τ),                 δ'  = G·q' − e'(τ),
//! ```
//!
//! where `s` are the support stiffnesses over mass, `B` maps mesh forces to accelerations (M⁻¹Gᵀ
//! for the Lagrange forms, one-way for the paper's eq. 11), `G` maps coordinates to mesh
//! deflections and `c` is the static load F̃ over mass. [`super::build`] fills these from docs/model.md (M5)–(M7);
//! this file only evaluates them. The state is `[q, q']`, `N = 2·dim q`, with `NM` meshes.

use std::sync::Arc;

use crate::solver::lanes::Real;
use crate::solver::turn::Turn;
use crate::solver::{Linearized, LinearizedForcing, OdeSystem, PeriodicForcing};

/// Largest number of coordinates of any model (y1p, y1g, z1, z2).
pub const MAX_COORDINATES: usize = 4;

/// Backlash function f_b(x) = x − b for x > b, 0 for |x| ≤ b, x + b for x < −b (paper eq. 4),
/// over any number type: x − clamp(x, −b, b), two comparisons and a subtraction with no
/// branch, for one train (`f64`) or one train per SIMD lane alike. Exact: the same value as
/// the piecewise form for every finite x (an exact zero may carry the sign of x).
#[inline(always)]
#[must_use]
pub fn backlash<R: Real>(x: R, b: R) -> R {
    x - x.clamp_to(-b, b)
}

/// Slope of [`backlash`]: 1 in contact, 0 inside the gap (1 everywhere when b = 0, where
/// f_b is the identity). On a contact boundary (|x| = b, where an integrator that locates the
/// kinks ends its steps) the slope is the one on the side the motion goes to: `rate` (x') away
/// from the gap means contact. The variational equations then stay exact across the kink.
#[inline(always)]
#[must_use]
pub fn backlash_slope(x: f64, rate: f64, b: f64) -> f64 {
    let gap = x.abs() - b;
    let boundary = 1e-9 * b;
    if b == 0.0 || gap > boundary || (gap >= -boundary && x * rate > 0.0) {
        1.0
    } else {
        0.0
    }
}

/// One mesh's time-varying excitation at an instant (of one train, or of each lane's train).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshForcing<S = f64> {
    /// Stiffness k_i(τ).
    pub stiffness: S,
    /// Transmission error e_i(τ).
    pub error: S,
    /// Its rate e_i'(τ).
    pub error_rate: S,
}

/// One mesh: excitation and contact law (docs/model.md §3).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Mesh frequency Ω_i.
    pub frequency: f64,
    /// Mesh periods in one period T of the train's excitation: Ω_i T / 2π, an integer (8 and 7
    /// for pairs of 8 and 7 mesh periods in their common period, docs/model.md §6 item 2).
    pub cycles: u32,
    /// Mean stiffness κ_i.
    pub stiffness: f64,
    /// Absolute stiffness amplitudes κ_i ε_h of harmonics h = 1, 2, … (shared, not copied,
    /// when a train is cloned: a basin picture clones its train for every cell's lane).
    pub stiffness_harmonics: Arc<[f64]>,
    /// Error amplitudes ẽ_h of harmonics h = 1, 2, …
    pub error_harmonics: Arc<[f64]>,
    /// Damping coefficient 2ζ_i.
    pub damping: f64,
    /// Half backlash b̃_i.
    pub backlash: f64,
}

impl Mesh {
    /// k_i(τ) = κ + Σ κε_h cos(hΩτ), e_i(τ) = Σ ẽ_h sin(hΩτ) and e_i'(τ).
    #[must_use]
    pub fn forcing(&self, tau: f64) -> MeshForcing {
        self.with_phases(|h| (h as f64 * self.frequency * tau).sin_cos())
    }

    /// [`Self::forcing`] at τ = j·T/n on a grid of n = `turn.parts()` points a period T of the
    /// train's excitation: harmonic h's phase hΩτ = 2π·(h·cycles·j)/n, reduced exactly in
    /// integers and read off the shared `turn` (no rounding of Ω·τ, no sin or cos computed).
    #[must_use]
    pub fn grid_forcing(&self, turn: &Turn, j: u64) -> MeshForcing {
        self.with_phases(|h| turn.at(h as u64 * u64::from(self.cycles) * j))
    }

    /// Number of harmonics of the excitation (of the stiffness or the error, whichever has
    /// more).
    #[must_use]
    pub fn harmonics(&self) -> usize {
        self.stiffness_harmonics
            .len()
            .max(self.error_harmonics.len())
    }

    /// Harmonic h's amplitudes (h = 1, 2, …; 0 past the last): κε_h of cos hΩτ in k_i,
    /// ẽ_h of sin hΩτ in e_i and ẽ_h·hΩ of cos hΩτ in e_i'.
    #[must_use]
    pub fn harmonic(&self, h: usize) -> MeshForcing {
        let e = self.error_harmonics.get(h - 1).copied().unwrap_or(0.0);
        MeshForcing {
            stiffness: self.stiffness_harmonics.get(h - 1).copied().unwrap_or(0.0),
            error: e,
            error_rate: e * (h as f64 * self.frequency),
        }
    }

    /// The excitation given (sin, cos) of each harmonic h's phase hΩτ by `phase`: its
    /// harmonics added up in order ([`accumulate`]).
    #[inline]
    fn with_phases(&self, phase: impl Fn(usize) -> (f64, f64)) -> MeshForcing {
        let mut out = MeshForcing {
            stiffness: self.stiffness,
            ..MeshForcing::default()
        };
        for h in 1..=self.harmonics() {
            let (sin, cos) = phase(h);
            accumulate(&mut out, &self.harmonic(h), sin, cos);
        }
        out
    }
}

/// Adds one harmonic of amplitudes `amplitude` ([`Mesh::harmonic`]) at phase (sin, cos) to
/// `out`: k += κε_h cos, e += ẽ_h sin, e' += ẽ_h·hΩ cos. The one form of the sum, for one
/// train and for a train a lane alike (its operations f64's, in this order).
#[inline(always)]
pub fn accumulate<R: Real>(out: &mut MeshForcing<R>, amplitude: &MeshForcing<R>, sin: R, cos: R) {
    out.stiffness += amplitude.stiffness * cos;
    out.error += amplitude.error * sin;
    out.error_rate += amplitude.error_rate * cos;
}

/// What a coefficient of G, B, s or c is in a model's structure, whatever the parameters: a
/// term of a structural zero is skipped, one of ±1 added or subtracted (exact: 1·x = x and
/// (−1)·x = −x, so the result is the full product's but for the sign of an exact zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entry {
    /// Always 0.
    Zero,
    /// Always 1.
    One,
    /// Always −1.
    MinusOne,
    /// Any value.
    Any,
}

impl Entry {
    /// `acc + coefficient·x` as the entry allows (`coefficient` is read only for [`Self::Any`]).
    #[inline(always)]
    pub fn add_product<R: Real>(self, acc: R, coefficient: impl FnOnce() -> R, x: R) -> R {
        match self {
            Self::Zero => acc,
            Self::One => acc + x,
            Self::MinusOne => acc - x,
            Self::Any => acc + coefficient() * x,
        }
    }

    /// `acc − coefficient·x` as the entry allows.
    #[inline(always)]
    pub fn sub_product<R: Real>(self, acc: R, coefficient: impl FnOnce() -> R, x: R) -> R {
        match self {
            Self::Zero => acc,
            Self::One => acc - x,
            Self::MinusOne => acc + x,
            Self::Any => acc - coefficient() * x,
        }
    }

    /// Whether `value` is what the entry says.
    #[must_use]
    pub fn admits(self, value: f64) -> bool {
        match self {
            Self::Zero => value == 0.0,
            Self::One => value == 1.0,
            Self::MinusOne => value == -1.0,
            Self::Any => true,
        }
    }
}

/// Which coefficients of a model shape's G, B, s and c are structural zeros or ±1
/// ([`Entry`]); indices as [`GearTrain`]'s arrays (meshes beyond the shape's unused).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Structure {
    /// G_ij.
    pub gap_map: [[Entry; MAX_COORDINATES]; 2],
    /// B_ji.
    pub force_map: [[Entry; 2]; MAX_COORDINATES],
    /// s_j.
    pub support: [Entry; MAX_COORDINATES],
    /// c_j.
    pub load: [Entry; MAX_COORDINATES],
}

impl Structure {
    /// Every coefficient any value.
    pub const DENSE: Self = Self {
        gap_map: [[Entry::Any; MAX_COORDINATES]; 2],
        force_map: [[Entry::Any; 2]; MAX_COORDINATES],
        support: [Entry::Any; MAX_COORDINATES],
        load: [Entry::Any; MAX_COORDINATES],
    };

    /// Whether `train`'s coefficients are as the structure says.
    #[must_use]
    pub fn admits<const N: usize, const NM: usize>(&self, train: &GearTrain<N, NM>) -> bool {
        let n = N / 2;
        (0..n).all(|j| {
            self.support[j].admits(train.support[j])
                && self.load[j].admits(train.load[j])
                && (0..NM).all(|i| {
                    self.gap_map[i][j].admits(train.gap_map[i][j])
                        && self.force_map[j][i].admits(train.force_map[j][i])
                })
        })
    }
}

/// The equations of the module documentation, written once over the number type
/// [`Self::Real`]: `f64` for one [`GearTrain`], one lane per train for an ensemble
/// ([`crate::ensemble`]). An implementation gives the coefficients; the methods evaluate.
pub trait Equations<const N: usize, const NM: usize> {
    /// The numbers: `f64`, or lanes.
    type Real: Real;
    /// The structural zeros and ±1 of the coefficients that the evaluation may use
    /// ([`Structure::DENSE`]: none).
    const STRUCTURE: Structure = Structure::DENSE;
    /// s_j, support stiffness over mass.
    fn support(&self, j: usize) -> Self::Real;
    /// B_ji.
    fn force_map(&self, j: usize, i: usize) -> Self::Real;
    /// G_ij.
    fn gap_map(&self, i: usize, j: usize) -> Self::Real;
    /// c_j, static load over mass.
    fn load(&self, j: usize) -> Self::Real;
    /// 2ζ_i.
    fn damping(&self, i: usize) -> Self::Real;
    /// b̃_i, half backlash.
    fn backlash(&self, i: usize) -> Self::Real;

    /// δ_i, δ_i' and F_i = k_i f_b(δ_i) + 2ζ_i δ_i' of mesh `i` for state `y` under `forcing`.
    #[inline(always)]
    fn mesh(
        &self,
        i: usize,
        y: &[Self::Real; N],
        forcing: &MeshForcing<Self::Real>,
    ) -> MeshState<Self::Real> {
        let n = N / 2;
        let mut deflection = -forcing.error;
        let mut rate = -forcing.error_rate;
        for j in 0..n {
            let entry = Self::STRUCTURE.gap_map[i][j];
            deflection = entry.add_product(deflection, || self.gap_map(i, j), y[j]);
            rate = entry.add_product(rate, || self.gap_map(i, j), y[n + j]);
        }
        MeshState {
            deflection,
            rate,
            force: forcing.stiffness * backlash(deflection, self.backlash(i))
                + self.damping(i) * rate,
        }
    }

    /// `dy = [q', c − s q − B F]` given the mesh forces (without `c` when `load` is false:
    /// the tangent map).
    #[inline(always)]
    fn accelerations(
        &self,
        y: &[Self::Real; N],
        forces: &[Self::Real; NM],
        load: bool,
        dy: &mut [Self::Real; N],
    ) {
        let n = N / 2;
        for j in 0..n {
            dy[j] = y[n + j];
            let structure = Self::STRUCTURE;
            let mut a = if load && structure.load[j] != Entry::Zero {
                self.load(j)
            } else {
                Self::Real::splat(0.0)
            };
            a = structure.support[j].sub_product(a, || self.support(j), y[j]);
            for i in 0..NM {
                a = structure.force_map[j][i].sub_product(a, || self.force_map(j, i), forces[i]);
            }
            dy[n + j] = a;
        }
    }

    /// `y' = f(y)` given the excitation of every mesh.
    #[inline(always)]
    fn derivative(
        &self,
        y: &[Self::Real; N],
        forcing: &[MeshForcing<Self::Real>; NM],
        dy: &mut [Self::Real; N],
    ) {
        // A loop, not `array::from_fn`: a closure handed to std is not inlined into the
        // ensemble's vectorised loop.
        let mut forces = [Self::Real::splat(0.0); NM];
        for i in 0..NM {
            forces[i] = self.mesh(i, y, &forcing[i]).force;
        }
        self.accelerations(y, &forces, true, dy);
    }
}

/// A gear model with `N/2` coordinates and `NM` meshes (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct GearTrain<const N: usize, const NM: usize> {
    /// Names of the coordinates, e.g. `["y1p", "y1g", "z1", "z2"]`.
    pub coordinates: &'static [&'static str],
    /// Support stiffness over mass, per coordinate (`s`).
    pub support: [f64; MAX_COORDINATES],
    /// Mesh-force map `B`: `q''_j −= B[j][i] F_i`.
    pub force_map: [[f64; NM]; MAX_COORDINATES],
    /// Deflection map `G`: `δ_i = Σ_j G[i][j] q_j − e_i`.
    pub gap_map: [[f64; MAX_COORDINATES]; NM],
    /// Static load over mass, per coordinate (`c`).
    pub load: [f64; MAX_COORDINATES],
    /// The meshes.
    pub meshes: [Mesh; NM],
    /// Period of the whole excitation, τ (pair 1's mesh period times [`Self::excitation_meshes`]).
    pub excitation_period: f64,
    /// Mesh periods of pair 1 in one excitation period (the common period of both meshes,
    /// [`crate::model::Coefficients::common_period_meshes`]; 1 for one mesh).
    pub excitation_meshes: u32,
    /// Static-equilibrium state (docs/model.md §3, "Initial state").
    pub equilibrium: [f64; N],
}

/// Mesh deflections and rates of a state (given the excitation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshState<S = f64> {
    /// δ_i.
    pub deflection: S,
    /// δ_i'.
    pub rate: S,
    /// F_i.
    pub force: S,
}

impl<const N: usize, const NM: usize> Equations<N, NM> for GearTrain<N, NM> {
    type Real = f64;

    #[inline(always)]
    fn support(&self, j: usize) -> f64 {
        self.support[j]
    }

    #[inline(always)]
    fn force_map(&self, j: usize, i: usize) -> f64 {
        self.force_map[j][i]
    }

    #[inline(always)]
    fn gap_map(&self, i: usize, j: usize) -> f64 {
        self.gap_map[i][j]
    }

    #[inline(always)]
    fn load(&self, j: usize) -> f64 {
        self.load[j]
    }

    #[inline(always)]
    fn damping(&self, i: usize) -> f64 {
        self.meshes[i].damping
    }

    #[inline(always)]
    fn backlash(&self, i: usize) -> f64 {
        self.meshes[i].backlash
    }
}

impl<const N: usize, const NM: usize> GearTrain<N, NM> {
    /// δ_i, δ_i' and F_i of mesh `i` for state `y` under `forcing`.
    #[inline(always)]
    #[must_use]
    pub fn mesh_state(&self, i: usize, y: &[f64; N], forcing: &MeshForcing) -> MeshState {
        self.mesh(i, y, forcing)
    }

    /// The trace of the Jacobian ∂f/∂y, −Σ_j Σ_i B_ji 2ζ_i G_ij: a constant (only the mesh
    /// damping, which acts in and out of contact (M4), enters it), the phase-space contraction
    /// rate and so the sum of the Lyapunov exponents (Liouville: det M = exp(trace · t)).
    #[must_use]
    pub fn trace(&self) -> f64 {
        -(0..N / 2)
            .map(|j| {
                (0..NM)
                    .map(|i| self.force_map[j][i] * self.meshes[i].damping * self.gap_map[i][j])
                    .sum::<f64>()
            })
            .sum::<f64>()
    }

    /// The excitation of every mesh at `tau`.
    #[must_use]
    pub fn mesh_forcing(&self, tau: f64) -> [MeshForcing; NM] {
        std::array::from_fn(|i| self.meshes[i].forcing(tau))
    }

    /// The excitation of every mesh at grid point `j` of `turn` ([`Mesh::grid_forcing`]).
    #[must_use]
    pub fn mesh_grid_forcing(&self, turn: &Turn, j: u64) -> [MeshForcing; NM] {
        std::array::from_fn(|i| self.meshes[i].grid_forcing(turn, j))
    }
}

impl<const N: usize, const NM: usize> OdeSystem<N> for GearTrain<N, NM> {
    fn rhs(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        self.rhs_forced(y, &self.mesh_forcing(t), dy);
    }

    fn event_count(&self) -> usize {
        2 * NM
    }

    /// Switching functions δ_i − b_i and δ_i + b_i: zero where a tooth pair enters or leaves
    /// contact on the drive or the back side.
    fn events(&self, t: f64, y: &[f64; N], out: &mut [f64]) {
        let forcing = self.mesh_forcing(t);
        for i in 0..NM {
            let deflection = self.mesh_state(i, y, &forcing[i]).deflection;
            out[2 * i] = deflection - self.meshes[i].backlash;
            out[2 * i + 1] = deflection + self.meshes[i].backlash;
        }
    }
}

impl<const N: usize, const NM: usize> PeriodicForcing<N> for GearTrain<N, NM> {
    type Forcing = [MeshForcing; NM];

    fn forcing_period(&self) -> f64 {
        self.excitation_period
    }

    fn forcing(&self, t: f64) -> Self::Forcing {
        self.mesh_forcing(t)
    }

    fn grid_forcing(&self, turn: &Turn, j: u64) -> Self::Forcing {
        self.mesh_grid_forcing(turn, j)
    }

    #[inline(always)]
    fn rhs_forced(&self, y: &[f64; N], forcing: &Self::Forcing, dy: &mut [f64; N]) {
        self.derivative(y, forcing, dy);
    }
}

impl<const N: usize, const NM: usize> Linearized<N> for GearTrain<N, NM> {
    fn tangent(&self, t: f64, y: &[f64; N], v: &[f64; N], dv: &mut [f64; N]) {
        self.tangent_forced(y, v, &self.mesh_forcing(t), dv);
    }
}

impl<const N: usize, const NM: usize> LinearizedForcing<N> for GearTrain<N, NM> {
    /// Tangent map: the same structure with dF_i = k_i(τ) H(|δ_i| − b_i) dδ_i + 2ζ_i dδ_i'
    /// (the backlash Jacobian is piecewise constant) and no load or excitation.
    #[inline(always)]
    fn tangent_forced(
        &self,
        y: &[f64; N],
        v: &[f64; N],
        forcing: &Self::Forcing,
        dv: &mut [f64; N],
    ) {
        let n = N / 2;
        let forces: [f64; NM] = std::array::from_fn(|i| {
            let state = self.mesh_state(i, y, &forcing[i]);
            let (mut d, mut r) = (0.0, 0.0);
            for j in 0..n {
                d += self.gap_map[i][j] * v[j];
                r += self.gap_map[i][j] * v[n + j];
            }
            let mesh = &self.meshes[i];
            forcing[i].stiffness * backlash_slope(state.deflection, state.rate, mesh.backlash) * d
                + mesh.damping * r
        });
        self.accelerations(v, &forces, false, dv);
    }
}
