//! `shadelab bench --preset NAME`: one preset rendered back to back, measured the way a
//! sample program's window loop is (the interval between successive frames), headless into a
//! target or in a window (run by `preset_run`). No sweep, no Pareto gate: one line of output.

use std::time::{Duration, Instant};

use crate::scene::Params;

/// Warm-up before any frame is counted (the texture upload, the first frames' pipeline).
pub const WARM_UP: Duration = Duration::from_secs(2);
/// The longest the warm-up waits for the specialised pipeline (compiled on a worker thread)
/// before it measures the general one and says so.
pub const SPECIALISE_WAIT: Duration = Duration::from_secs(30);
/// Frames in flight at most without `wait`: the queue cannot grow without bound.
pub const MAX_IN_FLIGHT: usize = 2;

/// What to measure.
#[derive(Debug, Clone)]
pub struct PresetBench {
    pub name: String,
    pub params: Params,
    pub width: u32,
    pub height: u32,
    /// In a window of exactly this size (presenting with vsync off), or headless.
    pub window: bool,
    /// Wait for each frame's completion before the next one is recorded.
    pub wait: bool,
    /// How the window's frames reach the screen.
    pub present: Present,
    /// How long frames are counted after the warm-up.
    pub seconds: f64,
}

/// How `bench --preset --window` puts its frames into the window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Present {
    /// Software where the adapter is a CPU (llvmpipe), the surface otherwise.
    Auto,
    /// The wgpu surface (`AutoNoVsync`): rendered straight into the swapchain's image.
    Surface,
    /// Rendered offscreen, copied back and put into the window by the CPU (softbuffer:
    /// MIT-SHM on X11), as GL's software rasteriser presents (`bench::soft_present`).
    Software,
}

impl Present {
    /// The path taken on an adapter of this type (never `Auto`).
    pub fn resolve(self, device_type: wgpu::DeviceType) -> Self {
        match self {
            Self::Auto if device_type == wgpu::DeviceType::Cpu => Self::Software,
            Self::Auto => Self::Surface,
            other => other,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Surface => "surface",
            Self::Software => "software",
        }
    }
}

/// The measurement: per-frame intervals after the warm-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameStats {
    pub frames: usize,
    /// Frames per second over the measured time (frames ÷ the sum of their intervals).
    pub fps: f64,
    /// Median per-frame interval, milliseconds.
    pub median_ms: f64,
    /// (p90 − p10) ÷ median of the per-frame intervals, in percent.
    pub spread_pct: f64,
    /// The specialised pipeline drew every measured frame.
    pub specialised: bool,
    /// The process's CPU time (all threads: llvmpipe's rasteriser threads too) per measured
    /// frame, milliseconds, where `/proc/self/stat` has it: steadier than wall time on a
    /// loaded machine, so shader variants are compared by it.
    pub cpu_ms: Option<f64>,
    /// How a window's frames reached it (`None` headless).
    pub present: Option<Present>,
}

impl FrameStats {
    /// Statistics of per-frame intervals in milliseconds; `None` without a finite one.
    pub fn of(intervals_ms: &[f64], specialised: bool) -> Option<Self> {
        let mut v: Vec<f64> = intervals_ms.iter().copied().filter(|x| x.is_finite() && *x >= 0.0).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let median_ms = super::median(&v);
        // Nearest-rank percentiles of the sorted intervals.
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        let total: f64 = v.iter().sum();
        let spread_pct = if median_ms > 0.0 { 100.0 * (at(0.9) - at(0.1)) / median_ms } else { 0.0 };
        let fps = if total > 0.0 { 1e3 * v.len() as f64 / total } else { f64::INFINITY };
        Some(Self { frames: v.len(), fps, median_ms, spread_pct, specialised, cpu_ms: None, present: None })
    }
}

impl PresetBench {
    /// The one line `bench --preset` prints.
    pub fn line(&self, stats: &FrameStats) -> String {
        format!(
            "preset {} {}x{} {} {}: {:.1} fps, {:.3} ms/frame (median), spread {:.1} %",
            self.name,
            self.width,
            self.height,
            if self.window { "window" } else { "headless" },
            if self.wait { "wait" } else { "no-wait" },
            stats.fps,
            stats.median_ms,
            stats.spread_pct,
        )
    }
}

/// Frame intervals after a warm-up: at least [`WARM_UP`] and, up to [`SPECIALISE_WAIT`],
/// until the specialised pipeline draws (the general one would be measured otherwise).
#[derive(Debug)]
pub struct FrameClock {
    start: Instant,
    /// When counting began and the last frame's end.
    counting: Option<(Instant, Instant)>,
    /// The process's CPU time when counting began, and at the last frame.
    cpu: Option<(f64, f64)>,
    seconds: f64,
    intervals: Vec<f64>,
    specialised: bool,
}

impl FrameClock {
    pub fn new(seconds: f64) -> Self {
        Self { start: Instant::now(), counting: None, cpu: None, seconds, intervals: Vec::new(), specialised: true }
    }

    /// One frame ended now, drawn by the specialised pipeline or not; true once done.
    pub fn tick(&mut self, specialised: bool) -> bool {
        let now = Instant::now();
        let Some((began, last)) = self.counting else {
            let warm = now - self.start >= WARM_UP;
            if warm && (specialised || now - self.start >= SPECIALISE_WAIT) {
                self.counting = Some((now, now));
                self.cpu = cpu_seconds().map(|c| (c, c));
            }
            return false;
        };
        self.intervals.push((now - last).as_secs_f64() * 1e3);
        self.specialised &= specialised;
        self.counting = Some((began, now));
        if (now - began).as_secs_f64() >= self.seconds {
            self.cpu = self.cpu.and_then(|(start, _)| cpu_seconds().map(|c| (start, c)));
            return true;
        }
        false
    }

    pub fn stats(&self) -> Option<FrameStats> {
        let cpu_ms = self.cpu.map(|(a, b)| 1e3 * (b - a) / self.intervals.len().max(1) as f64);
        FrameStats::of(&self.intervals, self.specialised).map(|s| FrameStats { cpu_ms, ..s })
    }
}

/// This process's user + system CPU time in seconds, all threads (`/proc/self/stat`, Linux).
#[cfg(any(target_os = "linux", target_os = "android"))]
fn cpu_seconds() -> Option<f64> {
    let bytes =
        crate::files::read_limited(std::path::Path::new("/proc/self/stat"), crate::files::Kind::Params, 4096).ok()?;
    let text = String::from_utf8_lossy(&bytes);
    // Fields after the command name (which may hold spaces, so split after its ')'):
    // utime and stime are the 12th and 13th, in clock ticks (USER_HZ, 100 on Linux).
    let rest = text.rsplit_once(')')?.1;
    let mut fields = rest.split_whitespace().skip(11);
    let utime: f64 = fields.next()?.parse().ok()?;
    let stime: f64 = fields.next()?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// Elsewhere no CPU time is reported (std has no portable reading of it).
#[cfg(not(any(target_os = "linux", target_os = "android")))]
fn cpu_seconds() -> Option<f64> {
    None
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn stats_of_known_intervals() {
        // 1..=11 ms: median 6, p10 2, p90 10 → spread 8/6; 11 frames in 66 ms.
        let v: Vec<f64> = (1..=11).map(f64::from).collect();
        let s = FrameStats::of(&v, true).unwrap();
        assert_eq!(s.frames, 11);
        assert_eq!(s.median_ms, 6.0);
        assert!((s.spread_pct - 100.0 * 8.0 / 6.0).abs() < 1e-9, "{s:?}");
        assert!((s.fps - 1e3 * 11.0 / 66.0).abs() < 1e-9, "{s:?}");
        assert_eq!(FrameStats::of(&[f64::NAN], true), None);
        assert_eq!(FrameStats::of(&[], true), None);
    }

    #[test]
    fn the_line_has_the_documented_format() {
        let bench = PresetBench {
            name: "phong-8".into(),
            params: Params::default(),
            width: 800,
            height: 600,
            window: false,
            wait: true,
            present: Present::Auto,
            seconds: 1.0,
        };
        let stats = FrameStats {
            frames: 3,
            fps: 250.04,
            median_ms: 4.0,
            spread_pct: 12.34,
            specialised: true,
            cpu_ms: None,
            present: None,
        };
        assert_eq!(
            bench.line(&stats),
            "preset phong-8 800x600 headless wait: 250.0 fps, 4.000 ms/frame (median), spread 12.3 %"
        );
        let window = PresetBench { window: true, wait: false, ..bench };
        assert!(window.line(&stats).starts_with("preset phong-8 800x600 window no-wait: "));
    }
}
