//! A CPU renderer of egui's tessellated frames for the snapshot test, so the tests need no
//! GPU stack (egui_kittest's wgpu renderer pulls in wgpu and its shader compiler, the larger
//! part of building the tests). Neither software renderer for egui in the registry fits:
//! `egui_software_backend` 0.0.3 is built on egui 0.34, `dream-soft-render` is not in it.
//!
//! It fills each triangle of each clipped mesh (barycentric coordinates at pixel centres),
//! interpolates the premultiplied vertex colours and texture coordinates, samples the texture
//! bilinearly and blends "over" in gamma space, as egui's own renderers do.

use std::collections::HashMap;

use egui::epaint::{Primitive, Vertex};
use egui::{Color32, ColorImage, ImageData, TextureId, TexturesDelta};
use egui_kittest::TestRenderer;

/// A premultiplied RGBA pixel in `[0, 1]`.
type Pixel = [f32; 4];

/// The renderer: the textures egui has uploaded.
#[derive(Default)]
pub struct SoftwareRenderer {
    textures: HashMap<TextureId, ColorImage>,
}

impl TestRenderer for SoftwareRenderer {
    fn handle_delta(&mut self, delta: &mut TexturesDelta) {
        for (id, changes) in std::mem::take(&mut delta.set) {
            for change in changes {
                let ImageData::Color(image) = change.image;
                match (change.pos, self.textures.get_mut(&id)) {
                    (Some([x0, y0]), Some(texture)) => {
                        let [w, h] = image.size;
                        for y in 0..h {
                            for x in 0..w {
                                texture[(x0 + x, y0 + y)] = image[(x, y)];
                            }
                        }
                    }
                    _ => {
                        self.textures.insert(id, (*image).clone());
                    }
                }
            }
        }
        for id in std::mem::take(&mut delta.free) {
            self.textures.remove(&id);
        }
    }

    fn render(
        &mut self,
        ctx: &egui::Context,
        output: &egui::FullOutput,
    ) -> Result<image::RgbaImage, String> {
        let ppp = ctx.pixels_per_point();
        let size = ctx.content_rect().size() * ppp;
        let (width, height) = (size.x.round() as usize, size.y.round() as usize);
        // The window's clear: the panels' colour (they have no fill of their own).
        let clear = premultiplied(geardyn_gui::background(&ctx.global_style().visuals));
        let mut frame: Vec<Pixel> = vec![clear; width * height];
        for clipped in ctx.tessellate(output.shapes.clone(), ppp) {
            let Primitive::Mesh(mesh) = clipped.primitive else {
                return Err("paint callbacks are not supported".into());
            };
            let texture = self
                .textures
                .get(&mesh.texture_id)
                .ok_or_else(|| format!("unknown texture {:?}", mesh.texture_id))?;
            let clip = clipped.clip_rect;
            let bounds = [
                (clip.min.x * ppp).max(0.0).round() as usize,
                (clip.min.y * ppp).max(0.0).round() as usize,
                ((clip.max.x * ppp).round().max(0.0) as usize).min(width),
                ((clip.max.y * ppp).round().max(0.0) as usize).min(height),
            ];
            for triangle in mesh.indices.chunks_exact(3) {
                let corners = [0, 1, 2].map(|k| mesh.vertices[triangle[k] as usize]);
                fill(&mut frame, width, bounds, corners, ppp, texture);
            }
        }
        let bytes = frame
            .iter()
            .flat_map(|p| {
                let alpha = p[3].clamp(0.0, 1.0);
                let straight = |c: f32| if alpha > 0.0 { c / alpha } else { 0.0 };
                [straight(p[0]), straight(p[1]), straight(p[2]), alpha]
                    .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
            })
            .collect();
        image::RgbaImage::from_raw(width as u32, height as u32, bytes)
            .ok_or_else(|| "frame of the wrong size".to_string())
    }
}

fn premultiplied(c: Color32) -> Pixel {
    c.to_array().map(|v| f32::from(v) / 255.0)
}

/// The texture at `(u, v)` (normalised), bilinearly.
fn sample(texture: &ColorImage, u: f32, v: f32) -> Pixel {
    let [w, h] = texture.size;
    let x = (u * w as f32 - 0.5).clamp(0.0, (w - 1) as f32);
    let y = (v * h as f32 - 0.5).clamp(0.0, (h - 1) as f32);
    let (x0, y0) = (x.floor() as usize, y.floor() as usize);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let (fx, fy) = (x - x0 as f32, y - y0 as f32);
    let at = |x: usize, y: usize| premultiplied(texture[(x, y)]);
    let (a, b, c, d) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
    std::array::from_fn(|i| {
        let top = a[i] + fx * (b[i] - a[i]);
        let bottom = c[i] + fx * (d[i] - c[i]);
        top + fy * (bottom - top)
    })
}

/// Fills one triangle (vertex positions in points) into `frame` within `bounds` (pixels).
fn fill(
    frame: &mut [Pixel],
    width: usize,
    [x_min, y_min, x_max, y_max]: [usize; 4],
    corners: [Vertex; 3],
    ppp: f32,
    texture: &ColorImage,
) {
    let p = corners.map(|v| (v.pos.x * ppp, v.pos.y * ppp));
    let edge = |a: (f32, f32), b: (f32, f32), x: f32, y: f32| {
        (b.0 - a.0) * (y - a.1) - (b.1 - a.1) * (x - a.0)
    };
    let area = edge(p[0], p[1], p[2].0, p[2].1);
    if area.abs() < 1e-12 {
        return;
    }
    let lo = |i: usize| {
        p.iter()
            .map(|q| if i == 0 { q.0 } else { q.1 })
            .fold(f32::INFINITY, f32::min)
    };
    let hi = |i: usize| {
        p.iter()
            .map(|q| if i == 0 { q.0 } else { q.1 })
            .fold(f32::NEG_INFINITY, f32::max)
    };
    let x0 = (lo(0).floor().max(0.0) as usize).max(x_min);
    let y0 = (lo(1).floor().max(0.0) as usize).max(y_min);
    let x1 = ((hi(0).ceil().max(0.0) as usize) + 1).min(x_max);
    let y1 = ((hi(1).ceil().max(0.0) as usize) + 1).min(y_max);
    let colors = corners.map(|v| premultiplied(v.color));
    for y in y0..y1 {
        for x in x0..x1 {
            let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
            let w = [
                edge(p[1], p[2], cx, cy) / area,
                edge(p[2], p[0], cx, cy) / area,
                edge(p[0], p[1], cx, cy) / area,
            ];
            if w.iter().any(|w| *w < 0.0) {
                continue;
            }
            let u = w[0] * corners[0].uv.x + w[1] * corners[1].uv.x + w[2] * corners[2].uv.x;
            let v = w[0] * corners[0].uv.y + w[1] * corners[1].uv.y + w[2] * corners[2].uv.y;
            let texel = sample(texture, u, v);
            let src: Pixel = std::array::from_fn(|i| {
                (w[0] * colors[0][i] + w[1] * colors[1][i] + w[2] * colors[2][i]) * texel[i]
            });
            let dst = &mut frame[y * width + x];
            for i in 0..4 {
                dst[i] = src[i] + dst[i] * (1.0 - src[3]);
            }
        }
    }
}
