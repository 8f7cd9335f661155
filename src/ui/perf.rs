//! The instrumented run: timings printed to stderr, for measuring the window, not for users.
//!
//! - `GEARDYN_PERF=1`: every [`REPORT_FRAMES`] frames (and at a screenshot's exit) one line
//!   with the time from launch to the first plot, each parameter change to the first frame with
//!   its new data (both since launch), and, over the frames since the previous line, the app's
//!   `ui()` time, eframe's frame time (app, tessellation and painting; what egui calls frame
//!   time, without the buffer swap) and the interval between frames.
//! - `GEARDYN_PERF_FILL=1`: a measurement of the full view in three steps of one run. First
//!   [`BASELINE_FRAMES`] frames of an empty window of the same size on the same renderer (the
//!   baseline), then the worker fills the buffers at full speed with both models (overlay, whole
//!   buffer in view), then, with 500 000 samples in view and the worker paused,
//!   [`STATIC_FRAMES`] frames of the full view. It prints both and their ratio, then exits.

use std::time::{Duration, Instant};

/// Frames per line of a live report.
pub const REPORT_FRAMES: usize = 300;

/// Frames of the empty-window baseline.
pub const BASELINE_FRAMES: usize = 120;

/// Frames measured once the buffers hold [`FILL_SAMPLES`] samples.
pub const STATIC_FRAMES: usize = 300;

/// Samples in view at which `GEARDYN_PERF_FILL` stops filling.
pub const FILL_SAMPLES: usize = 500_000;

/// Where a `GEARDYN_PERF_FILL` measurement is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Plain `GEARDYN_PERF`, or not instrumented.
    Live,
    /// Drawing an empty window; frames so far.
    Baseline(usize),
    /// The worker fills the buffers.
    Filling,
    /// Full view, worker paused; frames so far.
    Static(usize),
}

/// What the app should do after a frame of the measurement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// Nothing.
    Continue,
    /// The baseline is done: resume the worker.
    StartFilling,
    /// The buffers are full: pause the worker.
    StartMeasuring,
    /// Done: close the window.
    Exit,
}

/// Frame timings of one stage.
#[derive(Debug, Default, Clone)]
pub struct Timings {
    /// The app's `ui()` time.
    pub ui: Vec<Duration>,
    /// eframe's frame time (app, tessellation and painting).
    pub frame_cpu: Vec<Duration>,
    /// Time between the starts of successive frames.
    pub interval: Vec<Duration>,
}

impl Timings {
    fn clear(&mut self) {
        *self = Self::default();
    }

    fn summary(&self) -> String {
        format!(
            "ui() time {}; frame time (app + tessellation + paint) {}; frame interval {}",
            stats(&self.ui),
            stats(&self.frame_cpu),
            stats(&self.interval)
        )
    }
}

/// Mean, 95th percentile and maximum in milliseconds.
fn stats(values: &[Duration]) -> String {
    if values.is_empty() {
        return "n/a".to_string();
    }
    let mut sorted: Vec<f64> = values.iter().map(|d| d.as_secs_f64() * 1e3).collect();
    sorted.sort_by(f64::total_cmp);
    format!(
        "mean {:.2} ms, p95 {:.2} ms, max {:.2} ms (n = {})",
        mean_ms(values),
        sorted[(sorted.len() * 95 / 100).min(sorted.len() - 1)],
        sorted[sorted.len() - 1],
        sorted.len()
    )
}

fn mean_ms(values: &[Duration]) -> f64 {
    values.iter().map(Duration::as_secs_f64).sum::<f64>() * 1e3 / values.len().max(1) as f64
}

/// Timings of an instrumented run.
#[derive(Debug)]
pub struct Perf {
    /// Whether anything is measured.
    pub enabled: bool,
    /// The measurement's stage.
    pub stage: Stage,
    launched: Instant,
    first_plot: Option<Duration>,
    change_at: Option<(Instant, u64)>,
    latencies: Vec<Duration>,
    last_frame: Option<Instant>,
    frame_started: Option<Instant>,
    timings: Timings,
    baseline: Option<Timings>,
    points: usize,
}

impl Perf {
    /// The instrumentation the environment asks for.
    #[must_use]
    pub fn from_env() -> Self {
        let fill = std::env::var_os("GEARDYN_PERF_FILL").is_some();
        Self {
            enabled: fill || std::env::var_os("GEARDYN_PERF").is_some(),
            stage: if fill {
                Stage::Baseline(0)
            } else {
                Stage::Live
            },
            launched: Instant::now(),
            first_plot: None,
            change_at: None,
            latencies: Vec::new(),
            last_frame: None,
            frame_started: None,
            timings: Timings::default(),
            baseline: None,
            points: 0,
        }
    }

    /// Whether this is a `GEARDYN_PERF_FILL` measurement.
    #[must_use]
    pub fn fills(&self) -> bool {
        self.stage != Stage::Live
    }

    /// Whether the window should be drawn empty (the baseline).
    #[must_use]
    pub fn empty_window(&self) -> bool {
        matches!(self.stage, Stage::Baseline(_))
    }

    /// Time since launch.
    #[must_use]
    pub fn since_launch(&self) -> Duration {
        self.launched.elapsed()
    }

    /// A parameter changed: the run of `generation` starts now.
    pub fn changed(&mut self, generation: u64) {
        self.change_at = Some((Instant::now(), generation));
    }

    /// The start of a frame's `ui()`, with eframe's time of the previous frame.
    pub fn frame_start(&mut self, previous_frame_cpu: Option<f32>) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        if let Some(last) = self.last_frame {
            self.timings.interval.push(now - last);
        }
        self.last_frame = Some(now);
        self.frame_started = Some(now);
        if let Some(cpu) = previous_frame_cpu {
            self.timings.frame_cpu.push(Duration::from_secs_f32(cpu));
        }
    }

    /// The end of a frame's `ui()`: `points` samples in view, `generation` on screen (if it
    /// has data). Returns what the app should do next.
    pub fn frame_end(&mut self, points: usize, shown: Option<u64>) -> Step {
        if !self.enabled {
            return Step::Continue;
        }
        if let Some(started) = self.frame_started.take() {
            self.timings.ui.push(started.elapsed());
        }
        self.points = points;
        if let Some(generation) = shown {
            if self.first_plot.is_none() {
                self.first_plot = Some(self.launched.elapsed());
            }
            if let Some((at, changed)) = self.change_at
                && changed == generation
            {
                self.latencies.push(at.elapsed());
                self.change_at = None;
            }
        }
        let (stage, step) = match self.stage {
            Stage::Live => (Stage::Live, Step::Continue),
            Stage::Baseline(frames) if frames + 1 >= BASELINE_FRAMES => {
                self.baseline = Some(std::mem::take(&mut self.timings));
                (Stage::Filling, Step::StartFilling)
            }
            Stage::Baseline(frames) => (Stage::Baseline(frames + 1), Step::Continue),
            Stage::Filling if points >= FILL_SAMPLES => {
                self.timings.clear();
                (Stage::Static(0), Step::StartMeasuring)
            }
            Stage::Filling => (Stage::Filling, Step::Continue),
            Stage::Static(frames) if frames + 1 == STATIC_FRAMES => {
                (Stage::Static(frames + 1), Step::Exit)
            }
            Stage::Static(frames) => (Stage::Static(frames + 1), Step::Continue),
        };
        self.stage = stage;
        if matches!(step, Step::StartFilling | Step::StartMeasuring) {
            // The first interval of a stage spans the switch; leave it out.
            self.last_frame = None;
        }
        step
    }

    /// The periodic line of a live run once [`REPORT_FRAMES`] frames are timed, which starts
    /// the next window of frames.
    pub fn periodic_report(&mut self) -> Option<String> {
        let due = self.enabled
            && self.stage == Stage::Live
            && self.timings.interval.len() >= REPORT_FRAMES;
        due.then(|| {
            let line = self.report();
            self.timings.clear();
            line
        })
    }

    /// The report line.
    #[must_use]
    pub fn report(&self) -> String {
        let ms = |d: Duration| format!("{:.0} ms", d.as_secs_f64() * 1e3);
        // A fill measurement starts with the baseline, so its launch and change times say nothing.
        let mut line = if self.fills() {
            format!(
                "geardyn perf: {}; samples in view {}",
                self.timings.summary(),
                self.points
            )
        } else {
            format!(
                "geardyn perf: first plot {} after launch; slider-to-new-data {}; {}; samples in view {}",
                self.first_plot.map_or("n/a".into(), ms),
                stats(&self.latencies),
                self.timings.summary(),
                self.points
            )
        };
        if let Some(baseline) = &self.baseline {
            let ratio = |full: &[Duration], empty: &[Duration]| mean_ms(full) / mean_ms(empty);
            line.push_str(&format!(
                " (full view, worker paused)\ngeardyn perf: baseline, empty window of the same size: {}\ngeardyn perf: full view / empty window: frame time {:.1}×, frame interval {:.1}×",
                baseline.summary(),
                ratio(&self.timings.frame_cpu, &baseline.frame_cpu),
                ratio(&self.timings.interval, &baseline.interval),
            ));
        }
        line
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fill_measurement_walks_its_stages_in_order() {
        let mut perf = Perf::from_env();
        perf.enabled = true;
        perf.stage = Stage::Baseline(0);
        let mut steps = Vec::new();
        for _ in 0..BASELINE_FRAMES {
            perf.frame_start(Some(0.001));
            steps.push(perf.frame_end(0, None));
        }
        assert_eq!(steps.last(), Some(&Step::StartFilling));
        assert!(
            steps[..BASELINE_FRAMES - 1]
                .iter()
                .all(|s| *s == Step::Continue)
        );
        assert_eq!(perf.frame_end(1000, Some(1)), Step::Continue);
        assert_eq!(perf.frame_end(FILL_SAMPLES, Some(1)), Step::StartMeasuring);
        let last = (0..STATIC_FRAMES)
            .map(|_| {
                perf.frame_start(Some(0.002));
                perf.frame_end(FILL_SAMPLES, Some(1))
            })
            .last();
        assert_eq!(last, Some(Step::Exit));
        let report = perf.report();
        assert!(report.contains("baseline, empty window"), "{report}");
        assert!(report.contains("frame time 2.0×"), "{report}");
    }

    #[test]
    fn a_change_is_timed_to_the_first_frame_of_its_generation() {
        let mut perf = Perf::from_env();
        perf.enabled = true;
        perf.stage = Stage::Live;
        perf.changed(7);
        perf.frame_end(10, Some(6));
        assert!(perf.latencies.is_empty());
        perf.frame_end(10, Some(7));
        assert_eq!(perf.latencies.len(), 1);
    }

    #[test]
    fn live_lines_cover_the_frames_since_the_previous_line() {
        let mut perf = Perf::from_env();
        perf.enabled = true;
        perf.stage = Stage::Live;
        let mut lines = Vec::new();
        for k in 0..=2 * REPORT_FRAMES {
            // 1 ms frames for the first window, 3 ms ones after.
            let ms = if k <= REPORT_FRAMES { 0.001 } else { 0.003 };
            perf.frame_start(Some(ms));
            perf.frame_end(10, Some(1));
            lines.extend(perf.periodic_report());
        }
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(lines[0].contains("frame time (app + tessellation + paint) mean 1.00 ms"));
        assert!(lines[1].contains("frame time (app + tessellation + paint) mean 3.00 ms"));
    }
}
