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
