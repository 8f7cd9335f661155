//! Poincaré map: the state at each strobe (mesh or common period), on the phase-portrait axes.

use egui::Ui;
use egui_plot::{Legend, Plot, PlotPoint, PlotPoints, Points};

use super::shared::{
    Command, PanelId, Snapshot, axis_label, panel_header, phase_pair, run_color, value_unit,
};

/// Most strobe points drawn per run (the newest).
pub const MAX_POINCARE_POINTS: usize = 20_000;

/// The Poincaré panel.
#[derive(Default)]
pub struct Poincare {
    points: Vec<Vec<PlotPoint>>,
    /// Points drawn last frame.
    pub drawn: usize,
}

impl Poincare {
    /// Draws the panel.
    pub fn ui(&mut self, ui: &mut Ui, snap: &Snapshot<'_>) -> Command {
        let Self { points, drawn } = self;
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
            points.push(
                strobes[start..]
                    .iter()
                    .map(|(_, _, row)| PlotPoint::new(row[xi] * x_factor, row[yi] * y_factor))
                    .collect(),
            );
        }
        *drawn = points.iter().map(Vec::len).sum();
        let strobe = match snap.scenario.run.strobe {
            crate::analysis::Strobe::Mesh => "mesh period",
            crate::analysis::Strobe::Common => "common period",
        };
        ui.label(format!("{} strobes · every {strobe}", *drawn));
        let radius = 1.5 * snap.line_scale;
        let points = &*points;
        Plot::new("poincare")
            .y_axis_min_width(44.0)
            .x_grid_spacer(super::shared::grid_1_2_5)
            .y_grid_spacer(super::shared::grid_1_2_5)
            .x_axis_formatter(super::shared::tick_label)
            .y_axis_formatter(super::shared::tick_label)
            .legend(Legend::default())
            .x_axis_label(axis_label(&x_key, x_unit))
            .y_axis_label(axis_label(&y_key, y_unit))
            .link_axis(egui::Id::unique("phase_poincare"), [true, true])
            .show(ui, |plot_ui| {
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
