//! The window's handle on its paint resources: egui's render state (none without a GPU
//! renderer), the report the callbacks fill and the adapter's name. The UI reaches the
//! resources only through it.

use std::sync::PoisonError;

use super::resources::PaintResources;
use super::types::{SharedReport, ViewportReport};
use crate::RenderError;

pub struct PaintHandle {
    render_state: Option<egui_wgpu::RenderState>,
    report: SharedReport,
    adapter: String,
}

impl PaintHandle {
    /// Installs the resources in `render_state`'s renderer; the error says why the viewport
    /// is unavailable (the window still opens).
    pub fn new(render_state: Option<egui_wgpu::RenderState>) -> (Self, Option<RenderError>) {
        let report = SharedReport::default();
        let mut adapter = "no GPU renderer".to_owned();
        let mut error = None;
        if let Some(rs) = &render_state {
            adapter = crate::gpu::describe_adapter(&rs.adapter.get_info());
            error = PaintResources::install(rs, report.clone()).err();
        }
        (Self { render_state, report, adapter }, error)
    }

    /// egui's render state (its device and queue), if the window has a GPU renderer.
    pub fn render_state(&self) -> Option<&egui_wgpu::RenderState> {
        self.render_state.as_ref()
    }

    /// Runs `f` on the installed resources (`None` without them).
    pub fn with<T>(&self, f: impl FnOnce(&mut PaintResources) -> T) -> Option<T> {
        PaintResources::with(self.render_state.as_ref()?, f)
    }

    /// Reads or changes the report (a callback that panicked leaves it as it was).
    pub fn report<T>(&self, f: impl FnOnce(&mut ViewportReport) -> T) -> T {
        f(&mut self.report.lock().unwrap_or_else(PoisonError::into_inner))
    }

    /// The colours the heat table shows from the next frame on (false colour, the difference
    /// and error maps): a write only when `map` changes.
    pub fn set_heat_map(&self, map: crate::figure::HeatMap) {
        let Some(rs) = &self.render_state else { return };
        PaintResources::with(rs, |r| r.pipelines.set_heat_map(&rs.queue, map));
    }

    pub fn adapter(&self) -> &str {
        &self.adapter
    }
}
