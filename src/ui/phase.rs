//! Phase portrait: the observable against its rate over the newest mesh periods.

use egui::Ui;
use egui_plot::PlotPoint;

use crate::analysis::decimate::simplify_polyline;

use super::raster::{RasterTextures, Style};
use super::shared::{Command, PanelId, PhaseAxes, Snapshot, data_per_pixel, panel_header, per_run};

/// Most points of one phase-portrait line (older samples are strided).
pub const MAX_PHASE_POINTS: usize = 20_000;

/// The phase-portrait panel.
pub struct Phase {
    /// Mesh periods shown.
    pub periods: f64,
    lines: Vec<Vec<PlotPoint>>,
    /// Data units per pixel along x and y, from the last frame's plot transform.
    cell: [f64; 2],
    textures: RasterTextures,
}

impl Default for Phase {
    fn default() -> Self {
        Self {
            periods: 64.0,
            lines: Vec::new(),
            cell: [0.0; 2],
            textures: RasterTextures::default(),
        }
    }
}

impl Phase {
    /// Draws the panel.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Self {
            periods,
            lines,
            cell,
            textures,
        } = self;
        let command = panel_header(ui, "Phase portrait", PanelId::Phase);
        ui.add(
            egui::Slider::new(periods, 1.0..=1024.0)
                .logarithmic(true)
                .text("periods"),
        )
        .on_hover_text("How many of the newest mesh periods the portrait shows");
        let Some(axes) = PhaseAxes::of(snap) else {
            ui.label("no phase pair for this observable");
            return command;
        };
        let [x_factor, y_factor] = axes.factors;
        lines.clear();
        for run in snap.runs {
            let Some((xi, yi)) = axes.indices(run) else {
                lines.push(Vec::new());
                continue;
            };
            let per_period = f64::from(run.info.scenario.run.steps_per_period);
            let wanted = (*periods * per_period) as usize;
            let (x, y) = (run.column(xi), run.column(yi));
            let start = x.len().saturating_sub(wanted);
            let stride = ((x.len() - start) / MAX_PHASE_POINTS).max(1);
            let curve: Vec<[f64; 2]> = (start..x.len())
                .step_by(stride)
                .map(|k| [x[k] * x_factor, y[k] * y_factor])
                .collect();
            lines.push(
                simplify_polyline(&curve, *cell, 0.5)
                    .into_iter()
                    .map(|[a, b]| PlotPoint::new(a, b))
                    .collect(),
            );
        }
        let width = 1.0 * snap.line_scale;
        let lines = &*lines;
        axes.plot("phase").show(ui, |plot_ui| {
            *cell = data_per_pixel(plot_ui.transform());
            let series =
                per_run(lines, snap.runs).map(|(name, color, line)| (name, color, line.as_slice()));
            textures.show(plot_ui, series, Style::Line(width));
        });
        command
    }
}
