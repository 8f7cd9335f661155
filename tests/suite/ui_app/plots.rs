//! What the plots show: the window's snapshot, a maximized panel, a period-1 orbit's single
//! Poincaré point, both overlaid models' clouds, status lines and legends, and a legend kept
//! clear of the data.

use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use geardyn::analysis::{Classification, ContactRegime};
use geardyn::scenario::{Scenario, preset};
use geardyn::simulation::{Quiet, Session, Stage, run};
use geardyn_gui::dialog::FixedDialog;
use geardyn_gui::worker::{Event, Progress, RunInfo, Status};
use geardyn_gui::{AppOptions, Settings};

use super::{Hosted, Window, hosted_with, quick, settings_json};
use crate::software_renderer::SoftwareRenderer;

/// Feeds the app a deterministic engine run instead of the live worker.
fn inject_engine_run(h: &mut Harness<'_, Hosted>, scenario: &Scenario) {
    let mut session = Session::new(scenario).expect("session");
    session.advance(64 * 40).expect("transient");
    let chunk = session.record(64 * 48, 1);
    let info = RunInfo::of_session(
        "coupled (Lagrange), elastic supports".into(),
        scenario,
        &session,
    );
    let generation = h.state().app().generation();
    let app = h.state_mut().app_mut();
    app.apply_event(Event::Started {
        generation,
        runs: vec![info],
        note: None,
    });
    app.apply_event(Event::Chunk {
        generation,
        run: 0,
        chunk,
        progress: Progress {
            stage: Stage::Free,
            fraction: 1.0,
        },
    });
    app.apply_event(Event::Status {
        generation,
        run: 0,
        status: Status {
            classification: Classification::Periodic { period: 1 },
            lyapunov_per_period: Some((-0.0421, 0.0032)),
            strobe_meshes: 1,
            contact: vec![ContactRegime::NoImpact, ContactRegime::NoContact],
            amplitude: 1.25,
            observable: scenario.run.observable,
            zero_one: None,
            elapsed: Duration::from_millis(120),
            warnings: Vec::new(),
        },
    });
}

#[test]
fn main_window_snapshot() {
    let scenario = quick("paper-fig4", &[]);
    let options = AppOptions {
        dialog: Box::new(FixedDialog::default()),
        settings_json: Some(settings_json(&scenario, None)),
        settings_file: None,
        autostart: false,
        ..AppOptions::default()
    };
    let builder = Harness::<Hosted>::builder()
        .with_render_cursor(false)
        .renderer(SoftwareRenderer::default());
    let mut h = hosted_with(builder, options);
    h.step();
    inject_engine_run(&mut h, &scenario);
    h.run_steps(6);
    // The map panel's λ decided by the cost it measures on a helper thread.
    let deadline = Instant::now() + Duration::from_secs(30);
    while h.query_by_label_contains("λ auto…").is_some() {
        assert!(Instant::now() < deadline, "the map's cost measured");
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
    h.run_steps(2);
    h.snapshot_options(
        "main_window",
        &SnapshotOptions::new().threshold(1.0).max_failed_pixels(50),
    );
}

#[test]
fn a_panel_maximizes_to_fill_the_plot_area_and_esc_restores_the_others() {
    let mut w = Window::of(&quick("paper-fig4", &[]), None, FixedDialog::default());
    w.h.run_steps(2);
    assert_eq!(w.app().panel_rects().len(), 6);
    let full = w
        .app()
        .panel_rects()
        .iter()
        .fold(egui::Rect::NOTHING, |r, (_, c)| r.union(*c));
    let buttons: Vec<_> = w.h.get_all_by_label("Maximize").collect();
    assert_eq!(buttons.len(), 6);
    // The bifurcation diagram's is the lowest and leftmost.
    buttons
        .iter()
        .max_by(|a, b| {
            (a.rect().min.y, -a.rect().min.x)
                .partial_cmp(&(b.rect().min.y, -b.rect().min.x))
                .expect("finite")
        })
        .expect("a button")
        .click();
    w.h.run_steps(2);
    assert_eq!(
        w.app().settings().maximized,
        Some(geardyn_gui::PanelId::Bifurcation)
    );
    let rects = w.app().panel_rects();
    assert_eq!(rects.len(), 1);
    assert_eq!(rects[0].0, geardyn_gui::PanelId::Bifurcation);
    assert!(
        (rects[0].1.height() - full.height()).abs() < 2.0
            && (rects[0].1.width() - full.width()).abs() < 2.0,
        "{:?} vs {full:?}",
        rects[0].1
    );
    w.h.get_by_label("Restore");
    w.h.key_press(egui::Key::Escape);
    w.h.run_steps(2);
    assert_eq!(w.app().settings().maximized, None);
    assert_eq!(w.app().panel_rects().len(), 6);
}

/// A period-1 orbit's Poincaré map is one point on the screen with distinct tick labels: the
/// automatic range does not zoom into the round-off between its strobes (issue 12, point 1).
#[test]
fn a_period_1_orbit_shows_one_poincare_point_and_distinct_tick_labels() {
    let scenario = preset("paper-fig3")
        .and_then(|s| s.with_assignments(&["record_periods=40", "lyapunov_periods=0"]))
        .expect("scenario");
    let report = run(&scenario, &Quiet).expect("engine run");
    assert_eq!(
        report.outcome.classification,
        Classification::Periodic { period: 1 }
    );
    let mut w = Window::of(&scenario, None, FixedDialog::default());
    w.pump("60 strobes past the transient", |app| {
        app.runs().first().is_some_and(|r| r.strobes.len() >= 60)
    });
    w.h.run_steps(3);
    let run = &w.app().runs()[0];
    let info = &run.info;
    let (x, y) = info
        .phase_pair(scenario.run.observable)
        .expect("a phase pair");
    let strobes: Vec<&Vec<f64>> = run
        .strobes
        .as_slice()
        .iter()
        .rev()
        .take(20)
        .map(|(_, _, r)| r)
        .collect();
    let spread = |i: usize| {
        let values = strobes.iter().map(|r| r[i]);
        values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min)
    };
    assert!(
        spread(x) < 1e-6 && spread(y) < 1e-6,
        "a period-1 orbit: the strobes repeat"
    );
    let memory =
        egui_plot::PlotMemory::load(&w.h.ctx, geardyn_gui::plot::PhaseAxes::plot_id("poincare"))
            .expect("the Poincaré plot drawn");
    let transform = memory.transform();
    let pixels: Vec<egui::Pos2> = strobes
        .iter()
        .map(|r| transform.position_from_point(&egui_plot::PlotPoint::new(r[x], r[y])))
        .collect();
    let reach = pixels
        .iter()
        .map(|p| p.distance(pixels[0]))
        .fold(0.0_f32, f32::max);
    assert!(
        reach < 1.0,
        "the last 20 strobes land within {reach} px: one visible point"
    );
    let bounds = memory.bounds();
    let units = w.app().settings().units;
    let factor = |i: usize| {
        info.scales()
            .unit(info.observables[i].quantity.dimension(), units)
            .0
    };
    for (axis, column) in [x, y].into_iter().enumerate() {
        let span = bounds.max()[axis] - bounds.min()[axis];
        let floor = geardyn_gui::plot::RANGE_FLOOR * factor(column);
        assert!(
            span >= 0.9 * floor,
            "axis {axis} spans {span}, the floor is {floor}"
        );
        // Tick labels as the panel writes them, at egui_plot's finest step for the span.
        let step = span / 10.0;
        let labels: Vec<String> = (0..10)
            .map(|k| {
                let mark = egui_plot::GridMark {
                    value: bounds.min()[axis] + k as f64 * step,
                    step_size: step,
                };
                geardyn_gui::plot::tick_label(mark, &(0.0..=1.0))
            })
            .collect();
        let mut distinct = labels.clone();
        distinct.dedup();
        assert_eq!(distinct.len(), labels.len(), "{labels:?}");
        assert!(
            labels.iter().all(|l| l.len() <= 8),
            "short labels: {labels:?}"
        );
    }
}

/// With both models overlaid on paper-fig4, the Poincaré panel shows pixels of both models'
/// colours: the second cloud is drawn translucent over the first, which shows through; a
/// click on its legend entry hides it (issue 12, point 2).
#[test]
fn both_overlaid_clouds_are_visible_in_the_poincare_map() {
    let settings = Settings {
        scenario_toml: quick("paper-fig4", &[]).to_toml(),
        overlay: true,
        ..Settings::default()
    };
    let mut w = Window::rendered(&settings);
    w.pump("both clouds", |app| {
        app.runs().len() == 2 && app.runs().iter().all(|r| r.strobes.len() >= 400)
    });
    w.h.get_by_role_and_label(Role::Button, "Pause").click();
    w.h.run_steps(4);
    let poincare = w.h.get_by_label("Poincaré map").rect();
    let spectrum = w.h.get_by_label("Spectrum (FFT)").rect();
    let image = w.h.render().expect("a software rendering");
    let ppp = w.h.ctx.pixels_per_point();
    // The run colours over the plot background at any opacity: blue has more blue than red,
    // orange more red than blue; the background, grid and text are grey.
    let hue = |p: &image::Rgba<u8>| i32::from(p.0[2]) - i32::from(p.0[0]);
    let (mut blue, mut orange) = (0, 0);
    let (x0, x1) = ((poincare.min.x * ppp) as u32, (spectrum.min.x * ppp) as u32);
    let (y0, y1) = (
        (poincare.max.y * ppp) as u32,
        ((poincare.max.y + 200.0) * ppp) as u32,
    );
    for y in y0..y1.min(image.height()) {
        for x in x0..x1.min(image.width()) {
            match hue(image.get_pixel(x, y)) {
                h if h > 40 => blue += 1,
                h if h < -40 => orange += 1,
                _ => {}
            }
        }
    }
    assert!(
        blue > 100 && orange > 100,
        "blue {blue}, orange {orange} pixels"
    );

    // A click on the second model's entry in the Poincaré legend hides its cloud.
    let label = w.app().runs()[1].info.label.clone();
    let entry =
        w.h.get_all_by_role_and_label(Role::CheckBox, &label)
            .find(|n| (x0 as f32..x1 as f32).contains(&(n.rect().center().x * ppp)))
            .expect("the second model's legend entry in the Poincaré panel");
    entry.click();
    w.h.run_steps(3);
    let id = geardyn_gui::plot::PhaseAxes::plot_id("poincare");
    let memory = egui_plot::PlotMemory::load(&w.h.ctx, id).expect("the plot");
    assert_eq!(memory.hidden_items.len(), 1, "one series hidden");
    let image = w.h.render().expect("a software rendering");
    let orange_left = (y0..y1.min(image.height()))
        .flat_map(|y| (x0..x1.min(image.width())).map(move |x| (x, y)))
        .filter(|&(x, y)| hue(image.get_pixel(x, y)) < -40)
        .count();
    assert!(
        orange_left < orange / 10,
        "{orange_left} orange pixels left of {orange}"
    );
}

/// A plot of a cluster of points in one corner (`state`: the cluster's centre), with a
/// legend of two entries placed by [`geardyn_gui::plot::Survey`].
fn clustered_plot(ui: &mut egui::Ui, centre: &mut [f64; 2]) {
    let id = egui::Id::unique("legend test");
    let cluster: Vec<egui_plot::PlotPoint> = (0..400)
        .map(|k| {
            let (a, r) = (k as f64 * 2.4, 0.15 * (k as f64 / 400.0).sqrt());
            egui_plot::PlotPoint::new(centre[0] + r * a.cos(), centre[1] + r * a.sin())
        })
        .collect();
    let entries = ["first".to_string(), "second".to_string()];
    let survey = geardyn_gui::plot::Survey::of(ui, id, &entries, cluster.iter().copied());
    let plot = egui_plot::Plot::new("legend test")
        .id(id)
        .include_x(0.0)
        .include_x(1.0)
        .include_y(0.0)
        .include_y(1.0);
    geardyn_gui::plot::with_legend(plot, ui.ctx(), &survey).show(ui, |plot_ui| {
        for name in &entries {
            plot_ui.points(egui_plot::Points::new(
                name.as_str(),
                egui_plot::PlotPoints::Borrowed(&cluster),
            ));
        }
    });
}

#[test]
fn a_legend_takes_the_corner_its_data_leaves_empty_and_a_small_plot_has_none() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(600.0, 400.0))
        .build_ui_state(clustered_plot, [0.8, 0.8]);
    h.run_steps(4);
    let centre = |h: &Harness<'_, [f64; 2]>| {
        h.get_by_role_and_label(Role::CheckBox, "first")
            .rect()
            .center()
    };
    // The data in the top right: the legend goes top left (the first empty corner).
    let at = centre(&h);
    assert!(at.x < 300.0 && at.y < 200.0, "legend at {at:?}");
    // The data moves to the top left: the legend leaves it for the top right.
    *h.state_mut() = [0.2, 0.8];
    h.run_steps(4);
    let at = centre(&h);
    assert!(at.x > 300.0 && at.y < 200.0, "legend at {at:?}");
    // Then to the bottom half: the legend stays where it is (no data there).
    *h.state_mut() = [0.5, 0.2];
    h.run_steps(4);
    assert!(
        (centre(&h) - at).length() < 1.0,
        "the legend kept its corner"
    );

    // A plot too small for its legend shows none.
    let mut small = Harness::builder()
        .with_size(egui::vec2(160.0, 110.0))
        .build_ui_state(clustered_plot, [0.8, 0.8]);
    small.run_steps(4);
    assert!(
        small
            .query_by_role_and_label(Role::CheckBox, "first")
            .is_none(),
        "no legend in a 160 × 110 plot"
    );
}

/// With both models overlaid, the status strip gives each model its own line, no phrase runs
/// past the window's edge or breaks in two, and the legends list the models in one order.
#[test]
fn overlaid_models_have_a_status_line_each_and_one_legend_order() {
    let mut w = Window::with(&Settings {
        scenario_toml: quick("paper-fig4", &["lyapunov_periods=20"]).to_toml(),
        overlay: true,
        ..Settings::default()
    });
    w.pump("both statuses", |app| {
        app.runs().len() == 2
            && app
                .runs()
                .iter()
                .all(|r| r.status.is_some() && r.strobes.len() >= 50)
    });
    w.h.run_steps(3);
    let labels: Vec<String> = w
        .app()
        .runs()
        .iter()
        .map(|r| r.info.label.clone())
        .collect();
    let names: Vec<egui::Rect> = labels
        .iter()
        .map(|l| w.h.get_by_label(&format!("{l}:")).rect())
        .collect();
    assert!(
        names[1].min.y >= names[0].max.y,
        "one line per model: {names:?}"
    );
    let right = 1280.0 + 8.0;
    let lambdas: Vec<egui::Rect> =
        w.h.get_all_by_label_contains("per strobe period")
            .map(|n| n.rect())
            .collect();
    assert_eq!(lambdas.len(), 2, "one λ phrase per model");
    let row = names[0].height();
    for phrase in &lambdas {
        assert!(
            phrase.height() < 1.5 * row,
            "a λ phrase broken over lines: {phrase:?}"
        );
    }
    for phrase in w.h.get_all_by_label_contains(" · ") {
        assert!(
            phrase.rect().max.x <= right,
            "{phrase:?} runs past the edge"
        );
    }
    // The legends: coupled above uncoupled in every panel that has one.
    for panel in ["Phase portrait", "Poincaré map"] {
        let cell = w.h.get_by_label(panel).rect();
        let entry = |label: &str| {
            w.h.get_all_by_role_and_label(Role::CheckBox, label)
                .map(|n| n.rect())
                .find(|r| r.center().x > cell.min.x && r.center().x < cell.min.x + 300.0)
                .unwrap_or_else(|| panic!("{panel}: no legend entry {label}"))
        };
        let (first, second) = (entry(&labels[0]), entry(&labels[1]));
        assert!(
            first.center().y < second.center().y,
            "{panel}: {labels:?} in the run order"
        );
    }
}

/// A period-2 orbit's two Poincaré points are drawn inside the frame with a margin of the
/// marker's radius and a few pixels, not on the frame at the corners of the automatic range
/// (issue 42, point 1).
#[test]
fn the_poincare_points_keep_a_margin_from_the_frame() {
    let scenario = preset("regime-map")
        .and_then(|s| s.with_assignments(&["record_periods=40", "lyapunov_periods=0"]))
        .expect("scenario");
    let mut w = Window::of(&scenario, None, FixedDialog::default());
    w.pump("40 strobes past the transient", |app| {
        app.runs().first().is_some_and(|r| r.strobes.len() >= 40)
    });
    w.h.run_steps(3);
    let run = &w.app().runs()[0];
    let info = &run.info;
    let (x, y) = info
        .phase_pair(scenario.run.observable)
        .expect("a phase pair");
    let units = w.app().settings().units;
    let factor = |i: usize| {
        info.scales()
            .unit(info.observables[i].quantity.dimension(), units)
            .0
    };
    let memory =
        egui_plot::PlotMemory::load(&w.h.ctx, geardyn_gui::plot::PhaseAxes::plot_id("poincare"))
            .expect("the Poincaré plot drawn");
    let transform = memory.transform();
    let frame = *transform.frame();
    let inset = geardyn_gui::plot::MARKER_RADIUS + 8.0;
    let mut distinct: Vec<egui::Pos2> = Vec::new();
    for (_, _, row) in run.strobes.as_slice().iter().rev().take(20) {
        let at = transform.position_from_point(&egui_plot::PlotPoint::new(
            row[x] * factor(x),
            row[y] * factor(y),
        ));
        let room = (at.x - frame.left())
            .min(frame.right() - at.x)
            .min(at.y - frame.top())
            .min(frame.bottom() - at.y);
        assert!(
            room >= inset,
            "a point {room:.1} px from the frame {frame:?}, at least {inset}"
        );
        if distinct.iter().all(|p| p.distance(at) > 2.0) {
            distinct.push(at);
        }
    }
    assert_eq!(distinct.len(), 2, "a period-2 orbit: {distinct:?}");
}

/// The spectrum panel's line (bin, window, floor) is whole at 1280 × 820: its label is as
/// wide as its text, not cut short (issue 42, point 4), for a chaotic run's Hann window and a
/// periodic run's whole periods alike; the tooltip has it in full.
#[test]
fn the_spectrum_panels_line_fits_its_panel() {
    let chaotic = quick("paper-fig4", &["window=\"hann\""]);
    let periodic = preset("regime-map")
        .and_then(|s| s.with_assignments(&["record_periods=40", "lyapunov_periods=0"]))
        .expect("scenario");
    for (scenario, window) in [(chaotic, "Hann"), (periodic, "whole periods")] {
        let mut w = Window::of(&scenario, None, FixedDialog::default());
        let line = |n: &egui_kittest::kittest::AccessKitNode<'_>| {
            n.value()
                .is_some_and(|l| l.starts_with("bin ") && l.contains(window))
        };
        w.pump_window("the spectrum's line", |h| {
            h.query_all_by(line).next().is_some()
        });
        let node = w.h.query_all_by(line).next().expect("the line");
        let text = egui_kittest::kittest::NodeT::accesskit_node(&node)
            .value()
            .expect("a text");
        let font = egui::TextStyle::Body.resolve(&w.h.ctx.global_style());
        let width = w.h.ctx.fonts_mut(|f| {
            f.layout_no_wrap(text.clone(), font, egui::Color32::WHITE)
                .size()
                .x
        });
        assert!(
            node.rect().width() + 0.5 >= width,
            "{text:?} needs {width} points, has {}",
            node.rect().width()
        );
    }
}
