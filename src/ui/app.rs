//! The explorer app: persisted [`Settings`] apart from the runtime handles (worker, buffers,
//! dialogs), `logic()` draining the worker's events under a time budget, `ui()` laying out the
//! panels and applying their [`Command`]s in one place ([`App::apply`]).

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::analysis::Spectrum;
use crate::export;
use crate::model::UnitSystem;
use crate::model::observables::Dimension;
use crate::scenario::{self, Scenario};
use crate::worker::{Cmd, DEFAULT_PACE, Event, RunHistory, StartFrom, Worker};

use super::bifurcation::{Bifurcation, SweepSettings};
use super::controls::Controls;
use super::dialog::{FileDialog, FileFilter, RfdDialog};
use super::help::Help;
use super::perf::{Perf, Step};
use super::phase::Phase;
use super::poincare::Poincare;
use super::shared::{Command, Message, PanelId, Snapshot, SweepView, value_unit};
use super::spectrum::{SPECTRUM_SAMPLES, SpectrumPanel};
use super::status::StatusStrip;
use super::teaching::Teaching;
use super::time_history::TimeHistory;

/// Storage key of the settings (JSON text in eframe's storage).
pub const SETTINGS_KEY: &str = "geardyn-settings";

/// Longest time `logic()` spends draining the worker's events per frame.
pub const DRAIN_BUDGET: Duration = Duration::from_millis(10);

/// Longest wait of the screenshot mode for the analysis and the sweep after its frames.
const SCREENSHOT_WAIT: Duration = Duration::from_secs(30);

/// How often the live spectra are recomputed.
const SPECTRUM_INTERVAL: Duration = Duration::from_millis(250);

/// What is kept between launches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The scenario, as a preset file's text.
    pub scenario_toml: String,
    /// The preset it came from, if unchanged since.
    pub preset: Option<String>,
    /// Coupled and uncoupled side by side.
    pub overlay: bool,
    /// Parameter changes continue from the current state.
    pub continue_on_change: bool,
    /// Display units.
    pub units: UnitSystem,
    /// Presentation mode.
    pub presentation: bool,
    /// Pace, mesh periods per second (`None`: unlimited).
    pub pace: Option<f64>,
    /// Teaching panel shown.
    pub show_teaching: bool,
    /// Help panel shown.
    pub show_help: bool,
    /// Bifurcation panel shown.
    pub show_bifurcation: bool,
    /// Next sweep.
    pub sweep: SweepSettings,
}

impl Default for Settings {
    fn default() -> Self {
        let scenario = scenario::preset("paper-fig3").unwrap_or_default();
        Self {
            scenario_toml: scenario.to_toml(),
            preset: Some("paper-fig3".into()),
            overlay: false,
            continue_on_change: false,
            units: UnitSystem::Physical,
            presentation: false,
            pace: Some(DEFAULT_PACE),
            show_teaching: false,
            show_help: false,
            show_bifurcation: true,
            sweep: SweepSettings::default(),
        }
    }
}

/// How the app starts (the window, tests, the screenshot mode).
pub struct AppOptions {
    /// File dialogs (default: rfd).
    pub dialog: Box<dyn FileDialog>,
    /// Saved settings text to use instead of eframe's storage (tests).
    pub settings_json: Option<String>,
    /// Preset to open with (overrides the saved scenario).
    pub preset: Option<String>,
    /// Save a PNG here after `frames` frames, then close.
    pub screenshot: Option<PathBuf>,
    /// Frames before the screenshot.
    pub frames: u32,
    /// Where the screenshot mode reports a failure.
    pub outcome: Arc<Mutex<Option<String>>>,
    /// Start the worker at once.
    pub autostart: bool,
    /// Save settings on exit.
    pub persist: bool,
}

impl Default for AppOptions {
    fn default() -> Self {
        Self {
            dialog: Box::new(RfdDialog),
            settings_json: None,
            preset: None,
            screenshot: None,
            frames: 60,
            outcome: Arc::new(Mutex::new(None)),
            autostart: true,
            persist: true,
        }
    }
}

/// A PNG being captured.
struct ScreenshotJob {
    path: PathBuf,
    /// Region in points (one panel), or the whole window.
    crop: Option<egui::Rect>,
    /// Close the window afterwards (screenshot mode).
    exit: bool,
    requested: bool,
    result: Arc<Mutex<Option<Result<(), String>>>>,
}

/// The panels.
#[derive(Default)]
struct Panels {
    controls: Controls,
    time_history: TimeHistory,
    phase: Phase,
    poincare: Poincare,
    spectrum: SpectrumPanel,
    bifurcation: Bifurcation,
    status: StatusStrip,
    teaching: Teaching,
    help: Help,
}

/// The explorer app.
pub struct App {
    /// Persisted settings.
    settings: Settings,
    /// The scenario the controls show (parsed from `settings.scenario_toml`).
    scenario: Scenario,
    worker: Worker,
    /// Live runs of the current generation.
    runs: Vec<RunHistory>,
    spectra: Vec<Spectrum>,
    spectra_at: Option<Instant>,
    data_changed: bool,
    paused: bool,
    sweep: SweepView,
    messages: Vec<Message>,
    dialog: Box<dyn FileDialog>,
    panels: Panels,
    panel_rects: Vec<(PanelId, egui::Rect)>,
    screenshot: Option<ScreenshotJob>,
    screenshot_frames: Option<u32>,
    outcome: Arc<Mutex<Option<String>>>,
    frame: u64,
    persist: bool,
    style_applied: Option<bool>,
    perf: Perf,
}

/// Reads saved settings text, falling back to the defaults with a message.
fn read_settings(text: Option<&str>) -> (Settings, Option<String>) {
    let Some(text) = text else {
        return (Settings::default(), None);
    };
    let settings: Settings = match serde_json::from_str(text) {
        Ok(s) => s,
        Err(e) => {
            return (
                Settings::default(),
                Some(format!(
                    "the saved settings could not be read ({e}); using the defaults"
                )),
            );
        }
    };
    match Scenario::from_toml(&settings.scenario_toml, "saved settings") {
        Ok(_) => (settings, None),
        Err(e) => (
            Settings {
                scenario_toml: Settings::default().scenario_toml,
                preset: Settings::default().preset,
                ..settings
            },
            Some(format!(
                "the saved scenario is invalid ({e}); using the default preset"
            )),
        ),
    }
}

impl App {
    /// The window's app: rfd dialogs, eframe storage.
    #[must_use]
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        Self::with_options(cc, AppOptions::default())
    }

    /// The app with injected dialogs, settings and start-up options.
    #[must_use]
    pub fn with_options(cc: &eframe::CreationContext<'_>, options: AppOptions) -> Self {
        let stored = options
            .settings_json
            .clone()
            .or_else(|| cc.storage.and_then(|s| s.get_string(SETTINGS_KEY)));
        let (mut settings, warning) = read_settings(stored.as_deref());
        let mut messages = Vec::new();
        if let Some(text) = warning {
            messages.push(Message { text, error: true });
        }
        if let Some(name) = &options.preset {
            match scenario::preset(name) {
                Ok(s) => {
                    settings.scenario_toml = s.to_toml();
                    settings.preset = Some(name.clone());
                }
                Err(e) => messages.push(Message {
                    text: e.to_string(),
                    error: true,
                }),
            }
        }
        let perf = Perf::from_env();
        if perf.fills() {
            settings.pace = None;
            settings.overlay = true;
        }
        let scenario = Scenario::from_toml(&settings.scenario_toml, "settings").unwrap_or_default();
        let ctx = cc.egui_ctx.clone();
        let worker = Worker::spawn(move || ctx.request_repaint());
        let screenshot = options.screenshot.as_ref().map(|path| ScreenshotJob {
            path: path.clone(),
            crop: None,
            exit: true,
            requested: false,
            result: Arc::new(Mutex::new(None)),
        });
        let mut app = Self {
            settings,
            scenario,
            worker,
            runs: Vec::new(),
            spectra: Vec::new(),
            spectra_at: None,
            data_changed: false,
            paused: false,
            sweep: SweepView::default(),
            messages,
            dialog: options.dialog,
            panels: Panels::default(),
            panel_rects: Vec::new(),
            screenshot_frames: screenshot.as_ref().map(|_| options.frames),
            screenshot,
            outcome: options.outcome,
            frame: 0,
            persist: options.persist,
            style_applied: None,
            perf,
        };
        if app.perf.fills() {
            // A measurement, not a session: its settings (overlay, full pace) are not kept.
            app.panels.time_history.whole_buffer = true;
            app.persist = false;
        }
        app.panels.bifurcation.settings = app.settings.sweep.clone();
        app.worker.send(Cmd::Pace(app.settings.pace));
        if options.autostart {
            app.restart(StartFrom::Equilibrium);
            // The screenshot mode shows a computed bifurcation diagram too.
            if app.screenshot.is_some() && app.settings.show_bifurcation {
                let ctx = cc.egui_ctx.clone();
                let spec = app.sweep_spec();
                app.apply(&ctx, Command::ComputeSweep(spec));
            }
        }
        if app.perf.fills() {
            // The empty-window baseline comes first, with the worker idle.
            app.worker.send(Cmd::Pause);
        }
        app
    }

    /// The persisted settings.
    #[must_use]
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The scenario the controls show.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The live runs of the current generation.
    #[must_use]
    pub fn runs(&self) -> &[RunHistory] {
        &self.runs
    }

    /// Generation of the live run.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.worker.generation()
    }

    /// Messages shown in the status strip (newest last).
    #[must_use]
    pub fn messages(&self) -> &[Message] {
        &self.messages
    }

    /// The bifurcation sweep.
    #[must_use]
    pub fn sweep(&self) -> &SweepView {
        &self.sweep
    }

    /// Whether the live run is paused.
    #[must_use]
    pub fn paused(&self) -> bool {
        self.paused
    }

    /// Poincaré points drawn in the last frame (all runs).
    #[must_use]
    pub fn poincare_points_drawn(&self) -> usize {
        self.panels.poincare.drawn
    }

    /// Sends a command to the worker directly (tests).
    pub fn send_to_worker(&self, cmd: Cmd) {
        self.worker.send(cmd);
    }

    fn note(&mut self, text: impl Into<String>, error: bool) {
        self.messages.push(Message {
            text: text.into(),
            error,
        });
        if self.messages.len() > 20 {
            self.messages.remove(0);
        }
    }

    /// Restarts the live run with the current scenario.
    fn restart(&mut self, from: StartFrom) {
        let _ = self
            .worker
            .start(&self.scenario, self.settings.overlay, from);
        if self.paused {
            self.worker.send(Cmd::Resume);
            self.paused = false;
        }
        self.runs.clear();
        self.spectra.clear();
        self.perf.changed(self.worker.generation());
    }

    /// Takes a validated scenario and restarts.
    fn set_scenario(&mut self, scenario: Scenario, preset: Option<String>) {
        self.settings.scenario_toml = scenario.to_toml();
        self.settings.preset = preset;
        self.scenario = scenario;
        let from = if self.settings.continue_on_change {
            StartFrom::Current
        } else {
            StartFrom::Equilibrium
        };
        self.restart(from);
    }

    /// Applies one event of the worker; events of older generations are dropped.
    pub fn apply_event(&mut self, event: Event) {
        let current = self.worker.generation();
        match event {
            Event::Started {
                generation,
                runs,
                note,
            } if generation == current => {
                self.runs = runs.into_iter().map(RunHistory::new).collect();
                self.spectra = vec![Spectrum::default(); self.runs.len()];
                if let Some(note) = note {
                    self.note(note, false);
                }
            }
            Event::Chunk {
                generation,
                run,
                chunk,
            } if generation == current => {
                if let Some(r) = self.runs.get_mut(run) {
                    r.absorb(chunk);
                    self.data_changed = true;
                }
            }
            Event::Status {
                generation,
                run,
                status,
            } if generation == current => {
                if let Some(r) = self.runs.get_mut(run) {
                    r.status = Some(status);
                }
            }
            Event::Diverged {
                generation,
                run,
                message,
            } if generation == current => {
                let label = self.runs.get(run).map(|r| r.info.label.clone());
                if let Some(r) = self.runs.get_mut(run) {
                    r.diverged = Some(message.clone());
                }
                self.note(
                    format!(
                        "the {} run diverged: {message}. Change a parameter or press Reset.",
                        label.unwrap_or_default()
                    ),
                    true,
                );
            }
            Event::Failed {
                generation,
                message,
            } if generation == current => self.note(format!("cannot run: {message}"), true),
            Event::Panicked { message } => self.note(
                format!(
                    "the worker panicked ({message}); change a parameter or press Reset to restart"
                ),
                true,
            ),
            Event::Paused(paused) => self.paused = paused,
            Event::SweepProgress {
                generation,
                fraction,
            } if generation == self.worker.sweep_generation() => self.sweep.fraction = fraction,
            Event::SweepDone { generation, points }
                if generation == self.worker.sweep_generation() =>
            {
                self.sweep.points = points;
                self.sweep.running = false;
                self.sweep.fraction = 1.0;
            }
            Event::SweepFailed {
                generation,
                message,
            } if generation == self.worker.sweep_generation() => {
                self.sweep.running = false;
                self.sweep.error = Some(message);
            }
            _ => {}
        }
    }

    /// Drains the worker's events for at most [`DRAIN_BUDGET`]; never blocks.
    fn drain(&mut self, ctx: &egui::Context) {
        let started = Instant::now();
        while let Some(event) = self.worker.try_recv() {
            self.apply_event(event);
            if started.elapsed() > DRAIN_BUDGET {
                ctx.request_repaint();
                break;
            }
        }
    }

    /// Recomputes the live spectra when new data came in (at most every 250 ms).
    fn refresh_spectra(&mut self) {
        let due = self
            .spectra_at
            .is_none_or(|t| t.elapsed() >= SPECTRUM_INTERVAL);
        if !(self.data_changed && due) {
            return;
        }
        self.spectra_at = Some(Instant::now());
        self.data_changed = false;
        let key = self.scenario.run.observable.clone();
        self.spectra = self
            .runs
            .iter()
            .map(|r| {
                r.info
                    .observable_index(&key)
                    .map(|i| r.spectrum(i, SPECTRUM_SAMPLES))
                    .unwrap_or_default()
            })
            .collect();
    }

    fn apply_style(&mut self, ctx: &egui::Context) {
        let presentation = self.settings.presentation;
        if self.style_applied == Some(presentation) {
            return;
        }
        self.style_applied = Some(presentation);
        if presentation {
            ctx.set_theme(egui::Theme::Light);
            ctx.set_zoom_factor(1.4);
        } else {
            ctx.set_theme(egui::Theme::Dark);
            ctx.set_zoom_factor(1.0);
        }
    }

    /// Applies a panel's command.
    pub fn apply(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::Nothing => {}
            Command::Assign { field, assignments } => {
                match self.scenario.with_assignments(&assignments) {
                    Ok(s) => self.set_scenario(s, None),
                    Err(e) => self.note(format!("{field}: {e}"), true),
                }
            }
            Command::Replace(s) => match Scenario::from_toml(&s.to_toml(), "controls") {
                Ok(s) => self.set_scenario(s, None),
                Err(e) => self.note(e.to_string(), true),
            },
            Command::Overlay(on) => {
                self.settings.overlay = on;
                self.restart(StartFrom::Equilibrium);
            }
            Command::ContinueOnChange(on) => self.settings.continue_on_change = on,
            Command::Pace(pace) => {
                self.settings.pace = pace;
                self.worker.send(Cmd::Pace(pace));
            }
            Command::LoadPreset(name) => match scenario::preset(&name) {
                Ok(s) => {
                    self.note(format!("preset {name}: {}", s.description), false);
                    self.set_scenario(s, Some(name));
                }
                Err(e) => self.note(e.to_string(), true),
            },
            Command::OpenPresetFile => {
                if let Some(path) = self.dialog.open("Open a preset", FileFilter::TOML) {
                    match Scenario::from_file(&path) {
                        Ok(s) => {
                            self.note(format!("loaded {}", path.display()), false);
                            self.set_scenario(s, None);
                        }
                        Err(e) => self.note(e.to_string(), true),
                    }
                } else {
                    self.no_dialog();
                }
            }
            Command::SavePresetFile => {
                let name = format!(
                    "{}.toml",
                    self.settings.preset.as_deref().unwrap_or("my-preset")
                );
                if let Some(path) = self.dialog.save("Save preset", &name, FileFilter::TOML) {
                    let text = self.scenario.to_toml();
                    self.write(&path, text.as_bytes());
                } else {
                    self.no_dialog();
                }
            }
            Command::TogglePause => {
                self.paused = !self.paused;
                self.worker
                    .send(if self.paused { Cmd::Pause } else { Cmd::Resume });
            }
            Command::Reset => self.restart(StartFrom::Equilibrium),
            Command::ContinueNow => self.restart(StartFrom::Current),
            Command::ExportCsv(panel) => self.export_csv(panel),
            Command::ScreenshotWindow => self.ask_screenshot(None),
            Command::ScreenshotPanel(panel) => self.ask_screenshot(Some(panel)),
            Command::JumpToSpeed(speed) => self.apply(
                ctx,
                Command::Assign {
                    field: "Speed Ω".into(),
                    assignments: vec![format!("speed={speed:e}")],
                },
            ),
            Command::ComputeSweep(spec) => {
                let s = &self.panels.bifurcation.settings;
                self.settings.sweep = s.clone();
                let base = self.scenario.with_assignments(&[
                    format!("transient_periods={}", s.transient),
                    format!("record_periods={}", s.record),
                ]);
                match base {
                    Ok(base) => {
                        self.sweep.running = true;
                        self.sweep.fraction = 0.0;
                        self.sweep.error = None;
                        self.sweep.key = spec.key.clone();
                        self.sweep.observable = base.run.observable.clone();
                        let _ = self.worker.sweep(&base, spec);
                    }
                    Err(e) => self.sweep.error = Some(e.to_string()),
                }
            }
            Command::CancelSweep => {
                self.worker.send(Cmd::CancelSweep);
                self.sweep.running = false;
            }
            Command::Units(units) => self.settings.units = units,
            Command::Presentation(on) => {
                self.settings.presentation = on;
                self.apply_style(ctx);
            }
            Command::ShowTeaching(on) => self.settings.show_teaching = on,
            Command::ShowHelp(on) => self.settings.show_help = on,
        }
    }

    /// The sweep the bifurcation panel's settings describe.
    fn sweep_spec(&self) -> crate::sweep::SweepSpec {
        let s = &self.panels.bifurcation.settings;
        crate::sweep::SweepSpec {
            key: "speed".into(),
            from: s.from,
            to: s.to,
            steps: s.steps,
            direction: s.direction,
            start: s.start,
        }
    }

    fn no_dialog(&mut self) {
        self.note(
            "no file chosen (cancelled, or no file dialog available on this desktop)",
            false,
        );
    }

    fn write(&mut self, path: &Path, bytes: &[u8]) {
        match export::write_atomic(path, bytes) {
            Ok(()) => self.note(format!("wrote {}", path.display()), false),
            Err(e) => self.note(e.to_string(), true),
        }
    }

    /// The CSV of what a panel shows, for run `k` (history, Poincaré and spectrum use the
    /// engine's own export functions).
    #[must_use]
    pub fn panel_csv(&self, panel: PanelId, k: usize) -> Option<Vec<u8>> {
        let units = self.settings.units;
        if panel == PanelId::Bifurcation {
            let first = self.runs.first()?;
            let scales = first.info.scales();
            let key = &self.sweep.observable;
            let quantity = first.info.observables[first.info.observable_index(key)?].quantity;
            let (factor, unit) = value_unit(&scales, quantity, units);
            let length = scales.unit(Dimension::Length, units);
            return Some(export::sweep_csv(
                &self.sweep.key,
                key,
                &self.sweep.points,
                (factor, unit),
                length,
            ));
        }
        let run = self.runs.get(k)?;
        let spectrum = self.spectra.get(k).cloned().unwrap_or_default();
        let report = run.report(spectrum);
        Some(match panel {
            PanelId::TimeHistory => export::history_csv(&report, units),
            PanelId::Poincare => export::poincare_csv(&report, units),
            PanelId::Spectrum => export::spectrum_csv(&report, units),
            PanelId::Phase => {
                let (xi, yi) = run.info.phase_pair(&self.scenario.run.observable)?;
                let scales = run.info.scales();
                let (tf, tu) = scales.time(units);
                let o = &run.info.observables;
                let (xf, yf) = (
                    value_unit(&scales, o[xi].quantity, units).0,
                    value_unit(&scales, o[yi].quantity, units).0,
                );
                let time = if units == UnitSystem::Physical {
                    format!("t [{tu}]")
                } else {
                    "tau".into()
                };
                let headers = vec![
                    time,
                    o[xi].header(&scales, units),
                    o[yi].header(&scales, units),
                ];
                let per_period = f64::from(run.info.scenario.run.steps_per_period);
                let wanted = (self.panels.phase.periods * per_period) as usize;
                let (tau, x, y) = (run.tau.as_slice(), run.column(xi), run.column(yi));
                let start = tau.len().saturating_sub(wanted);
                export::csv_text(
                    &headers,
                    (start..tau.len()).map(|i| vec![tau[i] * tf, x[i] * xf, y[i] * yf]),
                )
            }
            PanelId::Bifurcation => return None,
        })
    }

    fn export_csv(&mut self, panel: PanelId) {
        let Some(path) = self.dialog.save(
            "Export CSV",
            &format!("{}.csv", panel.stem()),
            FileFilter::CSV,
        ) else {
            self.no_dialog();
            return;
        };
        let runs = if panel == PanelId::Bifurcation {
            1
        } else {
            self.runs.len()
        };
        if runs == 0 {
            self.note("nothing to export yet", true);
            return;
        }
        for k in 0..runs {
            let Some(bytes) = self.panel_csv(panel, k) else {
                self.note("nothing to export for this panel", true);
                return;
            };
            let target = if k == 0 {
                path.clone()
            } else {
                let label = self.runs[k].info.label.replace(' ', "-");
                let stem = path
                    .file_stem()
                    .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
                path.with_file_name(format!("{stem}-{label}.csv"))
            };
            self.write(&target, &bytes);
        }
    }

    fn ask_screenshot(&mut self, panel: Option<PanelId>) {
        let name = format!("geardyn-{}.png", panel.map_or("window", PanelId::stem));
        let Some(path) = self.dialog.save("Save screenshot", &name, FileFilter::PNG) else {
            self.no_dialog();
            return;
        };
        let crop = panel.and_then(|p| {
            self.panel_rects
                .iter()
                .find(|(id, _)| *id == p)
                .map(|(_, r)| *r)
        });
        self.screenshot = Some(ScreenshotJob {
            path,
            crop,
            exit: false,
            requested: false,
            result: Arc::new(Mutex::new(None)),
        });
    }

    /// Advances a screenshot: request it when due, finish it when the image has arrived.
    fn drive_screenshot(&mut self, ctx: &egui::Context) {
        let due = match self.screenshot_frames {
            // Screenshot mode: after the frames, once the analysis has arrived (or 4× later).
            Some(frames) => {
                let analysed = !self.runs.is_empty()
                    && self
                        .runs
                        .iter()
                        .all(|r| r.status.is_some() || r.diverged.is_some())
                    && !self.sweep.running;
                let waited = self.perf.since_launch() > SCREENSHOT_WAIT;
                self.frame >= u64::from(frames) && (analysed || waited)
            }
            None => true,
        };
        let Some(job) = &mut self.screenshot else {
            return;
        };
        if !job.requested && due {
            job.requested = true;
            let (path, crop, result, ctx2) =
                (job.path.clone(), job.crop, job.result.clone(), ctx.clone());
            let ppp = ctx.pixels_per_point();
            ctx.request_screenshot(move |image: Arc<egui::ColorImage>| {
                let image = match crop {
                    Some(rect) => Arc::new(image.region(&rect, Some(ppp))),
                    None => image,
                };
                let saved = save_png(&image, &path);
                if let Ok(mut slot) = result.lock() {
                    *slot = Some(saved);
                }
                ctx2.request_repaint();
            });
        }
        let finished = job.result.lock().ok().and_then(|mut r| r.take());
        if let Some(result) = finished {
            let exit = job.exit;
            let path = job.path.clone();
            self.screenshot = None;
            match result {
                Ok(()) => self.note(format!("saved {}", path.display()), false),
                Err(e) => {
                    self.note(format!("screenshot failed: {e}"), true);
                    if exit && let Ok(mut o) = self.outcome.lock() {
                        *o = Some(format!("screenshot failed: {e}"));
                    }
                }
            }
            if exit {
                if self.perf.enabled {
                    eprintln!("{}", self.perf.report());
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        ctx.request_repaint();
    }

    /// The end of a frame for the instrumented run ([`super::perf`]).
    fn perf_step(&mut self, ctx: &egui::Context, points: usize, shown: Option<u64>) {
        match self.perf.frame_end(points, shown) {
            Step::Continue => {}
            Step::StartFilling => self.worker.send(Cmd::Resume),
            Step::StartMeasuring => self.worker.send(Cmd::Pause),
            Step::Exit => {
                eprintln!("{}", self.perf.report());
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        if self.perf.fills() {
            ctx.request_repaint();
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) -> Vec<Command> {
        if ctx.egui_wants_keyboard_input() {
            return Vec::new();
        }
        let s = &self.settings;
        let table = [
            (egui::Key::Space, Command::TogglePause),
            (egui::Key::R, Command::Reset),
            (egui::Key::S, Command::ScreenshotWindow),
            (egui::Key::P, Command::Presentation(!s.presentation)),
            (egui::Key::T, Command::ShowTeaching(!s.show_teaching)),
            (egui::Key::F1, Command::ShowHelp(!s.show_help)),
            (egui::Key::H, Command::ShowHelp(!s.show_help)),
        ];
        table
            .into_iter()
            .filter(|(key, _)| ctx.input(|i| i.key_pressed(*key)))
            .map(|(_, c)| c)
            .collect()
    }

    fn toolbar(&mut self, ui: &mut egui::Ui) -> Command {
        let mut command = Command::Nothing;
        ui.horizontal(|ui| {
            ui.strong("geardyn");
            ui.label(
                egui::RichText::new(
                    crate::model::Coefficients::new(&self.scenario.params)
                        .model
                        .describe(),
                )
                .weak(),
            );
            ui.separator();
            let mut units = self.settings.units;
            ui.selectable_value(&mut units, UnitSystem::Physical, "physical units")
                .on_hover_text("µm, m/s, N, ms, Hz");
            ui.selectable_value(&mut units, UnitSystem::Dimensionless, "dimensionless")
                .on_hover_text("τ = ω_n t, lengths in b_c, forces in k_m b_c (MODEL.md §3)");
            if units != self.settings.units {
                command = Command::Units(units);
            }
            ui.separator();
            let mut presentation = self.settings.presentation;
            if ui
                .toggle_value(&mut presentation, "Presentation")
                .on_hover_text("Large fonts, thick lines, light theme (P)")
                .changed()
            {
                command = Command::Presentation(presentation);
            }
            let mut teaching = self.settings.show_teaching;
            if ui
                .toggle_value(&mut teaching, "Teaching")
                .on_hover_text("The model's equations and parameters (T)")
                .changed()
            {
                command = Command::ShowTeaching(teaching);
            }
            let mut help = self.settings.show_help;
            if ui
                .toggle_value(&mut help, "Help")
                .on_hover_text("Shortcuts (F1)")
                .changed()
            {
                command = Command::ShowHelp(help);
            }
            ui.toggle_value(&mut self.settings.show_bifurcation, "Bifurcation")
                .on_hover_text("Show the bifurcation diagram");
            if ui
                .button("Screenshot")
                .on_hover_text("Save a PNG of the window (S)")
                .clicked()
            {
                command = Command::ScreenshotWindow;
            }
        });
        command
    }
}

/// Encodes an egui image as PNG and writes it whole or not at all.
///
/// # Errors
/// Encoding or I/O, as text.
pub fn save_png(image: &egui::ColorImage, path: &Path) -> Result<(), String> {
    let [w, h] = image.size;
    let rgba: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(|c| c.to_srgba_unmultiplied())
        .collect();
    let buffer = image::RgbaImage::from_raw(w as u32, h as u32, rgba)
        .ok_or_else(|| "image buffer of the wrong size".to_string())?;
    let mut bytes = std::io::Cursor::new(Vec::new());
    buffer
        .write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    export::write_atomic(path, bytes.get_ref()).map_err(|e| e.to_string())
}

impl eframe::App for App {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.apply_style(ctx);
        self.drain(ctx);
        self.refresh_spectra();
        for command in self.shortcuts(ctx) {
            self.apply(ctx, command);
        }
        if self.screenshot.is_some() {
            self.drive_screenshot(ctx);
        }
        if let Some(line) = self.perf.periodic_report() {
            eprintln!("{line}");
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.perf.frame_start(frame.info().cpu_usage);
        self.frame += 1;
        let ctx = ui.ctx().clone();
        if self.perf.empty_window() {
            egui::CentralPanel::default().show(ui, |ui| ui.label("measuring an empty window"));
            self.perf_step(&ctx, 0, None);
            return;
        }
        let mut commands = Vec::new();
        commands.push(
            egui::Panel::top("toolbar")
                .show(ui, |ui| self.toolbar(ui))
                .inner,
        );
        let line_scale = if self.settings.presentation { 2.0 } else { 1.0 };
        let snap = Snapshot {
            scenario: &self.scenario,
            runs: &self.runs,
            generation: self.worker.generation(),
            spectra: &self.spectra,
            units: self.settings.units,
            line_scale,
            overlay: self.settings.overlay,
            paused: self.paused,
            continue_on_change: self.settings.continue_on_change,
            pace: self.settings.pace,
            sweep: &self.sweep,
            messages: &self.messages,
            preset: self.settings.preset.as_deref(),
            presentation: self.settings.presentation,
        };
        let panels = &mut self.panels;
        let rects = &mut self.panel_rects;
        rects.clear();
        commands.push(
            egui::Panel::bottom("status")
                .show(ui, |ui| panels.status.ui(ui, &snap))
                .inner,
        );
        commands.push(
            egui::Panel::left("controls")
                .resizable(true)
                .default_size(340.0)
                // Narrower, a slider row's label and slider would overlap.
                .size_range(300.0..=560.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .show(ui, |ui| panels.controls.ui(ui, &snap))
                        .inner
                })
                .inner,
        );
        if self.settings.show_teaching {
            egui::Panel::right("teaching")
                .resizable(true)
                .default_size(420.0)
                .show(ui, |ui| panels.teaching.ui(ui));
        }
        let show_bifurcation = self.settings.show_bifurcation;
        commands.push(
            egui::CentralPanel::default()
                .show(ui, |ui| {
                    let mut command = Command::Nothing;
                    let full = ui.available_size();
                    let gap = ui.spacing().item_spacing.y;
                    let (top, middle) = if show_bifurcation {
                        (0.30, 0.38)
                    } else {
                        (0.42, 0.58)
                    };
                    let mut cell =
                        |ui: &mut egui::Ui,
                         size: egui::Vec2,
                         id: PanelId,
                         draw: &mut dyn FnMut(&mut egui::Ui) -> Command| {
                            let layout = egui::Layout::top_down(egui::Align::Min);
                            let response = ui.allocate_ui_with_layout(size, layout, |ui| {
                                ui.set_min_size(size);
                                ui.set_max_size(size);
                                draw(ui)
                            });
                            rects.push((id, response.response.rect));
                            response.inner
                        };
                    let row = egui::vec2(full.x, full.y * top - gap);
                    command.keep(cell(ui, row, PanelId::TimeHistory, &mut |ui| {
                        panels.time_history.ui(ui, &snap)
                    }));
                    let third = egui::vec2(
                        (full.x - 2.0 * ui.spacing().item_spacing.x) / 3.0,
                        full.y * middle - gap,
                    );
                    ui.horizontal(|ui| {
                        command.keep(cell(ui, third, PanelId::Phase, &mut |ui| {
                            panels.phase.ui(ui, &snap)
                        }));
                        command.keep(cell(ui, third, PanelId::Poincare, &mut |ui| {
                            panels.poincare.ui(ui, &snap)
                        }));
                        command.keep(cell(ui, third, PanelId::Spectrum, &mut |ui| {
                            panels.spectrum.ui(ui, &snap)
                        }));
                    });
                    if show_bifurcation {
                        let rest = egui::vec2(full.x, ui.available_height());
                        command.keep(cell(ui, rest, PanelId::Bifurcation, &mut |ui| {
                            panels.bifurcation.ui(ui, &snap)
                        }));
                    }
                    command
                })
                .inner,
        );
        let drawn = panels.time_history.drawn;
        if self.settings.show_help {
            let mut open = true;
            egui::Window::new("Help")
                .open(&mut open)
                .default_width(420.0)
                .show(&ctx, |ui| self.panels.help.ui(ui));
            if !open {
                commands.push(Command::ShowHelp(false));
            }
        }
        for command in commands {
            self.apply(&ctx, command);
        }
        if !self.paused && !self.runs.is_empty() {
            ctx.request_repaint_after(Duration::from_millis(16));
        }
        // After the commands: a change this frame restarted the run and cleared its data.
        let has_data = self.runs.iter().any(|r| !r.tau.is_empty());
        let shown = has_data.then(|| self.worker.generation());
        self.perf_step(&ctx, drawn.1, shown);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if !self.persist || self.screenshot_frames.is_some() {
            return;
        }
        self.settings.sweep = self.panels.bifurcation.settings.clone();
        if let Ok(text) = serde_json::to_string(&self.settings) {
            storage.set_string(SETTINGS_KEY, text);
        }
    }

    fn raw_input_hook(&mut self, _ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        if self.screenshot_frames.is_some() {
            raw_input
                .events
                .retain(|e| !matches!(e, egui::Event::PointerMoved(_)));
            raw_input.events.push(egui::Event::PointerGone);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corrupt_settings_fall_back_to_defaults_with_a_message() {
        let (settings, message) = read_settings(Some("{not json"));
        assert_eq!(settings, Settings::default());
        assert!(message.is_some_and(|m| m.contains("could not be read")));
    }

    #[test]
    fn an_invalid_saved_scenario_falls_back_to_the_default_preset() {
        let text =
            serde_json::json!({ "scenario_toml": "backlash = -1", "overlay": true }).to_string();
        let (settings, message) = read_settings(Some(&text));
        assert!(settings.overlay);
        assert_eq!(settings.scenario_toml, Settings::default().scenario_toml);
        assert!(message.is_some_and(|m| m.contains("backlash")));
    }

    #[test]
    fn settings_round_trip_through_json() {
        let settings = Settings {
            overlay: true,
            presentation: true,
            ..Settings::default()
        };
        let text = serde_json::to_string(&settings).unwrap_or_default();
        assert_eq!(read_settings(Some(&text)), (settings, None));
    }
}
