//! The difference layout's ꟻLIP map in the window: asked for once views A and B stop
//! changing (never during a drag) and shown once made (`paint::flip` makes it); the linear
//! map shows meanwhile.

use super::ShadelabApp;
use super::multiview::{FlipKey, WindowLayout};
use super::paint::Paint;
use crate::figure::DifferenceSpace;

pub use super::paint::FlipStatus;

impl ShadelabApp {
    /// In the difference layout with ꟻLIP: which generation of the views this frame shows,
    /// whether the views have settled enough to ask for their map, and what is shown. The
    /// status is also kept in `compare.flip_status` for the overlay and tests.
    pub(super) fn flip_frame(&mut self, ui: &egui::Ui, size: [u32; 2]) -> Option<u64> {
        let on = self.effective_layout() == Some(WindowLayout::Difference)
            && self.compare.difference == DifferenceSpace::Flip;
        if !on {
            self.compare.flip_status = FlipStatus::Off;
            return None;
        }
        let key = FlipKey { views: [self.view(0), self.view(1)], size };
        if self.compare.flip_key.as_ref() != Some(&key) {
            self.compare.flip_key = Some(key);
            self.compare.flip_generation += 1;
        }
        let generation = self.compare.flip_generation;
        let status = self.viewport.paint.with(|r| r.flip_status(generation));
        self.compare.flip_status = status.unwrap_or(FlipStatus::Failed);
        let dragging = ui.ctx().dragged_id().is_some() || ui.input(|i| i.pointer.any_down());
        let settled = self.viewport.scale == 1 && !dragging && !self.compiling();
        if self.compare.flip_status == FlipStatus::Pending {
            // Come back for the map (or to ask for it once the drag is over).
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
        }
        settled.then_some(generation)
    }
}

impl ShadelabApp {
    /// The difference layout's paint: the ꟻLIP map once it is made for these views, else
    /// the heat map (linear light while ꟻLIP is pending).
    pub(super) fn difference_paint(&self) -> Paint {
        if matches!(self.compare.flip_status, FlipStatus::Shown { .. }) {
            return Paint::Flip;
        }
        let space = match self.compare.difference {
            DifferenceSpace::Flip => DifferenceSpace::Linear,
            s => s,
        };
        Paint::Difference {
            outputs: [self.view(0).output, self.view(1).output],
            full_scale: self.compare.full_scale[usize::from(space == DifferenceSpace::Codes)],
            space,
        }
    }
}
