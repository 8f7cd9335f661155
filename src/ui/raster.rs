//! Dense series drawn as one image per series instead of one shape per marker or segment.
//!
//! A Poincaré map or a bifurcation diagram can hold tens of thousands of points, a phase
//! portrait thousands of segments. As egui shapes, each marker is a feathered circle (about
//! twenty triangles) and each segment four feathered triangles, and on a software renderer
//! (Mesa llvmpipe) triangle setup is what such a frame costs. [`Raster`] draws the series into
//! an image of the plot frame's physical pixels when the plot paints (with the plot's final
//! transform for that frame, so zoom and pan stay exact): a disk stamped per point, or the
//! polyline stroked with anti-aliasing by tiny-skia. The image is drawn as one textured quad,
//! so the renderer's cost no longer grows with the number of points.

use std::ops::RangeInclusive;

use egui::{Color32, ColorImage, Rect, Shape, TextureHandle, TextureId, TextureOptions, Ui};
use egui_plot::{
    PlotBounds, PlotGeometry, PlotItem, PlotItemBase, PlotPoint, PlotTransform, PlotUi,
};

/// Largest image side in pixels (a plot frame larger than this is drawn scaled).
const MAX_SIDE: usize = 4096;

/// Textures owned by a panel, one per scatter series, allocated on first use and reused.
#[derive(Default)]
pub struct RasterTextures {
    handles: Vec<TextureHandle>,
}

impl RasterTextures {
    /// Adds one series per `(name, colour, points)` to the plot, each drawn as `style`.
    pub fn show<'a>(
        &mut self,
        plot_ui: &mut PlotUi<'a>,
        series: impl IntoIterator<Item = (String, Color32, &'a [PlotPoint])>,
        style: Style,
    ) {
        for (k, (name, color, points)) in series.into_iter().enumerate() {
            let texture = self.texture(plot_ui.ctx(), k);
            plot_ui.add(Raster::new(name, points, color, style, texture));
        }
    }

    fn texture(&mut self, ctx: &egui::Context, k: usize) -> TextureId {
        while self.handles.len() <= k {
            let name = format!("scatter-{}", self.handles.len());
            let blank = ColorImage::filled([1, 1], Color32::TRANSPARENT);
            self.handles
                .push(ctx.load_texture(name, blank, TextureOptions::NEAREST));
        }
        self.handles[k].id()
    }
}

/// How a [`Raster`] series is drawn (sizes in ui points).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// A disk of this radius per point (a scatter plot).
    Markers(f32),
    /// A polyline of this width through the points in order, anti-aliased.
    Line(f32),
}

/// One series painted as an image of the plot frame (see the module docs).
pub struct Raster<'a> {
    base: PlotItemBase,
    points: &'a [PlotPoint],
    color: Color32,
    style: Style,
    texture: TextureId,
    bounds: PlotBounds,
}

impl<'a> Raster<'a> {
    /// A series of `points` in `color`, painted into `texture` (a texture the caller keeps alive).
    #[must_use]
    pub fn new(
        name: impl Into<String>,
        points: &'a [PlotPoint],
        color: Color32,
        style: Style,
        texture: TextureId,
    ) -> Self {
        let mut bounds = PlotBounds::NOTHING;
        for p in points.iter().filter(|p| p.x.is_finite() && p.y.is_finite()) {
            bounds.extend_with(p);
        }
        Self {
            base: PlotItemBase::new(name.into()),
            points,
            color,
            style,
            texture,
            bounds,
        }
    }
}

/// Offsets of the pixels of a disk of `radius` pixels around its centre pixel (at least one).
fn disk(radius: f32) -> Vec<(i64, i64)> {
    let reach = radius.floor() as i64;
    let r2 = f64::from(radius * radius);
    let mut offsets: Vec<(i64, i64)> = (-reach..=reach)
        .flat_map(|dy| (-reach..=reach).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| (dx * dx + dy * dy) as f64 <= r2)
        .collect();
    if offsets.is_empty() {
        offsets.push((0, 0));
    }
    offsets
}

/// Stamps `stamp` around each of `pixels` (fractional pixel positions) into a `size` image.
#[must_use]
pub fn rasterize(
    size: [usize; 2],
    pixels: impl Iterator<Item = [f32; 2]>,
    stamp: &[(i64, i64)],
    color: Color32,
) -> ColorImage {
    let [w, h] = size;
    let mut image = ColorImage::filled(size, Color32::TRANSPARENT);
    for [x, y] in pixels {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let (cx, cy) = (x.floor() as i64, y.floor() as i64);
        for &(dx, dy) in stamp {
            let (px, py) = (cx + dx, cy + dy);
            if (0..w as i64).contains(&px) && (0..h as i64).contains(&py) {
                image.pixels[py as usize * w + px as usize] = color;
            }
        }
    }
    image
}

/// Strokes the polyline through `pixels` (fractional pixel positions) into a `size` image,
/// `width` pixels wide and anti-aliased.
#[must_use]
pub fn stroke(
    size: [usize; 2],
    pixels: impl Iterator<Item = [f32; 2]>,
    width: f32,
    color: Color32,
) -> ColorImage {
    let blank = || ColorImage::filled(size, Color32::TRANSPARENT);
    let Some(mut pixmap) = tiny_skia::Pixmap::new(size[0] as u32, size[1] as u32) else {
        return blank();
    };
    let mut path = tiny_skia::PathBuilder::new();
    for (k, [x, y]) in pixels
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .enumerate()
    {
        if k == 0 {
            path.move_to(x, y);
        } else {
            path.line_to(x, y);
        }
    }
    let Some(path) = path.finish() else {
        return blank();
    };
    let mut paint = tiny_skia::Paint::default();
    let [r, g, b, a] = color.to_srgba_unmultiplied();
    paint.set_color_rgba8(r, g, b, a);
    paint.anti_alias = true;
    let line = tiny_skia::Stroke {
        width,
        line_join: tiny_skia::LineJoin::Round,
        ..tiny_skia::Stroke::default()
    };
    pixmap.stroke_path(&path, &paint, &line, tiny_skia::Transform::identity(), None);
    ColorImage::from_rgba_premultiplied(size, pixmap.data())
}

impl PlotItem for Raster<'_> {
    fn shapes(&self, ui: &Ui, transform: &PlotTransform, shapes: &mut Vec<Shape>) {
        let frame = *transform.frame();
        let ppp = ui.ctx().pixels_per_point();
        let side = |v: f32| ((v * ppp).round().max(1.0) as usize).min(MAX_SIDE);
        let size = [side(frame.width()), side(frame.height())];
        // Physical pixels per ui point along each axis of the image.
        let scale = [
            size[0] as f32 / frame.width().max(1.0),
            size[1] as f32 / frame.height().max(1.0),
        ];
        let pixels = self.points.iter().map(|p| {
            let at = transform.position_from_point(p) - frame.min;
            [at.x * scale[0], at.y * scale[1]]
        });
        // A highlighted series (legend hover) draws larger, as egui_plot's own do.
        let grow = if self.highlighted() { 1.0 } else { 0.0 };
        let image = match self.style {
            Style::Markers(radius) => {
                rasterize(size, pixels, &disk((radius + grow) * ppp), self.color)
            }
            Style::Line(width) => stroke(size, pixels, (width + grow) * ppp, self.color),
        };
        ui.ctx().tex_manager().write().set(
            self.texture,
            egui::epaint::ImageDelta::full(image, TextureOptions::NEAREST),
        );
        let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        shapes.push(Shape::image(self.texture, frame, uv, Color32::WHITE));
    }

    fn initialize(&mut self, _x_range: RangeInclusive<f64>) {}

    fn color(&self) -> Color32 {
        self.color
    }

    fn geometry(&self) -> PlotGeometry<'_> {
        PlotGeometry::Points(self.points)
    }

    fn bounds(&self) -> PlotBounds {
        self.bounds
    }

    fn base(&self) -> &PlotItemBase {
        &self.base
    }

    fn base_mut(&mut self) -> &mut PlotItemBase {
        &mut self.base
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_colours_its_disk_and_nothing_else() {
        let red = Color32::RED;
        let image = rasterize([10, 10], [[4.5, 5.5]].into_iter(), &disk(1.5), red);
        let coloured: Vec<(usize, usize)> = (0..100)
            .filter(|i| image.pixels[*i] == red)
            .map(|i| (i % 10, i / 10))
            .collect();
        // radius 1.5 px: the 3 × 3 block around pixel (4, 5).
        assert_eq!(coloured.len(), 9);
        assert!(
            coloured
                .iter()
                .all(|&(x, y)| (3..=5).contains(&x) && (4..=6).contains(&y))
        );
    }

    #[test]
    fn points_outside_the_frame_or_not_finite_are_skipped() {
        let image = rasterize(
            [4, 4],
            [[-3.0, 1.0], [9.0, 9.0], [f32::NAN, 1.0]].into_iter(),
            &disk(1.0),
            Color32::RED,
        );
        assert!(image.pixels.iter().all(|c| *c == Color32::TRANSPARENT));
    }

    #[test]
    fn a_tiny_radius_still_draws_one_pixel() {
        assert_eq!(disk(0.2), vec![(0, 0)]);
        assert_eq!(disk(1.0).len(), 5);
    }

    #[test]
    fn a_stroked_line_covers_its_pixels_and_stays_off_the_rest() {
        let red = Color32::RED;
        // A horizontal line along the middle of row 5, 2 px wide, from x = 1 to x = 9.
        let image = stroke([12, 12], [[1.0, 5.5], [9.0, 5.5]].into_iter(), 2.0, red);
        let at = |x: usize, y: usize| image.pixels[y * 12 + x];
        assert_eq!(at(5, 5), red);
        assert!(at(5, 4).a() > 0 && at(5, 6).a() > 0);
        assert_eq!(at(5, 1), Color32::TRANSPARENT);
        assert_eq!(at(11, 5), Color32::TRANSPARENT);
    }
}
