//! What the SVG draws around the data: the grid, the frame with its ticks and labels, the
//! axes' labels, the legend, the colour key and the title with its notes.

use std::fmt::Write as _;

use base64::Engine as _;

use crate::fonts;
use crate::model::{Figure, Key};
use crate::raster;
use crate::ticks::Mark;

use super::layout::{NOTE_SCALE, scale_label};
use super::page::{FRAME, GRID, PT_PER_MM, Rect, Transform, escape, hex};

pub(super) fn grid(out: &mut String, t: &Transform, x: &[(Mark, String)], y: &[(Mark, String)]) {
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

pub(super) fn frame_and_labels(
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

/// The colours' key to the right of the plot.
pub(super) fn key(out: &mut String, figure: &Figure, plot: Rect) {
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
pub(super) fn header(out: &mut String, figure: &Figure, plot: Rect) {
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
