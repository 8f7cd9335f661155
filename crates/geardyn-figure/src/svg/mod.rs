//! A [`Figure`] as SVG: the page in points (its width and height in mm), the axes, ticks,
//! labels, legend (off the data: [`legend`]) and key as vector shapes and real `<text>`, dense layers (more than
//! [`DENSE_POINTS`] markers, a map's cells) as PNG images inside it, the way matplotlib's
//! `rasterized=True` keeps a figure small with its text and axes still vector.

mod frame;
mod layout;
mod legend;
mod page;
mod series;

use std::fmt::Write as _;

use crate::fonts::{FAMILY, WEIGHT};
use crate::model::Figure;

use frame::{frame_and_labels, grid, header, key};
use layout::{axis_ticks, x_spacing, y_spacing};
use legend::{legend, place};
pub use page::PT_PER_MM;
use page::{TEXT, Transform, escape, hex};
use series::layers;
pub use series::{DENSE_POINTS, DENSE_VERTICES, RASTER_DPI};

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
    let (plot, legend_place) = place(figure, width, height);
    let transform = Transform::new(plot, &figure.x, &figure.y);
    let x_ticks = axis_ticks(&figure.x, x_spacing(figure, plot));
    let y_ticks = axis_ticks(&figure.y, y_spacing(figure, plot));
    grid(&mut out, &transform, &x_ticks, &y_ticks);
    layers(&mut out, figure, &transform);
    frame_and_labels(&mut out, figure, &transform, &x_ticks, &y_ticks);
    legend(&mut out, figure, &transform, legend_place);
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

/// The plot's area on the page, mm from the top left: (left, top, right, bottom). The data
/// is drawn in it, the axes' ranges at its edges.
#[must_use]
pub fn plot_area_mm(figure: &Figure) -> [f64; 4] {
    let page = figure.page;
    let (plot, _) = place(
        figure,
        page.size_mm.0 * PT_PER_MM,
        page.size_mm.1 * PT_PER_MM,
    );
    [plot.left, plot.top, plot.right, plot.bottom].map(|v| v / PT_PER_MM)
}
