//! The series' legend, where it hides no data: on a white box in the first corner of the plot
//! that covers none of the series' points, lines or bands and none of its images (top right,
//! top left, bottom right, bottom left), else in a strip of its own above the plot, its entries
//! side by side, as the window keeps its legends off the data.

use std::fmt::Write as _;

use crate::fonts;
use crate::model::{Figure, Layer, Shape};

use super::layout::layout;
use super::page::{GRID, Rect, Transform, escape, hex};
use super::series::{look, marker_shape, stroke};

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Place {
    /// No series is named: no legend.
    None,
    /// A box inside the plot, its left and top, pt.
    Corner(f64, f64),
    /// A strip above the plot.
    Above,
}

/// The plot's area on a page `width` × `height` pt and where its legend goes: inside when a
/// corner hides no data, else above the plot, which gives the strip its height.
pub(super) fn place(figure: &Figure, width: f64, height: f64) -> (Rect, Place) {
    let plot = layout(figure, width, height, 0.0);
    let Some(size) = box_size(figure) else {
        return (plot, Place::None);
    };
    let t = Transform::new(plot, &figure.x, &figure.y);
    let gap = 0.4 * figure.page.font_pt;
    match free_corner(figure, &t, size, gap) {
        Some((left, top)) => (plot, Place::Corner(left, top)),
        None => {
            let strip = strip_rows(figure, plot.width()).len() as f64 * row(figure) + gap;
            (layout(figure, width, height, strip), Place::Above)
        }
    }
}

/// Height of an entry's row, pt.
fn row(figure: &Figure) -> f64 {
    1.2 * figure.page.font_pt
}

/// Length of an entry's sample (line, band or marker), pt.
fn sample(figure: &Figure) -> f64 {
    1.8 * figure.page.font_pt
}

/// Width and height of the legend's box inside the plot, pt (`None` without entries).
fn box_size(figure: &Figure) -> Option<(f64, f64)> {
    let entries = figure.legend();
    if entries.is_empty() {
        return None;
    }
    let f = figure.page.font_pt;
    let names = entries
        .iter()
        .map(|(name, ..)| fonts::width(name, f))
        .fold(0.0, f64::max);
    Some((
        0.4 * f + sample(figure) + 0.4 * f + names + 0.4 * f,
        entries.len() as f64 * row(figure) + 0.3 * f,
    ))
}

/// The first corner of the plot, `gap` in from the frame, where a box `w` × `h` pt covers no
/// data; its left and top.
fn free_corner(figure: &Figure, t: &Transform, (w, h): (f64, f64), gap: f64) -> Option<(f64, f64)> {
    let plot = t.plot;
    [
        (plot.right - gap - w, plot.top + gap),
        (plot.left + gap, plot.top + gap),
        (plot.right - gap - w, plot.bottom - gap - h),
        (plot.left + gap, plot.bottom - gap - h),
    ]
    .into_iter()
    .find(|&(left, top)| {
        let area = Rect {
            left,
            top,
            right: left + w,
            bottom: top + h,
        };
        !figure.layers.iter().any(|layer| covers(layer, t, area))
    })
}

/// Whether `layer` draws anything inside `area` (page points): a point, a line's segment, a
/// band's edge or part of an image.
fn covers(layer: &Layer, t: &Transform, area: Rect) -> bool {
    match layer {
        Layer::Image(image) => {
            let [left, right, bottom, top] = image.extent;
            match (t.point([left, bottom]), t.point([right, top])) {
                (Some((x0, y0)), Some((x1, y1))) => {
                    x0.max(x1) > area.left
                        && x0.min(x1) < area.right
                        && y0.max(y1) > area.top
                        && y0.min(y1) < area.bottom
                }
                _ => true,
            }
        }
        Layer::Series { points, shape, .. } => {
            let at: Vec<Option<(f64, f64)>> = points.iter().map(|&p| t.point(p)).collect();
            let joined = |at: &[Option<(f64, f64)>]| {
                at.windows(2).any(|pair| match (pair[0], pair[1]) {
                    (Some(a), Some(b)) => crosses(a, b, area),
                    _ => false,
                })
            };
            match shape {
                Shape::Points(..) => at.iter().flatten().any(|&p| inside(p, area)),
                Shape::Line(_) => joined(&at) || at.iter().flatten().any(|&p| inside(p, area)),
                Shape::Band { upper } => {
                    let highs: Vec<Option<(f64, f64)>> = points
                        .iter()
                        .zip(upper)
                        .map(|(p, &u)| t.point([p[0], u]))
                        .collect();
                    joined(&at) || joined(&highs) || band_over(&at, &highs, area)
                }
            }
        }
    }
}

/// Whether the band between `low` and `high` spans `area`'s height at a column inside it.
fn band_over(low: &[Option<(f64, f64)>], high: &[Option<(f64, f64)>], area: Rect) -> bool {
    low.iter().zip(high).any(|pair| match pair {
        (Some((x, y0)), Some((_, y1))) => {
            (area.left..=area.right).contains(x)
                && y0.max(*y1) >= area.top
                && y0.min(*y1) <= area.bottom
        }
        _ => false,
    })
}

fn inside((x, y): (f64, f64), area: Rect) -> bool {
    (area.left..=area.right).contains(&x) && (area.top..=area.bottom).contains(&y)
}

/// Whether the segment from `a` to `b` passes through `area` (Liang–Barsky clipping).
fn crosses(a: (f64, f64), b: (f64, f64), area: Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut low, mut high) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - area.left),
        (dx, area.right - a.0),
        (-dy, a.1 - area.top),
        (dy, area.bottom - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                low = low.max(r);
            } else {
                high = high.min(r);
            }
        }
    }
    low <= high
}

/// The entries of a strip `width` pt wide, row by row: as many side by side as fit.
fn strip_rows(figure: &Figure, width: f64) -> Vec<Vec<usize>> {
    let f = figure.page.font_pt;
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = f64::INFINITY;
    for (k, (name, ..)) in figure.legend().iter().enumerate() {
        let entry = sample(figure) + 0.4 * f + fonts::width(name, f);
        if used + entry > width {
            rows.push(Vec::new());
            used = 0.0;
        }
        if let Some(row) = rows.last_mut() {
            row.push(k);
        }
        used += entry + 1.2 * f;
    }
    rows
}

/// The legend where `place` puts it over or above the plot of `t`.
pub(super) fn legend(out: &mut String, figure: &Figure, t: &Transform, place: Place) {
    let f = figure.page.font_pt;
    let entries = figure.legend();
    let positions: Vec<(f64, f64)> = match place {
        Place::None => return,
        Place::Corner(left, top) => {
            let (w, h) = box_size(figure).unwrap_or_default();
            let _ = writeln!(
                out,
                r#"<rect x="{left:.2}" y="{top:.2}" width="{w:.2}" height="{h:.2}" fill="white" fill-opacity="0.9" stroke="{}" stroke-width="0.4"/>"#,
                hex(GRID)
            );
            (0..entries.len())
                .map(|k| {
                    (
                        left + 0.4 * f,
                        top + 0.15 * f + (k as f64 + 0.5) * row(figure),
                    )
                })
                .collect()
        }
        Place::Above => {
            let rows = strip_rows(figure, t.plot.width());
            let top = t.plot.top - 0.4 * f - rows.len() as f64 * row(figure);
            let mut at = vec![(0.0, 0.0); entries.len()];
            for (r, ks) in rows.iter().enumerate() {
                let y = top + (r as f64 + 0.5) * row(figure);
                let mut x = t.plot.left;
                for &k in ks {
                    at[k] = (x, y);
                    x += sample(figure) + 0.4 * f + fonts::width(entries[k].0, f) + 1.2 * f;
                }
            }
            at
        }
    };
    for (k, ((name, colour, shape), (x, y))) in entries.iter().zip(positions).enumerate() {
        let (colour, shape) = look(figure.page.style, k, *colour, shape);
        let sample = sample(figure);
        match &shape {
            Shape::Line(dash) => {
                stroke(out, &[Some((x, y)), Some((x + sample, y))], colour, *dash);
            }
            Shape::Band { .. } => {
                let _ = writeln!(
                    out,
                    r#"<rect x="{x:.2}" y="{:.2}" width="{sample:.2}" height="{:.2}" fill="{}"/>"#,
                    y - 0.3 * f,
                    0.6 * f,
                    hex(colour)
                );
            }
            Shape::Points(marker, _) => {
                let shape = marker_shape(*marker, 0.6 * f, colour);
                let _ = writeln!(
                    out,
                    r#"<g transform="translate({:.2} {y:.2})">{shape}</g>"#,
                    x + sample / 2.0
                );
            }
        }
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{:.2}">{}</text>"#,
            x + sample + 0.4 * f,
            y + 0.35 * f,
            escape(name)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Axis, Dash, Image, Key, Page, Provenance};

    /// A unit-square plot with `layers`.
    fn figure(layers: Vec<Layer>) -> Figure {
        let axis = |label: &str| Axis {
            label: label.into(),
            range: (0.0, 1.0),
            log: false,
        };
        Figure {
            page: Page::default(),
            title: String::new(),
            x: axis("x"),
            y: axis("y"),
            layers,
            key: Key::None,
            notes: Vec::new(),
            provenance: Provenance::default(),
        }
    }

    fn line(name: &str, points: Vec<[f64; 2]>) -> Layer {
        Layer::Series {
            name: name.into(),
            colour: [0, 0, 0],
            points,
            shape: Shape::Line(Dash::Solid),
        }
    }

    fn placed(figure: &Figure) -> (Rect, Place) {
        let page = figure.page;
        place(
            figure,
            page.size_mm.0 * super::super::PT_PER_MM,
            page.size_mm.1 * super::super::PT_PER_MM,
        )
    }

    #[test]
    fn a_legend_takes_the_first_corner_its_box_hides_nothing_in() {
        // A rising diagonal crosses the top right and the bottom left corners.
        let diagonal = figure(vec![line("rising", vec![[0.0, 0.0], [1.0, 1.0]])]);
        let (plot, place) = placed(&diagonal);
        let Place::Corner(left, top) = place else {
            panic!("{place:?}");
        };
        let gap = 0.4 * diagonal.page.font_pt;
        assert_eq!((left, top), (plot.left + gap, plot.top + gap), "top left");
        // Without a line through it (only its two ends), the top right is taken.
        let mut ends = diagonal.clone();
        ends.layers = vec![Layer::Series {
            name: "ends".into(),
            colour: [0, 0, 0],
            points: vec![[0.5, 0.5]],
            shape: Shape::Points(crate::model::Marker::Disk, 2.0),
        }];
        let (plot, place) = placed(&ends);
        let Place::Corner(_, top) = place else {
            panic!("{place:?}");
        };
        assert_eq!(top, plot.top + gap);
        assert_eq!(placed(&figure(Vec::new())).1, Place::None);
    }

    #[test]
    fn a_legend_over_a_map_or_over_data_in_every_corner_goes_above_the_plot() {
        let map = Layer::Image(Image {
            extent: [0.0, 1.0, 0.0, 1.0],
            width: 1,
            height: 1,
            rgba: vec![0, 0, 0, 255],
        });
        // Both diagonals, a break between: through every corner.
        let cross = vec![
            [0.0, 0.0],
            [1.0, 1.0],
            [f64::NAN; 2],
            [0.0, 1.0],
            [1.0, 0.0],
        ];
        let (alone, _) = placed(&figure(vec![line("alone", vec![[0.5, 0.5]])]));
        for layers in [
            vec![map, line("a curve", vec![[0.2, 0.3], [0.4, 0.5]])],
            vec![line("a cross", cross)],
        ] {
            let f = figure(layers);
            let (plot, place) = placed(&f);
            assert_eq!(place, Place::Above);
            // The strip's one row of entries pushes the plot down by its height.
            let strip = row(&f) + 0.4 * f.page.font_pt;
            assert!((plot.top - alone.top - strip).abs() < 1e-9, "{plot:?}");
            let mut out = String::new();
            legend(&mut out, &f, &Transform::new(plot, &f.x, &f.y), place);
            let text_y: f64 = out
                .split("<text x=\"")
                .nth(1)
                .and_then(|s| s.split("y=\"").nth(1))
                .and_then(|s| s.split('"').next())
                .and_then(|y| y.parse().ok())
                .expect("an entry's text");
            assert!(
                text_y < plot.top && text_y > alone.top - 1.0,
                "{text_y} {plot:?}"
            );
        }
    }
}
