//! Bounded, time-windowed telemetry history of one robot: what the link
//! worker writes and the monitor reads (latest value plus history).
//!
//! Every buffer has a time window and a sample cap, whichever is smaller
//! wins, so a session of any length at any rate holds at most a fixed
//! number of samples (the most common complaint about telemetry viewers
//! is memory that grows with the session).

use std::collections::VecDeque;
use std::sync::Arc;

use protocol::robot_to_studio::LogLine;
use protocol::telemetry::TelemetryView;

/// A frame and when it arrived (ms since the Unix epoch).
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub received_ms: u64,
    pub frame: Arc<TelemetryView>,
}

impl Sample {
    /// Receive time minus the robot's send time (same clock on loopback;
    /// across machines it includes the clocks' offset).
    pub fn latency_ms(&self) -> i64 {
        self.received_ms as i64 - self.frame.sent_ms as i64
    }
}

/// A log line and when it arrived.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    pub received_ms: u64,
    pub robot: u32,
    pub line: LogLine,
}

/// The limits of one buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bounds {
    /// Samples older than this (behind the newest) are dropped.
    pub window_ms: u64,
    /// At most this many samples.
    pub max_samples: usize,
}

/// Frames: the last 60 s, at most 2048 (60 s at 30 Hz fits).
pub const FRAME_BOUNDS: Bounds = Bounds {
    window_ms: 60_000,
    max_samples: 2048,
};

/// Log lines: the last 10 minutes, at most 2000.
pub const LOG_BOUNDS: Bounds = Bounds {
    window_ms: 600_000,
    max_samples: 2000,
};

/// A ring of items ordered by arrival time, trimmed to its bounds.
#[derive(Debug, Clone)]
pub struct Ring<T> {
    items: VecDeque<T>,
    bounds: Bounds,
    /// Items ever pushed, and dropped by the bounds.
    pub pushed: u64,
    pub dropped: u64,
}

impl<T> Ring<T> {
    pub fn new(bounds: Bounds) -> Self {
        Self {
            items: VecDeque::with_capacity(bounds.max_samples.min(256)),
            bounds,
            pushed: 0,
            dropped: 0,
        }
    }

    /// Add an item that arrived at `at_ms`; `time` reads an item's time.
    fn push_at(&mut self, item: T, at_ms: u64, time: impl Fn(&T) -> u64) {
        self.items.push_back(item);
        self.pushed += 1;
        while self.items.len() > self.bounds.max_samples
            || self
                .items
                .front()
                .is_some_and(|f| time(f) + self.bounds.window_ms < at_ms)
        {
            self.items.pop_front();
            self.dropped += 1;
        }
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn last(&self) -> Option<&T> {
        self.items.back()
    }

    /// The items, oldest first, as one slice.
    pub fn as_slice(&mut self) -> &[T] {
        self.items.make_contiguous()
    }

    /// The items as one slice when the ring is contiguous (after
    /// [`Ring::as_slice`] and before the next push); else the older part.
    pub fn as_contiguous(&self) -> &[T] {
        self.items.as_slices().0
    }

    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &T> {
        self.items.iter()
    }

    pub fn clear(&mut self) {
        self.items.clear();
    }
}

/// One robot's history.
#[derive(Debug, Clone)]
pub struct History {
    pub frames: Ring<Sample>,
    pub logs: Ring<LogEntry>,
}

impl Default for History {
    fn default() -> Self {
        Self::new(FRAME_BOUNDS, LOG_BOUNDS)
    }
}

impl History {
    pub fn new(frames: Bounds, logs: Bounds) -> Self {
        Self {
            frames: Ring::new(frames),
            logs: Ring::new(logs),
        }
    }

    pub fn push_frame(&mut self, s: Sample) {
        let at = s.received_ms;
        self.frames.push_at(s, at, |f| f.received_ms);
    }

    pub fn push_log(&mut self, e: LogEntry) {
        let at = e.received_ms;
        self.logs.push_at(e, at, |l| l.received_ms);
    }

    pub fn latest(&self) -> Option<&Sample> {
        self.frames.last()
    }

    /// Frames per second over the last `span_ms` before `now_ms`.
    pub fn rate_hz(&self, now_ms: u64, span_ms: u64) -> f64 {
        let from = now_ms.saturating_sub(span_ms);
        let n = self
            .frames
            .iter()
            .rev()
            .take_while(|s| s.received_ms >= from)
            .count();
        n as f64 * 1000.0 / span_ms as f64
    }

    /// Median latency of the last `n` frames (ms).
    pub fn latency_ms(&self, n: usize) -> Option<i64> {
        let mut l: Vec<i64> = self
            .frames
            .iter()
            .rev()
            .take(n)
            .map(Sample::latency_ms)
            .collect();
        if l.is_empty() {
            return None;
        }
        l.sort_unstable();
        Some(l[l.len() / 2])
    }

    /// Samples held now (frames plus log lines): what the bounds cap.
    pub fn samples(&self) -> usize {
        self.frames.len() + self.logs.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use protocol::robot_to_studio::LogLevel;
    use protocol::telemetry::TelemetryFrame;

    fn frame(seq: u64, sent: u64) -> Arc<TelemetryView> {
        let f = TelemetryFrame {
            seq,
            sent,
            lps: vec![[0.0; 6]; 7],
            ..TelemetryFrame::default()
        };
        Arc::new(TelemetryView::from(&f))
    }

    #[test]
    fn an_hour_at_four_robots_and_thirty_hertz_stays_under_the_cap() {
        let mut robots: Vec<History> = (0..4).map(|_| History::default()).collect();
        let shared = frame(0, 0);
        let start = 1_000_000u64;
        let mut peak = 0;
        // 1 h at 30 Hz: 108 000 frames per robot, a log line every second.
        for k in 0..108_000u64 {
            let t = start + k * 1000 / 30;
            for (i, h) in robots.iter_mut().enumerate() {
                h.push_frame(Sample {
                    received_ms: t,
                    frame: Arc::clone(&shared),
                });
                if k.is_multiple_of(30) {
                    h.push_log(LogEntry {
                        received_ms: t,
                        robot: i as u32,
                        line: LogLine {
                            t_ms: t,
                            level: LogLevel::Print,
                            behavior: None,
                            text: "x".into(),
                        },
                    });
                }
            }
            peak = peak.max(robots.iter().map(History::samples).sum::<usize>());
        }
        let cap = 4 * (FRAME_BOUNDS.max_samples + LOG_BOUNDS.max_samples);
        assert!(peak <= cap, "{peak} samples held, cap {cap}");
        for h in &robots {
            assert_eq!(h.frames.pushed, 108_000);
            // 60 s at 30 Hz, within the window.
            assert!(
                (1790..=1801).contains(&h.frames.len()),
                "{}",
                h.frames.len()
            );
            // 600 log lines in 10 minutes.
            assert!((599..=601).contains(&h.logs.len()), "{}", h.logs.len());
            assert_eq!(h.frames.dropped + h.frames.len() as u64, 108_000);
        }
    }

    #[test]
    fn the_sample_cap_wins_over_the_window_at_high_rates() {
        let mut h = History::new(
            Bounds {
                window_ms: 60_000,
                max_samples: 100,
            },
            LOG_BOUNDS,
        );
        let f = frame(0, 0);
        for k in 0..1000 {
            h.push_frame(Sample {
                received_ms: 5000 + k,
                frame: Arc::clone(&f),
            });
        }
        assert_eq!(h.frames.len(), 100);
        assert_eq!(h.frames.as_slice()[0].received_ms, 5900);
    }

    #[test]
    fn rate_and_latency_come_from_the_timestamps() {
        let mut h = History::default();
        for k in 0..40u64 {
            // 10 Hz, each frame 7 ms after it was sent (one 50 ms outlier).
            let t = 10_000 + k * 100;
            let late = if k == 39 { 50 } else { 7 };
            h.push_frame(Sample {
                received_ms: t + late,
                frame: frame(k, t),
            });
        }
        let now = 10_000 + 39 * 100 + 8;
        assert!((h.rate_hz(now, 2000) - 10.0).abs() <= 0.5);
        assert_eq!(h.latency_ms(10), Some(7));
        assert_eq!(h.latest().map(|s| s.frame.seq), Some(39));
    }
}
