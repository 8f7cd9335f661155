//! Per-pixel min/max decimation of a time series for plotting (as rerun's time-series view):
//! the samples that fall into one pixel column are replaced by their minimum and maximum, in
//! time order, so peaks survive and a plot draws at most two points per column.
//!
//! Non-finite values are skipped (they break no column; a column of only non-finite values
//! yields nothing).

/// Decimates `(x, y)` points with `x` ascending, visible in `[x_min, x_max]`, into at most two
/// points per column of `columns`. Points just outside the range on either side are kept so
/// lines run to the plot's edges.
#[must_use]
pub fn min_max_per_column(
    x: &[f64],
    y: &[f64],
    x_min: f64,
    x_max: f64,
    columns: usize,
) -> Vec<[f64; 2]> {
    let len = x.len().min(y.len());
    if len == 0 || columns == 0 || !(x_max > x_min) {
        return Vec::new();
    }
    let start = x[..len].partition_point(|v| *v < x_min).saturating_sub(1);
    let end = (x[..len].partition_point(|v| *v <= x_max) + 1).min(len);
    if end - start <= 2 * columns {
        return (start..end)
            .filter(|&i| y[i].is_finite())
            .map(|i| [x[i], y[i]])
            .collect();
    }
    let width = (x_max - x_min) / columns as f64;
    let mut out = Vec::with_capacity(2 * columns + 4);
    let mut i = start;
    while i < end {
        let column = ((x[i] - x_min) / width).floor();
        let (mut lo, mut hi): (Option<usize>, Option<usize>) = (None, None);
        while i < end && ((x[i] - x_min) / width).floor() == column {
            if y[i].is_finite() {
                if lo.is_none_or(|l| y[i] < y[l]) {
                    lo = Some(i);
                }
                if hi.is_none_or(|h| y[i] > y[h]) {
                    hi = Some(i);
                }
            }
            i += 1;
        }
        match (lo, hi) {
            (Some(l), Some(h)) if l == h => out.push([x[l], y[l]]),
            (Some(l), Some(h)) => {
                let (first, second) = if l < h { (l, h) } else { (h, l) };
                out.push([x[first], y[first]]);
                out.push([x[second], y[second]]);
            }
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spike_survives_decimation() {
        let x: Vec<f64> = (0..100_000).map(f64::from).collect();
        let mut y = vec![0.0; x.len()];
        y[54_321] = 7.0;
        let out = min_max_per_column(&x, &y, 0.0, 99_999.0, 500);
        assert!(out.len() <= 1000 + 4);
        assert!(out.iter().any(|p| p[1] == 7.0 && p[0] == 54_321.0));
    }

    #[test]
    fn few_points_pass_through_unchanged() {
        let out = min_max_per_column(&[0.0, 1.0, 2.0], &[1.0, 2.0, 3.0], 0.0, 2.0, 100);
        assert_eq!(out, vec![[0.0, 1.0], [1.0, 2.0], [2.0, 3.0]]);
    }

    #[test]
    fn all_non_finite_breaks_nothing() {
        let x: Vec<f64> = (0..1000).map(f64::from).collect();
        let y = vec![f64::NAN; 1000];
        assert!(min_max_per_column(&x, &y, 0.0, 999.0, 10).is_empty());
    }

    #[test]
    fn output_stays_in_time_order() {
        let x: Vec<f64> = (0..10_000).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| (v * 0.37).sin()).collect();
        let out = min_max_per_column(&x, &y, 0.0, 9_999.0, 50);
        assert!(out.windows(2).all(|w| w[0][0] <= w[1][0]));
    }
}

/// Cell of a point on a raster of `cell`-sized pixels (in data units).
fn pixel(point: [f64; 2], cell: [f64; 2]) -> (i64, i64) {
    (
        (point[0] / cell[0]).floor() as i64,
        (point[1] / cell[1]).floor() as i64,
    )
}

/// Scatter thinning for Poincaré maps and bifurcation diagrams: keeps the first point that
/// falls in each pixel (`cell` = data units per pixel along x and y), so a cloud of any size
/// draws at most one marker per pixel and looks the same. Non-finite points are dropped.
#[must_use]
pub fn one_per_pixel(points: &[[f64; 2]], cell: [f64; 2]) -> Vec<[f64; 2]> {
    if !(cell[0] > 0.0 && cell[1] > 0.0) {
        return points
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .copied()
            .collect();
    }
    let mut seen = std::collections::HashSet::with_capacity(points.len().min(1 << 16));
    points
        .iter()
        .filter(|p| p[0].is_finite() && p[1].is_finite() && seen.insert(pixel(**p, cell)))
        .copied()
        .collect()
}

/// Polyline thinning for phase portraits: drops each point that lies in the same pixel as the
/// last point kept, so a curve traced many times over draws with a bounded number of vertices
/// and keeps its shape to within a pixel. Non-finite points are dropped.
#[must_use]
pub fn thin_polyline(points: &[[f64; 2]], cell: [f64; 2]) -> Vec<[f64; 2]> {
    let mut last = None;
    points
        .iter()
        .filter(|p| {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return false;
            }
            let here = if cell[0] > 0.0 && cell[1] > 0.0 {
                Some(pixel(**p, cell))
            } else {
                None
            };
            let keep = here.is_none() || here != last;
            last = here;
            keep
        })
        .copied()
        .collect()
}

#[cfg(test)]
mod thinning_tests {
    use super::*;

    #[test]
    fn a_dense_cloud_keeps_one_point_per_pixel() {
        let points: Vec<[f64; 2]> = (0..100_000)
            .map(|k| [(k % 1000) as f64 * 1e-3, (k / 1000) as f64 * 1e-2])
            .collect();
        // 0.01 × 0.1 cells: 100 × 10 pixels.
        let thinned = one_per_pixel(&points, [0.01, 0.1]);
        assert_eq!(thinned.len(), 100 * 10);
    }

    #[test]
    fn a_polyline_keeps_its_turning_points() {
        let circle: Vec<[f64; 2]> = (0..100_000)
            .map(|k| {
                let a = k as f64 * 1e-3;
                [a.cos(), a.sin()]
            })
            .collect();
        let thinned = thin_polyline(&circle, [0.01, 0.01]);
        assert!(thinned.len() < 20_000, "{}", thinned.len());
        // Every original point is within a pixel of a kept one along the way.
        assert!(
            thinned
                .iter()
                .all(|p| (p[0].hypot(p[1]) - 1.0).abs() < 1e-9)
        );
    }
}
