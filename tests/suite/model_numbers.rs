//! Every reference number of the specification (the table in docs/model.md §2 and the
//! natural frequencies of §9), to 5 significant digits.

use geardyn::model::{Coefficients, CouplingForm, Geometry, Params, Supports, build, coupling};

/// Asserts `actual` matches the reference `expected` (as printed) to 5 significant digits, or to
/// the last printed digit where the reference prints fewer.
fn assert_sig5(name: &str, actual: f64, expected: &str) {
    let value: f64 = expected.parse().expect("a number");
    let digits = expected
        .trim_start_matches(['-', '0', '.'])
        .replace('.', "")
        .len();
    let decimals = expected.split('.').nth(1).map_or(0, str::len) as i32;
    let tolerance = if digits >= 5 {
        5e-5 * value.abs()
    } else {
        0.5 * 10f64.powi(-decimals)
    };
    assert!(
        (actual - value).abs() <= tolerance,
        "{name}: {actual} differs from the reference {expected} by more than {tolerance:e}"
    );
}

fn coupled_lagrange() -> Params {
    Params {
        coupled: true,
        coupling_form: CouplingForm::Lagrange,
        ..Params::default()
    }
}

fn uncoupled() -> Params {
    Params {
        coupled: false,
        ..Params::default()
    }
}

#[test]
fn geometry_matches_model_section_3() {
    let g = Geometry::new(&Params::default());
    assert_sig5(
        "alpha_t [deg]",
        g.transverse_pressure_angle.to_degrees(),
        "20.845",
    );
    for (name, r, expected) in [
        ("r1p", g.base_radius[0], "20.775"),
        ("r1g", g.base_radius[1], "58.660"),
        ("r2p", g.base_radius[2], "28.108"),
        ("r2g", g.base_radius[3], "51.327"),
    ] {
        assert_sig5(name, r * 1e3, expected);
    }
    // Both centre distances are 85.0 mm (Table 1 is consistent).
    for a in g.centre_distance {
        assert!((a * 1e3 - 85.0).abs() < 0.05, "centre distance {a}");
    }
    assert_sig5("mt1p", g.torsional_mass[0], "0.66031");
    assert_sig5("mt1g", g.torsional_mass[1], "4.45221");
    assert_sig5("mt2p", g.torsional_mass[2], "1.17714");
    assert_sig5("m_e", g.reference_mass, "0.575025");
    assert_sig5("omega_n", g.natural_frequency, "28406.35");
    assert_sig5(
        "f_n [Hz]",
        g.natural_frequency / std::f64::consts::TAU,
        "4521.0",
    );
}

#[test]
fn dimensionless_coefficients_match_model_section_3() {
    let c = Coefficients::new(&coupled_lagrange());
    assert_sig5("zeta", c.zeta, "0.0019897");
    assert_sig5("beta", c.beta, "0.87500");
    assert_sig5("rho", c.rho, "0.87500");
    assert_sig5("Fm", c.fm, "1.037368");
    assert_sig5("eps", c.eps, "0.043103");
    assert_sig5("ks", c.ks, "1.034483");
    assert_sig5("b", c.b, "5.00000");
    assert_sig5("e", c.e, "1.00000");
    assert_eq!(c.common_period_meshes, 8);
}

#[test]
fn coupled_lagrange_masses_match_model_section_4() {
    let c = Coefficients::new(&coupled_lagrange());
    assert_sig5("M1", c.m1, "1.051696");
    assert_sig5("M2", c.m2, "4.862262");
    let mz = c.mz.expect("Lagrange form has M_z");
    assert_sig5("Mz11", mz[0][0], "1.060442");
    assert_sig5("Mz12", mz[0][1], "-0.137063");
    assert_sig5("Mz21", mz[1][0], "-0.137063");
    assert_sig5("Mz22", mz[1][1], "1.833302");
}

#[test]
fn uncoupled_and_paper_masses_match_model_section_4() {
    let single = Coefficients::new(&uncoupled());
    assert_sig5("M1", single.m1, "0.556497");
    assert_sig5("M2", single.m2, "3.443327");
    let paper = Coefficients::new(&Params {
        coupling_form: CouplingForm::Paper,
        ..coupled_lagrange()
    });
    assert_sig5("ma", paper.ma, "1.148310");
    assert_sig5("mb", paper.mb, "12.291171");
    assert_sig5("mc", paper.mc, "2.047102");
    assert_sig5("M1 (paper)", paper.m1, "0.556497");
    assert!(paper.mz.is_none());
}

#[test]
fn shaft_coupling_ratio_matches_model_section_5() {
    let p = Params::default();
    assert_sig5("alpha (R=4)", Coefficients::new(&p).alpha, "0.7400");
    let exact = coupling::beam_influence_ratio(p.bearing_span, p.pair1_position, p.pair2_position);
    assert_sig5("alpha (exact)", exact, "0.7386");
}

#[test]
fn paper_speeds_map_to_model_section_6() {
    let speed = |w: f64| {
        Coefficients::new(&Params {
            paper_speed: Some(w),
            ..Params::default()
        })
        .speed
    };
    assert_sig5("Omega(0.24)", speed(0.24), "0.04055");
    assert_sig5("Omega(5)", speed(5.0), "0.84488");
}

fn frequencies(p: &Params) -> Vec<f64> {
    build(&Coefficients::new(p))
        .modes()
        .iter()
        .map(|m| m.frequency)
        .collect()
}

#[test]
fn linearised_frequencies_match_model_section_4() {
    let single = frequencies(&uncoupled());
    assert_eq!(single.len(), 3);
    for (f, expected) in single.iter().zip(["0.447728", "0.794346", "2.101255"]) {
        assert_sig5("uncoupled mode", *f, expected);
    }
    let coupled = frequencies(&coupled_lagrange());
    assert_eq!(coupled.len(), 4);
    for (f, expected) in coupled
        .iter()
        .zip(["0.356699", "0.634424", "0.799545", "1.822140"])
    {
        assert_sig5("coupled mode", *f, expected);
    }
}

#[test]
fn rigid_single_pair_is_the_one_dof_oscillator_at_omega_n() {
    let rigid = frequencies(&Params {
        supports: Supports::Rigid,
        ..uncoupled()
    });
    assert_eq!(rigid.len(), 1);
    assert!((rigid[0] - 1.0).abs() < 1e-12, "{rigid:?}");
}
