//! The map panel: a regime map (a plane of two scenario keys, each cell a run, coloured by
//! period, λ, contact regime or DTE) or the basins of attraction (a plane of initial
//! conditions, each cell coloured by the attractor it settles on), computed in the background
//! coarse to fine: the picture fills in as it computes, a not-yet-computed cell shows its
//! nearest coarser one. Hovering a cell shows its values; a click starts the live run there.

use egui::{Color32, ColorImage, TextureHandle, TextureOptions, Ui};
use egui_plot::{PlotImage, PlotPoint};
use serde::{Deserialize, Serialize};

use crate::command::Command;
use crate::views::{MapView, Snapshot};
use crate::widgets::choice_combo;
use crate::worker::cost::CostProbe;
use crate::worker::{MapStudy, StudyKind};
use geardyn::maps::{
    self, Axis, BasinSpec, CellCost, Colouring, Grid, Label, Legend, MapSpec, Rgb, Table,
};
use geardyn::model::{Coefficients, build};
use geardyn::scenario::{Key, PlaneAxis, Scenario};
use geardyn::schema::{Shape, Value, short_number};
use geardyn::sweep::Start;

use super::bifurcation::{study_button, study_status};
use super::{CsvFile, FigureView, Panel, PanelId, map_curves};
use crate::views::CurvesView;
use geardyn::orbits::CurveSpec;
use geardyn_figure::kinds::{BasinPicture, RegimeMap, basin_picture, regime_map};

geardyn::choice! {
    /// What the map panel computes.
    pub enum MapKind {
        /// A plane of two scenario keys.
        #[default]
        Regime = "regime" / "regime map",
        /// A plane of initial conditions.
        Basins = "basins" / "basins of attraction",
    }
}

geardyn::choice! {
    /// When each cell of a map also computes its Lyapunov exponent (λ tells chaos from
    /// quasi-periodic motion where a cell is not periodic; it costs several plain periods).
    pub enum LyapunovWhen {
        /// Where the map with λ is measured to take at most [`AUTO_LYAPUNOV_SECONDS`].
        #[default]
        Auto = "auto" / "λ: auto (if under a minute)",
        /// In every map.
        Always = "always" / "λ: always",
        /// In no map: a cell that is not periodic cannot be told chaotic.
        Never = "never" / "λ: never",
    }
}

/// Longest map, in seconds on this machine, for which [`LyapunovWhen::Auto`] computes λ.
pub const AUTO_LYAPUNOV_SECONDS: f64 = 60.0;

/// One axis of the next map: what varies (a key or a state coordinate), its range (in the
/// key's SI unit, or b_c and b_c per unit τ) and its number of values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisSettings {
    /// Key or state coordinate.
    pub name: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub steps: usize,
}

impl AxisSettings {
    fn new(name: &str, from: f64, to: f64, steps: usize) -> Self {
        Self {
            name: name.to_string(),
            from,
            to,
            steps,
        }
    }

    fn axis(&self) -> Axis {
        Axis {
            name: self.name.clone(),
            from: self.from,
            to: self.to,
            steps: self.steps,
        }
    }
}

/// Most values per axis in the window (a 400 × 400 map is 160 000 runs).
pub const MAX_STEPS: usize = 400;

/// What the next map computes and how the panel colours it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MapSettings {
    /// Regime map or basins.
    pub kind: MapKind,
    /// The regime map's x and y.
    pub regime: [AxisSettings; 2],
    /// The basin picture's x and y.
    pub basins: [AxisSettings; 2],
    /// Transient mesh periods per cell.
    pub transient: u32,
    /// Recorded mesh periods per cell.
    pub record: u32,
    /// When a cell computes λ.
    pub lyapunov_when: LyapunovWhen,
    /// Mesh periods of the Lyapunov stretch per cell, when it computes λ.
    pub lyapunov_periods: u32,
    /// Regime map: cells from the equilibrium, or each row walked from its left neighbour.
    pub start: Start,
    /// Regime map: what the colours show.
    pub colouring: Colouring,
    /// Regime map: draw the curves of special points over it.
    pub show_curves: bool,
}

impl Default for MapSettings {
    fn default() -> Self {
        Self {
            kind: MapKind::Regime,
            regime: [
                AxisSettings::new("speed", 0.5, 0.75, 40),
                AxisSettings::new("input_torque", 10.0, 80.0, 30),
            ],
            basins: [
                AxisSettings::new("z1", -10.0, 10.0, 40),
                AxisSettings::new("z1_dot", -10.0, 10.0, 40),
            ],
            transient: 300,
            record: 64,
            lyapunov_when: LyapunovWhen::Auto,
            lyapunov_periods: 300,
            start: Start::Equilibrium,
            colouring: Colouring::Period,
            show_curves: true,
        }
    }
}

impl MapSettings {
    fn axes(&mut self) -> &mut [AxisSettings; 2] {
        match self.kind {
            MapKind::Regime => &mut self.regime,
            MapKind::Basins => &mut self.basins,
        }
    }

    fn axes_ref(&self) -> &[AxisSettings; 2] {
        match self.kind {
            MapKind::Regime => &self.regime,
            MapKind::Basins => &self.basins,
        }
    }

    /// The study these settings describe over `scenario`, with the stage lengths per cell
    /// (the Lyapunov stretch when `lyapunov`).
    ///
    /// # Errors
    /// A bad plane (same axis twice, an empty range, a key out of its range, a name that is
    /// not a state coordinate), in words.
    pub fn study(
        &self,
        scenario: &Scenario,
        lyapunov: bool,
    ) -> Result<(MapStudy, Vec<(Key, Value)>), String> {
        let axes = self.axes_ref();
        let grid = Grid::new(axes[0].axis(), axes[1].axis()).map_err(|e| e.to_string())?;
        let study = match self.kind {
            MapKind::Regime => {
                let spec = MapSpec {
                    x: Key::named(&grid.x.name).map_err(|e| e.to_string())?,
                    y: Key::named(&grid.y.name).map_err(|e| e.to_string())?,
                    grid,
                    start: self.start,
                };
                spec.check(scenario).map_err(|e| e.to_string())?;
                MapStudy::Regime(spec)
            }
            MapKind::Basins => {
                MapStudy::Basins(BasinSpec::new(scenario, grid).map_err(|e| e.to_string())?)
            }
        };
        Ok((study, self.lengths(lyapunov)))
    }

    /// Each cell's stage lengths, with the Lyapunov stretch or without.
    fn lengths(&self, lyapunov: bool) -> Vec<(Key, Value)> {
        [
            (Key::TRANSIENT_PERIODS, self.transient),
            (Key::RECORD_PERIODS, self.record),
            (
                Key::LYAPUNOV_PERIODS,
                if lyapunov { self.lyapunov_periods } else { 0 },
            ),
        ]
        .into_iter()
        .map(|(key, n)| (key, Value::Integer(n.into())))
        .collect()
    }

    /// The study and lengths of the next map over `scenario`, λ decided by a cost measured
    /// here and now where it needs one (a scripted start: the screenshot mode).
    ///
    /// # Errors
    /// As [`MapSettings::study`].
    pub fn study_measured(
        &self,
        scenario: &Scenario,
    ) -> Result<(MapStudy, Vec<(Key, Value)>), String> {
        let (study, _) = self.study(scenario, false)?;
        let cost = match self.lyapunov_when {
            LyapunovWhen::Auto => crate::worker::cost::measure(scenario, &study).ok(),
            LyapunovWhen::Always | LyapunovWhen::Never => None,
        };
        let lyapunov = self.lyapunov_plan(scenario, cost.as_ref()).on;
        Ok((study, self.lengths(lyapunov)))
    }

    /// Whether the next map over `scenario` computes λ, and what it would take without and
    /// with it (seconds on this machine's threads) once `cost` is measured.
    #[must_use]
    pub fn lyapunov_plan(&self, scenario: &Scenario, cost: Option<&CellCost>) -> LyapunovPlan {
        let cells = self.axes_ref().iter().map(|a| a.steps).product::<usize>();
        let seconds = cost.and_then(|cost| {
            let time = |lyapunov| {
                let run = scenario.with(&self.lengths(lyapunov)).ok()?.run;
                Some(cost.seconds(cells, &run))
            };
            Some((time(false)?, time(true)?))
        });
        let on = match self.lyapunov_when {
            LyapunovWhen::Always => true,
            LyapunovWhen::Never => false,
            LyapunovWhen::Auto => seconds.is_some_and(|(_, with)| with <= AUTO_LYAPUNOV_SECONDS),
        };
        LyapunovPlan { on, seconds }
    }

    /// Takes the plane a scenario carries (`plane_x`, …), if it has one: a regime map's when
    /// its names are keys, the basins' when they are state coordinates.
    pub fn adopt(&mut self, scenario: &Scenario) {
        let run = &scenario.run;
        let (Some(x_from), Some(x_to), Some(y_from), Some(y_to)) = (
            run.plane_x_from,
            run.plane_x_to,
            run.plane_y_from,
            run.plane_y_to,
        ) else {
            return;
        };
        // The scenario checked its plane whole: two keys or two of its state coordinates.
        self.kind = match (run.plane_x, run.plane_y) {
            (Some(PlaneAxis::State(_)), Some(PlaneAxis::State(_))) => MapKind::Basins,
            (Some(PlaneAxis::Key(_)), Some(PlaneAxis::Key(_))) => MapKind::Regime,
            _ => return,
        };
        let names = (
            run.plane_x.map_or("", PlaneAxis::name),
            run.plane_y.map_or("", PlaneAxis::name),
        );
        let axes = self.axes();
        let steps = (axes[0].steps, axes[1].steps);
        *axes = [
            AxisSettings::new(names.0, x_from, x_to, steps.0),
            AxisSettings::new(names.1, y_from, y_to, steps.1),
        ];
    }
}

/// Whether the next map computes λ, and its measured cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovPlan {
    /// λ in every cell.
    pub on: bool,
    /// Seconds the map takes without λ and with it, once measured.
    pub seconds: Option<(f64, f64)>,
}

impl LyapunovPlan {
    /// In a word or two, for the plane button: "λ on", "no λ", or "λ auto…" while the cost
    /// that decides is not known yet (what it is, is in the menu).
    fn brief(&self, when: LyapunovWhen) -> &'static str {
        match (when, self.seconds, self.on) {
            (LyapunovWhen::Auto, None, _) => "λ auto…",
            (_, _, true) => "λ on",
            (_, _, false) => "no λ",
        }
    }
}

/// A duration of seconds, rounded as an estimate is: "0.4 s", "17 s", "3 min", "5 h".
fn seconds_words(seconds: f64) -> String {
    if seconds < 1.0 {
        format!("{seconds:.1} s")
    } else if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.0} h", seconds / 3600.0)
    }
}

/// The map plot's id (one per window): its memory holds where it was drawn.
#[must_use]
pub fn plot_id() -> egui::Id {
    egui::Id::unique("map")
}

/// The picture as drawn: the texture and what it was made from.
struct Picture {
    texture: TextureHandle,
    /// (map revision, colouring) it shows.
    made_from: (u64, Colouring),
    legend: Legend,
}

/// The map panel.
pub struct MapPanel {
    /// What the next map computes.
    pub settings: MapSettings,
    picture: Option<Picture>,
    /// Why the last Compute was refused.
    error: Option<String>,
    /// The preset whose plane the settings last took.
    adopted: Option<String>,
    /// What a cell costs here, for the λ option.
    cost: Option<CostProbe>,
}

impl MapPanel {
    /// The panel, with `settings` for its next map.
    #[must_use]
    pub fn new(settings: MapSettings) -> Self {
        Self {
            settings,
            picture: None,
            error: None,
            adopted: None,
            cost: None,
        }
    }
}

impl Panel for MapPanel {
    fn id(&self) -> PanelId {
        PanelId::Map
    }

    fn plot_id(&self) -> egui::Id {
        plot_id()
    }

    /// The map in the panel's colouring, or the basins, over the panel's range.
    fn figure(&self, snap: &Snapshot<'_>, view: &FigureView) -> Option<geardyn_figure::Figure> {
        let map = snap.map;
        let (study, scenario) = (map.study.as_ref()?, map.scenario.as_ref()?);
        let description = "the window's map panel";
        let mut figure = match study {
            MapStudy::Regime(spec) => {
                let data = RegimeMap {
                    scenario,
                    grid: &spec.grid,
                    cells: &map.cells,
                    colouring: Some(self.settings.colouring),
                };
                let mut figure = regime_map(&data, view.page, description);
                if let Some(curves) = self.shown_curves(snap, study) {
                    figure.layers.extend(
                        map_curves::layers(curves, scenario, &spec.grid).unwrap_or_default(),
                    );
                }
                figure
            }
            MapStudy::Basins(spec) => {
                let data = BasinPicture {
                    scenario,
                    grid: &spec.grid,
                    labels: &map.labels,
                    attractors: &map.attractors,
                };
                basin_picture(&data, view.page, description)
            }
        };
        if let Some(x) = view.x {
            figure.x.range = x;
        }
        if let Some(y) = view.y {
            figure.y.range = y;
        }
        Some(view.shown(figure, "map"))
    }

    /// The cells done so far: `geardyn map`'s or `geardyn basins`' CSV.
    fn csv(&self, snap: &Snapshot<'_>) -> Vec<CsvFile> {
        let map = snap.map;
        let (Some(study), Some(scenario)) = (&map.study, &map.scenario) else {
            return Vec::new();
        };
        let mut bytes = Vec::new();
        let written = match study {
            MapStudy::Regime(spec) => Table::of(scenario, &spec.grid).write(&map.cells, &mut bytes),
            MapStudy::Basins(spec) => {
                maps::basins_csv(&spec.grid, &map.labels, &map.attractors, &mut bytes)
            }
        };
        if written.is_err() || bytes.is_empty() {
            return Vec::new();
        }
        vec![(String::new(), bytes)]
    }

    fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        if let Some(preset) = snap.preset.filter(|p| self.adopted.as_deref() != Some(*p)) {
            self.adopted = Some(preset.to_string());
            self.settings.adopt(snap.scenario);
        }
        let mut command = Command::Nothing;
        ui.horizontal_wrapped(|ui| command.keep(self.controls(ui, snap)));
        study_status(ui, &snap.map.state);
        if self.settings.kind == MapKind::Regime {
            study_status(ui, &snap.curves.state);
        }
        if let Some(error) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, error);
        }
        command.keep(self.plot(ui, snap));
        command
    }
}

/// The real-valued keys a regime map can vary, in declaration order.
fn real_keys() -> Vec<&'static str> {
    Key::all()
        .filter(|k| k.shape() == Shape::Real && k.control().is_some())
        .map(Key::name)
        .collect()
}

/// Shown value per stored value of an axis: a key's display factor (µm for metres, ζ for a
/// damping), 1 for a state coordinate; and the shown unit.
fn shown(name: &str, scenario: &Scenario) -> (f64, &'static str) {
    geardyn_figure::kinds::shown(name, scenario)
}

impl MapPanel {
    /// The measured cost of a cell of the next map, measuring it first where nothing
    /// measured fits; otherwise why there is none (under way, a bad plane, a failure).
    fn cost(&mut self, ctx: &egui::Context, scenario: &Scenario) -> Result<CellCost, String> {
        let (study, _) = self
            .settings
            .study(scenario, false)
            .map_err(|_| "The cost is not known: the plane is not valid.".to_string())?;
        let probe = match self.cost.take() {
            Some(probe) if probe.fits(scenario, &study) => probe,
            _ => {
                let ctx = ctx.clone();
                CostProbe::start(scenario, &study, move || ctx.request_repaint())
            }
        };
        let cost = match probe.cost() {
            None => Err("Measuring what a cell costs here…".to_string()),
            Some(Ok(cost)) => Ok(*cost),
            Some(Err(e)) => Err(format!("The cost is not known: {e}")),
        };
        self.cost = Some(probe);
        cost
    }

    fn controls(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let cost = self.cost(ui.ctx(), snap.scenario);
        let settings = &mut self.settings;
        choice_combo(
            ui,
            "map_kind",
            &mut settings.kind,
            "A plane of two parameters, or of two initial conditions",
        );
        if settings.kind == MapKind::Regime {
            choice_combo(
                ui,
                "map_colouring",
                &mut settings.colouring,
                "What the colours show",
            );
        }
        let plan = settings.lyapunov_plan(snap.scenario, cost.as_ref().ok());
        let [x, y] = settings.axes_ref();
        let title = format!(
            "plane: {} × {} · {}",
            x.name,
            y.name,
            plan.brief(settings.lyapunov_when)
        );
        ui.menu_button(title, |ui| {
            plane_controls(ui, settings, snap.scenario, (plan, cost.as_ref().err()));
        })
        .response
        .on_hover_text("The plane, its resolution and each cell's run (λ and what it costs)");
        let mut refused = None;
        let command = study_button(
            ui,
            &snap.map.state,
            StudyKind::Map,
            (
                "Compute map",
                "Compute the picture in the background, coarse to fine",
            ),
            || match settings.study(snap.scenario, plan.on) {
                Ok((study, lengths)) => Some(Command::ComputeMap { study, lengths }),
                Err(e) => {
                    refused = Some(e);
                    None
                }
            },
        );
        if command != Command::Nothing || refused.is_some() {
            self.error = refused;
        }
        if command == Command::Nothing && settings.kind == MapKind::Regime {
            return map_curves::controls(ui, &mut settings.show_curves, snap);
        }
        command
    }

    fn plot(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let map = snap.map;
        let (Some(study), Some(scenario)) = (&map.study, &map.scenario) else {
            ui.label("Press Compute map: each cell of the plane is a run; the picture fills in coarse to fine.");
            return Command::Nothing;
        };
        let grid = study.grid().clone();
        let colouring = self.settings.colouring;
        let picture = self.picture(ui.ctx(), map, &grid, colouring, scenario);
        let texture = picture.texture.id();
        let legend = picture.legend.clone();
        let (fx, ux) = shown(&grid.x.name, scenario);
        let (fy, uy) = shown(&grid.y.name, scenario);
        let legend_width = 170.0_f32.min(ui.available_width() * 0.3);
        let mut command = Command::Nothing;
        let curves = self.shown_curves(snap, study);
        let width = 1.5 * snap.line_scale;
        let height = ui.available_height();
        ui.horizontal(|ui| {
            let plot_width = ui.available_width() - legend_width - ui.spacing().item_spacing.x;
            let (dx, dy) = (grid.x.spacing().abs(), grid.y.spacing().abs());
            let x_range = (
                grid.x.from.min(grid.x.to) - dx / 2.0,
                grid.x.from.max(grid.x.to) + dx / 2.0,
            );
            let y_range = (
                grid.y.from.min(grid.y.to) - dy / 2.0,
                grid.y.from.max(grid.y.to) + dy / 2.0,
            );
            let uv = egui::Rect::from_min_max(
                egui::pos2(
                    if grid.x.to > grid.x.from { 0.0 } else { 1.0 },
                    if grid.y.to > grid.y.from { 0.0 } else { 1.0 },
                ),
                egui::pos2(
                    if grid.x.to > grid.x.from { 1.0 } else { 0.0 },
                    if grid.y.to > grid.y.from { 1.0 } else { 0.0 },
                ),
            );
            let label = |name: &str, unit: &str| {
                if unit.is_empty() {
                    name.to_string()
                } else {
                    format!("{name} [{unit}]")
                }
            };
            let response =
                crate::plot::labelled_plot("map", label(&grid.x.name, ux), label(&grid.y.name, uy))
                    .legend(crate::plot::legend())
                    .id(plot_id())
                    .width(plot_width.max(50.0))
                    .height(height.max(50.0))
                    .include_x(x_range.0 * fx)
                    .include_x(x_range.1 * fx)
                    .include_y(y_range.0 * fy)
                    .include_y(y_range.1 * fy)
                    .show(ui, |plot_ui| {
                        plot_ui.image(
                            PlotImage::new(
                                "",
                                texture,
                                PlotPoint::new(
                                    (x_range.0 + x_range.1) / 2.0 * fx,
                                    (y_range.0 + y_range.1) / 2.0 * fy,
                                ),
                                egui::vec2(
                                    ((x_range.1 - x_range.0) * fx) as f32,
                                    ((y_range.1 - y_range.0) * fy) as f32,
                                ),
                            )
                            .uv(uv),
                        );
                        let picked = curves
                            .and_then(|view| map_curves::draw(plot_ui, view, (fx, fy), width));
                        let cell = plot_ui
                            .pointer_coordinate()
                            .and_then(|p| cell_at(&grid, p.x / fx, p.y / fy));
                        (cell, plot_ui.response().clicked(), picked)
                    });
            let (hovered, clicked, picked) = response.inner;
            if let Some(pick) = picked {
                command = map_curves::start_from(snap.curves, pick);
                legend_ui(ui, &legend, legend_width);
                return;
            }
            if let Some(index) = hovered {
                let lines = describe(map, study, index, (fx, ux), (fy, uy));
                response.response.clone().on_hover_ui_at_pointer(|ui| {
                    for line in lines {
                        ui.label(line);
                    }
                    ui.weak("Click to run the live view from this cell");
                });
                if clicked {
                    command = start_from(study, scenario, index);
                }
            }
            legend_ui(ui, &legend, legend_width);
        });
        command
    }

    /// The curves to draw over `study`: when shown, over a regime map of the plane they
    /// were computed for.
    fn shown_curves<'a>(&self, snap: &Snapshot<'a>, study: &MapStudy) -> Option<&'a CurvesView> {
        let view = snap.curves;
        let planes = |a: &CurveSpec, b: &CurveSpec| a.x.0 == b.x.0 && a.y.0 == b.y.0;
        (self.settings.show_curves
            && view
                .spec
                .as_ref()
                .zip(map_curves::spec(study, snap.scenario).as_ref())
                .is_some_and(|(a, b)| planes(a, b)))
        .then_some(view)
    }

    /// The picture of `map`, repainted only when its cells or the colouring changed.
    fn picture(
        &mut self,
        ctx: &egui::Context,
        map: &MapView,
        grid: &Grid,
        colouring: Colouring,
        scenario: &Scenario,
    ) -> &Picture {
        let made_from = (map.revision, colouring);
        let paint = || {
            let (colours, legend) = match map.study {
                Some(MapStudy::Basins(_)) => maps::paint_basins(&map.labels, &map.attractors),
                _ => maps::paint(&map.cells, colouring, Table::of(scenario, grid).length_unit),
            };
            (fill_coarse_to_fine(grid, &colours), legend)
        };
        let picture = match self.picture.take() {
            Some(mut picture) => {
                if picture.made_from != made_from {
                    let (image, legend) = paint();
                    picture.texture.set(image, TextureOptions::NEAREST);
                    picture.made_from = made_from;
                    picture.legend = legend;
                }
                picture
            }
            None => {
                let (image, legend) = paint();
                Picture {
                    texture: ctx.load_texture("map", image, TextureOptions::NEAREST),
                    made_from,
                    legend,
                }
            }
        };
        self.picture.insert(picture)
    }
}

/// The image of the grid (row 0 at the bottom): each computed cell paints the block of cells
/// its level stands for until finer cells paint over it, so a partial map is already a
/// picture of the whole plane. Cells not reached by any computed one are transparent.
#[must_use]
pub fn fill_coarse_to_fine(grid: &Grid, colours: &[Option<Rgb>]) -> ColorImage {
    let (nx, ny) = (grid.x.steps, grid.y.steps);
    let top = grid.top_level();
    let mut by_level: Vec<Vec<usize>> = vec![Vec::new(); top as usize + 1];
    for (index, colour) in colours.iter().enumerate() {
        if colour.is_some() {
            by_level[grid.level(index, top) as usize].push(index);
        }
    }
    let mut pixels = vec![Color32::TRANSPARENT; nx * ny];
    for (level, cells) in by_level.iter().enumerate().rev() {
        let block = 1 << level;
        for &index in cells {
            let Some([r, g, b]) = colours[index] else {
                continue;
            };
            let (i, j) = grid.position(index);
            for jj in j..(j + block).min(ny) {
                let row = (ny - 1 - jj) * nx;
                for pixel in &mut pixels[row + i..row + (i + block).min(nx)] {
                    *pixel = Color32::from_rgb(r, g, b);
                }
            }
        }
    }
    ColorImage::new([nx, ny], pixels)
}

/// The cell under plot coordinates (in stored units), if inside the grid.
fn cell_at(grid: &Grid, x: f64, y: f64) -> Option<usize> {
    let index = |axis: &Axis, v: f64| {
        let k = ((v - axis.from) / axis.spacing()).round();
        (k >= 0.0 && k < axis.steps as f64).then_some(k as usize)
    };
    Some(index(&grid.y, y)? * grid.x.steps + index(&grid.x, x)?)
}

/// The tooltip of cell `index`.
fn describe(
    map: &MapView,
    study: &MapStudy,
    index: usize,
    (fx, ux): (f64, &str),
    (fy, uy): (f64, &str),
) -> Vec<String> {
    let grid = study.grid();
    let (x, y) = grid.values(index);
    let mut lines = vec![format!(
        "{} = {} {ux}, {} = {} {uy}",
        grid.x.name,
        short_number(x * fx),
        grid.y.name,
        short_number(y * fy)
    )];
    match study {
        MapStudy::Regime(_) => match map.cells.get(index).copied().flatten() {
            None => lines.push("not computed yet".into()),
            Some(cell) => {
                lines.push(cell.classification.label());
                if let (Some((lambda, error)), Some(s)) = (cell.lyapunov, &map.scenario) {
                    // The same words as the status strip and `geardyn run`.
                    let coefficients = geardyn::model::Coefficients::new(&s.params);
                    let steps =
                        geardyn::simulation::strobe_steps(&coefficients, &s.run, s.run.strobe);
                    lines.push(geardyn::export::lyapunov_words(
                        lambda,
                        error,
                        (steps / u64::from(s.run.steps_per_period)) as u32,
                        geardyn::export::floating_mesh(cell.contact.iter().copied()),
                    ));
                }
                for (mesh, regime) in cell.contact.iter().enumerate() {
                    if let Some(regime) = regime {
                        lines.push(format!("mesh {}: {}", mesh + 1, regime.label()));
                    }
                }
                lines.push(format!(
                    "DTE RMS {:.4}, peak-to-peak {:.4}",
                    cell.dte_rms, cell.dte_peak_to_peak
                ));
            }
        },
        MapStudy::Basins(_) => lines.push(match map.labels.get(index).copied().flatten() {
            None => "not computed yet".into(),
            Some(Label::Attractor(id)) => map.attractors.get(id - 1).map_or_else(
                || format!("attractor {id}"),
                |a| format!("attractor {id}: {}", a.classification.label()),
            ),
            Some(label) => label.word(),
        }),
    }
    lines
}

/// The command a click on cell `index` gives: the live run from that cell (its parameters
/// from the equilibrium, or its initial condition).
fn start_from(study: &MapStudy, scenario: &Scenario, index: usize) -> Command {
    match study {
        MapStudy::Regime(spec) => {
            let (x, y) = spec.grid.values(index);
            let changes = vec![(spec.x, Value::Real(x)), (spec.y, Value::Real(y))];
            match scenario.with(&changes) {
                Ok(cell) => Command::StartFromOrbit {
                    label: "Map cell",
                    state: build(&Coefficients::new(&cell.params)).equilibrium(),
                    changes,
                },
                Err(e) => Command::Refuse(format!("Map cell: {e}")),
            }
        }
        MapStudy::Basins(spec) => {
            let equilibrium = build(&Coefficients::new(&scenario.params)).equilibrium();
            Command::StartFromOrbit {
                label: "Basin cell",
                changes: Vec::new(),
                state: spec.initial_state(&equilibrium, index),
            }
        }
    }
}

/// The plane's axes and each cell's stage lengths (in the settings menu), with λ's option
/// and its measured cost beside it.
fn plane_controls(
    ui: &mut Ui,
    settings: &mut MapSettings,
    scenario: &Scenario,
    (plan, unknown): (LyapunovPlan, Option<&String>),
) {
    let names: Vec<String> = match settings.kind {
        MapKind::Regime => real_keys().into_iter().map(String::from).collect(),
        MapKind::Basins => maps::state_names(scenario),
    };
    for (axis, (salt, word)) in settings
        .axes()
        .iter_mut()
        .zip([("map_x", "x"), ("map_y", "y")])
    {
        ui.horizontal(|ui| axis_controls(ui, axis, &names, (salt, word), scenario));
    }
    ui.horizontal(|ui| {
        let label = ui.label("transient");
        ui.add(egui::DragValue::new(&mut settings.transient).range(0..=100_000))
            .labelled_by(label.id)
            .on_hover_text("Most mesh periods discarded at each cell");
        let label = ui.label("record");
        ui.add(egui::DragValue::new(&mut settings.record).range(1..=100_000))
            .labelled_by(label.id)
            .on_hover_text("Mesh periods recorded at each cell");
    });
    ui.horizontal(|ui| {
        choice_combo(
            ui,
            "map_lyapunov",
            &mut settings.lyapunov_when,
            "Each cell's Lyapunov exponent tells chaos from quasi-periodic motion where the cell is not periodic; without it such a cell is only \"aperiodic\"",
        );
        let label = ui.label("λ periods");
        ui.add(egui::DragValue::new(&mut settings.lyapunov_periods).range(1..=100_000))
            .labelled_by(label.id)
            .on_hover_text("Mesh periods of the Lyapunov stretch per cell, when it computes λ");
    });
    ui.label(cost_words(plan, unknown, settings.lyapunov_when));
    if settings.kind == MapKind::Regime {
        let mut walk = settings.start == Start::Continuation;
        if ui
            .checkbox(&mut walk, "walk rows")
            .on_hover_text("Each cell of a row starts from its left neighbour's end state, as an up sweep (shows hysteresis); off: each from the equilibrium")
            .changed()
        {
            settings.start = if walk { Start::Continuation } else { Start::Equilibrium };
        }
    }
}

/// What the next map costs, in words: "This plane: ≈ 2 s without λ, ≈ 17 s with it
/// (measured here): λ on, under 60 s"; or why it is not known.
fn cost_words(plan: LyapunovPlan, unknown: Option<&String>, when: LyapunovWhen) -> String {
    let Some((without, with)) = plan.seconds else {
        return unknown.cloned().unwrap_or_default();
    };
    let cost = format!(
        "This plane: ≈ {} without λ, ≈ {} with it (measured here)",
        seconds_words(without),
        seconds_words(with)
    );
    let limit = seconds_words(AUTO_LYAPUNOV_SECONDS);
    match (when, plan.on) {
        (LyapunovWhen::Auto, true) => format!("{cost}: λ on, under {limit}"),
        (LyapunovWhen::Auto, false) => format!("{cost}: λ off, over {limit}"),
        _ => cost,
    }
}

/// The controls of one axis: what varies, from, to, values.
fn axis_controls(
    ui: &mut Ui,
    axis: &mut AxisSettings,
    names: &[String],
    (salt, word): (&str, &str),
    scenario: &Scenario,
) {
    egui::ComboBox::from_id_salt(salt)
        .selected_text(format!("{word}: {}", axis.name))
        .show_ui(ui, |ui| {
            for name in names {
                ui.selectable_value(&mut axis.name, name.clone(), name);
            }
        })
        .response
        .on_hover_text(format!("What varies along {word}"));
    let (factor, unit) = shown(&axis.name, scenario);
    let speed = ((axis.to - axis.from).abs() * factor).max(1e-9) / 100.0;
    for (end, value) in [("from", &mut axis.from), ("to", &mut axis.to)] {
        let mut shown_value = *value * factor;
        let label = ui.label(end);
        if ui
            .add(
                egui::DragValue::new(&mut shown_value)
                    .speed(speed)
                    .suffix(format!(" {unit}")),
            )
            .labelled_by(label.id)
            .changed()
        {
            *value = shown_value / factor;
        }
    }
    let label = ui.label("values");
    ui.add(egui::DragValue::new(&mut axis.steps).range(2..=MAX_STEPS))
        .labelled_by(label.id);
}

/// The legend beside the plot: swatches and names, or a colour bar with its ends.
fn legend_ui(ui: &mut Ui, legend: &Legend, width: f32) {
    ui.vertical(|ui| {
        ui.set_width(width);
        let swatch = egui::vec2(14.0, 14.0);
        match legend {
            Legend::Categories(entries) => {
                for (name, [r, g, b]) in entries {
                    ui.horizontal(|ui| {
                        let (rect, _) = ui.allocate_exact_size(swatch, egui::Sense::hover());
                        ui.painter()
                            .rect_filled(rect, 2.0, Color32::from_rgb(*r, *g, *b));
                        ui.label(name);
                    });
                }
            }
            Legend::Scale {
                label,
                min,
                max,
                gradient,
            } => {
                ui.label(label);
                ui.label(short_number(*max));
                let height = (ui.available_height() - 40.0).clamp(40.0, 240.0);
                let (rect, _) = ui
                    .allocate_exact_size(egui::vec2(swatch.x * 1.5, height), egui::Sense::hover());
                let steps = 48;
                for k in 0..steps {
                    let t = 1.0 - (k as f64 + 0.5) / f64::from(steps);
                    let [r, g, b] = gradient.eval_continuous(t).into_array();
                    let top = rect.top() + rect.height() * k as f32 / steps as f32;
                    let band = egui::Rect::from_min_max(
                        egui::pos2(rect.left(), top),
                        egui::pos2(rect.right(), top + rect.height() / steps as f32 + 0.5),
                    );
                    ui.painter()
                        .rect_filled(band, 0.0, Color32::from_rgb(r, g, b));
                }
                ui.label(short_number(*min));
            }
        }
    });
}
