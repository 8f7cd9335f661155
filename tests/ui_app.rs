//! The explorer window driven headless through egui_kittest (no display needed): the real
//! `App`, a fake file dialog, short integration windows.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use geardyn::analysis::Classification;
use geardyn::model::{Coefficients, UnitSystem};
use geardyn::scenario::{Scenario, preset};
use geardyn::simulation::{Quiet, Session, run};
use geardyn::ui::controls::{SERIES_TERMS, all_fields, format_value};
use geardyn::ui::dialog::FixedDialog;
use geardyn::ui::{App, AppOptions, Settings};
use geardyn::worker::{Event, RunInfo, Status};

/// A short, quickly integrated variant of a preset (strobe every mesh period).
fn quick(name: &str, extra: &[&str]) -> Scenario {
    let mut assignments = vec![
        "transient_periods=2",
        "record_periods=8",
        "lyapunov_periods=0",
        "steps_per_period=64",
        "strobe=\"mesh\"",
    ];
    assignments.extend_from_slice(extra);
    preset(name)
        .and_then(|s| s.with_assignments(&assignments))
        .expect("a valid test scenario")
}

fn settings_json(scenario: &Scenario, pace: Option<f64>) -> String {
    let settings = Settings {
        scenario_toml: scenario.to_toml(),
        preset: None,
        pace,
        ..Settings::default()
    };
    serde_json::to_string(&settings).expect("settings serialise")
}

fn harness(options: AppOptions) -> Harness<'static, App> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 820.0))
        .build_eframe(move |cc| App::with_options(cc, options))
}

fn options(scenario: &Scenario, pace: Option<f64>, dialog: FixedDialog) -> AppOptions {
    AppOptions {
        dialog: Box::new(dialog),
        settings_json: Some(settings_json(scenario, pace)),
        persist: false,
        ..AppOptions::default()
    }
}

/// Steps frames until `done` holds (the worker runs on its own thread meanwhile).
fn pump(h: &mut Harness<'_, App>, what: &str, done: impl Fn(&App) -> bool) {
    let deadline = Instant::now() + Duration::from_secs(90);
    while !done(h.state()) {
        assert!(Instant::now() < deadline, "timed out waiting for {what}");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn has_data(app: &App) -> bool {
    app.runs().first().is_some_and(|r| !r.tau.is_empty())
}

#[test]
fn toggling_coupled_changes_the_model_the_worker_runs() {
    let scenario = quick("paper-fig4", &["coupled=true"]);
    let mut h = harness(options(&scenario, Some(500.0), FixedDialog::default()));
    pump(&mut h, "coupled data", has_data);
    assert_eq!(h.state().runs()[0].info.coefficients.meshes.len(), 2);
    let before = h.state().generation();

    h.get_by_role_and_label(Role::CheckBox, "Coupled").click();
    h.step();
    assert!(h.state().generation() > before, "the run restarted");
    assert!(!h.state().scenario().params.coupled);
    pump(&mut h, "uncoupled data", |app| {
        has_data(app) && app.runs()[0].info.coefficients.meshes.len() == 1
    });
    let run = &h.state().runs()[0];
    assert_eq!(run.info.observables.len(), 10, "3-DOF uncoupled model");
    assert!(!run.info.scenario.params.coupled);
}

#[test]
fn moving_the_speed_slider_restarts_the_run_and_the_poincare_panel_fills() {
    let scenario = quick("paper-fig4", &["coupled=false"]);
    let mut h = harness(options(&scenario, None, FixedDialog::default()));
    pump(&mut h, "first data", has_data);
    let before = h.state().generation();

    h.get_by_role_and_label(Role::Slider, "Speed Ω")
        .set_value_accesskit(0.5);
    h.step();
    assert!(
        h.state().generation() > before,
        "the slider restarted the run"
    );
    let speed = Coefficients::new(&h.state().scenario().params).speed;
    assert!((speed - 0.5).abs() < 1e-9, "Ω = {speed}");
    pump(&mut h, "Poincaré points at the new speed", |app| {
        app.runs().first().is_some_and(|r| {
            (r.info.coefficients.speed - 0.5).abs() < 1e-9 && r.strobes.len() >= 20
        }) && app.poincare_points_drawn() >= 20
    });
}

#[test]
fn exporting_the_time_history_writes_the_engines_own_csv() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path: PathBuf = dir.path().join("history.csv");
    let scenario = quick("paper-fig4", &["coupled=true"]);
    let dialog = FixedDialog {
        save: Some(path.clone()),
        open: None,
    };
    let mut h = harness(options(&scenario, Some(300.0), dialog));
    pump(&mut h, "data", |app| {
        app.runs().first().is_some_and(|r| r.tau.len() >= 64 * 16)
    });
    h.get_by_role_and_label(Role::Button, "Pause").click();
    h.step();
    assert!(h.state().paused());
    // Let the chunks already in flight arrive.
    let mut len = 0;
    loop {
        std::thread::sleep(Duration::from_millis(300));
        h.step();
        let now = h.state().runs()[0].tau.len();
        if now == len {
            break;
        }
        len = now;
    }
    let first_csv = h.get_all_by_label("CSV").next().expect("a CSV button");
    first_csv.click();
    h.step();
    let written = std::fs::read(&path).expect("the CSV was written");

    // The same window from the engine alone: the live view streams its transient too, so the
    // engine records exactly as many periods from the start.
    let run_info = &h.state().runs()[0].info;
    let periods = len / 64;
    assert_eq!(len % 64, 0, "whole periods were streamed");
    let engine_scenario = run_info
        .scenario
        .with_assignments(&[
            "transient_periods=0".into(),
            format!("record_periods={periods}"),
            "lyapunov_periods=0".into(),
        ])
        .expect("valid");
    let report = run(&engine_scenario, &Quiet).expect("engine run");
    let expected = geardyn::export::history_csv(&report, UnitSystem::Physical);
    assert_eq!(h.state().settings().units, UnitSystem::Physical);
    assert_eq!(
        String::from_utf8_lossy(&written).lines().next(),
        String::from_utf8_lossy(&expected).lines().next()
    );
    assert!(
        written == expected,
        "the GUI's CSV differs from export::history_csv"
    );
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
        "alpha=0.55",
        "pair2_mesh_stiffness=3e8",
        "pair2_stiffness_amplitude=1e7",
        "pair2_mesh_damping=40",
        "pair2_backlash=80e-6",
        "pair2_transmission_error=5e-6",
        "steps_per_period=128",
        "transient_periods=3",
        "supports=\"rigid\"",
        "integrator=\"dopri5\"",
    ]);
    let custom = custom.expect("valid custom scenario");
    std::fs::write(&file, custom.to_toml()).expect("write preset");
    let dialog = FixedDialog {
        save: None,
        open: Some(file),
    };
    let mut h = harness(options(&quick("paper-fig4", &[]), Some(200.0), dialog));
    h.step();
    h.get_by_role_and_label(Role::Button, "Open preset…")
        .click();
    h.step();
    assert_eq!(h.state().scenario(), &custom);
    h.get_by_label("Advanced").click();
    h.run_steps(3);

    let c = Coefficients::new(&custom.params);
    for field in all_fields().iter().filter(|f| f.key != SERIES_TERMS.key) {
        let node = h.get_by_role_and_label(Role::TextInput, field.label);
        let shown = node.value().unwrap_or_default();
        let expected = format_value(field.display_value(&custom, &c));
        assert_eq!(shown, expected, "control {} ({})", field.label, field.key);
    }
    // Independent spot checks in display units.
    let shown = |h: &Harness<'_, App>, label: &str| {
        h.get_by_role_and_label(Role::TextInput, label)
            .value()
            .unwrap_or_default()
    };
    assert_eq!(shown(&h, "Backlash b"), "37");
    assert_eq!(shown(&h, "Speed Ω"), "0.6");
    assert_eq!(shown(&h, "Pair 2 backlash b2"), "80");
    assert_eq!(shown(&h, "Input torque T_in"), "250");
    let combo =
        |h: &Harness<'_, App>, label: &str| h.get_by_role_and_label(Role::ComboBox, label).value();
    assert_eq!(combo(&h, "Supports").as_deref(), Some("rigid"));
    assert_eq!(
        combo(&h, "Integrator").as_deref(),
        Some("DOPRI5 (adaptive)")
    );
    assert_eq!(combo(&h, "Coupling form").as_deref(), Some("Lagrange"));
    assert_eq!(combo(&h, "Observable").as_deref(), Some("y1g"));
}

#[test]
fn the_paper_figure_buttons_load_their_presets() {
    let mut h = harness(options(
        &quick("paper-fig4", &[]),
        Some(200.0),
        FixedDialog::default(),
    ));
    h.step();
    h.get_by_role_and_label(Role::Button, "paper-fig3").click();
    h.step();
    let expected = preset("paper-fig3").expect("preset");
    assert_eq!(h.state().scenario(), &expected);
    assert_eq!(h.state().settings().preset.as_deref(), Some("paper-fig3"));
    let speed = Coefficients::new(&expected.params).speed;
    h.run_steps(2);
    assert_eq!(
        h.get_by_role_and_label(Role::TextInput, "Speed Ω").value(),
        Some(format_value(speed))
    );
}

#[test]
fn a_bad_typed_value_names_the_field_and_range() {
    let mut h = harness(options(
        &quick("paper-fig4", &[]),
        Some(200.0),
        FixedDialog::default(),
    ));
    h.step();
    let before = h.state().scenario().clone();
    let node = h.get_by_role_and_label(Role::TextInput, "Backlash b");
    node.click();
    h.step();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.get_by_role_and_label(Role::TextInput, "Backlash b")
        .type_text("50000");
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    assert_eq!(h.state().scenario(), &before, "the scenario is unchanged");
    let message = h.state().messages().last().expect("a message").clone();
    assert!(message.error);
    assert!(
        message.text.contains("Backlash b") && message.text.contains("[0, 0.01]"),
        "{}",
        message.text
    );
}

#[test]
fn corrupt_saved_settings_fall_back_to_defaults_with_a_message() {
    let mut h = harness(AppOptions {
        dialog: Box::new(FixedDialog::default()),
        settings_json: Some("{ definitely not json".into()),
        persist: false,
        autostart: false,
        ..AppOptions::default()
    });
    h.step();
    assert_eq!(h.state().settings(), &Settings::default());
    assert!(
        h.state()
            .messages()
            .iter()
            .any(|m| m.error && m.text.contains("saved settings"))
    );
}

/// Feeds the app a deterministic engine run instead of the live worker.
fn inject_engine_run(h: &mut Harness<'_, App>, scenario: &Scenario) {
    let mut session = Session::new(scenario).expect("session");
    session.advance(64 * 40).expect("transient");
    let chunk = session.record(64 * 48, 1);
    let info = RunInfo::of_session(
        "coupled (Lagrange), elastic supports".into(),
        scenario,
        &session,
    );
    let generation = h.state().generation();
    let app = h.state_mut();
    app.apply_event(Event::Started {
        generation,
        runs: vec![info],
        note: None,
    });
    app.apply_event(Event::Chunk {
        generation,
        run: 0,
        chunk,
    });
    app.apply_event(Event::Status {
        generation,
        run: 0,
        status: Status {
            classification: Classification::Periodic { period: 1 },
            lyapunov_per_period: Some((-0.0421, 0.0032)),
            contact: vec!["no impact".into(), "no contact".into()],
            amplitude: 1.25,
            observable: scenario.run.observable.clone(),
            elapsed: Duration::from_millis(120),
            warnings: Vec::new(),
        },
    });
}

#[test]
fn main_window_snapshot() {
    let scenario = quick("paper-fig4", &[]);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 820.0))
        .with_render_cursor(false)
        .build_eframe({
            let options = AppOptions {
                dialog: Box::new(FixedDialog::default()),
                settings_json: Some(settings_json(&scenario, None)),
                persist: false,
                autostart: false,
                ..AppOptions::default()
            };
            move |cc| App::with_options(cc, options)
        });
    h.step();
    inject_engine_run(&mut h, &scenario);
    h.run_steps(6);
    h.snapshot_options(
        "main_window",
        &SnapshotOptions::new().threshold(1.0).max_failed_pixels(50),
    );
}
