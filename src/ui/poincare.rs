//! Poincaré map: the state at each strobe (mesh or common period), on the phase-portrait axes.

use egui::Ui;
use egui_plot::{PlotPoint, PlotPoints, Points};

use crate::analysis::decimate::one_per_pixel;

use super::shared::{
    Command, PanelId, PhaseAxes, Snapshot, data_per_pixel, panel_header, run_color,
};

/// Most strobe points drawn per run (the newest).
pub const MAX_POINCARE_POINTS: usize = 20_000;

/// The Poincaré panel.
#[derive(Default)]
pub struct Poincare {
    points: Vec<Vec<PlotPoint>>,
    /// Strobe points shown last frame (before thinning to one marker per pixel).
    pub drawn: usize,
    /// Data units per pixel along x and y, from the last frame's plot transform.
    cell: [f64; 2],
}

impl Poincare {
    /// Draws the panel.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Self {
            points,
            drawn,
            cell,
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
            let strobes = run.strobes.as_slice();
            let start = strobes.len().saturating_sub(MAX_POINCARE_POINTS);
            let cloud: Vec<[f64; 2]> = strobes[start..]
                .iter()
                .map(|(_, _, row)| [row[xi] * x_factor, row[yi] * y_factor])
                .collect();
            *drawn += cloud.len();
            points.push(
                one_per_pixel(&cloud, *cell)
                    .into_iter()
                    .map(|[x, y]| PlotPoint::new(x, y))
                    .collect(),
            );
        }
        let strobe = match snap.scenario.run.strobe {
            crate::analysis::Strobe::Mesh => "mesh period",
            crate::analysis::Strobe::Common => "common period",
        };
        ui.label(format!("{} strobes · every {strobe}", *drawn));
        let radius = 1.5 * snap.line_scale;
        let points = &*points;
        axes.plot("poincare").show(ui, |plot_ui| {
            *cell = data_per_pixel(plot_ui.transform());
            for (k, (series, run)) in points.iter().zip(snap.runs).enumerate() {
                plot_ui.points(
                    Points::new(run.info.label.clone(), PlotPoints::Borrowed(series))
                        .color(run_color(k))
                        .radius(radius),
                );
            }
        });
        command
    }
}
