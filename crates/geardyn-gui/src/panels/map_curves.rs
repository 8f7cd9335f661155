//! The curves of special points over the map panel's regime map: computed in the background
//! for the map's plane (every kind, five seeds), drawn as lines (each kind its dash and legend
//! entry, the codimension-two points ringed); a click on a curve point runs the live view from
//! that orbit, at its x and y; the panel figure draws them as `geardyn plot map` does.

use egui_plot::{
    Line, LineStyle, MarkerShape, PlotPoint, PlotPoints, PlotTransform, PlotUi, Points,
};

use crate::command::Command;
use crate::views::{CurvesView, Snapshot};
use crate::worker::MapStudy;
use crate::worker::StudyKind;
use geardyn::model::Coefficients;
use geardyn::orbits::{ContinuationSpec, CurveSpec, SpecialKind};
use geardyn::scenario::{Key, Scenario};
use geardyn::schema::Value;

use super::bifurcation::study_button;
use super::response::nearest_pick;

/// Seeds of the window's curves: five values of y, as `geardyn curves` by default.
const SEEDS: usize = geardyn::request::SEEDS;

/// The curves of every kind over the plane of `study` (a regime map; `None` for basins).
#[must_use]
pub fn spec(study: &MapStudy, scenario: &Scenario) -> Option<CurveSpec> {
    let MapStudy::Regime(map) = study else {
        return None;
    };
    let grid = &map.grid;
    Some(CurveSpec {
        x: (map.x, grid.x.from, grid.x.to),
        y: (map.y, grid.y.from, grid.y.to),
        kinds: <SpecialKind as geardyn::schema::Choice>::VARIANTS.to_vec(),
        seeds: SEEDS,
        period: 1,
        max_points: geardyn::request::CURVE_POINTS,
        step: geardyn::request::CURVE_STEP,
        samples: scenario.run.steps_per_period
            * Coefficients::new(&scenario.params).common_period_meshes,
    })
}

/// A curve's legend entry and line style, by its kind's word, as the figures draw them.
fn look(word: &str) -> (&'static str, LineStyle) {
    match word {
        "fold" => ("fold curves", LineStyle::Solid),
        "period-doubling" => ("period-doubling curves", LineStyle::dashed_loose()),
        "neimark-sacker" => ("Neimark–Sacker curves", LineStyle::dotted_dense()),
        _ => ("grazing curves", LineStyle::dotted_loose()),
    }
}

/// Draws `view`'s curves in shown units (`fx`, `fy` per stored unit) and returns the curve
/// point (curve, index) a click picked, if any.
pub fn draw(
    plot_ui: &mut PlotUi<'_>,
    view: &CurvesView,
    (fx, fy): (f64, f64),
    width: f32,
) -> Option<(usize, usize)> {
    let colour = plot_ui.ctx().global_style().visuals.text_color();
    let mut picks = Vec::new();
    for (c, curve) in view.curves.iter().enumerate() {
        let points: Vec<PlotPoint> = curve
            .points
            .iter()
            .map(|p| PlotPoint::new(p.x * fx, p.y * fy))
            .collect();
        picks.extend(points.iter().enumerate().map(|(i, p)| (*p, c, i)));
        let (name, style) = look(curve.condition.special().word());
        plot_ui.line(
            Line::new(name, PlotPoints::Owned(points))
                .color(colour)
                .style(style)
                .width(width),
        );
    }
    let codim2: Vec<[f64; 2]> = view
        .curves
        .iter()
        .flat_map(|c| &c.codim2)
        .map(|p| [p.at.0 * fx, p.at.1 * fy])
        .collect();
    if !codim2.is_empty() {
        plot_ui.points(
            Points::new("codimension-two points", codim2)
                .shape(MarkerShape::Circle)
                .color(colour)
                .filled(false)
                .radius(5.0),
        );
    }
    let transform: PlotTransform = *plot_ui.transform();
    plot_ui
        .response()
        .clicked()
        .then(|| plot_ui.pointer_coordinate())
        .flatten()
        .and_then(|at| nearest_pick(&transform, &picks, at))
}

/// The live run from curve point (`c`, `i`) of `view`: its keys' values and its orbit; where
/// x is the speed, with the continuation in speed over the curves' range that shows the
/// point's special point in the frequency response.
pub fn start_from(view: &CurvesView, (c, i): (usize, usize)) -> Command {
    let (Some(spec), Some(curve)) = (&view.spec, view.curves.get(c)) else {
        return Command::Nothing;
    };
    let Some(point) = curve.points.get(i) else {
        return Command::Nothing;
    };
    let (x, from, to) = spec.x;
    let follow = (x == Key::SPEED).then(|| {
        let continuation = ContinuationSpec {
            key: x,
            from,
            to,
            max_points: geardyn::request::BRANCH_POINTS,
            step: (to - from).abs() / 100.0,
            samples: spec.samples,
        };
        (continuation, curve.period)
    });
    Command::StartFromCurvePoint {
        changes: vec![
            (spec.x.0, Value::Real(point.x)),
            (spec.y.0, Value::Real(point.y)),
        ],
        state: point.orbit.state.clone(),
        follow,
    }
}

/// The figure's layers of the curves over a map of `grid`: the table `geardyn curves` writes,
/// drawn as `geardyn plot map` draws it.
pub fn layers(
    view: &CurvesView,
    scenario: &Scenario,
    grid: &geardyn::maps::Grid,
) -> Option<Vec<geardyn_figure::Layer>> {
    let spec = view.spec.as_ref()?;
    let csv = geardyn::export::curves_of(scenario, spec.x.0, spec.y.0, &view.curves).csv();
    let table = geardyn_figure::data::Table::parse(
        std::path::Path::new("curves.csv"),
        std::str::from_utf8(&csv).ok()?,
    )
    .ok()?;
    let codim2: Vec<(f64, f64)> = view
        .curves
        .iter()
        .flat_map(|c| &c.codim2)
        .map(|p| p.at)
        .collect();
    geardyn_figure::kinds::curves_over_map(&table, &codim2, scenario, grid).ok()
}

/// The curves' toggle and button: follow the special points over the map's plane (the
/// plane of the last map computed).
pub fn controls(ui: &mut egui::Ui, show: &mut bool, snap: &Snapshot<'_>) -> Command {
    let Some(spec) = snap
        .map
        .study
        .as_ref()
        .zip(snap.map.scenario.as_ref())
        .and_then(|(study, scenario)| spec(study, scenario))
    else {
        return Command::Nothing;
    };
    ui.checkbox(show, "curves")
        .on_hover_text("Draw the curves of special points over the map");
    study_button(
        ui,
        &snap.curves.state,
        StudyKind::Curves,
        (
            "Compute curves",
            "Follow the folds, period doublings and grazings of this plane as curves, in the background",
        ),
        || Some(Command::ComputeCurves(spec.clone())),
    )
}
