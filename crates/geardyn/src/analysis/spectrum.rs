//! One-sided FFT amplitude spectrum (rustfft), scaled so that a unit-amplitude sine at a bin
//! frequency reads 1: `A_k = 2|X_k| / Σ w_n` (`A_0 = |X_0| / Σ w_n`), with `X_k = Σ w_n x_n e^{−2πikn/N}`.

use std::cell::RefCell;
use std::sync::Arc;

use rustfft::{Fft, FftPlanner, num_complex::Complex};
use serde::Serialize;

crate::choice! {
    /// Window applied before the transform.
    pub enum Window {
        /// No window (w = 1).
        Rectangular = "rectangular" / "rectangular",
        /// Hann, w = sin²(πn/N) (periodic form).
        #[default]
        Hann = "hann" / "Hann",
        /// Hamming, w = 0.54 − 0.46 cos(2πn/N).
        Hamming = "hamming" / "Hamming",
        /// Blackman, w = 0.42 − 0.5 cos(2πn/N) + 0.08 cos(4πn/N).
        Blackman = "blackman" / "Blackman",
    }
}

impl Window {
    /// Weight of sample `n` of `len`.
    #[must_use]
    pub fn weight(self, n: usize, len: usize) -> f64 {
        let x = std::f64::consts::TAU * n as f64 / len as f64;
        match self {
            Self::Rectangular => 1.0,
            Self::Hann => 0.5 - 0.5 * x.cos(),
            Self::Hamming => 0.54 - 0.46 * x.cos(),
            Self::Blackman => 0.42 - 0.5 * x.cos() + 0.08 * (2.0 * x).cos(),
        }
    }
}

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Spectrum {
    /// Angular frequency of each bin in units of the signal's time (for τ signals: ω/ω_n, the
    /// same scale as Ω).
    pub frequency: Vec<f64>,
    /// Amplitude of each bin (unit sine → 1).
    pub amplitude: Vec<f64>,
    /// The window it was taken with.
    pub window: Window,
}

/// Amplitudes below this part of the largest are round-off, not signal: what plots draw as
/// their floor (a line of a periodic record's spectrum is exact to about 10⁻¹⁵ of the largest;
/// Hann's side lobes of a windowed one fall below it within a few dozen bins).
pub const ROUND_OFF_FLOOR: f64 = 1e-12;

/// A spectral peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Angular frequency (signal time units).
    pub frequency: f64,
    /// Amplitude.
    pub amplitude: f64,
}

/// Amplitude spectrum of `signal` sampled every `dt`; with `detrend` the mean is removed first
/// (so the DC bin does not leak through the window into the low bins).
#[must_use]
pub fn amplitude_spectrum(signal: &[f64], dt: f64, window: Window, detrend: bool) -> Spectrum {
    let len = signal.len();
    if len < 2 || !(dt > 0.0) {
        return Spectrum::default();
    }
    let mean = if detrend {
        signal.iter().sum::<f64>() / len as f64
    } else {
        0.0
    };
    let weights: Vec<f64> = (0..len).map(|n| window.weight(n, len)).collect();
    let gain: f64 = weights.iter().sum();
    let mut buffer: Vec<Complex<f64>> = signal
        .iter()
        .zip(&weights)
        .map(|(x, w)| Complex::new((x - mean) * w, 0.0))
        .collect();
    forward_fft(len).process(&mut buffer);
    let bins = len / 2 + 1;
    let resolution = std::f64::consts::TAU / (len as f64 * dt);
    let amplitude = buffer[..bins]
        .iter()
        .enumerate()
        .map(|(k, x)| {
            let one_sided = if k == 0 || (len.is_multiple_of(2) && k == len / 2) {
                1.0
            } else {
                2.0
            };
            one_sided * x.norm() / gain
        })
        .collect();
    Spectrum {
        frequency: (0..bins).map(|k| k as f64 * resolution).collect(),
        amplitude,
        window,
    }
}

/// A forward transform and its length.
type Planned = (usize, Arc<dyn Fft<f64>>);

thread_local! {
    /// This thread's last forward transform and its length: a live window's worker asks for
    /// the same length every quarter second, and planning one costs as much as running it
    /// (for a prime length, Bluestein's twiddles, more). One only, so a session that changes
    /// lengths keeps no plans it does not use.
    static LAST_FFT: RefCell<Option<Planned>> = const { RefCell::new(None) };
}

/// A forward FFT of `len` points: this thread's last one when it has that length.
fn forward_fft(len: usize) -> Arc<dyn Fft<f64>> {
    LAST_FFT.with(|last| {
        let mut last = last.borrow_mut();
        match &*last {
            Some((planned, fft)) if *planned == len => Arc::clone(fft),
            _ => {
                let fft = FftPlanner::new().plan_fft_forward(len);
                *last = Some((len, Arc::clone(&fft)));
                fft
            }
        }
    })
}

/// The spectrum of a record of a motion that may be periodic, with `period` its period in
/// samples when it is periodic and that is a whole number. Periodic: over the longest stretch
/// of whole periods at the record's end with no window, so each harmonic and combination of
/// the motion falls on a bin and is one bin wide (a record that is not a whole number of
/// periods leaks a line into its neighbours). Otherwise over the whole record, with `window`
/// against the leakage of a record that does not repeat. The mean is removed either way.
#[must_use]
pub fn record_spectrum(signal: &[f64], dt: f64, period: Option<usize>, window: Window) -> Spectrum {
    match period.filter(|&p| p > 0 && signal.len() >= p) {
        Some(p) => {
            let whole = signal.len() / p * p;
            amplitude_spectrum(
                &signal[signal.len() - whole..],
                dt,
                Window::Rectangular,
                true,
            )
        }
        None => amplitude_spectrum(signal, dt, window, true),
    }
}

impl Spectrum {
    /// The bin width (angular frequency, signal time units), 0 without bins.
    #[must_use]
    pub fn resolution(&self) -> f64 {
        self.frequency.get(1).copied().unwrap_or(0.0)
    }

    /// The `count` largest local maxima (excluding DC), largest first.
    #[must_use]
    pub fn peaks(&self, count: usize) -> Vec<Peak> {
        let a = &self.amplitude;
        let mut peaks: Vec<Peak> = (1..a.len())
            .filter(|&k| a[k] > a[k - 1] && a.get(k + 1).is_none_or(|next| a[k] >= *next))
            .map(|k| Peak {
                frequency: self.frequency[k],
                amplitude: a[k],
            })
            .collect();
        peaks.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
        peaks.truncate(count);
        peaks
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(amplitude: f64, frequency: f64, dt: f64, len: usize) -> Vec<f64> {
        (0..len)
            .map(|n| amplitude * (frequency * n as f64 * dt).sin())
            .collect()
    }

    /// The thread's last plan serves its own length only: spectra of 1024, 1000 (a plan of
    /// another length) and 1024 points again read their sines' amplitudes on their bins, and
    /// the second 1024-point one is the first, bit for bit.
    #[test]
    fn a_spectrum_after_one_of_another_length_is_its_own() {
        let dt = 0.1;
        let on_bin = |len: usize, bin: f64| bin * std::f64::consts::TAU / (len as f64 * dt);
        let first = amplitude_spectrum(
            &sine(1.0, on_bin(1024, 37.0), dt, 1024),
            dt,
            Window::Hann,
            true,
        );
        let other = amplitude_spectrum(
            &sine(2.0, on_bin(1000, 21.0), dt, 1000),
            dt,
            Window::Hann,
            true,
        );
        let again = amplitude_spectrum(
            &sine(1.0, on_bin(1024, 37.0), dt, 1024),
            dt,
            Window::Hann,
            true,
        );
        assert_eq!((first.amplitude.len(), other.amplitude.len()), (513, 501));
        assert!((first.peaks(1)[0].amplitude - 1.0).abs() < 1e-9);
        assert!((other.peaks(1)[0].amplitude - 2.0).abs() < 1e-9);
        assert!((other.peaks(1)[0].frequency - on_bin(1000, 21.0)).abs() < 1e-12);
        let bits = |s: &Spectrum| s.amplitude.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&again), bits(&first));
    }

    #[test]
    fn unit_sine_on_a_bin_reads_one_with_every_window() {
        let (len, dt) = (1024, 0.1);
        let frequency = 37.0 * std::f64::consts::TAU / (len as f64 * dt);
        for window in [
            Window::Rectangular,
            Window::Hann,
            Window::Hamming,
            Window::Blackman,
        ] {
            let s = amplitude_spectrum(&sine(1.0, frequency, dt, len), dt, window, true);
            let peak = s.peaks(1)[0];
            assert!(
                (peak.amplitude - 1.0).abs() < 1e-9,
                "{window:?}: {}",
                peak.amplitude
            );
            assert!((peak.frequency - frequency).abs() < 1e-12);
        }
    }

    /// A periodic record of 3.5 periods: the whole periods at its end, unwindowed, put each
    /// harmonic on one bin with its exact amplitude and nothing elsewhere; the whole record
    /// with no window leaks every line into its neighbours.
    #[test]
    fn a_periodic_record_over_whole_periods_has_lines_one_bin_wide() {
        let (period, dt) = (64usize, 0.05);
        let omega = std::f64::consts::TAU / (period as f64 * dt);
        let signal: Vec<f64> = (0..(7 * period / 2))
            .map(|n| {
                let t = n as f64 * dt;
                0.7 * (omega * t).sin() + 0.2 * (3.0 * omega * t + 0.4).cos()
            })
            .collect();
        let s = record_spectrum(&signal, dt, Some(period), Window::Hann);
        assert_eq!(s.window, Window::Rectangular);
        assert!(
            (s.resolution() - omega / 3.0).abs() < 1e-12,
            "three periods"
        );
        for (k, a) in s.amplitude.iter().enumerate() {
            let want = match k {
                3 => 0.7,
                9 => 0.2,
                _ => 0.0,
            };
            assert!((a - want).abs() < 1e-12, "bin {k}: {a}");
        }
        let leaky = amplitude_spectrum(&signal, dt, Window::Rectangular, true);
        let beside = leaky.amplitude.iter().filter(|a| **a > 1e-3).count();
        assert!(beside > 10, "{beside} bins above 1e-3");
        // Not periodic: the whole record, windowed.
        let windowed = record_spectrum(&signal, dt, None, Window::Hann);
        assert_eq!(
            (windowed.window, windowed.frequency.len()),
            (Window::Hann, signal.len() / 2 + 1)
        );
    }

    #[test]
    fn hann_scalloping_loss_between_bins_is_at_most_1_42_db() {
        let (len, dt) = (1024, 0.1);
        let frequency = 37.5 * std::f64::consts::TAU / (len as f64 * dt);
        let s = amplitude_spectrum(&sine(2.0, frequency, dt, len), dt, Window::Hann, true);
        let peak = s.peaks(1)[0].amplitude;
        // Hann's worst-case scalloping: 20 log10(peak / true) = −1.42 dB.
        assert!(
            (peak / 2.0 - 10f64.powf(-1.42 / 20.0)).abs() < 2e-3,
            "peak {peak}"
        );
    }

    #[test]
    fn dc_reads_the_mean_without_detrending() {
        let s = amplitude_spectrum(&[3.0; 64], 1.0, Window::Rectangular, false);
        assert!((s.amplitude[0] - 3.0).abs() < 1e-12);
        assert!(s.amplitude[1..].iter().all(|a| a.abs() < 1e-12));
        let detrended = amplitude_spectrum(&[3.0; 64], 1.0, Window::Hann, true);
        assert!(detrended.amplitude.iter().all(|a| a.abs() < 1e-12));
    }
}
