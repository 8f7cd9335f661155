//! The explorer window driven headless through egui_kittest (no display needed): the real
//! `App`, a fake file dialog, short integration windows. Tests wait for the worker on a
//! doorbell it rings after every event (the map panel's cost probe, a helper thread of the
//! panel, by polling the frames until it shows), never by sleeping a fixed time.
//!
//! This module holds what the tests share (the hosted app, its harness and doorbell, quick
//! scenarios, clicks); its submodules group the tests by concern.

mod bifurcation;
mod controls;
mod exports;
mod lessons;
mod maps;
mod plots;
mod startup;

use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use geardyn::scenario::{Key, Scenario, preset};
use geardyn_gui::dialog::FixedDialog;
use geardyn_gui::{App, AppOptions, Settings};

use super::software_renderer::SoftwareRenderer;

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

/// Counts the worker's events; a test waits on it for the next one.
#[derive(Default)]
struct Doorbell {
    rings: Mutex<u64>,
    rung: Condvar,
}

impl Doorbell {
    fn ring(&self) {
        if let Ok(mut rings) = self.rings.lock() {
            *rings += 1;
        }
        self.rung.notify_all();
    }

    fn rings(&self) -> u64 {
        self.rings.lock().map_or(0, |r| *r)
    }

    /// Waits until it has rung more than `seen` times (or `limit` passed).
    fn wait_past(&self, seen: u64, limit: Duration) {
        if let Ok(rings) = self.rings.lock() {
            let _ = self.rung.wait_timeout_while(rings, limit, |r| *r <= seen);
        }
    }
}

/// The app as the harness drives it: made on the first frame, on the harness's context, then
/// driven as eframe drives it (the logic, then the frame).
struct Hosted {
    options: Option<AppOptions>,
    app: Option<App>,
}

impl Hosted {
    fn frame(&mut self, ui: &mut egui::Ui) {
        let app = match (&mut self.app, self.options.take()) {
            (Some(app), _) => app,
            (None, Some(options)) => self.app.insert(App::with_options(ui.ctx(), options)),
            (None, None) => return,
        };
        app.logic(ui.ctx());
        app.ui(ui, None);
    }

    fn app(&self) -> &App {
        self.app.as_ref().expect("made on the first frame")
    }

    fn app_mut(&mut self) -> &mut App {
        self.app.as_mut().expect("made on the first frame")
    }
}

fn hosted_with(
    builder: egui_kittest::HarnessBuilder<Hosted>,
    options: AppOptions,
) -> Harness<'static, Hosted> {
    hosted_at([1280.0, 820.0], builder, options)
}

/// The app in a harness of a window of `size` points.
fn hosted_at(
    size: [f32; 2],
    builder: egui_kittest::HarnessBuilder<Hosted>,
    options: AppOptions,
) -> Harness<'static, Hosted> {
    // egui_kittest frames a hosted ui with an 8-point margin.
    builder
        .with_size(egui::vec2(size[0] + 16.0, size[1] + 16.0))
        .build_ui_state(
            |ui, hosted: &mut Hosted| hosted.frame(ui),
            Hosted {
                options: Some(options),
                app: None,
            },
        )
}

/// The app in a harness, with its doorbell.
struct Window {
    h: Harness<'static, Hosted>,
    bell: Arc<Doorbell>,
}

impl Window {
    fn new(options: AppOptions) -> Self {
        Self::at([1280.0, 820.0], options)
    }

    /// The app in a window of `size` points.
    fn at(size: [f32; 2], mut options: AppOptions) -> Self {
        let bell = Arc::new(Doorbell::default());
        let ringer = bell.clone();
        options.wake = Some(Arc::new(move || ringer.ring()));
        Self {
            h: hosted_at(size, Harness::<Hosted>::builder(), options),
            bell,
        }
    }

    fn app(&self) -> &App {
        self.h.state().app()
    }

    /// The window with `settings` saved from a previous launch.
    fn with(settings: &Settings) -> Self {
        Self::with_at([1280.0, 820.0], settings)
    }

    /// The window of `size` points with `settings` saved from a previous launch.
    fn with_at(size: [f32; 2], settings: &Settings) -> Self {
        Self::at(
            size,
            AppOptions {
                dialog: Box::new(FixedDialog::default()),
                settings_json: Some(serde_json::to_string(settings).expect("settings")),
                settings_file: None,
                ..AppOptions::default()
            },
        )
    }

    fn of(scenario: &Scenario, pace: Option<f64>, dialog: FixedDialog) -> Self {
        Self::new(AppOptions {
            dialog: Box::new(dialog),
            settings_json: Some(settings_json(scenario, pace)),
            settings_file: None,
            ..AppOptions::default()
        })
    }

    /// The window with `settings`, on the software renderer (for its pictures).
    fn rendered(settings: &Settings) -> Self {
        let bell = Arc::new(Doorbell::default());
        let ringer = bell.clone();
        let options = AppOptions {
            dialog: Box::new(FixedDialog::default()),
            settings_json: Some(serde_json::to_string(settings).expect("settings")),
            settings_file: None,
            wake: Some(Arc::new(move || ringer.ring())),
            ..AppOptions::default()
        };
        let builder = Harness::<Hosted>::builder()
            .with_render_cursor(false)
            .renderer(SoftwareRenderer::default());
        Self {
            h: hosted_with(builder, options),
            bell,
        }
    }

    /// Steps frames until `done` holds, waiting for the worker's next event in between.
    fn pump(&mut self, what: &str, done: impl Fn(&App) -> bool) {
        self.pump_window(what, |h| done(h.state().app()));
    }

    /// Steps frames until `done` holds of what the window shows.
    fn pump_window(&mut self, what: &str, done: impl Fn(&Harness<'static, Hosted>) -> bool) {
        let deadline = Instant::now() + Duration::from_secs(90);
        loop {
            let seen = self.bell.rings();
            self.h.step();
            if done(&self.h) {
                return;
            }
            assert!(Instant::now() < deadline, "timed out waiting for {what}");
            self.bell.wait_past(seen, Duration::from_millis(200));
        }
    }
}

/// A primary click at `at` (screen points), a frame after the press and one after the release.
fn click_at(h: &mut Harness<'static, Hosted>, at: egui::Pos2) {
    h.event(egui::Event::PointerMoved(at));
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.step();
    }
}

fn has_data(app: &App) -> bool {
    app.runs().first().is_some_and(|r| !r.tau.is_empty())
}

fn key(name: &str) -> Key {
    Key::named(name).expect("a key")
}
