//! The map panel: regime maps as the command line computes them, their cost and λ, a large
//! map filling in and cancelled, clicks on its cells and on its curves of special points, and
//! the map and basin studies the engine refuses.

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use geardyn::scenario::{Key, preset};
use geardyn::simulation::Quiet;
use geardyn_gui::Settings;

use super::{Window, click_at, has_data};

/// The regime-map preset, quick, with the map panel set to a `nx` × `ny` plane of it.
fn map_window(nx: usize, ny: usize, transient: u32) -> Window {
    let scenario = preset("regime-map").expect("preset");
    let mut settings = Settings {
        scenario_toml: scenario.to_toml(),
        preset: None,
        ..Settings::default()
    };
    let map = &mut settings.views.map;
    map.regime.plane.x_steps = nx;
    map.regime.plane.y_steps = ny;
    map.regime.lengths.transient = Some(transient.into());
    map.regime.lengths.record = Some(32);
    Window::with(&settings)
}

#[test]
fn the_map_panel_computes_the_cli_map_and_exports_it() {
    let mut w = map_window(8, 6, 100);
    w.h.get_by_role_and_label(Role::Button, "Compute map")
        .click();
    w.h.step();
    assert!(w.app().map().state.running);
    w.pump("the map", |app| !app.map().state.running);
    assert!(w.app().map().cells().iter().all(Option::is_some));
    // The same cells as the library's map (what `geardyn map` writes).
    let scenario = w.app().map().scenario().cloned().expect("its scenario");
    let Some((plan, _)) = w.app().map().regime() else {
        panic!("a regime map");
    };
    let spec = plan.spec.clone();
    assert_eq!(
        (spec.grid.x.name.name(), spec.grid.y.name.name()),
        ("speed", "input_torque")
    );
    let mut cells = vec![None; spec.grid.len()];
    geardyn::maps::map(&scenario, &spec, &|_| false, &Quiet, &mut |batch| {
        for (i, c) in batch {
            cells[i] = Some(c);
        }
        Ok(())
    })
    .expect("maps");
    assert!(cells == w.app().map().cells(), "the window's cells differ");
    let files = w.app().panel_csv(geardyn_gui::PanelId::Map);
    let text = String::from_utf8(files[0].1.clone()).expect("utf-8");
    assert!(
        text.starts_with("speed,input_torque,classification,period,"),
        "{text}"
    );
    assert_eq!(text.lines().count(), 1 + 48);
}

#[test]
fn the_map_panel_computes_lambda_where_the_plane_is_quick_and_says_what_it_costs() {
    // The regime-map preset's plane, 40 × 30 cells of 300 + 32 periods, takes seconds with λ
    // here; 400 × 400 cells of 20 000 periods would take hours: no λ, and the panel says why.
    for ((nx, ny, transient), (brief, words, periods)) in [
        ((40, 30, 300), ("λ on", "λ on, under 60 s", 300)),
        ((400, 400, 20_000), ("no λ", "λ off, over 60 s", 0)),
    ] {
        let mut w = map_window(nx, ny, transient);
        let plane = format!("plane: speed × input_torque · {brief}");
        w.pump_window("the cost measured", |h| {
            h.query_by_label_contains(&plane).is_some()
        });
        w.h.get_by_label_contains(&plane).click();
        w.h.run_steps(2);
        let cost = format!("with it (measured here): {words}");
        assert!(w.h.query_by_label_contains(&cost).is_some(), "{cost}");
        w.h.key_press(egui::Key::Escape);
        w.h.run_steps(2);
        w.h.get_by_role_and_label(Role::Button, "Compute map")
            .click();
        w.h.run_steps(2);
        let scenario = w.app().map().scenario().cloned().expect("its scenario");
        assert_eq!(scenario.run.lyapunov_periods, periods, "{brief}");
        w.h.get_by_role_and_label(Role::Button, "Cancel map")
            .click();
    }
}

#[test]
fn a_200_by_200_map_fills_in_while_the_window_draws_and_cancel_stops_it() {
    let mut w = map_window(200, 200, 400);
    w.pump("the first run", has_data);
    w.h.get_by_role_and_label(Role::Button, "Compute map")
        .click();
    // The window goes on drawing and the live run streaming while the map fills in.
    let streamed = w.app().runs()[0].tau.len();
    w.pump("a partial picture", |app| {
        app.map().cells().iter().filter(|c| c.is_some()).count() >= 16
    });
    let done = w.app().map().cells().iter().filter(|c| c.is_some()).count();
    assert!(done < 40_000, "{done} cells: the map is not done yet");
    w.pump("more of the live run", |app| {
        app.runs()[0].tau.len() > streamed
    });
    // The first cells lie on the coarse lattices: column and row multiples of 16 (of 128 first).
    let grid = w
        .app()
        .map()
        .outcome
        .as_ref()
        .and_then(geardyn::request::Outcome::grid)
        .expect("a study")
        .clone();
    for (index, cell) in w.app().map().cells().iter().enumerate() {
        if cell.is_some() {
            assert!(
                grid.level(index, grid.top_level()) >= 4,
                "cell {index} came early"
            );
        }
    }
    w.h.get_by_role_and_label(Role::Button, "Cancel map")
        .click();
    w.h.run_steps(2);
    assert!(!w.app().map().state.running);
    w.h.get_by_role_and_label(Role::Button, "Compute map");
}

#[test]
fn clicking_a_map_cell_runs_the_live_view_with_its_parameters() {
    let mut w = map_window(6, 5, 50);
    w.h.get_by_role_and_label(Role::Button, "Compute map")
        .click();
    w.pump("the map", |app| !app.map().state.running);
    w.h.run_steps(2);
    let grid = w
        .app()
        .map()
        .outcome
        .as_ref()
        .and_then(geardyn::request::Outcome::grid)
        .expect("a study")
        .clone();
    let index = 3 * 6 + 4;
    let (speed, torque) = grid.values(index);
    let transform = egui_plot::PlotMemory::load(&w.h.ctx, geardyn_gui::panels::map::plot_id())
        .expect("the plot drawn")
        .transform();
    // A third of a cell off its centre still picks it.
    let at = transform.position_from_point(&egui_plot::PlotPoint::new(
        speed + grid.x.spacing() / 3.0,
        torque - grid.y.spacing() / 3.0,
    ));
    click_at(&mut w.h, at);
    assert_eq!(w.app().scenario().params.speed, Some(speed));
    assert_eq!(w.app().scenario().params.input_torque, torque);
    w.pump("the run of the cell", |app| {
        app.runs()
            .first()
            .is_some_and(|r| (r.info.coefficients.speed - speed).abs() < 1e-12)
    });
}

/// Over a regime map, the map panel follows the plane's curves of special points in the
/// background and draws them (what its figure shows), and a click on a curve point runs the
/// live view from that orbit at its two keys' values (issue 22, section 2).
#[test]
fn the_map_panel_draws_the_planes_curves_and_a_click_on_one_runs_from_it() {
    use geardyn_gui::PanelId;
    use geardyn_gui::panels::FigureSize;
    let mut w = map_window(8, 6, 100);
    w.h.get_by_role_and_label(Role::Button, "Compute map")
        .click();
    w.pump("the map", |app| {
        !app.map().state.running && app.map().cells().iter().all(Option::is_some)
    });
    w.h.run_steps(2);
    w.h.get_by_role_and_label(Role::Button, "Compute curves")
        .click();
    w.h.step();
    assert!(w.app().curves().state.running);
    w.pump("the curves", |app| !app.curves().state.running);
    assert!(
        w.app().curves().state.error.is_none(),
        "{:?}",
        w.app().curves().state.error
    );
    let curves = w.app().curves().curves().to_vec();
    assert!(
        curves
            .iter()
            .any(|c| c.condition == geardyn::orbits::Condition::PeriodDoubling),
        "the plane's period-doubling curve"
    );
    w.h.run_steps(2);
    let ctx = w.h.ctx.clone();
    let figure = w
        .app()
        .panel_figure(&ctx, PanelId::Map, FigureSize::Column)
        .expect("a figure");
    let names: Vec<&str> = figure.legend().iter().map(|(n, ..)| *n).collect();
    assert!(names.contains(&"period-doubling curves"), "{names:?}");
    // A click on a point of the first period-doubling curve, where the window draws it.
    let curve = curves
        .iter()
        .find(|c| c.condition == geardyn::orbits::Condition::PeriodDoubling)
        .expect("a curve");
    let point = &curve.points[curve.points.len() / 2];
    let memory = egui_plot::PlotMemory::load(&ctx, geardyn_gui::panels::map::plot_id())
        .expect("the map was drawn");
    let (fx, _) = geardyn_figure::kinds::shown("speed", w.app().scenario());
    let (fy, _) = geardyn_figure::kinds::shown("input_torque", w.app().scenario());
    let at = memory
        .transform()
        .position_from_point(&egui_plot::PlotPoint::new(point.x * fx, point.y * fy));
    click_at(&mut w.h, at);
    w.h.run_steps(2);
    let run = w.app().scenario();
    let speed = run.get(Key::SPEED).as_real().expect("a speed");
    let torque = run
        .get(Key::named("input_torque").expect("a key"))
        .as_real()
        .expect("a torque");
    assert_eq!(
        (speed, torque),
        (point.x, point.y),
        "the live run is at the curve point"
    );
    // The frequency response at that torque: its branch has the period doubling at the
    // point's speed.
    assert!(
        w.app().settings().show_bifurcation,
        "the bifurcation row shows"
    );
    w.pump("the continuation at the point's torque", |app| {
        !app.continuation().state.running
    });
    let doublings: Vec<f64> = w
        .app()
        .continuation()
        .branches()
        .iter()
        .flat_map(|b| &b.points)
        .filter(|p| p.special == Some(geardyn::orbits::Special::PeriodDoubling))
        .map(|p| p.param)
        .collect();
    assert!(
        doublings.iter().any(|x| (x - point.x).abs() < 1e-4),
        "the response's period doublings {doublings:?}, the curve point at {}",
        point.x
    );
}

/// A study the window's settings ask for but the engine refuses is one line in its panel
/// naming the control in the window's words (the map's x range, the basins' x), and nothing
/// runs. (The bifurcation panel's controls hold its sweep's fields to their ranges.)
#[test]
fn a_refused_study_names_its_control_in_the_panel() {
    use geardyn_gui::panels::map::MapKind;
    let scenario = preset("regime-map").expect("preset");
    let mut settings = Settings {
        scenario_toml: scenario.to_toml(),
        preset: None,
        ..Settings::default()
    };
    let plane = &mut settings.views.map.regime.plane;
    plane.x_to = plane.x_from;
    let mut w = Window::with(&settings);
    w.h.run_steps(2);
    w.h.get_by_role_and_label(Role::Button, "Compute map")
        .click();
    w.h.run_steps(2);
    let words = "x from = 0.5 and x to = 0.5 make an empty range";
    assert!(w.h.query_by_label_contains(words).is_some(), "{words}");
    assert!(!w.app().map().state.running && w.app().map().outcome.is_none());
    settings.views.map.kind = MapKind::Basins;
    settings.views.map.basins.plane.x = Some("delta9".into());
    let mut w = Window::with(&settings);
    w.h.run_steps(2);
    w.h.get_by_role_and_label(Role::Button, "Compute map")
        .click();
    w.h.run_steps(2);
    let words = "x delta9: not a state coordinate of this model (available: z1, z1_dot)";
    assert!(w.h.query_by_label_contains(words).is_some(), "{words}");
}

/// A basin picture computed in the window says its basin entropy in the engine's words
/// (docs/model.md (B1)), the numbers of the window's own labels.
#[test]
fn the_basins_view_says_its_basin_entropy() {
    use geardyn_gui::panels::map::MapKind;
    let scenario = preset("coexisting-attractors").expect("preset");
    let mut settings = Settings {
        scenario_toml: scenario.to_toml(),
        preset: None,
        ..Settings::default()
    };
    let basins = &mut settings.views.map.basins;
    settings.views.map.kind = MapKind::Basins;
    (basins.plane.x_steps, basins.plane.y_steps) = (12, 10);
    let mut w = Window::with(&settings);
    w.h.run_steps(2);
    w.h.get_by_role_and_label(Role::Button, "Compute map")
        .click();
    w.h.step();
    // Until the picture is there: before the click's study starts, nothing runs either.
    w.pump("the basins", |app| {
        !app.map().state.running && app.map().basins().is_some()
    });
    w.h.run_steps(2);
    let (plan, basins) = w.app().map().basins().expect("basins");
    assert!(basins.labels.iter().all(Option::is_some));
    let entropy =
        geardyn::maps::basin_entropy(&plan.spec.grid, &basins.labels, 5).expect("whole boxes");
    assert_eq!(entropy.boxes, 2 * 2);
    let words = entropy.words();
    assert!(words.starts_with("basin entropy S_b = "), "{words}");
    assert!(w.h.query_by_label_contains(&words).is_some(), "{words}");
}

/// The map panel's legend is whole inside the panel on a laptop (1280 × 820) and on a
/// projector in presentation mode (1920 × 1080): regime-map's nine classes (period 1 to 8,
/// quasi-periodic, chaotic) in as many columns as the panel's height needs, no name cut short
/// and none below the panel's edge (issue 42, point 2).
#[test]
fn the_map_legend_fits_its_panel_on_a_laptop_and_a_projector() {
    use egui_kittest::kittest::NodeT;
    for (size, presentation) in [([1280.0, 820.0], false), ([1920.0, 1080.0], true)] {
        let settings = Settings {
            scenario_toml: preset("regime-map").expect("preset").to_toml(),
            preset: None,
            presentation,
            ..Settings::default()
        };
        let mut w = Window::with_at(size, &settings);
        w.h.step();
        w.h.get_by_role_and_label(Role::Button, "Compute map")
            .click();
        w.h.step();
        w.pump("the map", |app| !app.map().state.running);
        w.h.run_steps(3);
        let Some((plan, cells)) = w.app().map().regime() else {
            panic!("a regime map");
        };
        let colouring = geardyn_figure::Colouring::Period;
        let (_, legend) = geardyn_figure::paint(cells, colouring, plan.table.length_unit);
        let geardyn_figure::Legend::Categories(entries) = legend else {
            panic!("the period's categories");
        };
        assert!(entries.len() >= 9, "{size:?}: {entries:?}");
        let panel = w
            .app()
            .panel_rects()
            .iter()
            .find(|(id, _)| *id == geardyn_gui::PanelId::Map)
            .map(|(_, rect)| *rect)
            .expect("the map panel drawn");
        // The panel's rectangle grows with what overflows it: what shows ends at the status
        // strip, whose Pause button is below its top edge.
        let strip =
            w.h.get_by_role_and_label(Role::Button, "Pause")
                .rect()
                .top();
        let panel = panel.intersect(egui::Rect::everything_above(strip));
        let font = egui::TextStyle::Body.resolve(&w.h.ctx.global_style());
        for (name, _) in &entries {
            let node =
                w.h.query_all_by(|n| n.label().or(n.value()).is_some_and(|l| l == *name))
                    .next()
                    .unwrap_or_else(|| panic!("{size:?}: {name} in the legend"));
            let rect = node.rect();
            assert!(
                panel.expand(0.5).contains_rect(rect),
                "{size:?}: {name} at {rect:?}, outside the panel {panel:?}"
            );
            let text = node
                .accesskit_node()
                .value()
                .or(node.accesskit_node().label());
            let width = w.h.ctx.fonts_mut(|f| {
                f.layout_no_wrap(name.clone(), font.clone(), egui::Color32::WHITE)
                    .size()
                    .x
            });
            assert!(
                rect.width() + 0.5 >= width,
                "{size:?}: {name} cut short ({text:?}: {} of {width} points)",
                rect.width()
            );
        }
    }
}
