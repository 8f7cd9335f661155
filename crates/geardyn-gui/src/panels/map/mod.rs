//! The map panel: a regime map (a plane of two scenario keys, each cell a run, coloured by
//! period, λ, contact regime or DTE) or the basins of attraction (a plane of initial
//! conditions, each cell coloured by the attractor it settles on), computed in the background
//! coarse to fine: the picture fills in as it computes, a not-yet-computed cell shows its
//! nearest coarser one. Hovering a cell shows its values; a click starts the live run there.

mod legend;
mod picture;
mod settings;

use egui::{TextureHandle, TextureOptions, Ui};
use egui_plot::{PlotImage, PlotPoint};

use crate::command::{Command, Commands};
use crate::views::{Snapshot, StudyView};
use crate::widgets::choice_combo;
use crate::worker::Slot;
use crate::worker::cost::CostProbe;
use geardyn::maps::CellCost;
use geardyn::scenario::Scenario;
use geardyn_figure::kinds::{BasinPicture, RegimeMap, basin_picture, regime_map};
use geardyn_figure::{Colouring, Legend};

use super::bifurcation::{study_button, study_status};
use super::{FigureView, Panel, PanelId, RunTable, map_curves};
use legend::{LegendLayout, legend_ui};
pub use picture::{Shown, fill_coarse_to_fine};
use picture::{cell_at, describe, start_from};
pub use settings::{
    AUTO_LYAPUNOV_SECONDS, LyapunovPlan, LyapunovWhen, MAX_STEPS, MapKind, MapSettings,
};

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
        let shown = Shown::of(snap.map)?;
        let description = "the window's map panel";
        let mut figure = match shown {
            Shown::Regime(plan, cells) => {
                let data = RegimeMap {
                    scenario: &plan.base,
                    grid: &plan.spec.grid,
                    cells,
                    colouring: Some(self.settings.colouring),
                };
                let mut figure = regime_map(&data, view.page, description);
                if let Some(curves) = self.shown_curves(snap, shown) {
                    figure
                        .layers
                        .extend(map_curves::layers(curves, &plan.spec.grid).unwrap_or_default());
                }
                figure
            }
            Shown::Basins(plan, basins) => {
                let data = BasinPicture {
                    scenario: &plan.base,
                    grid: &plan.spec.grid,
                    labels: &basins.labels,
                    attractors: &basins.attractors,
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

    /// The cells done so far: `geardyn map`'s or `geardyn basins`' table.
    fn tables(&self, snap: &Snapshot<'_>) -> Vec<RunTable> {
        snap.map
            .outcome
            .as_ref()
            .filter(|o| o.grid().is_some())
            .map(|outcome| vec![(String::new(), outcome.table())])
            .unwrap_or_default()
    }

    fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Commands {
        if let Some(preset) = snap.preset.filter(|p| self.adopted.as_deref() != Some(*p)) {
            self.adopted = Some(preset.to_string());
            self.settings.adopt(snap.scenario);
        }
        let mut commands = Commands::default();
        ui.horizontal_wrapped(|ui| commands.append(self.controls(ui, snap)));
        study_status(ui, &snap.map.state);
        if self.settings.kind == MapKind::Regime {
            study_status(ui, &snap.curves.state);
        }
        if let Some(error) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, error);
        }
        commands.push(self.plot(ui, snap));
        commands
    }
}

impl MapPanel {
    /// The measured cost of a cell of the next map, measuring it first where nothing
    /// measured fits; otherwise why there is none (under way, a bad plane, a failure).
    fn cost(&mut self, ctx: &egui::Context, scenario: &Scenario) -> Result<CellCost, String> {
        let picture = self
            .settings
            .picture(scenario)
            .map_err(|_| "The cost is not known: the plane is not valid.".to_string())?;
        let probe = match self.cost.take() {
            Some(probe) if probe.fits(&picture) => probe,
            _ => {
                let ctx = ctx.clone();
                CostProbe::start(&picture, move || ctx.request_repaint())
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

    fn controls(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Commands {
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
        let (x, y) = settings.axis_names();
        let title = format!("plane: {x} × {y} · {}", plan.brief(settings.lyapunov_when));
        ui.menu_button(title, |ui| {
            settings::plane_controls(ui, settings, snap.scenario, (plan, cost.as_ref().err()));
        })
        .response
        .on_hover_text("The plane, its resolution and each cell's run (λ and what it costs)");
        let mut commands = Commands::default();
        commands.push(study_button(
            ui,
            &snap.map.state,
            Slot::Map,
            (
                "Compute map",
                "Compute the picture in the background, coarse to fine",
            ),
            || Some(Command::Compute(settings.request(plan.on))),
        ));
        if settings.kind == MapKind::Regime {
            commands.push(map_curves::controls(ui, &mut settings.show_curves, snap));
        }
        commands
    }

    fn plot(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Some(shown) = Shown::of(snap.map) else {
            ui.label("Press Compute map: each cell of the plane is a run; the picture fills in coarse to fine.");
            return Command::Nothing;
        };
        let (grid, scenario) = (shown.grid().clone(), shown.scenario());
        if let Shown::Basins(plan, basins) = shown
            && let Some(entropy) =
                geardyn::maps::basin_entropy(&grid, &basins.labels, plan.entropy_box)
        {
            ui.label(entropy.words()).on_hover_text(
                "How uncertain the final state is (Daza et al. 2016): the mean Gibbs entropy of \
                 the attractors' shares in boxes of cells, over all boxes (S_b) and over those a \
                 boundary runs through (S_bb); S_bb > ln 2 means a fractal boundary",
            );
        }
        let colouring = self.settings.colouring;
        let picture = self.picture(ui.ctx(), (shown, snap.map.revision), colouring);
        let texture = picture.texture.id();
        let legend = picture.legend.clone();
        let (fx, ux) = geardyn_figure::kinds::shown(grid.x.name.name(), scenario);
        let (fy, uy) = geardyn_figure::kinds::shown(grid.y.name.name(), scenario);
        let mut command = Command::Nothing;
        let curves = self.shown_curves(snap, shown);
        let width = 1.5 * snap.line_scale;
        let height = ui.available_height();
        let layout = LegendLayout::of(ui, &legend, height, ui.available_width());
        ui.horizontal(|ui| {
            let plot_width = ui.available_width() - layout.width - ui.spacing().item_spacing.x;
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
            let response = crate::plot::labelled_plot(
                "map",
                label(grid.x.name.name(), ux),
                label(grid.y.name.name(), uy),
            )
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
                let picked =
                    curves.and_then(|view| map_curves::draw(plot_ui, view, (fx, fy), width));
                let cell = plot_ui
                    .pointer_coordinate()
                    .and_then(|p| cell_at(&grid, p.x / fx, p.y / fy));
                (cell, plot_ui.response().clicked(), picked)
            });
            let (hovered, clicked, picked) = response.inner;
            if let Some(pick) = picked {
                command = map_curves::start_from(snap.curves, pick);
                legend_ui(ui, &legend, &layout);
                return;
            }
            if let Some(index) = hovered {
                let lines = describe(shown, index, (fx, ux), (fy, uy));
                response.response.clone().on_hover_ui_at_pointer(|ui| {
                    for line in lines {
                        ui.label(line);
                    }
                    ui.weak("Click to run the live view from this cell");
                });
                if clicked {
                    command = start_from(shown, index);
                }
            }
            legend_ui(ui, &legend, &layout);
        });
        command
    }

    /// The curves to draw over `shown`: when shown, over a regime map of the plane they
    /// were computed for.
    fn shown_curves<'a>(&self, snap: &Snapshot<'a>, shown: Shown<'_>) -> Option<&'a StudyView> {
        let (Shown::Regime(map, _), Some((curves, _))) = (shown, snap.curves.curve_study()) else {
            return None;
        };
        let same = curves.spec.x.0 == map.spec.x && curves.spec.y.0 == map.spec.y;
        (self.settings.show_curves && same).then_some(snap.curves)
    }

    /// The picture of `shown` at `revision`, repainted only when its cells or the colouring
    /// changed.
    fn picture(
        &mut self,
        ctx: &egui::Context,
        (shown, revision): (Shown<'_>, u64),
        colouring: Colouring,
    ) -> &Picture {
        let made_from = (revision, colouring);
        let paint = || {
            let (colours, legend) = match shown {
                Shown::Basins(_, basins) => {
                    geardyn_figure::paint_basins(&basins.labels, &basins.attractors)
                }
                Shown::Regime(plan, cells) => {
                    geardyn_figure::paint(cells, colouring, plan.table.length_unit)
                }
            };
            (fill_coarse_to_fine(shown.grid(), &colours), legend)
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
