//! A gearbox's equations (docs/model.md (G12)–(G14) into (M8)): the paper's AMT as a gearbox
//! file gives the paper presets' coefficients to 1e-12; a five-speed layshaft gearbox's static
//! equilibrium is one (every acceleration zero), its lateral modes mass-normalised
//! eigenvectors of its shafts' bending, its reduced mass matrix the kinetic energy at zero
//! momentum, its meshes' periods whole numbers of the common period.

use geardyn::gearbox::{Gearbox, GearboxError, Operating, Rotors, System};
use geardyn::model::{Coefficients, backlash, build};
use geardyn::scenario::preset;
use nalgebra::{DMatrix, DVector};

use super::gearbox::five_speed;

const PAPER_AMT: &str = include_str!("../../presets/gearbox/paper-amt.toml");

/// `a` and `b` agree to `tol` relative to the larger (absolutely near zero).
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300) || (a - b).abs() < 1e-15
}

fn operating(c: &Coefficients, scenario: &geardyn::scenario::Scenario) -> Operating {
    Operating {
        speed: c.speed,
        input_torque: scenario.params.input_torque,
        reference_length: scenario.params.reference_length,
    }
}

/// The paper presets' coupled model, elastic and rigid, against `presets/gearbox/paper-amt.toml`
/// with `lateral = "shape"` and `"rigid"`: every s, B, G, c, mesh and the equilibrium to 1e-12.
#[test]
fn the_papers_amt_as_a_gearbox_file_has_the_paper_presets_equations() {
    for name in ["paper-fig3", "paper-fig4"] {
        for (supports, lateral) in [("elastic", "shape"), ("rigid", "rigid")] {
            let scenario = preset(name)
                .and_then(|s| {
                    s.with_assignments(&[
                        format!("supports={supports}"),
                        "observable=delta1".into(),
                    ])
                })
                .expect("preset");
            let c = Coefficients::new(&scenario.params);
            let text =
                PAPER_AMT.replace("lateral = \"shape\"", &format!("lateral = \"{lateral}\""));
            let gearbox = Gearbox::from_toml(&text).expect("the paper's gearbox");
            let system = System::of(&gearbox, &operating(&c, &scenario)).expect("equations");
            let here = format!("{name}, {supports}");
            assert!(close(system.omega_n, c.omega_n, 1e-12), "{here}: ω_n");
            geardyn::with_model!(&build(&c), train => {
                let n = train.coordinates.len();
                assert_eq!(system.coordinates.len(), n, "{here}: {:?}", system.coordinates);
                for j in 0..n {
                    assert!(close(system.support[j], train.support[j], 1e-12), "{here}: s{j}");
                    assert!(close(system.load[j], train.load[j], 1e-12), "{here}: c{j}");
                    for i in 0..train.meshes.len() {
                        let (g, b) = (system.gap_map[(i, j)], system.force_map[(j, i)]);
                        assert!(close(g, train.gap_map[i][j], 1e-12), "{here}: G{i}{j} {g}");
                        assert!(close(b, train.force_map[j][i], 1e-12), "{here}: B{j}{i} {b}");
                    }
                }
                for (k, (x, y)) in system.equilibrium.iter().zip(&train.equilibrium).enumerate() {
                    assert!(close(*x, *y, 1e-12), "{here}: equilibrium {k}: {x} vs {y}");
                }
                assert!(close(system.excitation_period, train.excitation_period, 1e-12), "{here}");
                for (i, (mesh, expected)) in system.meshes.iter().zip(&c.meshes).enumerate() {
                    assert_eq!(system.cycles[i], train.meshes[i].cycles, "{here}: mesh {i}");
                    assert!(close(mesh.frequency, expected.frequency, 1e-12), "{here}: Ω{i}");
                    assert!(close(mesh.stiffness, expected.stiffness, 1e-12), "{here}: κ{i}");
                    assert!(close(mesh.damping_ratio, expected.damping_ratio, 1e-12), "{here}");
                    assert!(close(mesh.backlash, expected.backlash, 1e-12), "{here}");
                    for (a, b) in [
                        (&mesh.stiffness_harmonics, &expected.stiffness_harmonics),
                        (&mesh.error_harmonics, &expected.error_harmonics),
                    ] {
                        assert_eq!(a.len(), b.len(), "{here}");
                        assert!(a.iter().zip(b).all(|(x, y)| close(*x, *y, 1e-12)), "{here}");
                    }
                }
            });
        }
    }
}

/// The five-speed gearbox with every pair's damping and backlash, shafts bending in modes.
fn five_speed_dynamics(engaged: &str) -> Gearbox {
    let text = five_speed(engaged).replace(
        "face_width = ",
        "damping = 80.0\nbacklash = 40e-6\ntransmission_error = [5e-6]\nface_width = ",
    );
    Gearbox::from_toml(&text).expect("gearbox")
}

const FIVE_SPEED_RUN: Operating = Operating {
    speed: 0.5,
    input_torque: 120.0,
    reference_length: 1e-5,
};

/// At the static equilibrium every acceleration c − s q − B F(q) is zero, with F_i = κ_i
/// f_b(δ_i), δ = G q (mean stiffness, no error): the load path's meshes in contact, the four
/// idle ones at δ = 0 inside their backlash.
#[test]
fn a_five_speed_gearboxs_equilibrium_holds_every_coordinate_still() {
    let gearbox = five_speed_dynamics("3rd");
    let system = System::of(&gearbox, &FIVE_SPEED_RUN).expect("equations");
    let n = system.coordinates.len();
    // Lateral: the input shaft's 1 gear, the countershaft's 6, the main shaft's 5; 6 meshes.
    assert_eq!(n, 1 + 6 + 5 + 6, "{:?}", system.coordinates);
    let q = DVector::from_column_slice(&system.equilibrium[..n]);
    let deflection = &system.gap_map * &q;
    let forces = DVector::from_fn(system.meshes.len(), |i, _| {
        let mesh = &system.meshes[i];
        mesh.stiffness * backlash(deflection[i], mesh.backlash)
    });
    let acceleration =
        &system.load - system.support.component_mul(&q) - &system.force_map * &forces;
    let scale = system.load.amax();
    assert!(acceleration.amax() < 1e-12 * scale, "{acceleration}");
    let loaded: Vec<bool> = forces.iter().map(|f| *f > 0.0).collect();
    // The constant-mesh pair and 3rd gear carry the load; 1st, 2nd, 4th, 5th idle.
    assert_eq!(loaded, [true, false, false, true, false, false]);
    for i in [1, 2, 4, 5] {
        assert!(
            deflection[i].abs() < 1e-12,
            "idle mesh {i}: δ = {}",
            deflection[i]
        );
    }
}

/// Each shaft's lateral coordinates are its modes (G14): with the gears' masses M and the
/// influence matrix W of their positions (M15), W M φ = φ/λ and φᵀMφ = 1 for each, and the
/// modes M-orthogonal: checked from the gearbox's own W, built here, not the system's.
#[test]
fn a_gearboxs_lateral_coordinates_are_its_shafts_mass_normalised_modes() {
    let gearbox = five_speed_dynamics("3rd");
    let system = System::of(&gearbox, &FIVE_SPEED_RUN).expect("equations");
    let me = system.reference_mass;
    let km = gearbox.pairs[0].mesh.stiffness;
    for (s, shaft) in gearbox.shafts.iter().enumerate() {
        let gears: Vec<usize> = (0..gearbox.gears.len())
            .filter(|&g| gearbox.gears[g].shaft == s)
            .collect();
        let positions: Vec<f64> = gears.iter().map(|&g| gearbox.gears[g].position).collect();
        let bending = shaft.bending.expect("bending");
        let w = bending.influence_matrix(&positions, shaft.terms) * km;
        let mass = DMatrix::from_diagonal(&DVector::from_iterator(
            gears.len(),
            gears.iter().map(|&g| gearbox.gears[g].mass / me),
        ));
        let prefix = format!("y{}_", s + 1);
        let modes: Vec<usize> = (0..system.coordinates.len())
            .filter(|&j| system.coordinates[j].starts_with(&prefix))
            .collect();
        assert_eq!(modes.len(), gears.len(), "shaft {s}");
        // A gear's share of mode j is G's entry of the mesh it is in, signed by its side.
        let shapes: Vec<DVector<f64>> = modes
            .iter()
            .map(|&j| {
                DVector::from_iterator(
                    gears.len(),
                    gears.iter().map(|&g| {
                        let (i, pair) = (gearbox.pairs.iter().enumerate())
                            .find(|(_, p)| p.gears.contains(&g))
                            .expect("meshed");
                        let sign = if pair.gears[0] == g { 1.0 } else { -1.0 };
                        sign * system.gap_map[(i, j)]
                    }),
                )
            })
            .collect();
        for (a, &j) in modes.iter().enumerate() {
            let phi = &shapes[a];
            let lambda = system.support[j];
            let residual = &w * &mass * phi - phi / lambda;
            assert!(
                residual.amax() < 1e-9 * phi.amax() / lambda,
                "shaft {s} mode {a}"
            );
            for (b, other) in shapes.iter().enumerate() {
                let product = (phi.transpose() * &mass * other)[(0, 0)];
                let expected = if a == b { 1.0 } else { 0.0 };
                assert!(
                    (product - expected).abs() < 1e-9,
                    "shaft {s}: φ{a}ᵀMφ{b} = {product}"
                );
            }
            if a > 0 {
                assert!(lambda > system.support[modes[a - 1]], "lowest first");
            }
        }
    }
}

/// M_z is the rotors' kinetic energy at zero momentum (G13): for a mesh velocity z', the
/// rotors' speeds θ' = A z' + ρ φ' with φ' = −ρᵀJAz'/(ρᵀJρ) give ½ θ'ᵀJθ' = ½ z'ᵀ M_z z', and each
/// rotor's speed relation is the teeth's: r_a θ_A − r_b θ_B = z_i along every mesh.
#[test]
fn a_gearboxs_mesh_mass_matrix_is_its_kinetic_energy_at_zero_momentum() {
    let gearbox = five_speed_dynamics("2nd");
    let rotors = Rotors::of(&gearbox).expect("tree");
    let system = System::of(&gearbox, &FIVE_SPEED_RUN).expect("equations");
    let nl = system.coordinates.len() - gearbox.pairs.len();
    let nm = gearbox.pairs.len();
    let mz_inverse = system.force_map.view((nl, 0), (nm, nm)).into_owned();
    let mz = mz_inverse.try_inverse().expect("M_z invertible") * system.reference_mass;
    assert!(
        (&mz - mz.transpose()).amax() < 1e-12 * mz.amax(),
        "symmetric"
    );
    assert!(mz.clone().cholesky().is_some(), "positive definite");
    // Rotor speeds for z' = (1, 2, …) by walking the tree from the input at rate 0.
    let z_rate: Vec<f64> = (1..=nm).map(|i| i as f64 * 0.1).collect();
    let mut rate = vec![f64::NAN; rotors.names.len()];
    rate[0] = 0.0;
    while rate.iter().any(|r| r.is_nan()) {
        for (i, pair) in gearbox.pairs.iter().enumerate() {
            let [a, b] = pair.gears.map(|g| rotors.of_gear[g]);
            let [ra, rb] = [0, 1].map(|side| pair.base_radius(side, &gearbox.gears));
            if rate[a].is_finite() && rate[b].is_nan() {
                rate[b] = (ra * rate[a] - z_rate[i]) / rb;
            } else if rate[b].is_finite() && rate[a].is_nan() {
                rate[a] = (z_rate[i] + rb * rate[b]) / ra;
            }
        }
    }
    let inertia: Vec<f64> = (0..rotors.names.len())
        .map(|r| {
            let own = gearbox.shafts.get(r).map_or(0.0, |s| s.inertia);
            own + (0..gearbox.gears.len())
                .filter(|&g| rotors.of_gear[g] == r)
                .map(|g| gearbox.gears[g].inertia)
                .sum::<f64>()
        })
        .collect();
    let momentum = |extra: f64| -> f64 {
        (0..rate.len())
            .map(|r| inertia[r] * (rate[r] + extra * rotors.speed[r]) * rotors.speed[r])
            .sum()
    };
    let rigid_inertia: f64 = (0..rate.len())
        .map(|r| inertia[r] * rotors.speed[r].powi(2))
        .sum();
    let phi_rate = -momentum(0.0) / rigid_inertia;
    assert!(
        momentum(phi_rate).abs() < 1e-12 * rigid_inertia,
        "zero momentum"
    );
    let kinetic: f64 = (0..rate.len())
        .map(|r| 0.5 * inertia[r] * (rate[r] + phi_rate * rotors.speed[r]).powi(2))
        .sum();
    let z = DVector::from_vec(z_rate);
    let reduced = 0.5 * (z.transpose() * &mz * &z)[(0, 0)];
    assert!(
        (kinetic / reduced - 1.0).abs() < 1e-12,
        "{kinetic} vs {reduced}"
    );
}

/// Every mesh's periods in the common period are whole and in the ratio of its tooth passes
/// per input turn (z_a ρ_A), with no common factor; the excitation period is mesh 1's
/// periods over its frequency.
#[test]
fn a_gearboxs_meshes_fit_whole_periods_into_their_common_period() {
    let gearbox = five_speed_dynamics("3rd");
    let rotors = Rotors::of(&gearbox).expect("tree");
    let system = System::of(&gearbox, &FIVE_SPEED_RUN).expect("equations");
    let passes: Vec<f64> = (gearbox.pairs.iter())
        .map(|p| {
            f64::from(gearbox.gears[p.gears[0]].teeth) * rotors.speed[rotors.of_gear[p.gears[0]]]
        })
        .collect();
    for (i, &cycles) in system.cycles.iter().enumerate() {
        let ratio = f64::from(cycles) / f64::from(system.cycles[0]);
        assert!(
            (ratio / (passes[i] / passes[0]) - 1.0).abs() < 1e-12,
            "mesh {i}"
        );
        let whole = system.meshes[i].frequency * system.excitation_period / std::f64::consts::TAU;
        assert!(
            (whole - f64::from(cycles)).abs() < 1e-9,
            "mesh {i}: {whole}"
        );
    }
    let common = system
        .cycles
        .iter()
        .fold(0u64, |g, &c| geardyn::model::gcd(g, u64::from(c)));
    assert_eq!(common, 1, "{:?}", system.cycles);
}

/// A gearbox whose pair has no damping runs no dynamics: one line naming the key.
#[test]
fn a_gearbox_without_a_pairs_damping_names_the_key() {
    let text = five_speed("3rd").replace("face_width = ", "backlash = 40e-6\nface_width = ");
    let gearbox = Gearbox::from_toml(&text).expect("gearbox");
    let err = System::of(&gearbox, &FIVE_SPEED_RUN).expect_err("no damping");
    assert!(matches!(err, GearboxError::Missing { .. }), "{err:?}");
    assert_eq!(
        err.to_string(),
        "pair[0].damping is not given: the dynamics need it (mesh damping c, N s/m)"
    );
}

/// The paper's AMT as a gearbox file has the paper model's natural frequencies and mode
/// shapes (M9), which `geardyn info --gearbox` reports in Hz beside the coordinate moving most.
#[test]
fn the_papers_amt_as_a_gearbox_has_the_paper_models_modes() {
    let scenario = preset("paper-fig4").expect("preset");
    let expected = build(&Coefficients::new(&scenario.params)).modes();
    let gearbox = Gearbox::from_toml(PAPER_AMT).expect("gearbox");
    let modes = System::linear(&gearbox).expect("linear").modes();
    assert_eq!(modes.len(), expected.len());
    for (m, e) in modes.iter().zip(&expected) {
        assert!(close(m.frequency, e.frequency, 1e-10), "{m:?} vs {e:?}");
        assert!(
            m.shape
                .iter()
                .zip(&e.shape)
                .all(|(a, b)| (a - b).abs() < 1e-8),
            "{m:?} vs {e:?}"
        );
    }
    let report = geardyn::gearbox::Report::of(&gearbox, &Rotors::of(&gearbox).expect("tree"));
    let hz = Coefficients::new(&scenario.params).omega_n / std::f64::consts::TAU;
    assert!(close(
        report.modes[0].frequency_hz,
        expected[0].frequency * hz,
        1e-10
    ));
    assert_eq!(report.coordinates[report.modes[1].dominant()], "y1");
}
