//! The map panel's legend beside its plot: the categories' swatches and names in as many
//! columns as the plot's height needs (scrolled only where those would crowd the plot), or a
//! colour bar with its ends.

use egui::{Color32, Ui};

use geardyn::schema::short_number;
use geardyn_figure::{Legend, Rgb};

/// Side of a category's swatch, points.
const SWATCH: f32 = 14.0;

/// Space between a swatch and its name, points.
const NAME_GAP: f32 = 4.0;

/// The most of the panel's width the legend takes.
const WIDEST: f32 = 0.5;

/// The narrowest column the legend cuts its names short to, points: narrower, it scrolls.
const NARROWEST: f32 = 72.0;

/// Space between a column's entries, points (tighter than a ui's rows: a legend of a dozen
/// categories fits the map panel's height at 1280 × 820 in two columns).
const ROW_GAP: f32 = 2.0;

/// Width of a colour bar's legend, points (at most 30 % of the panel).
const SCALE_WIDTH: f32 = 170.0;

/// Where the legend's entries go.
pub(super) struct LegendLayout {
    /// Entries a column.
    rows: usize,
    /// Width of a column, points.
    column: f32,
    /// Width of the legend, points.
    pub width: f32,
    /// Its height (the plot's), points.
    height: f32,
}

impl LegendLayout {
    /// The layout of `legend` beside a plot `height` points tall in a panel `panel_width`
    /// points wide: the fewest columns whose entries fit the height, each as wide as the widest
    /// name, or the share of [`WIDEST`] of the panel they have (names cut short, whole on
    /// hover); where that share would make columns narrower than [`NARROWEST`], as many of
    /// those as it holds, scrolled.
    pub(super) fn of(ui: &Ui, legend: &Legend, height: f32, panel_width: f32) -> Self {
        let Legend::Categories(entries) = legend else {
            let width = SCALE_WIDTH.min(panel_width * 0.3);
            return Self {
                rows: usize::MAX,
                column: width,
                width,
                height,
            };
        };
        let gap = ui.spacing().item_spacing.x;
        let font = egui::TextStyle::Body.resolve(ui.style());
        let painter = ui.painter();
        let text = |t: &str| {
            painter
                .layout_no_wrap(t.into(), font.clone(), Color32::WHITE)
                .size()
        };
        // A horizontal row is at least the interaction height tall.
        let row = text("Mg").y.max(SWATCH).max(ui.spacing().interact_size.y) + ROW_GAP;
        let name = entries.iter().map(|(n, _)| text(n).x).fold(0.0, f32::max);
        let natural = SWATCH + NAME_GAP + name + 1.0;
        let widest = WIDEST * panel_width;
        let fit = ((height + ROW_GAP) / row).floor().max(1.0) as usize;
        let share = |columns: usize| (widest + gap) / columns as f32 - gap;
        let mut columns = entries.len().div_ceil(fit).max(1);
        let mut scroll_bar = 0.0;
        if columns > 1 && share(columns) < NARROWEST.min(natural) {
            let scroll = egui::style::ScrollStyle::solid().allocated_width();
            scroll_bar = scroll;
            columns = (((widest - scroll + gap) / (NARROWEST.min(natural) + gap)).floor() as usize)
                .max(1);
        }
        let column = natural.min(share(columns) - scroll_bar / columns as f32);
        Self {
            rows: entries.len().div_ceil(columns).max(1),
            column,
            width: columns as f32 * (column + gap) - gap + scroll_bar,
            height,
        }
    }
}

/// The legend as `layout` places it.
pub(super) fn legend_ui(ui: &mut Ui, legend: &Legend, layout: &LegendLayout) {
    match legend {
        Legend::Categories(entries) => {
            ui.scope(|ui| {
                // A bar in view where the entries scroll, not one shown on hover only.
                ui.spacing_mut().scroll = egui::style::ScrollStyle::solid();
                egui::ScrollArea::vertical()
                    .id_salt("map-legend")
                    .max_height(layout.height)
                    .show(ui, |ui| {
                        ui.horizontal_top(|ui| {
                            for column in entries.chunks(layout.rows) {
                                ui.vertical(|ui| {
                                    ui.set_width(layout.column);
                                    ui.spacing_mut().item_spacing.y = ROW_GAP;
                                    for (name, rgb) in column {
                                        category(ui, name, *rgb);
                                    }
                                });
                            }
                        });
                    });
            });
        }
        Legend::Scale {
            label,
            min,
            max,
            gradient,
        } => {
            ui.vertical(|ui| {
                ui.set_width(layout.width);
                ui.label(label);
                ui.label(short_number(*max));
                let height = (ui.available_height() - 40.0).clamp(40.0, 240.0);
                let (rect, _) =
                    ui.allocate_exact_size(egui::vec2(SWATCH * 1.5, height), egui::Sense::hover());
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
            });
        }
    }
}

/// A category's swatch and its name, on one row (a name too long cut short, whole on hover).
fn category(ui: &mut Ui, name: &str, [r, g, b]: Rgb) {
    ui.horizontal(|ui| {
        ui.spacing_mut().item_spacing.x = NAME_GAP;
        let (rect, _) = ui.allocate_exact_size(egui::vec2(SWATCH, SWATCH), egui::Sense::hover());
        ui.painter()
            .rect_filled(rect, 2.0, Color32::from_rgb(r, g, b));
        ui.add(egui::Label::new(name).truncate());
    });
}
