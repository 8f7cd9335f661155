//! Properties over random valid parameters: the static-equilibrium start is an equilibrium of
//! the mean system, the right-hand side is finite, and serialised scenarios reload unchanged.

use geardyn::model::{Coefficients, CouplingForm, Params, Supports, build};
use geardyn::scenario::Scenario;
use geardyn::solver::OdeSystem;
use proptest::prelude::*;

fn params() -> impl Strategy<Value = Params> {
    (
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        (0.05f64..5.0, 0.05f64..5.0, 0.05f64..5.0, 0.05f64..5.0),
        (1e7f64..1e9, 1e7f64..1e9, 0.0f64..2000.0),
        (0.0f64..1e-4, 0.0f64..500.0, 0.01f64..3.0),
    )
        .prop_map(|(coupled, paper, rigid, masses, stiffness, load)| Params {
            coupled,
            coupling_form: if paper {
                CouplingForm::Paper
            } else {
                CouplingForm::Lagrange
            },
            supports: if rigid {
                Supports::Rigid
            } else {
                Supports::Elastic
            },
            mass_1p: masses.0,
            mass_1g: masses.1,
            mass_2p: masses.2,
            mass_2g: masses.3,
            mesh_stiffness: stiffness.0,
            support_stiffness: stiffness.1,
            mesh_damping: stiffness.2,
            backlash: load.0,
            input_torque: load.1,
            speed: Some(load.2),
            paper_speed: None,
            ..Params::default()
        })
}

/// The residual |f(0, y_eq)|₁ with ε = 0 and e = 0 (the mean system), and whether it is finite.
fn equilibrium_residual(params: &Params) -> f64 {
    let mean = Params {
        stiffness_amplitude: 0.0,
        transmission_error: 0.0,
        ..params.clone()
    };
    let model = build(&Coefficients::new(&mean));
    geardyn::with_model!(&model, sys => {
        let mut dy = sys.equilibrium;
        sys.rhs(0.0, &sys.equilibrium, &mut dy);
        dy.iter().map(|v| v.abs()).sum::<f64>()
    })
}

proptest! {
    #[test]
    fn static_equilibrium_is_an_equilibrium_of_the_mean_system(p in params()) {
        let residual = equilibrium_residual(&p);
        prop_assert!(residual < 1e-9, "residual {residual}");
    }

    #[test]
    fn right_hand_side_is_finite_for_valid_parameters(p in params()) {
        let model = build(&Coefficients::new(&p));
        let finite = geardyn::with_model!(&model, sys => {
            let mut dy = sys.equilibrium;
            sys.rhs(1.234, &sys.equilibrium, &mut dy);
            dy.iter().all(|v| v.is_finite())
        });
        prop_assert!(finite);
    }

    #[test]
    fn any_backlash_in_range_round_trips(b in 0.0f64..0.01, torque in 0.0f64..1e5) {
        let base = geardyn::scenario::preset("paper-fig4").expect("preset");
        let s = base.with_assignments(&[format!("backlash={b:e}"), format!("input_torque={torque:e}")]).expect("in range");
        let again = Scenario::from_toml(&s.to_toml(), "round trip").expect("reloads");
        prop_assert_eq!(s, again);
    }
}
