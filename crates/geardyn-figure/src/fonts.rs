//! The figures' fonts: the window's own (Ubuntu Light for text, Hack where it lacks a glyph),
//! built in, so a figure's layout, its PDF's embedded font and its PNG are the same on every
//! machine. The SVG names them first and falls back to the reader's sans-serif.

use std::sync::{Arc, OnceLock};

use resvg::usvg::fontdb;

/// The SVG `font-family` of every text.
pub const FAMILY: &str = "Ubuntu, Hack, sans-serif";

/// The SVG `font-weight` of body text (Ubuntu Light).
pub const WEIGHT: u16 = 300;

/// The fonts as a database for usvg (the PDF's and the PNG's text).
#[must_use]
pub fn database() -> Arc<fontdb::Database> {
    static DATABASE: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DATABASE
        .get_or_init(|| {
            let mut db = fontdb::Database::new();
            db.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
            db.load_font_data(epaint_default_fonts::HACK_REGULAR.to_vec());
            db.set_sans_serif_family("Ubuntu");
            Arc::new(db)
        })
        .clone()
}

/// Width of `text` in points at `size` pt, from the text font's advances (a glyph it lacks
/// counts as the monospace fallback's, 0.6 em).
#[must_use]
pub fn width(text: &str, size: f64) -> f64 {
    static FACE: OnceLock<Option<ttf_parser::Face<'static>>> = OnceLock::new();
    let Some(face) =
        FACE.get_or_init(|| ttf_parser::Face::parse(epaint_default_fonts::UBUNTU_LIGHT, 0).ok())
    else {
        return 0.6 * size * text.chars().count() as f64;
    };
    let em = f64::from(face.units_per_em());
    let units: f64 = text
        .chars()
        .map(|c| {
            face.glyph_index(c)
                .and_then(|g| face.glyph_hor_advance(g))
                .map_or(0.6 * em, f64::from)
        })
        .sum();
    units / em * size
}
