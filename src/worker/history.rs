//! The samples a live run has streamed so far, in bounded ring buffers, and what the panels and
//! the exports derive from them.
//!
//! Memory bound: every series (τ and each observable) shows the last [`HISTORY_CAP`] samples;
//! the strobe list the last [`STROBE_CAP`] Poincaré samples. A buffer stores at most twice its
//! cap and, when full, moves its newest `cap` values to the front, so the shown values stay one
//! contiguous slice (plots borrow it without copying) and each value is moved at most once
//! (the live view streams over a million samples a second). A coupled run (15 observables plus
//! τ) therefore stays below 16 · 2 · 2^18 · 8 B = 64 MiB of samples however long it runs, plus
//! 2 · 2^16 strobe rows of ≈ 0.18 kB (23 MiB); the overlay mode (a coupled run and an
//! uncoupled one of 11 series) below ≈ 150 MiB in all.

use std::time::Duration;

use crate::analysis::{Classification, Spectrum, amplitude_spectrum};
use crate::export;
use crate::model::observables::Scales;
use crate::model::{Coefficients, Observable};
use crate::scenario::Scenario;
use crate::simulation::{Chunk, RunReport, Session};

/// Samples kept per series: 2^18 (1024 mesh periods at 256 steps per period).
pub const HISTORY_CAP: usize = 1 << 18;

/// Poincaré (strobe) samples kept per run: 2^16.
pub const STROBE_CAP: usize = 1 << 16;

/// A bounded buffer that shows the newest `cap` values as one contiguous slice (see the module
/// docs for how it stays bounded).
#[derive(Debug, Clone, PartialEq)]
pub struct Ring<T> {
    data: Vec<T>,
    cap: usize,
    pushed: u64,
}

impl<T: Clone> Ring<T> {
    /// An empty buffer keeping the last `cap` values (at least 1).
    #[must_use]
    pub fn with_cap(cap: usize) -> Self {
        Self {
            data: Vec::new(),
            cap: cap.max(1),
            pushed: 0,
        }
    }

    /// Appends values, dropping the oldest beyond the cap.
    pub fn extend_from_slice(&mut self, values: &[T]) {
        self.pushed += values.len() as u64;
        let tail = &values[values.len().saturating_sub(self.cap)..];
        if self.data.len() + tail.len() > self.max_len() {
            let keep = (self.cap - tail.len()).min(self.data.len());
            self.data.drain(..self.data.len() - keep);
        }
        self.data.extend_from_slice(tail);
    }

    /// Appends one value.
    pub fn push(&mut self, value: T) {
        self.extend_from_slice(std::slice::from_ref(&value));
    }

    /// The kept values, oldest first.
    #[must_use]
    pub fn as_slice(&self) -> &[T] {
        &self.data[self.data.len().saturating_sub(self.cap)..]
    }

    /// Number of kept values (at most the cap).
    #[must_use]
    pub fn len(&self) -> usize {
        self.data.len().min(self.cap)
    }

    /// Whether nothing is kept.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Values dropped so far to respect the cap.
    #[must_use]
    pub fn dropped(&self) -> u64 {
        self.pushed - self.len() as u64
    }

    /// The cap.
    #[must_use]
    pub fn cap(&self) -> usize {
        self.cap
    }

    /// The most values this buffer stores at once: twice the cap.
    #[must_use]
    pub fn max_len(&self) -> usize {
        2 * self.cap
    }

    /// Values stored now (shown ones and the ones waiting to be moved out).
    #[must_use]
    pub fn stored(&self) -> usize {
        self.data.len()
    }
}

/// One strobe sample: grid index, τ and every observable (dimensionless).
pub type StrobeSample = (u64, f64, Vec<f64>);

/// What the worker says about a run when it starts.
#[derive(Debug, Clone)]
pub struct RunInfo {
    /// "coupled", "uncoupled" or the model's description.
    pub label: String,
    /// The scenario the run integrates.
    pub scenario: Scenario,
    /// Its dimensionless coefficients.
    pub coefficients: Coefficients,
    /// The model's observables (the columns of each chunk).
    pub observables: Vec<Observable>,
    /// Step size h (τ).
    pub step: f64,
    /// Strobe period (τ).
    pub strobe_period: f64,
    /// Kept-sample stride of the chunks (grid steps).
    pub stride: u64,
}

impl RunInfo {
    /// The description of a freshly started `session` of `scenario`, with whole-grid chunks.
    #[must_use]
    pub fn of_session(label: String, scenario: &Scenario, session: &Session) -> Self {
        let strobe = session.strobe_steps(scenario.run.strobe);
        Self {
            label,
            scenario: scenario.clone(),
            coefficients: session.coefficients().clone(),
            observables: session.model().observables(),
            step: session.step_size(),
            strobe_period: strobe as f64 * session.step_size(),
            stride: 1,
        }
    }

    /// Display scales (b_c, ω_n, k_m b_c) of this run.
    #[must_use]
    pub fn scales(&self) -> Scales {
        let p = &self.scenario.params;
        export::scales(&self.coefficients, p.reference_length, p.mesh_stiffness)
    }

    /// Index of the observable called `key`.
    #[must_use]
    pub fn observable_index(&self, key: &str) -> Option<usize> {
        self.observables.iter().position(|o| o.key == key)
    }
}

/// The background analysis of a run (from [`crate::simulation::run`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// The response.
    pub classification: Classification,
    /// λ and its standard error per strobe period, if computed.
    pub lyapunov_per_period: Option<(f64, f64)>,
    /// Contact regime of each mesh ("no impact", "double-sided impact", …).
    pub contact: Vec<String>,
    /// Peak-to-peak of the analysed observable over the recorded window (dimensionless).
    pub amplitude: f64,
    /// Key of the analysed observable.
    pub observable: String,
    /// Wall time of the analysis.
    pub elapsed: Duration,
    /// Warnings of the run (coarse steps, …).
    pub warnings: Vec<String>,
}

impl Status {
    /// The status of a finished run.
    #[must_use]
    pub fn of(report: &RunReport) -> Self {
        Self {
            classification: report.classification,
            lyapunov_per_period: report.lyapunov_per_period(),
            contact: report
                .contact
                .iter()
                .map(|c| c.regime.label().to_string())
                .collect(),
            amplitude: report
                .history
                .stats
                .get(report.observable)
                .map_or(f64::NAN, |s| s.peak_to_peak()),
            observable: report.observables[report.observable].key.clone(),
            elapsed: report.elapsed,
            warnings: report.warnings.clone(),
        }
    }
}

/// The streamed samples of one run.
#[derive(Debug, Clone)]
pub struct RunHistory {
    /// What runs.
    pub info: RunInfo,
    /// τ of each kept sample.
    pub tau: Ring<f64>,
    /// One buffer per observable, aligned with `tau`.
    pub columns: Vec<Ring<f64>>,
    /// Poincaré samples.
    pub strobes: Ring<StrobeSample>,
    /// Why the run stopped, if it diverged.
    pub diverged: Option<String>,
    /// The background analysis, once it has finished.
    pub status: Option<Status>,
    /// Grid steps streamed so far.
    pub samples_received: u64,
}

impl RunHistory {
    /// An empty history of a run.
    #[must_use]
    pub fn new(info: RunInfo) -> Self {
        Self::with_caps(info, HISTORY_CAP, STROBE_CAP)
    }

    /// An empty history with other caps (tests).
    #[must_use]
    pub fn with_caps(info: RunInfo, history_cap: usize, strobe_cap: usize) -> Self {
        let columns = vec![Ring::with_cap(history_cap); info.observables.len()];
        Self {
            info,
            tau: Ring::with_cap(history_cap),
            columns,
            strobes: Ring::with_cap(strobe_cap),
            diverged: None,
            status: None,
            samples_received: 0,
        }
    }

    /// Appends a chunk.
    pub fn absorb(&mut self, chunk: Chunk) {
        let Chunk {
            tau,
            values,
            strobes,
            diverged,
            ..
        } = chunk;
        self.samples_received += tau.len() as u64;
        self.tau.extend_from_slice(&tau);
        for (ring, column) in self.columns.iter_mut().zip(&values) {
            ring.extend_from_slice(column);
        }
        for strobe in strobes {
            self.strobes.push(strobe);
        }
        if let Some(e) = diverged {
            self.diverged = Some(e.to_string());
        }
    }

    /// The kept samples of one observable.
    #[must_use]
    pub fn column(&self, index: usize) -> &[f64] {
        self.columns.get(index).map_or(&[], Ring::as_slice)
    }

    /// The kept samples as an engine chunk (what [`export::history_csv`] and
    /// [`export::poincare_csv`] read).
    #[must_use]
    pub fn chunk(&self) -> Chunk {
        Chunk {
            tau: self.tau.as_slice().to_vec(),
            values: self.columns.iter().map(|c| c.as_slice().to_vec()).collect(),
            strobes: self.strobes.as_slice().to_vec(),
            ..Chunk::default()
        }
    }

    /// Amplitude spectrum of observable `index` over the newest `max_len` samples (rounded
    /// down to a power of two), with the scenario's window.
    #[must_use]
    pub fn spectrum(&self, index: usize, max_len: usize) -> Spectrum {
        let column = self.column(index);
        let len = column.len().min(max_len);
        let len = if len < 2 {
            len
        } else {
            1 << (usize::BITS - 1 - len.leading_zeros())
        };
        let signal = &column[column.len() - len..];
        amplitude_spectrum(
            signal,
            self.info.step * self.info.stride as f64,
            self.info.scenario.run.window,
            true,
        )
    }

    /// The kept samples as a run report, so the engine's own export functions write them.
    /// Only the fields those functions read are meaningful; `spectrum` is the one given.
    #[must_use]
    pub fn report(&self, spectrum: Spectrum) -> RunReport {
        let info = &self.info;
        let observable = info
            .observable_index(&info.scenario.run.observable)
            .unwrap_or(0);
        RunReport {
            scenario: info.scenario.clone(),
            coefficients: info.coefficients.clone(),
            observables: info.observables.clone(),
            observable,
            history: self.chunk(),
            peaks: spectrum.peaks(5),
            spectrum,
            lyapunov: None,
            strobe_period: info.strobe_period,
            classification: self
                .status
                .as_ref()
                .map_or(Classification::QuasiPeriodic, |s| s.classification),
            contact: Vec::new(),
            diverged: None,
            cancelled: false,
            elapsed: Duration::ZERO,
            warnings: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_keeps_the_newest_values_and_stays_bounded() {
        let mut ring = Ring::with_cap(8);
        for k in 0..1000 {
            ring.push(k);
            assert!(ring.stored() <= ring.max_len());
            assert_eq!(ring.len(), (k + 1).min(8));
        }
        let kept = ring.as_slice();
        assert_eq!(kept, &[992, 993, 994, 995, 996, 997, 998, 999]);
        assert!(kept.windows(2).all(|w| w[1] == w[0] + 1));
        assert_eq!(ring.dropped() + ring.len() as u64, 1000);
    }

    #[test]
    fn ring_extend_larger_than_cap_keeps_the_tail() {
        let mut ring = Ring::with_cap(4);
        ring.extend_from_slice(&[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
        assert_eq!(ring.as_slice(), &[7, 8, 9, 10]);
        assert_eq!(ring.stored(), 4);
        assert_eq!(ring.dropped(), 6);
    }

    #[test]
    fn ring_moves_each_value_at_most_once_on_average() {
        // Chunks of 3 into a cap of 64: the buffer compacts once per 64 values or so, moving 64.
        let mut ring = Ring::with_cap(64);
        let mut compactions = 0;
        for k in 0..10_000u32 {
            let before = ring.stored();
            ring.extend_from_slice(&[3 * k, 3 * k + 1, 3 * k + 2]);
            if ring.stored() < before + 3 {
                compactions += 1;
            }
            assert!(ring.stored() <= 128);
            assert_eq!(ring.as_slice().last(), Some(&(3 * k + 2)));
        }
        assert!(compactions <= 30_000 / 60, "{compactions}");
    }
}
