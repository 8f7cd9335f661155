//! Where the plot goes on the page: the room the title, notes, tick labels, axis labels and
//! key take, and how close the axes' marks may be for their labels to fit.

use crate::fonts;
use crate::model::{Axis, Figure, Key};
use crate::ticks::{self, Mark};

use super::page::{Rect, shown_range};

/// A tick label of a log axis: the power of ten ("10^-3" as "1e-3").
fn log_label(mark: Mark) -> String {
    let power = mark.value.round() as i32;
    match power {
        0 => "1".into(),
        1 => "10".into(),
        _ => format!("1e{power}"),
    }
}

/// An axis's marks and their labels over its shown range, the marks no closer than `lines`
/// shown units (a log axis: whole decades only).
pub(super) fn axis_ticks(axis: &Axis, lines: f64) -> Vec<(Mark, String)> {
    let (low, high) = shown_range(axis);
    let lines = if axis.log { lines.max(1.0) } else { lines };
    ticks::nested(low, high, lines, lines * 0.75)
        .into_iter()
        .map(|m| {
            let label = if axis.log {
                log_label(m)
            } else {
                ticks::label(m, low, high)
            };
            (m, label)
        })
        .collect()
}

/// Height of the title and notes above the plot.
fn header_height(figure: &Figure) -> f64 {
    let f = figure.page.font_pt;
    let title = if figure.title.is_empty() {
        0.0
    } else {
        1.35 * f
    };
    title + figure.notes.len() as f64 * 1.15 * f * NOTE_SCALE
}

/// Notes are this much smaller than the body text.
pub(super) const NOTE_SCALE: f64 = 0.85;

/// Width of the key beside the plot (0 for none).
fn key_width(figure: &Figure) -> f64 {
    let f = figure.page.font_pt;
    match &figure.key {
        Key::None => 0.0,
        Key::Categories(entries) => {
            let names = entries
                .iter()
                .map(|(name, _)| fonts::width(name, f))
                .fold(0.0, f64::max);
            f + 0.4 * f + names + 0.8 * f
        }
        Key::Scale { min, max, .. } => {
            let labels = [*min, *max]
                .iter()
                .map(|v| fonts::width(&scale_label(*v), f))
                .fold(0.0, f64::max);
            // The bar, its labels, the rotated key label.
            1.0 * f + 0.4 * f + labels + 0.6 * f + 1.2 * f + 0.4 * f
        }
    }
}

/// A colour-scale end as written: three significant digits.
pub(super) fn scale_label(value: f64) -> String {
    let magnitude = if value == 0.0 || !value.is_finite() {
        0
    } else {
        value.abs().log10().floor() as i32
    };
    if !(-3..5).contains(&magnitude) {
        format!("{value:.2e}")
    } else {
        let decimals = (2 - magnitude).clamp(0, 6) as usize;
        format!("{value:.decimals$}")
    }
}

/// Where the plot goes: the page less the title, `above` pt (the legend's strip), the axes'
/// labels and the key, the y tick labels measured for the ticks that plot gets.
pub(super) fn layout(figure: &Figure, width: f64, height: f64, above: f64) -> Rect {
    let f = figure.page.font_pt;
    let pad = 0.5 * f;
    let tick = 0.35 * f;
    let top = pad
        + header_height(figure)
        + if figure.title.is_empty() && figure.notes.is_empty() {
            0.0
        } else {
            0.4 * f
        }
        + above;
    let bottom = height - (pad + 1.25 * f + 1.2 * f + tick);
    let right = width
        - pad
        - key_width(figure)
        - if matches!(figure.key, Key::None) {
            0.0
        } else {
            0.6 * f
        };
    // The y labels' width depends on the ticks, which depend on the plot's height only.
    let guess = Rect {
        left: 0.0,
        top,
        right,
        bottom,
    };
    let labels = axis_ticks(&figure.y, y_spacing(figure, guess))
        .iter()
        .map(|(_, label)| fonts::width(label, f))
        .fold(0.0, f64::max);
    let left = pad + 1.25 * f + 0.3 * f + labels + tick;
    Rect {
        left,
        top,
        right: right.max(left + f),
        bottom: bottom.max(top + f),
    }
}

/// Closest x marks in shown units: about four label widths of the widest label apart.
pub(super) fn x_spacing(figure: &Figure, plot: Rect) -> f64 {
    let (low, high) = shown_range(&figure.x);
    let f = figure.page.font_pt;
    let widest = [low, high]
        .iter()
        .map(|v| fonts::width(&format!("{v:.3}"), f))
        .fold(3.0 * f, f64::max);
    (high - low) * (widest + 1.5 * f) / plot.width().max(1.0)
}

/// Closest y marks in shown units: three line heights apart.
pub(super) fn y_spacing(figure: &Figure, plot: Rect) -> f64 {
    let (low, high) = shown_range(&figure.y);
    (high - low) * 3.0 * figure.page.font_pt / plot.height().max(1.0)
}
