//! Decimation for plotting: a time series reduced per pixel column (as rerun's time-series
//! view), and a phase-plane polyline simplified to within a fraction of a pixel.
//!
//! Time series: the samples that fall into one pixel column are replaced by their minimum and
//! maximum, so peaks survive and a plot draws a bounded number of vertices. Where there are
//! more samples than columns the result is an [`Envelope`], the band a min/max line would
//! fill, which a renderer draws as one quad per column instead of two full-height line
//! segments (on a software renderer those segments' pixels are what a frame costs).
//! Non-finite values are skipped (they break no column; a column of only non-finite values
//! yields nothing).

/// A time series reduced to the pixel columns of a plot.
#[derive(Debug, Clone, PartialEq)]
pub enum Decimated {
    /// Few enough samples to draw them all: `(x, y)` in order.
    Points(Vec<[f64; 2]>),
    /// More samples than columns: the band of each column.
    Envelope(Envelope),
}

/// The band of a dense time series: per pixel column with finite samples, the x midway
/// between its first and last sample and the smallest and largest y.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Envelope {
    /// Column positions, ascending.
    pub x: Vec<f64>,
    /// Smallest y of each column.
    pub low: Vec<f64>,
    /// Largest y of each column.
    pub high: Vec<f64>,
}

/// Decimates `(x, y)` points with `x` ascending, visible in `[x_min, x_max]`, to `columns`
/// pixel columns: the points themselves when there are at most two per column, else the
/// per-column [`Envelope`]. Points just outside the range on either side are kept so lines run
/// to the plot's edges.
#[must_use]
pub fn per_column(x: &[f64], y: &[f64], x_min: f64, x_max: f64, columns: usize) -> Decimated {
    let len = x.len().min(y.len());
    if len == 0 || columns == 0 || !(x_max > x_min) {
        return Decimated::Points(Vec::new());
    }
    let start = x[..len].partition_point(|v| *v < x_min).saturating_sub(1);
    let end = (x[..len].partition_point(|v| *v <= x_max) + 1).min(len);
    if end - start <= 2 * columns {
        return Decimated::Points(
            (start..end)
                .filter(|&i| y[i].is_finite())
                .map(|i| [x[i], y[i]])
                .collect(),
        );
    }
    let width = (x_max - x_min) / columns as f64;
    // Mean sample spacing: for an evenly sampled x it says where each column ends, so the
    // search reads one or two values of x rather than galloping over it.
    let spacing = (x[end - 1] - x[start]) / (end - 1 - start) as f64;
    let mut band = Envelope::default();
    let mut i = start;
    while i < end {
        // This column's samples: those left of the next column's edge (x ascending).
        let column = ((x[i] - x_min) / width).floor();
        let edge = x_min + (column + 1.0) * width;
        let guess = if spacing > 0.0 && spacing.is_finite() {
            ((edge - x[i]) / spacing).max(0.0) as usize
        } else {
            0
        };
        let stop = i + 1 + partition_near(&x[i + 1..end], edge, guess);
        if let Some((low, high)) = extremes(&y[i..stop]) {
            band.x.push(0.5 * (x[i] + x[stop - 1]));
            band.low.push(low);
            band.high.push(high);
        }
        i = stop;
    }
    Decimated::Envelope(band)
}

/// Number of leading values below `edge` in ascending `values`, searched from the front with
/// doubling steps (the answer is near the front, and this stays in cache).
fn gallop(values: &[f64], edge: f64) -> usize {
    let mut bound = 1;
    while bound < values.len() && values[bound - 1] < edge {
        bound *= 2;
    }
    let from = bound / 2;
    let to = bound.min(values.len());
    from + values[from..to].partition_point(|v| *v < edge)
}

/// Number of leading values below `edge` in ascending `values`, searched outwards from `guess`
/// with doubling steps (exact in one or two reads when the guess is right).
fn partition_near(values: &[f64], edge: f64, guess: usize) -> usize {
    let guess = guess.min(values.len());
    if guess < values.len() && values[guess] < edge {
        return guess + 1 + gallop(&values[guess + 1..], edge);
    }
    // The answer is at most `guess`: step back until a value below the edge (or the front).
    let mut step = 1;
    while step <= guess && values[guess - step] >= edge {
        step *= 2;
    }
    let low = guess.saturating_sub(step);
    let high = guess - step / 2;
    low + values[low..high].partition_point(|v| *v < edge)
}

/// The smallest and the largest finite value, if any is finite.
fn extremes(values: &[f64]) -> Option<(f64, f64)> {
    // Four independent lanes of plain comparisons (NaN never wins one), which compile to
    // vector min/max; infinities, if any, take the careful path below.
    let (mut low, mut high) = ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]);
    let chunks = values.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for lane in 0..4 {
            let v = chunk[lane];
            low[lane] = if v < low[lane] { v } else { low[lane] };
            high[lane] = if v > high[lane] { v } else { high[lane] };
        }
    }
    for &v in rest {
        low[0] = if v < low[0] { v } else { low[0] };
        high[0] = if v > high[0] { v } else { high[0] };
    }
    let low = low.into_iter().fold(f64::INFINITY, f64::min);
    let high = high.into_iter().fold(f64::NEG_INFINITY, f64::max);
    if low.is_finite() && high.is_finite() {
        return Some((low, high));
    }
    let (low, high) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    (low <= high).then_some((low, high))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn envelope(decimated: Decimated) -> Envelope {
        match decimated {
            Decimated::Envelope(band) => band,
            Decimated::Points(p) => panic!("expected an envelope, got {} points", p.len()),
        }
    }

    #[test]
    fn a_spike_survives_decimation() {
        let x: Vec<f64> = (0..100_000).map(f64::from).collect();
        let mut y = vec![0.0; x.len()];
        y[54_321] = 7.0;
        let band = envelope(per_column(&x, &y, 0.0, 99_999.0, 500));
        assert!(band.x.len() <= 500 + 2);
        let k = band
            .high
            .iter()
            .position(|v| *v == 7.0)
            .expect("spike kept");
        // The spike's column is the one around x = 54 321 (200 samples per column).
        assert!((band.x[k] - 54_321.0).abs() < 200.0, "{}", band.x[k]);
        assert_eq!(band.high.iter().filter(|v| **v != 0.0).count(), 1);
    }

    #[test]
    fn few_points_pass_through_unchanged() {
        let out = per_column(&[0.0, 1.0, 2.0], &[1.0, 2.0, 3.0], 0.0, 2.0, 100);
        assert_eq!(
            out,
            Decimated::Points(vec![[0.0, 1.0], [1.0, 2.0], [2.0, 3.0]])
        );
    }

    #[test]
    fn all_non_finite_breaks_nothing() {
        let x: Vec<f64> = (0..1000).map(f64::from).collect();
        let y = vec![f64::NAN; 1000];
        assert_eq!(
            envelope(per_column(&x, &y, 0.0, 999.0, 10)),
            Envelope::default()
        );
    }

    #[test]
    fn gallop_agrees_with_a_binary_search() {
        let values: Vec<f64> = (0..1000).map(|k| f64::from(k / 3)).collect();
        for edge in [-1.0, 0.0, 0.5, 1.0, 7.0, 100.0, 332.5, 333.0, 400.0] {
            for start in [0, 1, 500, 999, 1000] {
                let slice = &values[start..];
                assert_eq!(gallop(slice, edge), slice.partition_point(|v| *v < edge));
            }
        }
    }

    proptest::proptest! {
        /// Unevenly spaced x (gaps, repeats): the columns are those of a plain linear scan.
        #[test]
        fn columns_of_any_sampling_are_those_of_a_linear_scan(
            gaps in proptest::collection::vec(proptest::prop_oneof![proptest::strategy::Just(0.0), 0.0..1.0f64, 5.0..50.0f64], 50..3000),
            window in (0.0..0.5f64, 0.5..1.0f64),
            columns in 1usize..300,
        ) {
            let x: Vec<f64> = gaps.iter().scan(0.0, |t, g| { *t += g; Some(*t) }).collect();
            let y: Vec<f64> = (0..x.len()).map(|k| (k as f64 * 0.37).sin()).collect();
            let span = x[x.len() - 1];
            let (x_min, x_max) = (window.0 * span, window.1 * span);
            proptest::prop_assume!(x_max > x_min);
            let Decimated::Envelope(band) = per_column(&x, &y, x_min, x_max, columns) else {
                return Ok(());
            };
            // The reference: the same column rule, each column's end found by walking.
            let start = x.partition_point(|v| *v < x_min).saturating_sub(1);
            let end = (x.partition_point(|v| *v <= x_max) + 1).min(x.len());
            let width = (x_max - x_min) / columns as f64;
            let mut expected = Envelope::default();
            let mut i = start;
            while i < end {
                let edge = x_min + (((x[i] - x_min) / width).floor() + 1.0) * width;
                let stop = i + 1 + x[i + 1..end].iter().take_while(|v| **v < edge).count();
                let (low, high) = extremes(&y[i..stop]).expect("finite");
                expected.x.push(0.5 * (x[i] + x[stop - 1]));
                expected.low.push(low);
                expected.high.push(high);
                i = stop;
            }
            proptest::prop_assert_eq!(band, expected);
        }
    }

    #[test]
    fn a_search_from_any_guess_agrees_with_a_binary_search() {
        let values: Vec<f64> = (0..300).map(|k| f64::from(k / 3)).collect();
        for edge in [-1.0, 0.0, 0.5, 1.0, 7.0, 50.0, 99.0, 99.5, 100.0, 400.0] {
            for guess in [0, 1, 2, 3, 50, 149, 150, 151, 299, 300, 5000] {
                assert_eq!(
                    partition_near(&values, edge, guess),
                    values.partition_point(|v| *v < edge),
                    "edge {edge}, guess {guess}"
                );
            }
        }
        assert_eq!(partition_near(&[], 1.0, 3), 0);
    }

    #[test]
    fn the_envelope_bounds_every_sample_of_its_column() {
        let x: Vec<f64> = (0..10_000).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| (v * 0.37).sin()).collect();
        let band = envelope(per_column(&x, &y, 0.0, 9_999.0, 50));
        // 50 columns, and the last sample (x = x_max) starts one more.
        assert_eq!(band.x.len(), 51);
        assert!(band.x.windows(2).all(|w| w[0] < w[1]));
        // Column k holds samples 200k .. 200k + 199 (with the edge points on either side).
        for (k, (low, high)) in band.low.iter().zip(&band.high).enumerate() {
            if k >= 50 {
                break;
            }
            let column = &y[200 * k..200 * k + 199];
            let (lo, hi) = extremes(column).expect("finite");
            assert!(*low <= lo && *high >= hi, "column {k}");
        }
    }
}

/// Polyline simplification for phase portraits, by the sleeve (cone-intersection) method of
/// Zhao and Saalfeld (1997): a point is dropped when one straight segment from the last kept
/// point to a later one passes within `tolerance` pixels of it, so a curve traced many times
/// over draws with few vertices and keeps its shape: every dropped point lies within about
/// `tolerance` (at most √2 · `tolerance`) of the drawn line. The work is one pass, O(n).
///
/// `cell` is the data units per pixel along x and y; before the plot has a transform (`cell`
/// not positive) only non-finite points are dropped, as always.
#[must_use]
pub fn simplify_polyline(points: &[[f64; 2]], cell: [f64; 2], tolerance: f64) -> Vec<[f64; 2]> {
    let finite = points
        .iter()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .copied();
    if !(cell[0] > 0.0 && cell[1] > 0.0 && tolerance > 0.0) {
        return finite.collect();
    }
    let in_pixels = |p: [f64; 2]| [p[0] / cell[0], p[1] / cell[1]];
    let mut kept: Vec<[f64; 2]> = Vec::new();
    let mut sleeve: Option<Sleeve> = None;
    let mut previous: Option<[f64; 2]> = None;
    for point in finite {
        match (&mut sleeve, previous) {
            (Some(s), Some(prev)) => {
                if !s.admits(in_pixels(point), tolerance) {
                    kept.push(prev);
                    let mut fresh = Sleeve::from(in_pixels(prev));
                    fresh.admits(in_pixels(point), tolerance);
                    *s = fresh;
                }
            }
            _ => {
                kept.push(point);
                sleeve = Some(Sleeve::from(in_pixels(point)));
            }
        }
        previous = Some(point);
    }
    if let Some(last) = previous
        && kept.last() != Some(&last)
    {
        kept.push(last);
    }
    kept
}

/// The wedge of directions, seen from the last kept point, along which one straight segment
/// passes within the tolerance of every point taken since. Directions are unit vectors (no
/// trigonometry per point); the wedge is never wider than π.
struct Sleeve {
    origin: [f64; 2],
    /// Clockwise and counter-clockwise edges of the wedge, once a point lies beyond the
    /// tolerance.
    wedge: Option<([f64; 2], [f64; 2])>,
    /// Farthest distance from the origin so far (px).
    reach: f64,
}

/// z of `a × b`: positive when `b` is counter-clockwise of `a`.
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

impl From<[f64; 2]> for Sleeve {
    fn from(origin: [f64; 2]) -> Self {
        Self {
            origin,
            wedge: None,
            reach: 0.0,
        }
    }
}

impl Sleeve {
    /// Takes `point` (px) into the sleeve if one segment can still cover it, narrowing the wedge.
    fn admits(&mut self, point: [f64; 2], tolerance: f64) -> bool {
        let (dx, dy) = (point[0] - self.origin[0], point[1] - self.origin[1]);
        let distance = dx.hypot(dy);
        if distance < self.reach - tolerance {
            // The curve turns back towards the origin: a segment cannot follow it.
            return false;
        }
        if distance <= tolerance {
            // Near the origin: fine while every point is, but once the sleeve has a direction
            // such a point cannot end the segment (the farther ones would miss it).
            return self.wedge.is_none();
        }
        self.reach = self.reach.max(distance);
        let direction = [dx / distance, dy / distance];
        // The directions within the tolerance of this point: ± asin(tolerance / distance).
        let (sin, cos) = (
            tolerance / distance,
            (1.0 - (tolerance / distance).powi(2)).sqrt(),
        );
        let [x, y] = direction;
        let clockwise = [x * cos + y * sin, y * cos - x * sin];
        let counter = [x * cos - y * sin, y * cos + x * sin];
        match &mut self.wedge {
            None => self.wedge = Some((clockwise, counter)),
            Some((low, high)) => {
                if cross(*low, direction) < 0.0 || cross(direction, *high) < 0.0 {
                    return false;
                }
                if cross(*low, clockwise) > 0.0 {
                    *low = clockwise;
                }
                if cross(counter, *high) > 0.0 {
                    *high = counter;
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod simplify_tests {
    use super::*;

    /// Distance (px) from `p` to the segment `a`–`b`.
    fn to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
        let length2 = ux * ux + uy * uy;
        let t = if length2 > 0.0 {
            (((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / length2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p[0] - a[0] - t * ux).hypot(p[1] - a[1] - t * uy)
    }

    /// Largest distance of an original point from the kept segment that replaces it.
    fn worst_deviation(original: &[[f64; 2]], kept: &[[f64; 2]]) -> f64 {
        let mut j = 0;
        let mut worst: f64 = 0.0;
        for p in original {
            if j + 1 < kept.len() && *p == kept[j + 1] {
                j += 1;
                continue;
            }
            if j + 1 < kept.len() {
                worst = worst.max(to_segment(*p, kept[j], kept[j + 1]));
            }
        }
        worst
    }

    #[test]
    fn a_circle_traced_many_times_keeps_few_vertices_within_the_tolerance() {
        // Radius 100 px, 10 turns of 10 000 points each.
        let circle: Vec<[f64; 2]> = (0..100_000)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 10_000.0;
                [100.0 * a.cos(), 100.0 * a.sin()]
            })
            .collect();
        let kept = simplify_polyline(&circle, [1.0, 1.0], 0.5);
        // A chord of a 100 px circle stays within 0.5 px over 2·acos(1 − 0.005) ≈ 0.2 rad:
        // about 32 vertices per turn at best.
        assert!(kept.len() < 10 * 64, "{}", kept.len());
        assert!(kept.len() > 10 * 25, "{}", kept.len());
        assert!(worst_deviation(&circle, &kept) <= 0.5 * 2f64.sqrt());
        assert_eq!(kept.first(), circle.first());
        assert_eq!(kept.last(), circle.last());
    }

    #[test]
    fn a_random_walk_stays_within_the_tolerance() {
        // Deterministic pseudo-random walk with sharp turns and reversals.
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut at = [0.0, 0.0];
        let walk: Vec<[f64; 2]> = (0..50_000)
            .map(|_| {
                at = [at[0] + 3.0 * next(), at[1] + 3.0 * next()];
                at
            })
            .collect();
        // Cells of 0.5 × 2 data units per pixel: the tolerance holds in pixels.
        let kept = simplify_polyline(&walk, [0.5, 2.0], 0.5);
        let px = |p: &[f64; 2]| [p[0] / 0.5, p[1] / 2.0];
        let (walk_px, kept_px): (Vec<_>, Vec<_>) =
            (walk.iter().map(px).collect(), kept.iter().map(px).collect());
        let worst = worst_deviation(&walk_px, &kept_px);
        assert!(worst <= 0.5 * 2f64.sqrt() + 1e-9, "{worst}");
        assert!(kept.len() < walk.len());
    }

    proptest::proptest! {
        #[test]
        fn any_polyline_stays_within_the_tolerance(
            points in proptest::collection::vec((-100.0..100.0f64, -100.0..100.0f64), 2..400),
            cell in (0.05..5.0f64, 0.05..5.0f64),
            tolerance in 0.1..2.0f64,
        ) {
            let line: Vec<[f64; 2]> = points.iter().map(|&(x, y)| [x, y]).collect();
            let kept = simplify_polyline(&line, [cell.0, cell.1], tolerance);
            let px = |p: &[f64; 2]| [p[0] / cell.0, p[1] / cell.1];
            let (line_px, kept_px): (Vec<_>, Vec<_>) =
                (line.iter().map(px).collect(), kept.iter().map(px).collect());
            let worst = worst_deviation(&line_px, &kept_px);
            proptest::prop_assert!(worst <= tolerance * 2f64.sqrt() + 1e-9, "{worst}");
            proptest::prop_assert_eq!(kept.first(), line.first());
            proptest::prop_assert_eq!(kept.last(), line.last());
        }
    }

    #[test]
    fn a_reversal_keeps_its_turning_point() {
        let there_and_back = [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0], [5.0, 0.0], [2.0, 0.0]];
        let kept = simplify_polyline(&there_and_back, [1.0, 1.0], 0.5);
        assert!(kept.contains(&[10.0, 0.0]), "{kept:?}");
    }

    #[test]
    fn without_a_transform_only_non_finite_points_go() {
        let points = [[0.0, 1.0], [f64::NAN, 2.0], [1.0, 3.0]];
        assert_eq!(
            simplify_polyline(&points, [0.0, 0.0], 0.5),
            vec![[0.0, 1.0], [1.0, 3.0]]
        );
    }
}
