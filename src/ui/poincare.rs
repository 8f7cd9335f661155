//! Poincaré map: the state at each strobe (mesh or common period), on the phase-portrait axes.

use egui::Ui;
use egui_plot::{PlotPoint, PlotPoints, Points};

use crate::analysis::decimate::one_per_pixel;

use super::shared::{
    Command, PanelId, Snapshot, axis_label, data_per_pixel, panel_header, phase_pair, run_color,
    value_unit,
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
        let Some(first) = snap.runs.first() else {
            return command;
        };
        let key = &snap.scenario.run.observable;
        let scales = first.info.scales();
        let Some((x_index, y_index)) = phase_pair(first, key) else {
            return command;
        };
        let observables = &first.info.observables;
        let (x_factor, x_unit) = value_unit(&scales, observables[x_index].quantity, snap.units);
        let (y_factor, y_unit) = value_unit(&scales, observables[y_index].quantity, snap.units);
        let x_key = observables[x_index].key.clone();
        let y_key = observables[y_index].key.clone();
        points.clear();
        *drawn = 0;
        for run in snap.runs {
            let (Some(xi), Some(yi)) = (
                run.info.observable_index(&x_key),
                run.info.observable_index(&y_key),
            ) else {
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
        super::shared::labelled_plot(
            "poincare",
            axis_label(&x_key, x_unit),
            axis_label(&y_key, y_unit),
        )
        .link_axis(egui::Id::unique("phase_poincare"), [true, true])
        .show(ui, |plot_ui| {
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
