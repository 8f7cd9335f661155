//! The controls and the live run: a checkbox, a slider or a typed value restarts the run
//! with the scenario it sets, a preset loads into every control, and the status strip shows
//! the streamed run's analysis.

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use geardyn::scenario::{Key, preset};
use geardyn::schema::Widget;
use geardyn::simulation::{Quiet, run};
use geardyn_gui::AppOptions;
use geardyn_gui::controls::format_value;
use geardyn_gui::dialog::FixedDialog;

use super::{Window, has_data, key, quick, settings_json};

#[test]
fn toggling_coupled_changes_the_model_the_worker_runs() {
    let scenario = quick("paper-fig4", &["coupled=true"]);
    let mut w = Window::of(&scenario, Some(500.0), FixedDialog::default());
    w.pump("coupled data", has_data);
    assert_eq!(w.app().runs()[0].info.coefficients.meshes.len(), 2);
    let before = w.app().generation();

    w.h.get_by_role_and_label(Role::CheckBox, "Coupled").click();
    w.h.step();
    assert!(w.app().generation() > before, "the run restarted");
    assert!(!w.app().scenario().params.coupled);
    w.pump("uncoupled data", |app| {
        has_data(app) && app.runs()[0].info.coefficients.meshes.len() == 1
    });
    let run = &w.app().runs()[0];
    assert_eq!(run.info.observables.len(), 10, "3-DOF uncoupled model");
    assert!(!run.info.scenario.params.coupled);
}

#[test]
fn moving_the_speed_slider_restarts_the_run_and_the_poincare_panel_fills() {
    let scenario = quick("paper-fig4", &["coupled=false"]);
    let mut w = Window::of(&scenario, None, FixedDialog::default());
    w.pump("first data", has_data);
    let before = w.app().generation();

    w.h.get_by_role_and_label(Role::Slider, "Speed Ω")
        .set_value_accesskit(0.5);
    w.h.step();
    assert!(
        w.app().generation() > before,
        "the slider restarted the run"
    );
    assert_eq!(w.app().scenario().params.speed, Some(0.5));
    w.pump("Poincaré points at the new speed", |app| {
        app.runs().first().is_some_and(|r| {
            (r.info.coefficients.speed - 0.5).abs() < 1e-9 && r.strobes.len() >= 20
        }) && app.poincare_points_drawn() >= 20
    });
}

#[test]
fn the_status_strip_shows_the_streamed_runs_analysis() {
    let scenario = quick("paper-fig4", &["lyapunov_periods=20"]);
    let mut w = Window::of(&scenario, None, FixedDialog::default());
    w.pump("the status", |app| {
        app.runs().first().is_some_and(|r| r.status.is_some())
    });
    let status = w.app().runs()[0].status.clone().expect("a status");
    let report = run(&w.app().runs()[0].info.scenario, &Quiet).expect("engine run");
    assert_eq!(status.classification, report.classification());
    assert_eq!(status.lyapunov_per_period, report.lyapunov_per_period());
    w.h.step();
    assert!(
        w.h.query_by_label_contains("per strobe period (1 mesh period)")
            .is_some(),
        "λ is labelled with its period"
    );
}

/// Asked for, the whole spectrum follows the status into the strip, and the 0–1 test is
/// there beside λ: both the engine's words and numbers.
#[test]
fn the_status_strip_shows_the_spectrum_and_the_zero_one_test() {
    let scenario = quick(
        "paper-fig4",
        &[
            "record_periods=50",
            "lyapunov_periods=60",
            "lyapunov_spectrum=true",
        ],
    );
    let mut w = Window::of(&scenario, None, FixedDialog::default());
    w.pump("the spectrum", |app| {
        app.runs().first().is_some_and(|r| r.spectrum.is_some())
    });
    let report = run(&w.app().runs()[0].info.scenario, &Quiet).expect("engine run");
    let line = geardyn::export::spectrum_words(&report).expect("asked for");
    let zero_one = geardyn::export::ZeroOneSummary::of(&report).expect("110 mesh periods");
    let zero_one = geardyn::export::zero_one_line(&zero_one, report.classification());
    w.h.step();
    for words in line.split("; ").chain([zero_one.as_str()]) {
        assert!(w.h.query_by_label_contains(words).is_some(), "{words}");
    }
}

/// The keys with a slider, and their labels.
fn sliders() -> impl Iterator<Item = (Key, &'static str)> {
    Key::all().filter_map(|k| {
        let control = k.control()?;
        matches!(control.widget, Widget::Slider { .. }).then_some((k, control.label))
    })
}

#[test]
fn loading_a_preset_file_sets_every_control() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("custom.toml");
    let custom = quick("paper-fig3", &[]).with_assignments(&[
        "speed=0.6",
        "backlash=37e-6",
        "mesh_damping=120",
        "stiffness_amplitude=3.1e7",
        "transmission_error=12e-6",
        "input_torque=250",
        "support_stiffness=2.5e8",
        "series_terms=6",
        "alpha=0.55",
        "pair2_mesh_stiffness=3e8",
        "pair2_stiffness_amplitude=1e7",
        "pair2_mesh_damping=40",
        "pair2_backlash=80e-6",
        "pair2_transmission_error=5e-6",
        "steps_per_period=128",
        "transient_periods=3",
        "supports=\"rigid\"",
        // Rigid supports have no y1g.
        "observable=\"delta1\"",
        "integrator=\"dopri5\"",
    ]);
    let custom = custom.expect("valid custom scenario");
    std::fs::write(&file, custom.to_toml()).expect("write preset");
    let dialog = FixedDialog {
        open: Some(file),
        ..FixedDialog::default()
    };
    let mut w = Window::of(&quick("paper-fig4", &[]), Some(200.0), dialog);
    w.h.step();
    w.h.get_by_role_and_label(Role::Button, "Open preset…")
        .click();
    w.h.step();
    assert_eq!(w.app().scenario(), &custom);
    w.h.get_by_label("Advanced").click();
    w.h.run_steps(3);

    for (key, label) in sliders() {
        let node = w.h.get_by_role_and_label(Role::TextInput, label);
        let shown = node.value().unwrap_or_default();
        let expected = format_value(key.shown_value(&custom).expect("a value"));
        assert_eq!(shown, expected, "control {label} ({key})");
    }
    // Independent spot checks in display units.
    let shown = |w: &Window, label: &str| {
        w.h.get_by_role_and_label(Role::TextInput, label)
            .value()
            .unwrap_or_default()
    };
    assert_eq!(shown(&w, "Backlash b"), "37");
    assert_eq!(shown(&w, "Speed Ω"), "0.6");
    assert_eq!(shown(&w, "Pair 2 backlash b2"), "80");
    assert_eq!(shown(&w, "Input torque T_in"), "250");
    let combo = |w: &Window, label: &str| w.h.get_by_role_and_label(Role::ComboBox, label).value();
    assert_eq!(combo(&w, "Supports").as_deref(), Some("rigid"));
    assert_eq!(
        combo(&w, "Integrator").as_deref(),
        Some("DOPRI5 (adaptive)")
    );
    assert_eq!(combo(&w, "Coupling form").as_deref(), Some("Lagrange"));
    assert_eq!(combo(&w, "Observable").as_deref(), Some("delta1"));
}

#[test]
fn every_key_of_the_schema_has_a_control() {
    let mut w = Window::new(AppOptions {
        dialog: Box::new(FixedDialog::default()),
        settings_json: Some(settings_json(&quick("paper-fig3", &[]), Some(200.0))),
        settings_file: None,
        autostart: false,
        ..AppOptions::default()
    });
    w.h.step();
    // Opened bottom up, so each header is on screen when it is clicked.
    w.h.get_by_label("All parameters").click();
    w.h.run_steps(2);
    w.h.get_by_label("Advanced").click();
    w.h.run_steps(2);
    w.h.get_by_label("Pair 2's own mesh values").click();
    w.h.run_steps(3);
    let missing: Vec<&str> = Key::all()
        .map(|key| key.control().map_or(key.name(), |c| c.label))
        .filter(|label| w.h.query_all_by_label(label).next().is_none())
        .collect();
    assert!(missing.is_empty(), "no control for {missing:?}");
}

#[test]
fn a_typed_value_in_all_parameters_sets_its_key_in_si_units() {
    let mut w = Window::new(AppOptions {
        dialog: Box::new(FixedDialog::default()),
        settings_json: Some(settings_json(&quick("paper-fig3", &[]), Some(200.0))),
        settings_file: None,
        autostart: false,
        ..AppOptions::default()
    });
    w.h.step();
    w.h.get_by_label("All parameters").click();
    w.h.run_steps(2);
    w.h.get_by_role_and_label(Role::TextInput, "mass_1p")
        .click();
    w.h.step();
    w.h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    w.h.get_by_role_and_label(Role::TextInput, "mass_1p")
        .type_text("0.41");
    w.h.key_press(egui::Key::Enter);
    w.h.run_steps(2);
    assert_eq!(w.app().scenario().params.mass_1p, 0.41);
    assert_eq!(
        w.app().scenario().get(key("mass_1p")),
        geardyn::schema::Value::Real(0.41)
    );
}

#[test]
fn the_paper_figure_buttons_load_their_presets() {
    let mut w = Window::of(
        &quick("paper-fig4", &[]),
        Some(200.0),
        FixedDialog::default(),
    );
    w.h.step();
    w.h.get_by_role_and_label(Role::Button, "paper-fig3")
        .click();
    w.h.step();
    let expected = preset("paper-fig3").expect("preset");
    assert_eq!(w.app().scenario(), &expected);
    assert_eq!(w.app().settings().preset.as_deref(), Some("paper-fig3"));
    w.h.run_steps(2);
    let speed = key("speed").shown_value(&expected).expect("Ω");
    assert_eq!(
        w.h.get_by_role_and_label(Role::TextInput, "Speed Ω")
            .value(),
        Some(format_value(speed))
    );
}

#[test]
fn a_bad_typed_value_names_the_field_and_range() {
    let mut w = Window::of(
        &quick("paper-fig4", &[]),
        Some(200.0),
        FixedDialog::default(),
    );
    w.h.step();
    let before = w.app().scenario().clone();
    for (typed, expected) in [("50000", "[0, 0.01]"), ("fifty", "not a number")] {
        w.h.get_by_role_and_label(Role::TextInput, "Backlash b")
            .click();
        w.h.step();
        w.h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
        w.h.get_by_role_and_label(Role::TextInput, "Backlash b")
            .type_text(typed);
        w.h.key_press(egui::Key::Enter);
        w.h.run_steps(2);
        assert_eq!(w.app().scenario(), &before, "the scenario is unchanged");
        let message = w.app().messages().last().expect("a message").clone();
        assert!(message.error);
        assert!(
            message.text.contains("Backlash b") && message.text.contains(expected),
            "{}",
            message.text
        );
    }
}
