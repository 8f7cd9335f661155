//! Physical parameters of the transmission in SI units (MODEL.md §2) and the model choice.

use serde::{Deserialize, Serialize};

/// Which equations of motion (MODEL.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum CouplingForm {
    /// Derived from kinetic and potential energy: the idle mesh acts back on the shafts.
    #[default]
    Lagrange,
    /// The paper's eq. (11) as printed: pair 2 is driven one-way by pair 1.
    Paper,
}

/// How the shafts are supported at pair 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Supports {
    /// Translational degrees of freedom y1p, y1g on springs k_s.
    #[default]
    Elastic,
    /// y1p = y1g = 0: the uncoupled model becomes the classic one-degree-of-freedom gear pair.
    Rigid,
}

/// Every physical input of a model, in SI units. Defaults are MODEL.md §2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Coupled AMT model (both pairs) instead of the single pair 1.
    pub coupled: bool,
    /// Form of the coupled equations.
    pub coupling_form: CouplingForm,
    /// Elastic or rigid supports.
    pub supports: Supports,
    /// Ω = ω_h1/ω_n, dimensionless mesh frequency of pair 1 (MODEL.md §3). Give this or
    /// `paper_speed`.
    pub speed: Option<f64>,
    /// The paper's "dimensionless rotate speed" ω: ω_out = 100·ω rad/s (MODEL.md §6).
    pub paper_speed: Option<f64>,

    /// Teeth of 1p, 1g, 2p, 2g (Table 1).
    pub teeth_1p: u32,
    pub teeth_1g: u32,
    pub teeth_2p: u32,
    pub teeth_2g: u32,
    /// Lumped masses, kg (Table 1).
    pub mass_1p: f64,
    pub mass_1g: f64,
    pub mass_2p: f64,
    pub mass_2g: f64,
    /// Rotary inertias, kg m² (Table 1).
    pub inertia_1p: f64,
    pub inertia_1g: f64,
    pub inertia_2p: f64,
    pub inertia_2g: f64,
    /// Normal module m_n, m.
    pub normal_module: f64,
    /// Helix angle β_h, degrees.
    pub helix_angle: f64,
    /// Normal pressure angle α_n, degrees.
    pub pressure_angle: f64,

    /// Mean mesh stiffness k_m, N/m.
    pub mesh_stiffness: f64,
    /// First-harmonic amplitude of the mesh stiffness k_a, N/m.
    pub stiffness_amplitude: f64,
    /// Mesh damping c, N s/m.
    pub mesh_damping: f64,
    /// Half backlash b, m.
    pub backlash: f64,
    /// Static transmission error amplitude e, m.
    pub transmission_error: f64,
    /// Amplitudes of the 2nd, 3rd, … harmonics of the mesh stiffness, N/m (both meshes).
    pub stiffness_harmonics: Vec<f64>,
    /// Amplitudes of the 2nd, 3rd, … harmonics of the transmission error, m (both meshes).
    pub error_harmonics: Vec<f64>,
    /// Pair 2's own mesh values (default: pair 1's).
    pub pair2_mesh_stiffness: Option<f64>,
    pub pair2_stiffness_amplitude: Option<f64>,
    pub pair2_mesh_damping: Option<f64>,
    pub pair2_backlash: Option<f64>,
    pub pair2_transmission_error: Option<f64>,

    /// Support stiffness k_s of each shaft, N/m.
    pub support_stiffness: f64,
    /// Input torque T_in on 1p, N m.
    pub input_torque: f64,
    /// Reference length b_c of the dimensionless displacements, m.
    pub reference_length: f64,

    /// Bearing span L, m (MODEL.md §5).
    pub bearing_span: f64,
    /// Axial position c_1 of pair 1 on the shafts, m.
    pub pair1_position: f64,
    /// Axial position a_2 of pair 2 on the shafts, m.
    pub pair2_position: f64,
    /// Terms R of the mode-superposition series for α.
    pub series_terms: u32,
    /// Shaft coupling ratio α typed in directly (overrides the series).
    pub alpha: Option<f64>,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            coupled: true,
            coupling_form: CouplingForm::Lagrange,
            supports: Supports::Elastic,
            speed: None,
            paper_speed: Some(0.24),
            teeth_1p: 17,
            teeth_1g: 48,
            teeth_2p: 23,
            teeth_2g: 42,
            mass_1p: 0.32,
            mass_1g: 1.98,
            mass_2p: 0.52,
            mass_2g: 1.49,
            inertia_1p: 2.85e-4,
            inertia_1g: 1.532e-2,
            inertia_2p: 9.30e-4,
            inertia_2g: 9.00e-3,
            normal_module: 2.5e-3,
            helix_angle: 17.08,
            pressure_angle: 20.0,
            mesh_stiffness: 4.64e8,
            stiffness_amplitude: 0.2e8,
            mesh_damping: 65.0,
            backlash: 50e-6,
            transmission_error: 10e-6,
            stiffness_harmonics: Vec::new(),
            error_harmonics: Vec::new(),
            pair2_mesh_stiffness: None,
            pair2_stiffness_amplitude: None,
            pair2_mesh_damping: None,
            pair2_backlash: None,
            pair2_transmission_error: None,
            support_stiffness: 4.8e8,
            input_torque: 100.0,
            reference_length: 10e-6,
            bearing_span: 0.200,
            pair1_position: 0.060,
            pair2_position: 0.14853,
            series_terms: 4,
            alpha: None,
        }
    }
}
