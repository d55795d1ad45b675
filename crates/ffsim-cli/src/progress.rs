//! A progress line with an estimated time of arrival, on standard error
//! when it is a terminal and the run takes more than a couple of seconds
//! (redrawn at most a few times a second, erased at the end).

use ffsim::sim::Progress;
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// Shown only after this much wall time.
const AFTER: Duration = Duration::from_secs(2);
/// At most this often.
const EVERY: Duration = Duration::from_millis(250);

pub struct Display {
    enabled: bool,
    last: Option<Instant>,
    shown: bool,
}

impl Display {
    pub fn new() -> Self {
        Self { enabled: std::io::stderr().is_terminal(), last: None, shown: false }
    }

    pub fn update(&mut self, p: &Progress) {
        if !self.enabled || p.wall_s < AFTER.as_secs_f64() || self.last.is_some_and(|l| l.elapsed() < EVERY) {
            return;
        }
        self.last = Some(Instant::now());
        let fraction = (p.time_s / p.duration_s).clamp(0.0, 1.0);
        let eta = if fraction > 0.0 { p.wall_s * (1.0 - fraction) / fraction } else { f64::NAN };
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r  t = {:.0} of {:.0} s ({:.1}%), {} rows, {:.1} s wall, about {:.0} s to go   ",
            p.time_s,
            p.duration_s,
            100.0 * fraction,
            p.rows,
            p.wall_s,
            eta
        );
        let _ = err.flush();
        self.shown = true;
    }

    /// Erase the line.
    pub fn finish(&mut self) {
        if self.shown {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r{}\r", " ".repeat(100));
            let _ = err.flush();
        }
    }
}
