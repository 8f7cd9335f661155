//! A map as a PNG: one block of pixels per cell (row 0 of the grid at the bottom, as on a
//! plot), cells not computed transparent; what the colours and axes mean goes into the PNG's
//! text chunks (`Title`, `Software`, `Description`, `Legend`, `Scenario`).

use super::Grid;
use super::colour::{Legend, Rgb};

/// Pixels of the larger side the picture aims at (blocks are whole pixels).
const TARGET_SIDE: usize = 800;

/// The PNG of `colours` (one per cell of `grid`) with `text` chunks beside the legend's.
///
/// # Errors
/// The encoder's (never for valid sizes).
pub fn png(
    grid: &Grid,
    colours: &[Option<Rgb>],
    legend: &Legend,
    text: &[(&str, String)],
) -> Result<Vec<u8>, png::EncodingError> {
    let (nx, ny) = (grid.x.steps, grid.y.steps);
    let block = (TARGET_SIDE / nx.max(ny)).max(1);
    let (width, height) = (nx * block, ny * block);
    let mut pixels = vec![0_u8; width * height * 4];
    for (index, colour) in colours.iter().enumerate() {
        let Some([r, g, b]) = *colour else { continue };
        let (i, j) = grid.position(index);
        for row in 0..block {
            let y = (ny - 1 - j) * block + row;
            let start = (y * width + i * block) * 4;
            for pixel in pixels[start..start + block * 4].chunks_exact_mut(4) {
                pixel.copy_from_slice(&[r, g, b, 255]);
            }
        }
    }
    let axes = format!(
        "x: {} from {} to {} ({} cells), y: {} from {} to {} ({} cells); row 0 at the bottom",
        grid.x.name, grid.x.from, grid.x.to, nx, grid.y.name, grid.y.from, grid.y.to, ny
    );
    let mut chunks = vec![("Description", axes), ("Legend", legend_text(legend))];
    chunks.extend(text.iter().map(|(k, v)| (*k, v.clone())));
    crate::export::png_with_text(width, height, &pixels, &chunks)
}

/// The legend as lines of text: `name: #rrggbb`, or the scale's label and ends.
#[must_use]
pub fn legend_text(legend: &Legend) -> String {
    let hex = |[r, g, b]: Rgb| format!("#{r:02x}{g:02x}{b:02x}");
    match legend {
        Legend::Categories(entries) => entries
            .iter()
            .map(|(name, colour)| format!("{name}: {}", hex(*colour)))
            .collect::<Vec<_>>()
            .join("\n"),
        Legend::Scale {
            label,
            min,
            max,
            gradient,
        } => format!(
            "{label} from {min} ({}) to {max} ({}); cells without a value grey",
            hex(gradient.eval_continuous(0.0).into_array()),
            hex(gradient.eval_continuous(1.0).into_array())
        ),
    }
}
