//! The window's own pace: the intervals between the last 300 painted frames, reported as
//! `frame_ms_p50` and `frame_ms_p95` in the status file (the speed goals are set in these).

use std::collections::VecDeque;
use std::time::Instant;

/// How many intervals the percentiles are taken over.
pub const FRAMES: usize = 300;

#[derive(Debug, Default, Clone)]
pub struct FramePace {
    last: Option<Instant>,
    intervals_ms: VecDeque<f64>,
}

impl FramePace {
    /// Records a painted frame at `now`.
    pub fn frame(&mut self, now: Instant) {
        if let Some(last) = self.last {
            if self.intervals_ms.len() == FRAMES {
                self.intervals_ms.pop_front();
            }
            self.intervals_ms.push_back(now.saturating_duration_since(last).as_secs_f64() * 1e3);
        }
        self.last = Some(now);
    }

    /// Records one duration directly (the viewport's time in egui's `prepare`).
    pub fn push(&mut self, ms: f64) {
        if self.intervals_ms.len() == FRAMES {
            self.intervals_ms.pop_front();
        }
        self.intervals_ms.push_back(ms);
    }

    /// The `q`-quantile (0..1, nearest rank) of the recorded intervals in milliseconds.
    pub fn percentile(&self, q: f64) -> Option<f64> {
        let mut v: Vec<f64> = self.intervals_ms.iter().copied().collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let rank = ((q.clamp(0.0, 1.0) * v.len() as f64).ceil() as usize).clamp(1, v.len());
        Some(v[rank - 1])
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    #[test]
    fn percentiles_of_the_last_300_intervals() {
        let mut pace = FramePace::default();
        let t0 = Instant::now();
        pace.frame(t0);
        assert_eq!(pace.percentile(0.5), None, "one frame has no interval");
        // 400 frames: the first 100 intervals of 100 ms fall out of the window.
        let mut t = t0;
        for i in 0..400u64 {
            t += Duration::from_millis(if i < 100 { 100 } else { 10 + (i % 10) });
            pace.frame(t);
        }
        assert_eq!(pace.percentile(0.5), Some(14.0));
        assert_eq!(pace.percentile(0.95), Some(19.0));
        assert_eq!(pace.percentile(1.0), Some(19.0));
    }
}
