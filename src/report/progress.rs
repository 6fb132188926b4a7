//! Progress of long stages, and their wall times.
//!
//! A [`Progress`] sink shows one [`Stage`] at a time: on a terminal an indicatif bar with the
//! stage name, count and ETA; otherwise nothing, so that scripts and CI stay quiet. A log that
//! wants progress (a Slurm job's output) asks for plain lines with `SPURLAB_PROGRESS=log`:
//! `[sweep A] 40/200 (20%) 3.1 s, ETA 12 s` at most every [`LOG_INTERVAL`], plus a final line.
//! Warnings are shown in every mode. Whatever the mode, each finished stage's wall time is
//! recorded for the manifest ([`Progress::timings`]).
//!
//! A [`Stage`] is `Sync`: rayon workers call [`Stage::inc`] on a shared reference (an atomic
//! counter; the bar and the log line are rate-limited internally).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Minimum time between two plain log lines of one stage.
pub const LOG_INTERVAL: Duration = Duration::from_secs(5);

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressMode {
    /// An indicatif bar on stderr.
    Bar,
    /// Plain lines on stderr.
    Log,
    /// No progress (warnings and timings are still kept).
    Silent,
}

impl ProgressMode {
    /// `SPURLAB_PROGRESS=bar|log|off` if set, else a bar when stderr is a terminal and nothing
    /// when it is not.
    pub fn detect() -> Self {
        match std::env::var("SPURLAB_PROGRESS").as_deref() {
            Ok("bar") => ProgressMode::Bar,
            Ok("log") => ProgressMode::Log,
            Ok("off") => ProgressMode::Silent,
            _ if std::io::stderr().is_terminal() => ProgressMode::Bar,
            _ => ProgressMode::Silent,
        }
    }
}

/// Wall time of one finished stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageTiming {
    /// Stage name.
    pub name: String,
    /// Steps done (points, samples, generations …).
    pub steps: u64,
    /// Wall time in seconds.
    pub wall_s: f64,
}

type LogSink = Mutex<Box<dyn Write + Send>>;

/// The progress sink of a run.
pub struct Progress {
    mode: ProgressMode,
    log: Option<LogSink>,
    interval: Duration,
    timings: Mutex<Vec<StageTiming>>,
}

impl Progress {
    /// A sink in `mode`, writing to stderr.
    pub fn new(mode: ProgressMode) -> Self {
        let log: Option<LogSink> = match mode {
            ProgressMode::Log => Some(Mutex::new(Box::new(std::io::stderr()))),
            _ => None,
        };
        Progress {
            mode,
            log,
            interval: LOG_INTERVAL,
            timings: Mutex::new(Vec::new()),
        }
    }

    /// A sink that shows nothing.
    pub fn silent() -> Self {
        Self::new(ProgressMode::Silent)
    }

    /// Plain lines into `sink`, at most one per `interval` and stage (plus the final line).
    pub fn log_to(sink: impl Write + Send + 'static, interval: Duration) -> Self {
        Progress {
            mode: ProgressMode::Log,
            log: Some(Mutex::new(Box::new(sink))),
            interval,
            timings: Mutex::new(Vec::new()),
        }
    }

    /// The mode.
    pub fn mode(&self) -> ProgressMode {
        self.mode
    }

    /// Starts a stage of `total` steps.
    pub fn stage(&self, name: impl Into<String>, total: u64) -> Stage<'_> {
        let name = name.into();
        let bar = (self.mode == ProgressMode::Bar).then(|| {
            let style = ProgressStyle::with_template(
                "{prefix:>16.bold} [{bar:36}] {pos:>5}/{len:5} {elapsed:>4} ETA {eta:>4}",
            )
            .expect("the template is valid")
            .progress_chars("=> ");
            ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
                .with_style(style)
                .with_prefix(name.clone())
        });
        let now = Instant::now();
        Stage {
            progress: self,
            name,
            total,
            done: AtomicU64::new(0),
            start: now,
            last_log: Mutex::new(now),
            bar,
            finished: false,
        }
    }

    /// Prints a message line in every mode: into the log, else on stderr (above the bar on a
    /// terminal). Warnings go here, so that a quiet run still says them.
    pub fn message(&self, text: &str) {
        match self.mode {
            ProgressMode::Log => self.write_line(text),
            // Best effort, as the log: a closed stderr must not panic the run.
            ProgressMode::Bar | ProgressMode::Silent => {
                let _ = writeln!(std::io::stderr(), "{text}");
            }
        }
    }

    fn write_line(&self, text: &str) {
        if let Some(log) = &self.log {
            let mut w = log.lock().unwrap_or_else(|e| e.into_inner());
            // Progress output is best effort: a closed stderr must not fail the run.
            let _ = writeln!(w, "{text}");
            let _ = w.flush();
        }
    }

    /// Wall times of the stages finished so far, in order.
    pub fn timings(&self) -> Vec<StageTiming> {
        self.timings
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }
}

/// One running stage; finish it with [`Stage::finish`] (dropping it also records it).
pub struct Stage<'p> {
    progress: &'p Progress,
    name: String,
    total: u64,
    done: AtomicU64,
    start: Instant,
    last_log: Mutex<Instant>,
    bar: Option<ProgressBar>,
    finished: bool,
}

fn seconds(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 60.0 {
        format!("{s:.1} s")
    } else {
        format!("{}m{:02.0}s", (s / 60.0).floor(), s % 60.0)
    }
}

impl Stage<'_> {
    /// Counts `n` more steps done. Callable from any thread.
    pub fn inc(&self, n: u64) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        if let Some(bar) = &self.bar {
            bar.inc(n);
        }
        if self.progress.log.is_some() && done < self.total {
            // try_lock: a worker never waits for another worker's log line.
            if let Ok(mut last) = self.last_log.try_lock() {
                let now = Instant::now();
                if now.duration_since(*last) >= self.progress.interval {
                    *last = now;
                    let elapsed = now.duration_since(self.start);
                    let frac = done as f64 / self.total.max(1) as f64;
                    let eta = if frac > 0.0 {
                        elapsed.mul_f64((1.0 - frac) / frac)
                    } else {
                        Duration::ZERO
                    };
                    self.progress.write_line(&format!(
                        "[{}] {done}/{} ({:.0}%) {}, ETA {}",
                        self.name,
                        self.total,
                        100.0 * frac,
                        seconds(elapsed),
                        seconds(eta)
                    ));
                }
            }
        }
    }

    /// Steps done so far.
    pub fn done(&self) -> u64 {
        self.done.load(Ordering::Relaxed)
    }

    /// Ends the stage, records and returns its wall time.
    pub fn finish(mut self) -> StageTiming {
        self.record()
    }

    fn record(&mut self) -> StageTiming {
        self.finished = true;
        let wall = self.start.elapsed();
        let timing = StageTiming {
            name: self.name.clone(),
            steps: self.done(),
            wall_s: wall.as_secs_f64(),
        };
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        if self.progress.mode != ProgressMode::Silent {
            let line = format!(
                "[{}] done {}/{} in {}",
                self.name,
                timing.steps,
                self.total,
                seconds(wall)
            );
            self.progress.message(&line);
        }
        self.progress
            .timings
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(timing.clone());
        timing
    }
}

impl Drop for Stage<'_> {
    fn drop(&mut self) {
        if !self.finished {
            self.record();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;
    use std::sync::Arc;

    /// A `Write` whose contents the test can read.
    #[derive(Clone, Default)]
    struct Shared(Arc<Mutex<Vec<u8>>>);

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Shared {
        fn text(&self) -> String {
            String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
        }
    }

    #[test]
    fn parallel_increments_are_all_counted_and_timed() {
        let progress = Progress::silent();
        let stage = progress.stage("samples", 500);
        (0..500u64).into_par_iter().for_each(|_| stage.inc(1));
        assert_eq!(stage.done(), 500);
        let t = stage.finish();
        assert_eq!((t.name.as_str(), t.steps), ("samples", 500));
        progress.stage("second", 3).inc(3); // recorded on drop
        let names: Vec<String> = progress.timings().into_iter().map(|t| t.name).collect();
        assert_eq!(names, ["samples", "second"]);
    }

    #[test]
    fn bar_mode_counts_and_times_like_the_others() {
        // Off a terminal indicatif draws nothing; this checks the bar's template and counting.
        let progress = Progress::new(ProgressMode::Bar);
        let stage = progress.stage("fe", 10);
        (0..10u64).into_par_iter().for_each(|_| stage.inc(1));
        assert_eq!(stage.finish().steps, 10);
        assert_eq!(progress.timings().len(), 1);
    }

    #[test]
    fn log_lines_are_rate_limited_and_end_with_a_summary() {
        let sink = Shared::default();
        let progress = Progress::log_to(sink.clone(), Duration::from_secs(3600));
        let stage = progress.stage("sweep A", 200);
        for _ in 0..200 {
            stage.inc(1);
        }
        stage.finish();
        let text = sink.text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1, "{text}");
        assert!(lines[0].starts_with("[sweep A] done 200/200 in "));

        let sink = Shared::default();
        let progress = Progress::log_to(sink.clone(), Duration::ZERO);
        let stage = progress.stage("ga", 4);
        for _ in 0..4 {
            stage.inc(1);
        }
        drop(stage);
        let text = sink.text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert!(lines[1].starts_with("[ga] 2/4 (50%) "));
        assert!(lines[1].contains("ETA"));
    }
}
