//! Poincaré map: the state at each strobe (mesh or common period), on the phase-portrait axes.

use egui::Ui;
use egui_plot::PlotPoint;

use super::raster::{RasterTextures, Style};
use super::shared::{Command, PanelId, PhaseAxes, Snapshot, panel_header, per_run};

/// The Poincaré panel: every kept strobe sample (up to the history's strobe cap), painted as one
/// image per run (see [`super::raster`]).
#[derive(Default)]
pub struct Poincare {
    points: Vec<Vec<PlotPoint>>,
    /// Strobe points shown last frame.
    pub drawn: usize,
    textures: RasterTextures,
}

impl Poincare {
    /// Draws the panel.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Self {
            points,
            drawn,
            textures,
        } = self;
        let command = panel_header(ui, "Poincaré map", PanelId::Poincare);
        let Some(axes) = PhaseAxes::of(snap) else {
            return command;
        };
        let [x_factor, y_factor] = axes.factors;
        points.clear();
        *drawn = 0;
        for run in snap.runs {
            let Some((xi, yi)) = axes.indices(run) else {
                points.push(Vec::new());
                continue;
            };
            let cloud: Vec<PlotPoint> = run
                .strobes
                .as_slice()
                .iter()
                .map(|(_, _, row)| PlotPoint::new(row[xi] * x_factor, row[yi] * y_factor))
                .collect();
            *drawn += cloud.len();
            points.push(cloud);
        }
        let strobe = match snap.scenario.run.strobe {
            crate::analysis::Strobe::Mesh => "mesh period",
            crate::analysis::Strobe::Common => "common period",
        };
        ui.label(format!("{} strobes · every {strobe}", *drawn));
        let radius = 1.5 * snap.line_scale;
        let points = &*points;
        axes.plot("poincare").show(ui, |plot_ui| {
            let series = per_run(points, snap.runs)
                .map(|(name, color, series)| (name, color, series.as_slice()));
            textures.show(plot_ui, series, Style::Markers(radius));
        });
        command
    }
}
