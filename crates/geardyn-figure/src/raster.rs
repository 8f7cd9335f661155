//! The pictures a figure embeds: dense markers stamped into pixels (their opacity rising with
//! how many cover a pixel, as in the window), a colour bar's gradient, PNG encoding.

use crate::model::{Image, Rgb};

/// Opacity of a pixel covered by 1, 2–3, 4–7 and 8 or more markers (the window's levels).
pub const DENSITY_LEVELS: [f64; 4] = [0.6, 0.75, 0.9, 1.0];

/// Markers of `size` pt at `points` (page points from the plot's top left) over a plot of
/// `plot` pt, at `scale` pixels per point, as an image of `extent` (axis units). Points
/// on one pixel make one dot: a period-1 orbit shows one point however many strobes it has.
#[must_use]
pub fn markers(
    points: impl Iterator<Item = (f64, f64)>,
    plot: (f64, f64),
    (scale, size): (f64, f64),
    colour: Rgb,
    extent: [f64; 4],
) -> Image {
    let width = ((plot.0 * scale).ceil() as usize).clamp(1, 8192);
    let height = ((plot.1 * scale).ceil() as usize).clamp(1, 8192);
    let mut count = vec![0_u32; width * height];
    let radius = (size * scale / 2.0).max(0.75);
    let reach = radius.ceil() as i64;
    // Each distinct centre pixel stamps once per point over it.
    for (x, y) in points {
        let (cx, cy) = (x * scale, y * scale);
        let (px, py) = (cx.floor() as i64, cy.floor() as i64);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let (qx, qy) = (px + dx, py + dy);
                if qx < 0 || qy < 0 || qx >= width as i64 || qy >= height as i64 {
                    continue;
                }
                let (ox, oy) = (qx as f64 + 0.5 - cx, qy as f64 + 0.5 - cy);
                if ox * ox + oy * oy <= radius * radius {
                    count[qy as usize * width + qx as usize] += 1;
                }
            }
        }
    }
    let [r, g, b] = colour;
    let mut rgba = Vec::with_capacity(width * height * 4);
    for &n in &count {
        let alpha = if n == 0 {
            0.0
        } else {
            DENSITY_LEVELS[(n.ilog2() as usize).min(DENSITY_LEVELS.len() - 1)]
        };
        rgba.extend_from_slice(&[r, g, b, (alpha * 255.0).round() as u8]);
    }
    Image {
        extent,
        width,
        height,
        rgba,
    }
}

/// A polyline of `width` pt through `points` (page points from the plot's top left; `None`
/// lifts the pen) over a plot of `plot` pt, anti-aliased at `scale` pixels per point, as an
/// image of `extent` (axis units): a phase portrait too long for vector paths.
#[must_use]
pub fn polyline(
    points: &[Option<(f64, f64)>],
    plot: (f64, f64),
    (scale, width): (f64, f64),
    colour: Rgb,
    extent: [f64; 4],
) -> Image {
    use resvg::tiny_skia::{Paint, PathBuilder, Pixmap, Stroke, Transform};
    let (w, h) = (
        ((plot.0 * scale).ceil() as u32).clamp(1, 8192),
        ((plot.1 * scale).ceil() as u32).clamp(1, 8192),
    );
    let mut rgba = vec![0; w as usize * h as usize * 4];
    let mut builder = PathBuilder::new();
    let mut pen_down = false;
    for point in points {
        match point {
            Some((x, y)) => {
                let (x, y) = ((x * scale) as f32, (y * scale) as f32);
                if pen_down {
                    builder.line_to(x, y);
                } else {
                    builder.move_to(x, y);
                }
                pen_down = true;
            }
            None => pen_down = false,
        }
    }
    if let (Some(path), Some(mut pixmap)) = (builder.finish(), Pixmap::new(w, h)) {
        let mut paint = Paint::default();
        paint.set_color_rgba8(colour[0], colour[1], colour[2], 255);
        paint.anti_alias = true;
        let stroke = Stroke {
            width: (width * scale) as f32,
            line_join: resvg::tiny_skia::LineJoin::Round,
            ..Stroke::default()
        };
        pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        for (out, pixel) in rgba.chunks_exact_mut(4).zip(pixmap.pixels()) {
            let c = pixel.demultiply();
            out.copy_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
        }
    }
    Image {
        extent,
        width: w as usize,
        height: h as usize,
        rgba,
    }
}

/// A colour bar's picture: one pixel wide, `colours` from the bottom (first) to the top.
#[must_use]
pub fn gradient(colours: &[Rgb]) -> Image {
    let rgba = colours
        .iter()
        .rev()
        .flat_map(|&[r, g, b]| [r, g, b, 255])
        .collect();
    Image {
        extent: [0.0, 1.0, 0.0, 1.0],
        width: 1,
        height: colours.len().max(1),
        rgba,
    }
}

/// The image as PNG bytes (an embedded picture: only the `Software` chunk).
///
/// # Errors
/// The encoder's (a size that does not match its pixels).
pub fn encode_png(image: &Image) -> Result<Vec<u8>, png::EncodingError> {
    geardyn::export::png_with_text(image.width, image.height, &image.rgba, &[])
}
