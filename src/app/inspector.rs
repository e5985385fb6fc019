//! The pixel inspector's panel: for each probe (up to four pinned and the live one) and each
//! view, the table of `shadelab inspect` with a colour swatch beside each colour. Driven by
//! [`Inspection`]s only (from [`crate::inspect::Inspector`]); input handling — which pixel is
//! probed, pinning — is the viewport's.

use egui::{Color32, RichText, Ui};

use crate::inspect::Inspection;
use crate::inspect::table::{self, Cell, HEADS};

/// One table of the panel: which probe, which view, and its inspection.
#[derive(Debug, Clone)]
pub struct Entry {
    /// "·" for the current probe (the last click, or under the pointer with Shift), or the
    /// pinned probe's number "1" to "4".
    pub probe: String,
    /// The view's letter, 'A' to 'D'.
    pub view: char,
    pub inspection: Inspection,
}

const SWATCH: f32 = 12.0;

/// Flags that explain a value, drawn in the warning colour.
fn flag_color(ui: &Ui) -> Color32 {
    ui.visuals().warn_fg_color
}

/// The panel: one collapsible table per entry, in order.
pub fn show(ui: &mut Ui, entries: &[Entry]) {
    if entries.is_empty() {
        ui.label("Click the viewport to probe a pixel (Shift+hover: live, Ctrl+click: pin).");
        return;
    }
    egui::ScrollArea::vertical().auto_shrink([false, true]).show(ui, |ui| tables(ui, entries));
}

/// The tables of [`show`] without its scroll area (the docked panel scrolls them both ways).
pub fn tables(ui: &mut Ui, entries: &[Entry]) {
    if entries.is_empty() {
        ui.label("Waiting for the GPU's probes… (click: probe · Shift+hover: live · Ctrl+click: pin)");
        return;
    }
    for (k, e) in entries.iter().enumerate() {
        let probe = if e.probe == "·" { "current probe".to_owned() } else { format!("probe {}", e.probe) };
        let title = format!("{probe} · view {}: {}", e.view, table::heading(&e.inspection));
        egui::CollapsingHeader::new(title).id_salt(("inspector", k)).default_open(true).show(ui, |ui| {
            inspection(ui, &e.inspection, k);
        });
    }
}

fn cell(ui: &mut Ui, c: &Cell) {
    ui.horizontal(|ui| {
        if let Some([r, g, b]) = c.swatch {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(SWATCH, SWATCH), egui::Sense::hover());
            ui.painter().rect_filled(rect, 2.0, Color32::from_rgb(r, g, b));
        }
        ui.label(RichText::new(&c.text).monospace());
    });
}

fn inspection(ui: &mut Ui, i: &Inspection, k: usize) {
    if i.f64_exact.is_none() {
        ui.label("The exact ray through the pixel centre misses (f64 exact: background).");
    }
    egui::Grid::new(("inspector grid", k)).striped(true).num_columns(4).show(ui, |ui| {
        ui.label("");
        for head in HEADS {
            ui.strong(head);
        }
        ui.end_row();
        for row in table::rows(i) {
            ui.label(&row.label);
            for c in &row.cells {
                cell(ui, c);
            }
            ui.end_row();
        }
    });
    let color = flag_color(ui);
    for line in table::flag_lines(i) {
        ui.label(RichText::new(line).color(color));
    }
    ui.small(table::tolerance_line(i).trim_end());
}
