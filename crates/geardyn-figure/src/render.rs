//! A figure's PDF and PNG, both made from its SVG: usvg reads it with the built-in fonts,
//! svg2pdf writes the PDF (text as text, the fonts embedded as subsets), resvg paints the PNG.
//! So the three files of one figure show the same thing, and the SVG is what is tested.

use std::collections::HashMap;

use pdf_writer::{Finish, Name, Pdf, Rect, Ref, TextStr};
use resvg::{tiny_skia, usvg};

use crate::model::Figure;
use crate::svg::{PT_PER_MM, svg};

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The SVG did not parse (a bug: the writer made it).
    #[error("the figure's SVG does not parse: {0}")]
    Svg(#[from] usvg::Error),
    /// svg2pdf refused it.
    #[error("the figure's PDF cannot be made: {0}")]
    Pdf(String),
    /// No pixels for this size.
    #[error("a PNG of {0} × {1} pixels cannot be made")]
    Size(u32, u32),
    /// The PNG encoder failed.
    #[error("the figure's PNG cannot be encoded: {0}")]
    Png(#[from] png::EncodingError),
}

/// The SVG as usvg's tree, with the figures' fonts.
///
/// # Errors
/// SVG that does not parse.
pub fn tree(svg: &str) -> Result<usvg::Tree, usvg::Error> {
    let options = usvg::Options {
        fontdb: crate::fonts::database(),
        ..usvg::Options::default()
    };
    usvg::Tree::from_str(svg, &options)
}

/// The figure as a one-page PDF of its size, with its provenance in the document information
/// (title, creator, subject; the scenario under `Scenario`) and as XMP metadata.
///
/// # Errors
/// A conversion svg2pdf refuses.
pub fn pdf(figure: &Figure) -> Result<Vec<u8>, RenderError> {
    let tree = tree(&svg(figure))?;
    let (chunk, figure_ref) = svg2pdf::to_chunk(&tree, svg2pdf::ConversionOptions::default())
        .map_err(|e| RenderError::Pdf(e.to_string()))?;
    let mut next = Ref::new(1);
    let mut alloc = || next.bump();
    let (catalog, pages, page, content, info, xmp) =
        (alloc(), alloc(), alloc(), alloc(), alloc(), alloc());
    let mut renumbered = HashMap::new();
    let chunk = chunk.renumber(|old| *renumbered.entry(old).or_insert_with(&mut alloc));
    let figure_ref = renumbered[&figure_ref];
    let (width, height) = (
        figure.page.size_mm.0 * PT_PER_MM,
        figure.page.size_mm.1 * PT_PER_MM,
    );
    let p = &figure.provenance;
    let mut xmp_writer = xmp_writer::XmpWriter::new();
    xmp_writer
        .title([(None, p.title.as_str())])
        .description([(None, p.description.as_str())])
        .creator_tool(&p.software)
        .format("application/pdf");
    let xmp_bytes = xmp_writer.finish(None).into_bytes();

    let mut pdf = Pdf::new();
    pdf.catalog(catalog).pages(pages).metadata(xmp);
    pdf.pages(pages).kids([page]).count(1);
    let mut page_writer = pdf.page(page);
    page_writer
        .media_box(Rect::new(0.0, 0.0, width as f32, height as f32))
        .parent(pages)
        .contents(content);
    page_writer
        .resources()
        .x_objects()
        .pair(Name(b"Figure"), figure_ref);
    page_writer.finish();
    let mut drawing = pdf_writer::Content::new();
    drawing
        .transform([width as f32, 0.0, 0.0, height as f32, 0.0, 0.0])
        .x_object(Name(b"Figure"));
    pdf.stream(content, &drawing.finish());
    pdf.extend(&chunk);
    let mut document = pdf.document_info(info);
    document
        .title(TextStr(&p.title))
        .creator(TextStr(&p.software))
        .producer(TextStr("geardyn-figure (svg2pdf)"))
        .subject(TextStr(&p.description));
    document.pair(Name(b"Scenario"), TextStr(&p.scenario));
    document.finish();
    pdf.metadata(xmp, &xmp_bytes);
    Ok(pdf.finish())
}

/// The figure as a PNG at `dpi` dots per inch, its provenance in text chunks (`Title`,
/// `Software`, `Description`, `Scenario`), as the window's PNG exports have.
///
/// # Errors
/// A size with no pixels, the encoder's.
pub fn png(figure: &Figure, dpi: f64) -> Result<Vec<u8>, RenderError> {
    let tree = tree(&svg(figure))?;
    let (width, height) = pixels(figure, dpi);
    let mut pixmap =
        tiny_skia::Pixmap::new(width, height).ok_or(RenderError::Size(width, height))?;
    let size = tree.size();
    let transform = tiny_skia::Transform::from_scale(
        width as f32 / size.width(),
        height as f32 / size.height(),
    );
    resvg::render(&tree, transform, &mut pixmap.as_mut());
    let p = &figure.provenance;
    let chunks = [
        ("Title", p.title.clone()),
        ("Description", p.description.clone()),
        ("Scenario", p.scenario.clone()),
    ];
    // The page is painted white first: premultiplied and straight alpha are the same.
    Ok(geardyn::export::png_with_text(
        width as usize,
        height as usize,
        pixmap.data(),
        &chunks,
    )?)
}

/// The PNG's size in pixels at `dpi`.
#[must_use]
pub fn pixels(figure: &Figure, dpi: f64) -> (u32, u32) {
    let px = |mm: f64| (mm / 25.4 * dpi).round().clamp(1.0, 20_000.0) as u32;
    (px(figure.page.size_mm.0), px(figure.page.size_mm.1))
}
