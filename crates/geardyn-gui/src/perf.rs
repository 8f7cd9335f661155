//! The instrumented run: timings printed to stderr, for measuring the window, not for users.
//! It only observes: the measurements that need a particular state (a full buffer, a paused
//! worker) set it up from outside, as `benches/window.sh` does with a settings file and key
//! presses.
//!
//! `GEARDYN_PERF=1`: every [`REPORT_FRAMES`] frames (and at a screenshot's exit) one line with
//! the time from launch to the first plot, each parameter change to the first frame with its
//! new data (both since launch), and, over the frames since the previous line, the app's `ui()`
//! time, eframe's frame time (app, tessellation and painting; what egui calls frame time,
//! without the buffer swap), the interval between frames and the samples in view.

use std::time::{Duration, Instant};

/// Frames per line of a live report.
pub const REPORT_FRAMES: usize = 300;

/// Frame timings since the last report.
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
    launched: Instant,
    first_plot: Option<Duration>,
    change_at: Option<(Instant, u64)>,
    latencies: Vec<Duration>,
    last_frame: Option<Instant>,
    frame_started: Option<Instant>,
    timings: Timings,
    points: usize,
}

impl Perf {
    /// The instrumentation the environment asks for.
    #[must_use]
    pub fn from_env() -> Self {
        Self {
            enabled: std::env::var_os("GEARDYN_PERF").is_some(),
            launched: Instant::now(),
            first_plot: None,
            change_at: None,
            latencies: Vec::new(),
            last_frame: None,
            frame_started: None,
            timings: Timings::default(),
            points: 0,
        }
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
    /// has data).
    pub fn frame_end(&mut self, points: usize, shown: Option<u64>) {
        if !self.enabled {
            return;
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
    }

    /// The periodic line once [`REPORT_FRAMES`] frames are timed, which starts the next
    /// window of frames.
    pub fn periodic_report(&mut self) -> Option<String> {
        let due = self.enabled && self.timings.interval.len() >= REPORT_FRAMES;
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
        format!(
            "geardyn perf: first plot {} after launch; slider-to-new-data {}; {}; samples in view {}",
            self.first_plot.map_or("n/a".into(), ms),
            stats(&self.latencies),
            self.timings.summary(),
            self.points
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn enabled() -> Perf {
        Perf {
            enabled: true,
            ..Perf::from_env()
        }
    }

    #[test]
    fn a_change_is_timed_to_the_first_frame_of_its_generation() {
        let mut perf = enabled();
        perf.changed(7);
        perf.frame_end(10, Some(6));
        assert!(perf.latencies.is_empty());
        perf.frame_end(10, Some(7));
        assert_eq!(perf.latencies.len(), 1);
    }

    #[test]
    fn live_lines_cover_the_frames_since_the_previous_line() {
        let mut perf = enabled();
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
