//! TEMPORARY STUB of the sweep library's API (branch `sweep` writes the real one); reverted
//! when `sweep` is merged.
#![allow(clippy::missing_errors_doc)]

use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ease {
    Linear,
    Smooth,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    pub field: String,
    pub from: f64,
    pub to: f64,
    pub frames: u32,
    pub fps: f64,
    pub ease: Ease,
    pub there_and_back: bool,
    pub label: bool,
    pub plot: Option<crate::plot::PlotKind>,
}

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("the sweep was cancelled")]
    Cancelled,
    #[error("{0}")]
    Bad(String),
}

impl Sweep {
    pub fn check(&self, _start: &crate::presets::Preset) -> Result<(), SweepError> {
        if self.frames == 0 || self.frames > 1000 {
            return Err(SweepError::Bad(format!("--frames {}: a sweep has 1 to 1000 frames", self.frames)));
        }
        if self.to > 1024.0 {
            return Err(SweepError::Bad(format!("{}: {} is outside the control's range", self.field, self.to)));
        }
        Ok(())
    }

    pub fn values(&self) -> Vec<f64> {
        let n = self.frames.max(1);
        (0..n).map(|i| self.from + (self.to - self.from) * f64::from(i) / f64::from((n - 1).max(1))).collect()
    }
}

pub fn export(
    sweep: &Sweep,
    start: &crate::presets::Preset,
    size: (u32, u32),
    _out: &Path,
    renderer: &mut crate::gpu::Renderer,
    progress: &mut dyn FnMut(usize, usize) -> bool,
) -> Result<(), SweepError> {
    sweep.check(start)?;
    let crate::presets::Preset::Single(p) = start else { return Err(SweepError::Bad("stub: single only".into())) };
    let n = sweep.values().len();
    for i in 0..n {
        renderer.render_image(p, size.0, size.1).map_err(|e| SweepError::Bad(e.to_string()))?;
        if !progress(i + 1, n) {
            return Err(SweepError::Cancelled);
        }
    }
    Ok(())
}
