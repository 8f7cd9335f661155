//! The samples a live run has streamed so far, in bounded buffers, and what the panels and
//! the exports derive from them.
//!
//! Memory bound: every series (τ and each observable) keeps the last [`HISTORY_CAP`] samples;
//! the strobe list the last [`STROBE_CAP`] Poincaré samples. The series the panels draw (τ, the
//! run's observable and its phase-portrait pair, see [`RunInfo::shown_columns`]) are copied
//! into a [`Ring`] as chunks come: it stores at most twice its cap and, when full, moves its
//! newest `cap` values to the front, so the shown values stay one contiguous slice (plots borrow
//! it without copying) and each value is moved at most once. The other observables keep the
//! chunks' own buffers as they came (moved, not copied; ≤ cap + one chunk of samples) until an
//! export gathers them: the live view streams millions of samples a second, and copying all
//! 16 series of a coupled run was the larger part of a frame. A coupled run (15 observables plus
//! τ) therefore stays below 16 · 2 · 2^18 · 8 B = 64 MiB of samples however long it runs, plus
//! 2 · 2^16 strobe rows of ≈ 0.18 kB (23 MiB); the overlay mode (a coupled run and an
//! uncoupled one of 11 series) below ≈ 150 MiB in all.

use std::collections::VecDeque;
use std::time::Duration;

use geardyn::analysis::{
    Classification, ContactRegime, RunningStats, Spectrum, ZeroOne, record_spectrum,
};
use geardyn::export::StrobeSample;
use geardyn::model::Scales;
use geardyn::model::{Coefficients, Observable, ObservableName};
use geardyn::scenario::Scenario;
use geardyn::simulation::{Chunk, Outcome, Session, Stage};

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

    /// Values appended so far.
    #[must_use]
    pub fn pushed(&self) -> u64 {
        self.pushed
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
    fn max_len(&self) -> usize {
        2 * self.cap
    }

    /// Values stored now (shown ones and the ones waiting to be moved out).
    #[cfg(test)]
    fn stored(&self) -> usize {
        self.data.len()
    }
}

/// The newest `cap` values of a series as the chunks that brought them (moved in, never
/// copied); at most `cap` plus one chunk's values are stored.
#[derive(Debug, Clone, PartialEq)]
pub struct ChunkQueue {
    chunks: VecDeque<Vec<f64>>,
    stored: usize,
    cap: usize,
}

impl ChunkQueue {
    /// An empty queue keeping the last `cap` values (at least 1).
    #[must_use]
    pub fn with_cap(cap: usize) -> Self {
        Self {
            chunks: VecDeque::new(),
            stored: 0,
            cap: cap.max(1),
        }
    }

    /// Appends a chunk's values, dropping whole chunks no longer among the newest `cap`.
    pub fn push(&mut self, values: Vec<f64>) {
        self.stored += values.len();
        self.chunks.push_back(values);
        while let Some(front) = self.chunks.front()
            && self.stored - front.len() >= self.cap
        {
            self.stored -= front.len();
            self.chunks.pop_front();
        }
    }

    /// The newest `count` values (at most the cap and what came), oldest first.
    #[must_use]
    pub fn newest(&self, count: usize) -> Vec<f64> {
        let count = count.min(self.cap).min(self.stored);
        let mut skip = self.stored - count;
        let mut out = Vec::with_capacity(count);
        for chunk in &self.chunks {
            let start = skip.min(chunk.len());
            skip -= start;
            out.extend_from_slice(&chunk[start..]);
        }
        out
    }
}

/// One observable's kept samples: in a ring when a panel draws it, as chunks otherwise (see
/// the module docs).
#[derive(Debug, Clone, PartialEq)]
enum Column {
    Shown(Ring<f64>),
    Queued(ChunkQueue),
}

impl Column {
    fn push(&mut self, values: Vec<f64>) {
        match self {
            Self::Shown(ring) => ring.extend_from_slice(&values),
            Self::Queued(queue) => queue.push(values),
        }
    }

    /// The newest `count` values.
    fn newest(&self, count: usize) -> Vec<f64> {
        match self {
            Self::Shown(ring) => {
                let kept = ring.as_slice();
                kept[kept.len().saturating_sub(count)..].to_vec()
            }
            Self::Queued(queue) => queue.newest(count),
        }
    }
}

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
    /// Warnings about the settings (coarse steps, …).
    pub warnings: Vec<String>,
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
            warnings: geardyn::simulation::warnings(session),
        }
    }

    /// The columns of this run's tables in `units` (every observable).
    #[must_use]
    pub fn columns(&self, units: geardyn::model::UnitSystem) -> geardyn::export::Columns<'_> {
        geardyn::export::Columns {
            observables: &self.observables,
            scales: self.scales(),
            units,
        }
    }

    /// Mesh period of pair 1 (τ).
    #[must_use]
    pub fn mesh_period(&self) -> f64 {
        std::f64::consts::TAU / self.coefficients.speed
    }

    /// Display scales (b_c, ω_n, k_m b_c) of this run.
    #[must_use]
    pub fn scales(&self) -> Scales {
        Scales::new(&self.coefficients, &self.scenario.params)
    }

    /// Index of the observable called `key`.
    #[must_use]
    pub fn observable_index(&self, key: ObservableName) -> Option<usize> {
        self.observables.iter().position(|o| o.key == key)
    }

    /// The phase-portrait pair of the observable `key`: itself and its time derivative, or
    /// δ1 and δ1' when it has none among the observables.
    #[must_use]
    pub fn phase_pair(&self, key: ObservableName) -> Option<(usize, usize)> {
        geardyn::model::phase_pair(&self.observables, key)
    }

    /// Columns the panels draw: the scenario's observable (time history, spectrum) and its
    /// phase pair (phase portrait). A change of observable restarts the run, so they are fixed.
    #[must_use]
    pub fn shown_columns(&self) -> Vec<usize> {
        let key = self.scenario.run.observable;
        let pair = self.phase_pair(key);
        let mut shown: Vec<usize> = self
            .observable_index(key)
            .into_iter()
            .chain(pair.map(|p| p.0))
            .chain(pair.map(|p| p.1))
            .collect();
        shown.sort_unstable();
        shown.dedup();
        shown
    }
}

/// What the analysis of a live run found ([`geardyn::simulation::Staged`] over the samples it
/// streamed: the same numbers `geardyn run` reports).
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// The response.
    pub classification: Classification,
    /// λ and its standard error per strobe period, if computed.
    pub lyapunov_per_period: Option<(f64, f64)>,
    /// Mesh periods of pair 1 in one strobe period (the unit of λ above).
    pub strobe_meshes: u32,
    /// Contact regime of each mesh.
    pub contact: Vec<ContactRegime>,
    /// Peak-to-peak of the analysed observable over the recorded window (dimensionless).
    pub amplitude: f64,
    /// Key of the analysed observable.
    pub observable: ObservableName,
    /// The 0–1 test beside λ's classification (docs/model.md (L2)), when the record and the
    /// Lyapunov stretch had enough mesh periods.
    pub zero_one: Option<geardyn::export::ZeroOneSummary>,
    /// Wall time from the start of the run to its status.
    pub elapsed: Duration,
    /// Warnings of the run (coarse steps, …).
    pub warnings: Vec<String>,
}

impl Status {
    /// The status of a finished analysis of a run of `info`, with the statistics of every
    /// observable over its record window (`amplitudes`) and its 0–1 test.
    #[must_use]
    pub fn of(
        outcome: &Outcome,
        amplitudes: &[RunningStats],
        zero_one: Option<ZeroOne>,
        info: &RunInfo,
        elapsed: Duration,
    ) -> Self {
        let observable = info.scenario.run.observable;
        let amplitude = info
            .observable_index(observable)
            .and_then(|i| amplitudes.get(i))
            .map_or(f64::NAN, |s| s.peak_to_peak());
        Self {
            classification: outcome.classification,
            lyapunov_per_period: outcome.lyapunov_per_period(),
            strobe_meshes: (info.strobe_period / info.mesh_period()).round() as u32,
            contact: outcome.contact.iter().map(|c| c.regime).collect(),
            amplitude,
            observable,
            zero_one: zero_one.map(|test| {
                geardyn::export::ZeroOneSummary::new(
                    test,
                    outcome.classification,
                    outcome.lyapunov.is_some(),
                )
            }),
            elapsed,
            warnings: info.warnings.clone(),
        }
    }
}

/// How far the analysis of a live run has come.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// The stage the run is in.
    pub stage: Stage,
    /// Fraction of it done.
    pub fraction: f64,
}

/// The streamed samples of one run.
#[derive(Debug, Clone)]
pub struct RunHistory {
    /// What runs.
    pub info: RunInfo,
    /// τ of each kept sample.
    pub tau: Ring<f64>,
    /// One buffer per observable, aligned with `tau`.
    columns: Vec<Column>,
    /// Poincaré samples.
    pub strobes: Ring<StrobeSample>,
    /// Why the run stopped, if it diverged.
    pub diverged: Option<String>,
    /// The analysis, once it has finished.
    pub status: Option<Status>,
    /// The whole Lyapunov spectrum (when the scenario asks for it), or why there is none.
    pub spectrum: Option<Result<geardyn::export::SpectrumSummary, String>>,
    /// How far the analysis has come.
    pub progress: Progress,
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
        let shown = info.shown_columns();
        let columns = (0..info.observables.len())
            .map(|i| {
                if shown.contains(&i) {
                    Column::Shown(Ring::with_cap(history_cap))
                } else {
                    Column::Queued(ChunkQueue::with_cap(history_cap))
                }
            })
            .collect();
        Self {
            info,
            tau: Ring::with_cap(history_cap),
            columns,
            strobes: Ring::with_cap(strobe_cap),
            diverged: None,
            status: None,
            spectrum: None,
            progress: Progress {
                stage: Stage::Transient,
                fraction: 0.0,
            },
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
        for (column, values) in self.columns.iter_mut().zip(values) {
            column.push(values);
        }
        for strobe in strobes {
            self.strobes.push(strobe);
        }
        if let Some(e) = diverged {
            self.diverged = Some(e.to_string());
        }
    }

    /// The kept samples of one observable the panels draw ([`RunInfo::shown_columns`]),
    /// aligned with `tau`; empty for the others (read them through [`Self::chunk`]).
    #[must_use]
    pub fn column(&self, index: usize) -> &[f64] {
        match self.columns.get(index) {
            Some(Column::Shown(ring)) => ring.as_slice(),
            _ => &[],
        }
    }

    /// The kept samples as an engine chunk (what `export::history` and
    /// `export::poincare` read).
    #[must_use]
    pub fn chunk(&self) -> Chunk {
        Chunk {
            tau: self.tau.as_slice().to_vec(),
            values: self
                .columns
                .iter()
                .map(|c| c.newest(self.tau.len()))
                .collect(),
            strobes: self.strobes.as_slice().to_vec(),
            ..Chunk::default()
        }
    }

    /// Amplitude spectrum of observable `index` over the newest `max_len` samples: once the
    /// analysis has found the response periodic, over whole periods (at least four where the
    /// history holds them) with no window, each line one bin wide; before that, or when it is
    /// not periodic, over a power of two of them with the scenario's window
    /// ([`record_spectrum`], as `geardyn run`).
    #[must_use]
    pub fn spectrum(&self, index: usize, max_len: usize) -> Spectrum {
        let column = self.column(index);
        let run = &self.info.scenario.run;
        let period = self.status.as_ref().and_then(|s| {
            geardyn::simulation::response_period_samples(
                &self.info.coefficients,
                run,
                s.classification,
                self.info.stride,
            )
        });
        let len = match period {
            // At least four periods where the history has them (a period of the common
            // strobe may be as long as `max_len`).
            Some(p) => column.len().min(max_len.max(4 * p)),
            None if column.len().min(max_len) < 2 => column.len(),
            None => 1 << (usize::BITS - 1 - column.len().min(max_len).leading_zeros()),
        };
        let signal = &column[column.len() - len..];
        record_spectrum(
            signal,
            self.info.step * self.info.stride as f64,
            period,
            run.window,
        )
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

    #[test]
    fn chunk_queue_keeps_the_newest_values_in_whole_chunks() {
        let mut queue = ChunkQueue::with_cap(10);
        let mut next = 0.0;
        for len in [3, 4, 5, 1, 7, 2, 6, 3] {
            queue.push((0..len).map(|k| next + f64::from(k)).collect());
            next += f64::from(len);
            // Never more than the cap plus one chunk.
            assert!(queue.stored < 10 + len as usize, "{}", queue.stored);
            let kept = queue.newest(usize::MAX);
            assert_eq!(kept.len(), (next as usize).min(10));
            assert_eq!(kept.last(), Some(&(next - 1.0)));
            assert!(kept.windows(2).all(|w| w[1] == w[0] + 1.0));
        }
        assert_eq!(queue.newest(4), vec![27.0, 28.0, 29.0, 30.0]);
        assert!(ChunkQueue::with_cap(3).newest(5).is_empty());
    }

    fn streamed(history_cap: usize, chunks: usize) -> RunHistory {
        let scenario = geardyn::scenario::preset("paper-fig4").expect("preset");
        let session = Session::new(&scenario).expect("session");
        let info = RunInfo::of_session("coupled".into(), &scenario, &session);
        let columns = info.observables.len();
        let mut history = RunHistory::with_caps(info, history_cap, 8);
        let mut tau = 0.0;
        for k in 0..chunks {
            let len = 5 + k % 7;
            let taus: Vec<f64> = (0..len).map(|i| tau + i as f64).collect();
            tau += len as f64;
            // Column j holds τ + 1000 j, so any misalignment shows.
            let values = (0..columns)
                .map(|j| taus.iter().map(|t| t + 1000.0 * j as f64).collect())
                .collect();
            history.absorb(Chunk {
                tau: taus,
                values,
                ..Chunk::default()
            });
        }
        history
    }

    #[test]
    fn only_the_shown_columns_are_copied_and_every_column_exports_aligned() {
        let history = streamed(50, 40);
        let shown = history.info.shown_columns();
        let key = history.info.scenario.run.observable;
        let (x, v) = history.info.phase_pair(key).expect("pair");
        assert!(shown.contains(&x) && shown.contains(&v));
        assert!(shown.contains(&history.info.observable_index(key).expect("observable")));
        assert!(shown.len() < history.info.observables.len());
        let tau = history.tau.as_slice();
        assert_eq!(tau.len(), 50);
        let chunk = history.chunk();
        assert_eq!(chunk.tau, tau);
        for (j, values) in chunk.values.iter().enumerate() {
            let expected: Vec<f64> = tau.iter().map(|t| t + 1000.0 * j as f64).collect();
            assert_eq!(values, &expected, "column {j}");
            if shown.contains(&j) {
                assert_eq!(history.column(j), expected.as_slice());
            } else {
                assert!(history.column(j).is_empty());
            }
        }
    }
}
