//! Lessons, teaching and presentation: a lesson stepped through, its panels, presentation
//! mode's legible text, and the teaching panel's headers and equations on a laptop's and a
//! projector's screen.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use geardyn_gui::dialog::FixedDialog;
use geardyn_gui::{AppOptions, Settings};

use super::{Hosted, Window, hosted_at, quick};
use crate::software_renderer::SoftwareRenderer;

/// A lesson from the Lessons menu steps through its scenarios with Next and Back, each step
/// with its panel in view, and ends (issue 12, point 8).
#[test]
fn a_lesson_steps_through_all_its_scenarios() {
    let lesson = geardyn::lessons::Lesson::shipped("route-to-chaos").expect("lesson");
    let mut w = Window::of(&quick("paper-fig3", &[]), None, FixedDialog::default());
    w.h.run_steps(2);
    w.h.get_by_label("Lessons").click();
    w.h.run_steps(2);
    w.h.get_by_label(&lesson.title).click();
    w.h.run_steps(2);
    let n = lesson.steps.len();
    for (k, step) in lesson.steps.iter().enumerate() {
        let state = w.app().lesson().expect("a lesson under way").clone();
        assert_eq!(state.step, k);
        assert_eq!(
            w.app().scenario(),
            &step.scenario().expect("scenario"),
            "step {k}"
        );
        assert_eq!(w.app().settings().overlay, step.overlay);
        let panel = state.panel().expect("the step's panel");
        assert_eq!(geardyn::schema::Choice::word(panel), step.panel);
        if step.panel == "bifurcation" {
            assert!(
                w.app().settings().show_bifurcation,
                "the studies row is shown"
            );
        }
        assert!(
            w.h.query_by_label_contains(&format!("step {} of {n}", k + 1))
                .is_some()
        );
        if k + 1 < n {
            w.h.get_by_label("Next").click();
            w.h.run_steps(2);
        }
    }
    // Page Up is Back, as a presenter's remote sends it.
    w.h.key_press(egui::Key::PageUp);
    w.h.run_steps(2);
    assert_eq!(w.app().lesson().map(|l| l.step), Some(n - 2));
    w.h.get_by_label("Back").click();
    w.h.run_steps(2);
    assert_eq!(w.app().lesson().map(|l| l.step), Some(n - 3));
    w.h.get_by_label("End lesson").click();
    w.h.run_steps(2);
    assert!(w.app().lesson().is_none());
}

/// The panel names a lesson may use are the window's panels.
#[test]
fn lesson_panels_are_the_windows_panels() {
    assert_eq!(
        <geardyn_gui::PanelId as geardyn::schema::Choice>::WORDS,
        geardyn::lessons::PANELS
    );
}

/// Presentation mode keeps every text style at 14 px or more (the plots' tick labels use the
/// small style) and draws lines twice as thick (issue 12, point 9).
#[test]
fn presentation_mode_keeps_every_text_legible() {
    let settings = Settings {
        scenario_toml: quick("paper-fig4", &[]).to_toml(),
        presentation: true,
        ..Settings::default()
    };
    let mut w = Window::with(&settings);
    w.h.run_steps(3);
    let ctx = &w.h.ctx;
    let zoom = ctx.zoom_factor();
    let smallest = ctx
        .global_style()
        .text_styles
        .values()
        .map(|f| f.size * zoom)
        .fold(f32::INFINITY, f32::min);
    assert!(
        smallest >= geardyn_gui::MIN_PRESENTATION_TEXT_PX - 1e-3,
        "{smallest} px"
    );
    assert!(w.app().settings().presentation);
}

/// Where a panel header's title and buttons overlap each other (none should).
fn header_overlaps(h: &Harness<'static, Hosted>) -> Vec<String> {
    let buttons: Vec<(String, egui::Rect)> = ["Maximize", "PNG", "CSV", "Figure", "…"]
        .into_iter()
        .flat_map(|label| {
            h.query_all_by_label(label)
                .map(move |n| (label.to_string(), n.rect()))
        })
        .collect();
    let titles: Vec<(String, egui::Rect)> =
        <geardyn_gui::PanelId as geardyn::schema::Choice>::VARIANTS
            .iter()
            .flat_map(|p| {
                let title = geardyn::schema::Choice::label(*p);
                h.query_all_by_label(title)
                    .map(move |n| (title.to_string(), n.rect()))
            })
            .collect();
    let mut overlaps = Vec::new();
    let all: Vec<&(String, egui::Rect)> = titles.iter().chain(&buttons).collect();
    for (i, (a, ra)) in all.iter().enumerate() {
        for (b, rb) in &all[i + 1..] {
            if ra.shrink(0.5).intersects(rb.shrink(0.5)) {
                overlaps.push(format!("{a} {ra:?} and {b} {rb:?}"));
            }
        }
    }
    let headers = buttons
        .iter()
        .filter(|(l, _)| l == "Maximize" || l == "…")
        .count();
    assert!(
        headers >= 5,
        "every panel's header has its buttons or its menu: {buttons:?}"
    );
    overlaps
}

/// With the teaching panel open, no panel title and no header button overlap, at the
/// default 1280 × 820 and on a 1920 × 1080 projector in presentation mode (issue 12, point 3).
/// The window sizes a class sees the teaching panel at: the laptop's, and the projector's in
/// presentation mode.
const TEACHING_SIZES: [([f32; 2], bool); 2] = [([1280.0, 820.0], false), ([1920.0, 1080.0], true)];

/// paper-fig4 at `size` with the teaching and bifurcation panels open, four frames in.
fn with_teaching(
    size: [f32; 2],
    presentation: bool,
    builder: egui_kittest::HarnessBuilder<Hosted>,
) -> Harness<'static, Hosted> {
    let settings = Settings {
        scenario_toml: quick("paper-fig4", &[]).to_toml(),
        show_teaching: true,
        show_bifurcation: true,
        presentation,
        ..Settings::default()
    };
    let options = AppOptions {
        dialog: Box::new(FixedDialog::default()),
        settings_json: Some(serde_json::to_string(&settings).expect("settings")),
        settings_file: None,
        ..AppOptions::default()
    };
    let mut h = hosted_at(size, builder, options);
    h.run_steps(4);
    h
}

#[test]
fn with_the_teaching_panel_open_no_header_overlaps() {
    for (size, presentation) in TEACHING_SIZES {
        let builder = Harness::<Hosted>::builder().renderer(SoftwareRenderer::default());
        let mut h = with_teaching(size, presentation, builder);
        if let Ok(path) = std::env::var("GEARDYN_LAYOUT_PNG") {
            let _ = h
                .render()
                .map(|i| i.save(format!("{path}-{}.png", size[0])));
        }
        let overlaps = header_overlaps(&h);
        assert!(overlaps.is_empty(), "{size:?}: {overlaps:#?}");
    }
}

/// The teaching panel's equations are readable in full at 1280 × 820 and in presentation mode
/// at 1920 × 1080: the first and last words of every equation line are on rows that end inside
/// the window (a row too wide is broken at its clauses or operators, not clipped).
#[test]
fn every_equation_of_the_teaching_panel_fits_the_panel() {
    for (size, presentation) in TEACHING_SIZES {
        let h = with_teaching(size, presentation, Harness::<Hosted>::builder());
        let right = size[0] + 8.0;
        let left = h.get_by_label("The model").rect().min.x - 1.0;
        let running = geardyn::model::ModelKind::of(&quick("paper-fig4", &[]).params);
        let model = geardyn_gui::teaching::equations_of(running).rows;
        let lines = [
            geardyn_gui::teaching::SHARED,
            model,
            geardyn_gui::teaching::SCALES,
        ]
        .into_iter()
        .flat_map(str::lines)
        .filter(|l| !l.trim().is_empty());
        for line in lines {
            let words: Vec<&str> = line.split_whitespace().collect();
            for word in [words[0], words[words.len() - 1]] {
                let inside = h
                    .query_all_by_label_contains(word)
                    .any(|n| n.rect().max.x <= right && n.rect().min.x >= left);
                assert!(
                    inside,
                    "{size:?}: '{word}' of '{line}' is not inside the window"
                );
            }
        }
    }
}

/// The teaching panel shows the equations of the model that runs, for each of the six shapes
/// (rigid single pair, uncoupled elastic, coupled in the Lagrange and the paper form on either
/// support), and in overlay mode the coupled and the uncoupled one; the others are folded away
/// under "The other models" (issue 42, point 3).
#[test]
fn the_teaching_panel_shows_the_running_models_equations() {
    use geardyn_gui::teaching::{MODELS, equations_of};
    let shows = |h: &Harness<'static, Hosted>, text: &str| {
        h.query_all_by(|n| n.label().or(n.value()).is_some_and(|l| l == text))
            .next()
            .is_some()
    };
    let mut cases: Vec<(Vec<String>, bool, Vec<usize>)> = MODELS
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let form = geardyn::schema::Choice::word(m.form);
            let supports = geardyn::schema::Choice::word(m.supports);
            let assignments = vec![
                format!("coupled={}", m.coupled),
                format!("coupling_form=\"{form}\""),
                format!("supports=\"{supports}\""),
                "observable=\"z1\"".to_string(),
            ];
            (assignments, false, vec![k])
        })
        .collect();
    cases.push((
        vec!["supports=\"rigid\"".into(), "observable=\"z1\"".into()],
        true,
        vec![1, 3],
    ));
    for (assignments, overlay, running) in cases {
        let assignments: Vec<&str> = assignments.iter().map(String::as_str).collect();
        let settings = Settings {
            scenario_toml: quick("paper-fig4", &assignments).to_toml(),
            show_teaching: true,
            overlay,
            ..Settings::default()
        };
        let mut w = Window::with(&settings);
        w.pump("the runs started", |app| app.runs().len() == running.len());
        w.h.run_steps(2);
        assert!(shows(&w.h, "The other models"), "{assignments:?}");
        for (k, model) in MODELS.iter().enumerate() {
            let title = equations_of(*model).title;
            assert_eq!(
                shows(&w.h, title),
                running.contains(&k),
                "{assignments:?}, overlay {overlay}: {title}"
            );
        }
        // Its equations beneath it: the last row's first clause (rows may be broken).
        let last = equations_of(MODELS[running[0]])
            .rows
            .lines()
            .last()
            .expect("a row");
        let clause = last.trim().split("  ").next().expect("a clause");
        assert!(
            w.h.query_all_by_label_contains(clause).next().is_some(),
            "{assignments:?}: {clause}"
        );
    }
}
