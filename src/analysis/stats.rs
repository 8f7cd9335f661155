//! Running statistics of a signal (peak-to-peak, mean, RMS), in one pass, no storage.

/// Accumulates min, max, mean and RMS of a stream of values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunningStats {
    count: u64,
    sum: f64,
    sum_squares: f64,
    min: f64,
    max: f64,
}

impl Default for RunningStats {
    fn default() -> Self {
        Self {
            count: 0,
            sum: 0.0,
            sum_squares: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl RunningStats {
    /// Adds one value.
    #[inline]
    pub fn push(&mut self, value: f64) {
        self.count += 1;
        self.sum += value;
        self.sum_squares += value * value;
        self.min = self.min.min(value);
        self.max = self.max.max(value);
    }

    /// Number of values.
    #[must_use]
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Mean (NaN when empty).
    #[must_use]
    pub fn mean(&self) -> f64 {
        self.sum / self.count as f64
    }

    /// Peak-to-peak `max − min` (0 when empty).
    #[must_use]
    pub fn peak_to_peak(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.max - self.min
        }
    }

    /// Smallest value.
    #[must_use]
    pub fn min(&self) -> f64 {
        self.min
    }

    /// Largest value.
    #[must_use]
    pub fn max(&self) -> f64 {
        self.max
    }

    /// RMS of the fluctuation about the mean, sqrt(mean(x²) − mean(x)²).
    #[must_use]
    pub fn rms_fluctuation(&self) -> f64 {
        let mean = self.mean();
        (self.sum_squares / self.count as f64 - mean * mean)
            .max(0.0)
            .sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_has_rms_one_over_root_two_and_peak_to_peak_two() {
        let mut s = RunningStats::default();
        for n in 0..1000 {
            s.push(5.0 + (std::f64::consts::TAU * n as f64 / 1000.0).sin());
        }
        assert!((s.rms_fluctuation() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9);
        assert!((s.peak_to_peak() - 2.0).abs() < 1e-4);
        assert!((s.mean() - 5.0).abs() < 1e-12);
    }
}
