//! CPU time per `frame()` call: a fixed ring of the last [`FRAME_HISTORY`] frames (no
//! allocation per frame) and its median / p99 / max.

use rm501_teachbox::page::FrameStatsReport;
use serde::Serialize;

/// How many frames the statistics cover.
pub const FRAME_HISTORY: usize = 600;

/// The last [`FRAME_HISTORY`] frame times, milliseconds.
#[derive(Debug, Clone)]
pub struct FrameTimes {
    ring_ms: [f64; FRAME_HISTORY],
    next: usize,
    len: usize,
    total_frames: u64,
}

impl Default for FrameTimes {
    fn default() -> Self {
        Self {
            ring_ms: [0.0; FRAME_HISTORY],
            next: 0,
            len: 0,
            total_frames: 0,
        }
    }
}

/// What `frameStats()` returns to the page.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrameStats {
    /// Frames measured since the handle was created (the statistics cover the last 600).
    pub frames: u64,
    pub median_ms: f64,
    pub p99_ms: f64,
    pub max_ms: f64,
}

impl FrameTimes {
    /// Records one frame (non-finite or negative times count as 0).
    pub fn push(&mut self, cpu_ms: f64) {
        self.ring_ms[self.next] = if cpu_ms.is_finite() {
            cpu_ms.max(0.0)
        } else {
            0.0
        };
        self.next = (self.next + 1) % FRAME_HISTORY;
        self.len = (self.len + 1).min(FRAME_HISTORY);
        self.total_frames += 1;
    }

    /// Median, 99th percentile (nearest rank) and maximum of the recorded frames; zeros when empty.
    pub fn stats(&self) -> FrameStats {
        let mut sorted: Vec<f64> = self.ring_ms[..self.len].to_vec();
        rm501_teachbox::sorting::sort_by_key_stable(&mut sorted, |ms| {
            rm501_teachbox::sorting::total_order_key(*ms)
        });
        let rank = |q: f64| -> f64 {
            if sorted.is_empty() {
                return 0.0;
            }
            let index = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
            sorted[index]
        };
        FrameStats {
            frames: self.total_frames,
            median_ms: rank(0.5),
            p99_ms: rank(0.99),
            max_ms: sorted.last().copied().unwrap_or(0.0),
        }
    }
}

/// Everything `frameStats()` counts: the whole `frame()` call, its core share (step, snapshot,
/// scene input) and its GPU share (instances, encode, submit, present), the state reads, the
/// page's own frame callback, skipped frames.
#[derive(Debug, Clone, Default)]
pub struct FrameStatsSet {
    pub total: FrameTimes,
    /// The core's share of each frame: `step`, `snapshot`, building the scene input.
    pub update: FrameTimes,
    /// The GPU share: instance list, encoding, submit and present.
    pub draw: FrameTimes,
    /// Each `state()` / `frameState()` call: build, serialise, parse.
    pub state: FrameTimes,
    /// The page's whole frame callback, as the page reports it (`recordPageFrame`).
    pub page: FrameTimes,
    /// Frames that drew nothing (surface timeout/outdated, or no GPU during a recovery).
    pub skipped_frames: u64,
}

impl FrameStatsSet {
    /// The report, with the GPU re-creations counted elsewhere.
    pub fn report(&self, recoveries: u32) -> FrameStatsReport {
        let (total, update, draw) = (self.total.stats(), self.update.stats(), self.draw.stats());
        let (state, page) = (self.state.stats(), self.page.stats());
        FrameStatsReport {
            frames: total.frames,
            median_ms: total.median_ms,
            p99_ms: total.p99_ms,
            max_ms: total.max_ms,
            update_median_ms: update.median_ms,
            update_p99_ms: update.p99_ms,
            draw_median_ms: draw.median_ms,
            draw_p99_ms: draw.p99_ms,
            state_median_ms: state.median_ms,
            state_p99_ms: state.p99_ms,
            page_frames: page.frames,
            page_median_ms: page.median_ms,
            page_p99_ms: page.p99_ms,
            page_max_ms: page.max_ms,
            skipped_frames: self.skipped_frames,
            recoveries,
        }
    }

    /// Forgets the recorded times (the skipped-frame count stays, as before).
    pub fn reset_times(&mut self) {
        self.total = FrameTimes::default();
        self.update = FrameTimes::default();
        self.draw = FrameTimes::default();
        self.state = FrameTimes::default();
        self.page = FrameTimes::default();
    }
}
