//! The sweep's data (configurations, rows, the sweep), its size checks and statistics.

use crate::export::ExportError;
use crate::files::{self, FileError};
use crate::gpu::RenderError;
use crate::scene::{Params, SizeError};
use image::RgbaImage;
use std::path::Path;

/// Rays per pixel side of the reference the errors are measured against.
pub const REFERENCE_SUPERSAMPLES: u32 = 4;
/// Mean FLIP bar of the textured floor (the core accuracy bar, bounded by lavapipe).
pub const FLOOR_FLIP_BAR: f64 = 0.008;
/// Error differences below this (code values) are ties: errors are deterministic.
pub const ERROR_EPSILON: f64 = 0.005;
/// Most pixels a sweep image may have: the sweep keeps three targets alive (one 4×
/// multisampled) and renders a 4×4-supersampled f64 reference of each group.
pub const MAX_BENCH_PIXELS: u64 = 4096 * 4096;

/// One configuration of the sweep.
#[derive(Debug, Clone)]
pub struct Config {
    pub name: String,
    /// Configurations are compared within their group (same scene, same reference).
    pub group: &'static str,
    pub params: Params,
    pub is_default: bool,
}

/// A configuration's measurements.
#[derive(Debug, Clone)]
pub struct Row {
    pub config: Config,
    /// Median render-pass time in milliseconds.
    pub frame_ms: f64,
    /// Relative spread of the per-round medians: (max − min) / median.
    pub spread: f64,
    pub ratio_to_fastest: f64,
    pub mean_code_err: f64,
    pub max_code_err: u8,
    pub pct_over_1: f64,
    pub flip_mean: f64,
    pub pareto: bool,
    /// For default rows: whether they meet the core accuracy bar.
    pub meets_bar: Option<bool>,
}

#[derive(Debug, Clone)]
pub struct Sweep {
    pub rows: Vec<Row>,
    /// The run-to-run spread used as the Pareto noise margin (not capped: a pass needs it
    /// to be at most [`MAX_NOISE_MARGIN`]).
    pub noise_margin: f64,
    /// Rounds measured in all, and how many of the latest ones were judged.
    pub rounds_measured: usize,
    pub rounds_judged: usize,
    pub width: u32,
    pub height: u32,
}

/// Why the plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot draw the plot: {0}")]
    Draw(String),
    #[error(transparent)]
    Export(#[from] ExportError),
}

/// Refuses a sweep size that one render target of `device` cannot hold, or that is larger
/// than the sweep allows, before anything is allocated: a timed frame is one render pass,
/// so the bench cannot tile as `render` does.
pub fn check_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), RenderError> {
    check_size_within(device.limits().max_texture_dimension_2d, width, height)
}

/// [`check_size`] for a device whose largest texture side is `max_side`.
pub fn check_size_within(max_side: u32, width: u32, height: u32) -> Result<(), RenderError> {
    crate::scene::check_size(width, height)?;
    let refuse = |reason: String| Err(RenderError::Size(SizeError { width, height, reason }));
    if width > max_side || height > max_side {
        return refuse(format!(
            "a bench image is one render target, at most {max_side} pixels per side on this GPU \
             (its largest texture)"
        ));
    }
    if u64::from(width) * u64::from(height) > MAX_BENCH_PIXELS {
        return refuse(format!("a bench image has at most {MAX_BENCH_PIXELS} pixels (4096×4096)"));
    }
    Ok(())
}

pub fn median(values: &[f64]) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// Mean (over pixels and channels) and max code error, and % of pixels more than 1 off.
pub fn code_errors(a: &RgbaImage, b: &RgbaImage) -> (f64, u8, f64) {
    let mut sum = 0.0;
    let mut max = 0u8;
    let mut over = 0usize;
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        let d = [pa[0].abs_diff(pb[0]), pa[1].abs_diff(pb[1]), pa[2].abs_diff(pb[2])];
        sum += d.iter().map(|x| f64::from(*x)).sum::<f64>() / 3.0;
        let m = d.into_iter().max().unwrap_or(0);
        max = max.max(m);
        over += usize::from(m > 1);
    }
    let n = (a.width() * a.height()).max(1) as f64;
    (sum / n, max, 100.0 * over as f64 / n)
}

/// The CPU model and core count, for the report.
pub fn machine() -> String {
    // Only the first "model name" line is used; the cap is generous for many-core machines.
    // Linux's /proc has it; elsewhere the CPU stays unnamed.
    let cpuinfo = Path::new("/proc/cpuinfo");
    let cpu = cfg!(any(target_os = "linux", target_os = "android"))
        .then(|| files::read_limited(cpuinfo, files::Kind::Params, 16 << 20).ok())
        .flatten()
        .and_then(|bytes| {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            text.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{cpu}, {cores} cores")
}

impl Sweep {
    /// Writes [`Sweep::csv`] to `path` atomically.
    pub fn write_csv(&self, path: &Path) -> Result<(), FileError> {
        files::write_bytes(path, self.csv().as_bytes())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::bench::configs;

    #[test]
    fn quick_sweep_has_at_least_8_configs_and_the_defaults() {
        let c = configs(true).unwrap();
        assert!(c.len() >= 8);
        assert_eq!(c.iter().filter(|c| c.is_default).count(), 2);
        assert!(configs(false).unwrap().len() > c.len());
    }

    #[test]
    fn median_of_even_and_odd() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
    }

    #[test]
    fn sizes_beyond_one_target_or_the_pixel_cap_are_refused() {
        assert!(check_size_within(16384, 16384, 10).is_ok());
        assert!(check_size_within(16384, 4096, 4096).is_ok());
        let e = check_size_within(16384, 20000, 10).unwrap_err().to_string();
        assert!(e.contains("20000×10") && e.contains("at most 16384 pixels per side"), "{e}");
        let e = check_size_within(16384, 4097, 4096).unwrap_err().to_string();
        assert!(e.contains("4096×4096"), "{e}");
        let e = check_size_within(16384, 0, 10).unwrap_err().to_string();
        assert!(e.contains("at least 1"), "{e}");
    }

    #[test]
    fn the_machine_names_a_cpu() {
        let m = machine();
        assert!(m.ends_with("cores"), "{m}");
        // Only x86's /proc/cpuinfo is sure to have the line.
        let listed = std::fs::read_to_string("/proc/cpuinfo").is_ok_and(|t| t.contains("model name"));
        assert_eq!(m.starts_with("unknown CPU"), !listed, "{m}");
    }
}
