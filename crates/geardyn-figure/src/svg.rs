//! A [`Figure`] as SVG: the page in points (its width and height in mm), the axes, ticks,
//! labels, legend and key as vector shapes and real `<text>`, dense layers (more than
//! [`DENSE_POINTS`] markers, a map's cells) as PNG images inside it, the way matplotlib's
//! `rasterized=True` keeps a figure small with its text and axes still vector.

use std::fmt::Write as _;

use base64::Engine as _;

use crate::fonts::{self, FAMILY, WEIGHT};
use crate::model::{Axis, Dash, Figure, Image, Key, Layer, Marker, Rgb, Shape, Style};
use crate::raster;
use crate::ticks::{self, Mark};

/// Points per millimetre.
pub const PT_PER_MM: f64 = 72.0 / 25.4;

/// Markers in a series beyond which it is drawn as an image.
pub const DENSE_POINTS: usize = 2000;

/// Resolution of the images of dense layers, dots per inch.
pub const RASTER_DPI: f64 = 300.0;

/// The text colour (the window's light theme).
const TEXT: Rgb = [40, 40, 40];
/// The frame around the plot.
const FRAME: Rgb = [110, 110, 110];
/// Grid lines.
const GRID: Rgb = [225, 225, 225];

/// A rectangle in page points, y down.
#[derive(Debug, Clone, Copy)]
struct Rect {
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
}

impl Rect {
    fn width(self) -> f64 {
        self.right - self.left
    }
    fn height(self) -> f64 {
        self.bottom - self.top
    }
}

/// From axis units to page points.
struct Transform {
    plot: Rect,
    x: (f64, f64),
    y: (f64, f64),
    log: (bool, bool),
}

impl Transform {
    fn new(plot: Rect, x: &Axis, y: &Axis) -> Self {
        Self {
            plot,
            x: shown_range(x),
            y: shown_range(y),
            log: (x.log, y.log),
        }
    }

    /// Where the shown value `v` of the x axis is, page points.
    fn x_at(&self, v: f64) -> f64 {
        self.plot.left + (v - self.x.0) / (self.x.1 - self.x.0) * self.plot.width()
    }

    /// Where the shown value `v` of the y axis is, page points.
    fn y_at(&self, v: f64) -> f64 {
        self.plot.bottom - (v - self.y.0) / (self.y.1 - self.y.0) * self.plot.height()
    }

    /// A page point from the plot's top left (an image of the plot's pixels).
    fn local(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (x - self.plot.left, y - self.plot.top)
    }

    fn point(&self, [x, y]: [f64; 2]) -> Option<(f64, f64)> {
        let (x, y) = (shown(x, self.log.0)?, shown(y, self.log.1)?);
        let p = &self.plot;
        Some((
            p.left + (x - self.x.0) / (self.x.1 - self.x.0) * p.width(),
            p.bottom - (y - self.y.0) / (self.y.1 - self.y.0) * p.height(),
        ))
    }
}

/// The axes' ranges as an image's extent: an image of the whole plot.
fn extent(figure: &Figure) -> [f64; 4] {
    [
        figure.x.range.0,
        figure.x.range.1,
        figure.y.range.0,
        figure.y.range.1,
    ]
}

/// A value as drawn: itself, or its log10 on a log axis (`None` where not finite or ≤ 0).
fn shown(value: f64, log: bool) -> Option<f64> {
    let v = if log { value.log10() } else { value };
    v.is_finite().then_some(v)
}

/// The range as drawn.
fn shown_range(axis: &Axis) -> (f64, f64) {
    if axis.log {
        (axis.range.0.log10(), axis.range.1.log10())
    } else {
        axis.range
    }
}

fn hex([r, g, b]: Rgb) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// Text for XML content and attributes.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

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
fn axis_ticks(axis: &Axis, lines: f64) -> Vec<(Mark, String)> {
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

/// The colour, dash and marker of series `k` in `style`.
fn look(style: Style, k: usize, colour: Rgb, shape: &Shape) -> (Rgb, Shape) {
    match style {
        Style::Colour => (colour, shape.clone()),
        Style::Mono => {
            const GREYS: [Rgb; 3] = [[0, 0, 0], [90, 90, 90], [150, 150, 150]];
            const DASHES: [Dash; 3] = [Dash::Solid, Dash::Dashed, Dash::Dotted];
            const MARKERS: [Marker; 3] = [Marker::Disk, Marker::Square, Marker::Triangle];
            let shape = match shape {
                Shape::Line(Dash::Solid) => Shape::Line(DASHES[k % 3]),
                Shape::Points(Marker::Disk, size) => Shape::Points(MARKERS[k % 3], *size),
                other => other.clone(),
            };
            (GREYS[k % 3], shape)
        }
    }
}

/// The figure as an SVG document.
#[must_use]
pub fn svg(figure: &Figure) -> String {
    let page = figure.page;
    let (width, height) = (page.size_mm.0 * PT_PER_MM, page.size_mm.1 * PT_PER_MM);
    let f = page.font_pt;
    let mut out = String::new();
    let _ = write!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.2}mm" height="{:.2}mm" viewBox="0 0 {width:.3} {height:.3}" font-family="{FAMILY}" font-weight="{WEIGHT}" font-size="{f:.2}" fill="{}">"#,
        page.size_mm.0,
        page.size_mm.1,
        hex(TEXT)
    );
    out.push('\n');
    metadata(&mut out, figure);
    let _ = writeln!(
        out,
        r#"<rect width="{width:.3}" height="{height:.3}" fill="white"/>"#
    );
    let plot = layout(figure, width, height);
    let transform = Transform::new(plot, &figure.x, &figure.y);
    let x_ticks = axis_ticks(&figure.x, x_spacing(figure, plot));
    let y_ticks = axis_ticks(&figure.y, y_spacing(figure, plot));
    grid(&mut out, &transform, &x_ticks, &y_ticks);
    layers(&mut out, figure, &transform);
    frame_and_labels(&mut out, figure, &transform, &x_ticks, &y_ticks);
    legend(&mut out, figure, &transform);
    key(&mut out, figure, plot);
    header(&mut out, figure, plot);
    out.push_str("</svg>\n");
    out
}

/// Title, software and scenario as SVG metadata (and the document's `<title>`).
fn metadata(out: &mut String, figure: &Figure) {
    let p = &figure.provenance;
    let _ = writeln!(out, "<title>{}</title>", escape(&p.title));
    let _ = writeln!(
        out,
        r#"<metadata><geardyn:provenance xmlns:geardyn="https://github.com/geardyn/geardyn" software="{}"><geardyn:description>{}</geardyn:description><geardyn:scenario>{}</geardyn:scenario></geardyn:provenance></metadata>"#,
        escape(&p.software),
        escape(&p.description),
        escape(&p.scenario)
    );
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
const NOTE_SCALE: f64 = 0.85;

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
fn scale_label(value: f64) -> String {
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

/// The plot's area on the page, mm from the top left: (left, top, right, bottom). The data
/// is drawn in it, the axes' ranges at its edges.
#[must_use]
pub fn plot_area_mm(figure: &Figure) -> [f64; 4] {
    let page = figure.page;
    let plot = layout(
        figure,
        page.size_mm.0 * PT_PER_MM,
        page.size_mm.1 * PT_PER_MM,
    );
    [plot.left, plot.top, plot.right, plot.bottom].map(|v| v / PT_PER_MM)
}

/// Where the plot goes: the page less the title, the axes' labels and the key, the y tick
/// labels measured for the ticks that plot gets.
fn layout(figure: &Figure, width: f64, height: f64) -> Rect {
    let f = figure.page.font_pt;
    let pad = 0.5 * f;
    let tick = 0.35 * f;
    let top = pad
        + header_height(figure)
        + if figure.title.is_empty() && figure.notes.is_empty() {
            0.0
        } else {
            0.4 * f
        };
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
fn x_spacing(figure: &Figure, plot: Rect) -> f64 {
    let (low, high) = shown_range(&figure.x);
    let f = figure.page.font_pt;
    let widest = [low, high]
        .iter()
        .map(|v| fonts::width(&format!("{v:.3}"), f))
        .fold(3.0 * f, f64::max);
    (high - low) * (widest + 1.5 * f) / plot.width().max(1.0)
}

/// Closest y marks in shown units: three line heights apart.
fn y_spacing(figure: &Figure, plot: Rect) -> f64 {
    let (low, high) = shown_range(&figure.y);
    (high - low) * 3.0 * figure.page.font_pt / plot.height().max(1.0)
}

fn grid(out: &mut String, t: &Transform, x: &[(Mark, String)], y: &[(Mark, String)]) {
    let p = t.plot;
    let _ = write!(out, r#"<g stroke="{}" stroke-width="0.5">"#, hex(GRID));
    for (m, _) in x {
        let px = t.x_at(m.value);
        let _ = write!(
            out,
            r#"<line x1="{px:.2}" y1="{:.2}" x2="{px:.2}" y2="{:.2}"/>"#,
            p.top, p.bottom
        );
    }
    for (m, _) in y {
        let py = t.y_at(m.value);
        let _ = write!(
            out,
            r#"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}"/>"#,
            p.left, p.right
        );
    }
    out.push_str("</g>\n");
}

fn layers(out: &mut String, figure: &Figure, t: &Transform) {
    let p = t.plot;
    let _ = writeln!(
        out,
        r#"<clipPath id="plot"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath>"#,
        p.left,
        p.top,
        p.width(),
        p.height()
    );
    out.push_str(r#"<g clip-path="url(#plot)">"#);
    out.push('\n');
    for layer in &figure.layers {
        match layer {
            Layer::Image(image) => embed_image(out, t, image),
            Layer::Series {
                name,
                colour,
                points,
                shape,
            } => {
                let place = figure.legend_place(name);
                let (colour, shape) = look(figure.page.style, place, *colour, shape);
                match &shape {
                    Shape::Line(dash) => line(out, (figure, t), points, colour, *dash),
                    Shape::Band { upper } => band(out, t, points, upper, colour),
                    Shape::Points(_, size) if points.len() > DENSE_POINTS => {
                        let image = raster::markers(
                            points
                                .iter()
                                .filter_map(|&point| t.point(point).map(|q| t.local(q))),
                            (p.width(), p.height()),
                            (RASTER_DPI / 72.0, *size),
                            colour,
                            extent(figure),
                        );
                        embed_image(out, t, &image);
                    }
                    Shape::Points(marker, size) => markers(out, t, points, colour, *marker, *size),
                }
            }
        }
    }
    out.push_str("</g>\n");
}

/// Points of a line closer than this to the last one drawn are left out, pt: a phase
/// portrait of 100 000 samples keeps the few thousand that show.
const LINE_RESOLUTION: f64 = 0.15;

/// Vertices beyond which a line is drawn as an image.
pub const DENSE_VERTICES: usize = 8000;

fn line(
    out: &mut String,
    (figure, t): (&Figure, &Transform),
    points: &[[f64; 2]],
    colour: Rgb,
    dash: Dash,
) {
    let mut kept: Vec<Option<(f64, f64)>> = Vec::new();
    let mut last: Option<(f64, f64)> = None;
    for (k, &point) in points.iter().enumerate() {
        let here = t.point(point);
        let close = matches!((last, here), (Some(a), Some(b)) if (a.0 - b.0).hypot(a.1 - b.1) < LINE_RESOLUTION);
        if !close || k + 1 == points.len() {
            kept.push(here);
            last = here;
        }
    }
    if kept.len() > DENSE_VERTICES && dash == Dash::Solid {
        let p = t.plot;
        let local: Vec<Option<(f64, f64)>> =
            kept.iter().map(|point| point.map(|q| t.local(q))).collect();
        let image = raster::polyline(
            &local,
            (p.width(), p.height()),
            (RASTER_DPI / 72.0, LINE_WIDTH),
            colour,
            extent(figure),
        );
        embed_image(out, t, &image);
    } else {
        stroke(out, &kept, colour, dash);
    }
}

/// Width of a series's line, pt.
const LINE_WIDTH: f64 = 0.9;

/// A polyline through page points (`None` lifts the pen).
fn stroke(out: &mut String, points: &[Option<(f64, f64)>], colour: Rgb, dash: Dash) {
    let mut d = String::new();
    let mut pen_down = false;
    for point in points {
        match point {
            Some((x, y)) => {
                let _ = write!(d, "{}{x:.2} {y:.2}", if pen_down { " L" } else { " M" });
                pen_down = true;
            }
            None => pen_down = false,
        }
    }
    let dasharray = match dash {
        Dash::Solid => "",
        Dash::Dashed => r#" stroke-dasharray="4 2""#,
        Dash::Dotted => r#" stroke-dasharray="1 1.6""#,
    };
    let _ = writeln!(
        out,
        r#"<path d="{}" fill="none" stroke="{}" stroke-width="{LINE_WIDTH}" stroke-linejoin="round"{dasharray}/>"#,
        d.trim_start(),
        hex(colour)
    );
}

fn band(out: &mut String, t: &Transform, low: &[[f64; 2]], upper: &[f64], colour: Rgb) {
    let lower = low.iter().filter_map(|&p| t.point(p));
    let top = low
        .iter()
        .zip(upper)
        .rev()
        .filter_map(|(&[x, _], &high)| t.point([x, high]));
    let mut d = String::new();
    for (k, (x, y)) in lower.chain(top).enumerate() {
        let _ = write!(d, "{}{x:.2} {y:.2}", if k == 0 { "M" } else { " L" });
    }
    let _ = writeln!(
        out,
        r#"<path d="{d} Z" fill="{0}" stroke="{0}" stroke-width="0.4" stroke-linejoin="round"/>"#,
        hex(colour)
    );
}

/// The SVG of one marker centred at (0, 0), `size` pt across.
fn marker_shape(marker: Marker, size: f64, colour: Rgb) -> String {
    let r = size / 2.0;
    let c = hex(colour);
    match marker {
        Marker::Disk => format!(r#"<circle r="{r:.2}" fill="{c}"/>"#),
        Marker::Ring => {
            format!(r#"<circle r="{r:.2}" fill="white" stroke="{c}" stroke-width="0.8"/>"#)
        }
        Marker::Square => format!(
            r#"<rect x="{:.2}" y="{:.2}" width="{size:.2}" height="{size:.2}" fill="{c}"/>"#,
            -r * 0.9,
            -r * 0.9
        ),
        Marker::Triangle => format!(
            r#"<path d="M0 {:.2} L{:.2} {:.2} L{:.2} {:.2} Z" fill="{c}"/>"#,
            -r * 1.1,
            r,
            r * 0.7,
            -r,
            r * 0.7
        ),
        Marker::Diamond => format!(
            r#"<path d="M0 {:.2} L{r:.2} 0 L0 {r:.2} L{:.2} 0 Z" fill="{c}"/>"#,
            -r, -r
        ),
    }
}

fn markers(
    out: &mut String,
    t: &Transform,
    points: &[[f64; 2]],
    colour: Rgb,
    marker: Marker,
    size: f64,
) {
    let shape = marker_shape(marker, size, colour);
    for &point in points {
        if let Some((x, y)) = t.point(point) {
            let _ = writeln!(
                out,
                r#"<g transform="translate({x:.2} {y:.2})">{shape}</g>"#
            );
        }
    }
}

/// An image as a base64 PNG over its extent, drawn with hard pixel edges.
fn embed_image(out: &mut String, t: &Transform, image: &Image) {
    let [left, right, bottom, top] = image.extent;
    let (Some((x0, y0)), Some((x1, y1))) = (t.point([left, top]), t.point([right, bottom])) else {
        return;
    };
    let Ok(png) = raster::encode_png(image) else {
        return;
    };
    let data = base64::engine::general_purpose::STANDARD.encode(png);
    let _ = writeln!(
        out,
        r#"<image x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" preserveAspectRatio="none" image-rendering="optimizeSpeed" href="data:image/png;base64,{data}"/>"#,
        x0.min(x1),
        y0.min(y1),
        (x1 - x0).abs(),
        (y1 - y0).abs()
    );
}

fn frame_and_labels(
    out: &mut String,
    figure: &Figure,
    t: &Transform,
    x: &[(Mark, String)],
    y: &[(Mark, String)],
) {
    let p = t.plot;
    let f = figure.page.font_pt;
    let tick = 0.35 * f;
    let _ = writeln!(
        out,
        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="{}" stroke-width="0.7"/>"#,
        p.left,
        p.top,
        p.width(),
        p.height(),
        hex(FRAME)
    );
    let _ = write!(out, r#"<g stroke="{}" stroke-width="0.7">"#, hex(FRAME));
    for (m, _) in x {
        let px = t.x_at(m.value);
        let _ = write!(
            out,
            r#"<line x1="{px:.2}" y1="{:.2}" x2="{px:.2}" y2="{:.2}"/>"#,
            p.bottom,
            p.bottom + tick
        );
    }
    for (m, _) in y {
        let py = t.y_at(m.value);
        let _ = write!(
            out,
            r#"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}"/>"#,
            p.left - tick,
            p.left
        );
    }
    out.push_str("</g>\n");
    let page_width = figure.page.size_mm.0 * PT_PER_MM;
    for (m, label) in x {
        let px = t.x_at(m.value);
        // A label at the right edge ends on the page.
        let half = fonts::width(label, f) / 2.0;
        let (px, anchor) = if px + half > page_width - 0.3 * f {
            (page_width - 0.3 * f, "end")
        } else {
            (px, "middle")
        };
        let _ = writeln!(
            out,
            r#"<text x="{px:.2}" y="{:.2}" text-anchor="{anchor}">{}</text>"#,
            p.bottom + tick + 0.95 * f,
            escape(label)
        );
    }
    for (m, label) in y {
        let py = t.y_at(m.value);
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            p.left - tick - 0.25 * f,
            py + 0.35 * f,
            escape(label)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
        (p.left + p.right) / 2.0,
        p.bottom + tick + 2.25 * f,
        escape(&figure.x.label)
    );
    let (lx, ly) = (0.5 * f + 0.95 * f, (p.top + p.bottom) / 2.0);
    let _ = writeln!(
        out,
        r#"<text x="{lx:.2}" y="{ly:.2}" text-anchor="middle" transform="rotate(-90 {lx:.2} {ly:.2})">{}</text>"#,
        escape(&figure.y.label)
    );
}

/// The corner of the plot for a legend box `w` × `h` pt: the one over the fewest of the
/// series' points (top right where they tie), `gap` in from the frame; its left and top.
fn legend_corner(figure: &Figure, t: &Transform, (w, h): (f64, f64), gap: f64) -> (f64, f64) {
    let plot = t.plot;
    let corners = [
        (plot.right - gap - w, plot.top + gap),
        (plot.left + gap, plot.top + gap),
        (plot.right - gap - w, plot.bottom - gap - h),
        (plot.left + gap, plot.bottom - gap - h),
    ];
    let covered = |&(left, top): &(f64, f64)| {
        figure
            .layers
            .iter()
            .filter_map(|layer| match layer {
                Layer::Series { points, .. } => Some(points),
                Layer::Image(_) => None,
            })
            .flatten()
            .filter_map(|&p| t.point(p))
            .filter(|&(x, y)| (left..=left + w).contains(&x) && (top..=top + h).contains(&y))
            .count()
    };
    let counts: Vec<usize> = corners.iter().map(covered).collect();
    let best = (0..corners.len()).min_by_key(|&k| counts[k]).unwrap_or(0);
    corners[best]
}

/// The series' legend on a white box, in the plot's corner that hides the least data.
fn legend(out: &mut String, figure: &Figure, t: &Transform) {
    let entries = figure.legend();
    if entries.is_empty() {
        return;
    }
    let f = figure.page.font_pt;
    let sample = 1.8 * f;
    let names = entries
        .iter()
        .map(|(name, ..)| fonts::width(name, f))
        .fold(0.0, f64::max);
    let (w, h) = (
        0.4 * f + sample + 0.4 * f + names + 0.4 * f,
        entries.len() as f64 * 1.2 * f + 0.3 * f,
    );
    let (left, top) = legend_corner(figure, t, (w, h), 0.4 * f);
    let _ = writeln!(
        out,
        r#"<rect x="{left:.2}" y="{top:.2}" width="{w:.2}" height="{h:.2}" fill="white" fill-opacity="0.9" stroke="{}" stroke-width="0.4"/>"#,
        hex(GRID)
    );
    for (k, (name, colour, shape)) in entries.iter().enumerate() {
        let (colour, shape) = look(figure.page.style, k, *colour, shape);
        let y = top + 0.15 * f + (k as f64 + 0.5) * 1.2 * f;
        let x = left + 0.4 * f;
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

/// The colours' key to the right of the plot.
fn key(out: &mut String, figure: &Figure, plot: Rect) {
    let f = figure.page.font_pt;
    let left = plot.right + 0.6 * f;
    match &figure.key {
        Key::None => {}
        Key::Categories(entries) => {
            for (k, (name, colour)) in entries.iter().enumerate() {
                let y = plot.top + k as f64 * 1.25 * f;
                let _ = writeln!(
                    out,
                    r#"<rect x="{left:.2}" y="{y:.2}" width="{f:.2}" height="{f:.2}" fill="{}" stroke="{}" stroke-width="0.3"/><text x="{:.2}" y="{:.2}">{}</text>"#,
                    hex(*colour),
                    hex(FRAME),
                    left + 1.4 * f,
                    y + 0.8 * f,
                    escape(name)
                );
            }
        }
        Key::Scale {
            label,
            min,
            max,
            colours,
        } => {
            let (top, bottom) = (plot.top, plot.bottom);
            let image = raster::gradient(colours);
            let png = raster::encode_png(&image).unwrap_or_default();
            let data = base64::engine::general_purpose::STANDARD.encode(png);
            let _ = writeln!(
                out,
                r#"<image x="{left:.2}" y="{top:.2}" width="{f:.2}" height="{:.2}" preserveAspectRatio="none" href="data:image/png;base64,{data}"/><rect x="{left:.2}" y="{top:.2}" width="{f:.2}" height="{:.2}" fill="none" stroke="{}" stroke-width="0.4"/>"#,
                bottom - top,
                bottom - top,
                hex(FRAME)
            );
            let tx = left + 1.4 * f;
            let _ = writeln!(
                out,
                r#"<text x="{tx:.2}" y="{:.2}">{}</text><text x="{tx:.2}" y="{:.2}">{}</text>"#,
                top + 0.75 * f,
                escape(&scale_label(*max)),
                bottom,
                escape(&scale_label(*min))
            );
            let labels = [*min, *max]
                .iter()
                .map(|v| fonts::width(&scale_label(*v), f))
                .fold(0.0, f64::max);
            let (lx, ly) = (tx + labels + 0.6 * f + 0.9 * f, (top + bottom) / 2.0);
            let _ = writeln!(
                out,
                r#"<text x="{lx:.2}" y="{ly:.2}" text-anchor="middle" transform="rotate(-90 {lx:.2} {ly:.2})">{}</text>"#,
                escape(label)
            );
        }
    }
}

/// The title (bold) and the notes above the plot, from its left edge.
fn header(out: &mut String, figure: &Figure, plot: Rect) {
    let f = figure.page.font_pt;
    let mut y = 0.5 * f;
    let room = figure.page.size_mm.0 * PT_PER_MM - plot.left - 0.5 * f;
    if !figure.title.is_empty() {
        y += 1.0 * f;
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{y:.2}" font-size="{:.2}">{}</text>"#,
            plot.left,
            1.1 * f,
            escape(&fitted(&figure.title, 1.1 * f, room))
        );
        y += 0.35 * f;
    }
    for note in &figure.notes {
        y += 1.15 * f * NOTE_SCALE;
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{y:.2}" font-size="{:.2}">{}</text>"#,
            plot.left,
            f * NOTE_SCALE,
            escape(&fitted(note, f * NOTE_SCALE, room))
        );
    }
}

/// `text`, cut at a word and ended with "…" where it is wider than `room` pt at `size` pt.
fn fitted(text: &str, size: f64, room: f64) -> String {
    if fonts::width(text, size) <= room {
        return text.to_string();
    }
    let words: Vec<&str> = text.split(' ').collect();
    (1..words.len())
        .rev()
        .map(|n| {
            format!(
                "{}…",
                words[..n].join(" ").trim_end_matches([',', ':', '·', ' '])
            )
        })
        .find(|cut| fonts::width(cut, size) <= room)
        .unwrap_or_else(|| "…".into())
}
