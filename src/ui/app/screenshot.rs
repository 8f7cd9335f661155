//! PNG captures of the window or of one panel: requested from egui, cropped to the panel's
//! cell, encoded and written whole or not at all.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::files;

/// A PNG being captured.
pub struct Capture {
    path: PathBuf,
    /// Region in points (one panel), or the whole window.
    crop: Option<egui::Rect>,
    requested: bool,
    result: Arc<Mutex<Option<Result<(), String>>>>,
}

impl Capture {
    /// A capture of `crop` (or the whole window) into `path`.
    #[must_use]
    pub fn new(path: PathBuf, crop: Option<egui::Rect>) -> Self {
        Self {
            path,
            crop,
            requested: false,
            result: Arc::new(Mutex::new(None)),
        }
    }

    /// The target file.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Asks egui for the frame's image (once); the PNG is written when it arrives.
    pub fn request(&mut self, ctx: &egui::Context) {
        if self.requested {
            return;
        }
        self.requested = true;
        let (path, crop, result, repaint) = (
            self.path.clone(),
            self.crop,
            self.result.clone(),
            ctx.clone(),
        );
        let ppp = ctx.pixels_per_point();
        ctx.request_screenshot(move |image: Arc<egui::ColorImage>| {
            let image = match crop {
                Some(rect) => Arc::new(image.region(&rect, Some(ppp))),
                None => image,
            };
            let saved = save_png(&image, &path);
            if let Ok(mut slot) = result.lock() {
                *slot = Some(saved);
            }
            repaint.request_repaint();
        });
    }

    /// Whether the request went out.
    #[must_use]
    pub fn requested(&self) -> bool {
        self.requested
    }

    /// The outcome, once the PNG was written (or failed).
    #[must_use]
    pub fn finished(&self) -> Option<Result<(), String>> {
        self.result.lock().ok().and_then(|mut r| r.take())
    }
}

/// Encodes an egui image as PNG and writes it whole or not at all.
///
/// # Errors
/// Encoding or I/O, as text.
pub fn save_png(image: &egui::ColorImage, path: &Path) -> Result<(), String> {
    let [w, h] = image.size;
    let rgba: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(|c| c.to_srgba_unmultiplied())
        .collect();
    let buffer = image::RgbaImage::from_raw(w as u32, h as u32, rgba)
        .ok_or_else(|| "image buffer of the wrong size".to_string())?;
    let mut bytes = std::io::Cursor::new(Vec::new());
    buffer
        .write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    files::write_atomic(path, bytes.get_ref()).map_err(|e| e.to_string())
}
