//! The app's side of false colour: choosing the term and reading its range back.

use super::ShadelabApp;
use super::falsecolour::{FalseColour, legend_ui};
use super::paint::Job;
use std::sync::Arc;

impl ShadelabApp {
    /// "Error vs f64": keeps view A's reference up to date with its job (a new one only once
    /// the view has stopped changing) and returns it when it matches what is drawn.
    pub(super) fn error_reference(&mut self, ui: &egui::Ui, jobs: &[Job]) -> Option<(Arc<image::RgbaImage>, u64)> {
        self.inspector.reference.waiting = false;
        if self.inspector.false_colour != FalseColour::ErrorVsF64 {
            return None;
        }
        let job = jobs.iter().find(|j| j.slot == 0)?;
        let settled = self.viewport.scale == 1 && ui.ctx().dragged_id().is_none();
        self.inspector.reference.waiting = self.inspector.reference.update(&job.params, job.size, settled);
        self.inspector.reference.current(&job.params, job.size)
    }

    /// The legend of what the viewport shows, if it is not the images.
    pub(super) fn false_colour_legend(&self, ui: &egui::Ui, rect: egui::Rect, difference: bool, have_reference: bool) {
        let (range, map) = (self.false_colour_range(), self.inspector.heat_map);
        match self.inspector.false_colour {
            FalseColour::Off => {}
            _ if difference => {}
            FalseColour::Term(t) => legend_ui(ui, rect, (t.label(), t.unit()), range, map),
            FalseColour::ErrorVsF64 if have_reference => {
                legend_ui(ui, rect, ("Error vs f64 (view A)", "|GPU − f64 reference|, 8-bit codes"), range, map);
            }
            FalseColour::ErrorVsF64 => {
                let unit = self.inspector.reference.error.as_deref().unwrap_or("computing the f64 reference…");
                legend_ui(ui, rect, ("Error vs f64 (view A)", unit), range, map);
            }
        }
    }
}

impl ShadelabApp {
    /// "Error vs f64": the reference is being computed (the window polls for it).
    pub fn reference_pending(&self) -> bool {
        self.inspector.reference.waiting
    }
}
