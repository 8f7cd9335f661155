//! The least span of an automatic range, the same in the window and in a figure: without it
//! a motion that repeats to round-off, or to the last digits of a slowly settling transient
//! (a period-1 orbit's Poincaré point, a flat line), is zoomed into 10⁻¹¹ and drawn as a
//! cloud with every tick label the same; with it a period-n orbit shows n points.

/// Least span of an automatic range, as a fraction of the physical scale: 0.1 % of the backlash
/// (b_c) for a length, of b_c per unit τ for a rate. Round-off is 10⁻¹¹ of it; the smallest real
/// motion worth a plot (a period-1 orbit far below resonance) is a few per cent.
pub const RANGE_FLOOR: f64 = 1e-3;

/// The range an automatic axis over data from `low` to `high` must at least show, centred on
/// the data: [`RANGE_FLOOR`] × `scale` (the size of b_c, or b_c per unit τ, in the axis's
/// unit; `None` for an axis without one) and 10⁻³ of the data's magnitude. `None` where the
/// data span it already.
#[must_use]
pub fn floor(low: f64, high: f64, scale: Option<f64>) -> Option<(f64, f64)> {
    let least = scale
        .map_or(0.0, |s| RANGE_FLOOR * s.abs())
        .max(1e-3 * low.abs().max(high.abs()));
    let centre = 0.5 * (low + high);
    (high - low < least).then_some((centre - 0.5 * least, centre + 0.5 * least))
}
