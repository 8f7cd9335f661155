//! Scenario files: every key checked, clear messages naming key, value and range.

use geardyn::scenario::{Scenario, ScenarioError, preset};

fn error_of(text: &str) -> String {
    Scenario::from_toml(text, "test.toml")
        .expect_err("must be rejected")
        .to_string()
}

#[test]
fn unknown_key_is_named_with_a_suggestion() {
    let message = error_of("backlsh = 1e-5");
    assert!(
        message.contains("unknown key `backlsh`") && message.contains("`backlash`"),
        "{message}"
    );
}

#[test]
fn negative_mass_names_key_value_and_range() {
    let message = error_of("mass_1p = -0.3");
    assert!(
        message.contains("mass_1p")
            && message.contains("-0.3")
            && message.contains("(0, 1000]")
            && message.contains("kg"),
        "{message}"
    );
}

#[test]
fn nan_and_infinity_are_out_of_range() {
    for text in ["backlash = nan", "mesh_stiffness = inf"] {
        let message = error_of(text);
        assert!(
            message.contains("outside the allowed range"),
            "{text}: {message}"
        );
    }
}

#[test]
fn wrong_types_say_what_is_expected() {
    assert!(error_of("coupled = 3").contains("true or false"));
    assert!(error_of("coupling_form = \"sideways\"").contains("one of lagrange, paper"));
    assert!(error_of("teeth_1p = 17.5").contains("whole number"));
}

#[test]
fn zero_speed_is_rejected() {
    let message = error_of("speed = 0.0");
    assert!(
        message.contains("speed") && message.contains("(0, 50]"),
        "{message}"
    );
}

#[test]
fn both_speeds_at_once_conflict() {
    assert!(error_of("speed = 0.5\npaper_speed = 1.0").contains("not both"));
}

#[test]
fn stiffness_amplitude_must_stay_below_the_mean() {
    assert!(error_of("stiffness_amplitude = 5e8").contains("negative"));
}

#[test]
fn absurd_step_counts_are_rejected() {
    let message = error_of("steps_per_period = 65536\nrecord_periods = 1000000");
    assert!(message.contains("exceeds the limit"), "{message}");
}

#[test]
fn malformed_toml_is_a_syntax_error() {
    assert!(matches!(
        Scenario::from_toml("backlash = = 3", "x.toml"),
        Err(ScenarioError::Syntax { .. })
    ));
}

#[test]
fn assignments_override_and_swap_speeds() {
    let base = preset("paper-fig4").expect("preset");
    let changed = base
        .with_assignments(&["speed=0.5", "coupled=false", "coupling_form=paper"])
        .expect("valid");
    assert_eq!(changed.params.speed, Some(0.5));
    assert_eq!(changed.params.paper_speed, None);
    assert!(!changed.params.coupled);
    let back = changed.with_assignments(&["paper_speed=2"]).expect("valid");
    assert_eq!(
        (back.params.speed, back.params.paper_speed),
        (None, Some(2.0))
    );
    assert!(base.with_assignments(&["speed"]).is_err());
    assert!(
        base.with_assignments(&["mass_1g=-1"])
            .expect_err("negative")
            .to_string()
            .contains("mass_1g")
    );
}

#[test]
fn scenarios_round_trip_through_toml() {
    for (name, _) in geardyn::scenario::PRESETS {
        let scenario = preset(name).expect("preset loads");
        let again = Scenario::from_toml(&scenario.to_toml(), "round trip").expect("reloads");
        assert_eq!(scenario, again, "{name}");
    }
}

#[test]
fn huge_numbers_are_quoted_briefly() {
    let message = preset("paper-fig4")
        .expect("preset")
        .with_assignments(&["speed=1e308"])
        .expect_err("out of range")
        .to_string();
    assert!(message.contains("speed = 1e308"), "{message}");
    assert!(
        message.len() < 200,
        "{} characters: {message}",
        message.len()
    );
}

#[test]
fn a_file_that_is_a_device_or_too_large_is_refused() {
    let message = Scenario::from_file(std::path::Path::new("/dev/zero"))
        .expect_err("refused")
        .to_string();
    assert!(
        message.contains("/dev/zero") && message.contains("larger than"),
        "{message}"
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let message = Scenario::from_file(dir.path())
        .expect_err("refused")
        .to_string();
    assert!(message.contains("directory"), "{message}");
}

/// `observable`, `study_key` and `plane_x`/`plane_y` are typed: a misspelt name is refused
/// when the scenario loads, naming the key and what it takes, not at the start of a run.
#[test]
fn misspelt_names_are_refused_when_the_scenario_loads() {
    let message = error_of("observable = \"delta3\"");
    assert!(
        message.contains("observable")
            && message.contains("delta3")
            && message.contains("delta1, delta1_dot"),
        "{message}"
    );
    let message = error_of("study_key = \"sped\"");
    assert!(
        message.contains("study_key") && message.contains("real-valued key"),
        "{message}"
    );
    // A key that is not real-valued is no study key.
    let message = error_of("study_key = \"coupled\"");
    assert!(message.contains("study_key"), "{message}");
    let message = error_of("plane_x = \"z9\"");
    assert!(
        message.contains("plane_x") && message.contains("state coordinate"),
        "{message}"
    );
}

/// A name the model does not have is refused too: pair 2's observable on the uncoupled
/// model, y1g on rigid supports, a basin axis the model lacks; the message lists what the
/// model has.
#[test]
fn a_name_the_model_lacks_is_refused_with_the_models_names() {
    let base = preset("idle-rattle").expect("preset");
    let message = base
        .with_assignments(&["coupled=false"])
        .expect_err("the uncoupled model has no delta2")
        .to_string();
    assert!(
        message.contains("observable = delta2")
            && message.contains("it has")
            && message.contains("delta1"),
        "{message}"
    );
    let rigid = preset("paper-fig4").and_then(|s| s.with_assignments(&["supports=rigid"]));
    assert!(rigid.is_err(), "y1g on rigid supports");
    let message = preset("coexisting-attractors")
        .expect("preset")
        .with_assignments(&["plane_x=y1p"])
        .expect_err("the rigid pair has no y1p")
        .to_string();
    assert!(message.contains("plane_x = y1p"), "{message}");
}

/// The window's controls change the model's shape without refusing: an observable the new
/// model lacks becomes the nearest it has (pair 1's for pair 2's, else δ1).
#[test]
fn a_shape_change_from_the_window_fits_the_observable() {
    use geardyn::model::ObservableName;
    use geardyn::scenario::Key;
    use geardyn::schema::Value;
    let coupled = Key::named("coupled").expect("key");
    let supports = Key::named("supports").expect("key");
    for (preset_name, observable, change, fitted) in [
        (
            "idle-rattle",
            "delta2",
            (coupled, Value::Bool(false)),
            ObservableName::Delta1,
        ),
        (
            "idle-rattle",
            "F2",
            (coupled, Value::Bool(false)),
            ObservableName::F1,
        ),
        (
            "paper-fig4",
            "y1g",
            (supports, Value::Word("rigid")),
            ObservableName::Delta1,
        ),
        (
            "paper-fig4",
            "z2",
            (supports, Value::Word("rigid")),
            ObservableName::Z2,
        ),
    ] {
        let base = preset(preset_name)
            .and_then(|s| s.with_assignments(&[format!("observable={observable}")]))
            .expect("preset");
        let next = base
            .with_observable_fitted(std::slice::from_ref(&change))
            .expect("the change is taken");
        assert_eq!(next.run.observable, fitted, "{preset_name} {observable}");
        assert_eq!(next.get(change.0), change.1);
    }
}

/// A scenario file of an earlier version, which wrote an unset plane as `plane_x = ""`,
/// still loads, its plane unset.
#[test]
fn an_earlier_versions_unset_plane_still_loads() {
    let scenario =
        Scenario::from_toml("plane_x = \"\"\nplane_y = \"\"", "old.toml").expect("loads");
    assert_eq!(scenario.run.plane_x, None);
    assert_eq!(scenario.run.plane_y, None);
}
