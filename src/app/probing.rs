//! The pixel inspector's input and markers: a click without dragging probes a pixel (a drag
//! still orbits, a double-click still resets the camera), Shift+hover probes live under the
//! pointer, Ctrl+click pins up to four probes, drawn as numbered markers. A probe is a pixel
//! of the views' full-resolution images; every view is probed at it (all the parts of a
//! layout render at one size), and the GPU's answers come back a frame or two later.

use super::inspector::Entry;
use super::multiview::ViewPart;
use super::paint::ProbeResult;
use crate::scene::Params;

/// Pinned probes at most (plus the current one).
pub const MAX_PINS: usize = 4;

/// Where the user probes, and what the GPU said.
#[derive(Debug, Default)]
pub struct Probing {
    /// The last click's pixel, or the pixel under the pointer while Shift is held.
    pub current: Option<[u32; 2]>,
    /// Ctrl+click pins, numbered 1.. in order.
    pub pinned: Vec<[u32; 2]>,
    /// The GPU's answers by view: the pixels asked (in the rendered target, so at reduced
    /// resolution while dragging), the target's size, and one probe per pixel.
    pub results: Vec<Option<ProbeResult>>,
    /// The f64 columns of the results, remade only when the results change.
    pub entries: Vec<Entry>,
    /// What `entries` were made from (the results and the views' params).
    pub(super) made_from: Option<(Vec<Option<ProbeResult>>, Vec<Params>)>,
    pub(super) inspector: crate::inspect::Inspector,
    /// Why the table could not be made (e.g. a texture file that vanished).
    pub error: Option<String>,
    /// The render size the pixels above belong to (`None` until a frame lays them out).
    pub(super) size: Option<[u32; 2]>,
}

impl Probing {
    /// Every probe's pixel: the current one first, then the pins.
    pub fn pixels(&self) -> Vec<[u32; 2]> {
        self.current.iter().chain(&self.pinned).copied().collect()
    }

    /// The label of probe `k` of [`Probing::pixels`]: "·" for the current one, then 1, 2, …
    pub fn label(&self, k: usize) -> String {
        match (self.current.is_some(), k) {
            (true, 0) => "·".into(),
            (true, k) => k.to_string(),
            (false, k) => (k + 1).to_string(),
        }
    }

    /// Forgets every probe.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// The probes moved to a `size` render (`fit_pins`: the pins too), each on its surface
    /// point ([`super::dock::refit`]); from now on the pixels are at `size`.
    pub(super) fn fit_to(&mut self, size: [u32; 2], fit_pins: bool) {
        if let Some(from) = self.size.filter(|from| *from != size) {
            let fit = |p: &mut [u32; 2]| *p = super::dock::refit(*p, from, size);
            self.current.iter_mut().for_each(fit);
            if fit_pins {
                self.pinned.iter_mut().for_each(fit);
            }
        }
        self.size = Some(size);
    }

    /// Pins `pixel` (a pin already there is removed instead: Ctrl+click toggles).
    pub(super) fn toggle_pin(&mut self, pixel: [u32; 2]) -> Option<String> {
        if let Some(k) = self.pinned.iter().position(|p| near(*p, pixel)) {
            self.pinned.remove(k);
            return Some(format!("probe {} unpinned", k + 1));
        }
        if self.pinned.len() >= MAX_PINS {
            return Some(format!("at most {MAX_PINS} pinned probes: Ctrl+click one to unpin it"));
        }
        self.pinned.push(pixel);
        None
    }
}

/// Two pixels a Ctrl+click cannot tell apart (a pin's marker is about this wide).
fn near(a: [u32; 2], b: [u32; 2]) -> bool {
    a[0].abs_diff(b[0]) <= 4 && a[1].abs_diff(b[1]) <= 4
}

/// The pixel of a part's full-resolution render under `pos` (logical points), if any.
pub(super) fn pixel_at(parts: &[ViewPart], rect: egui::Rect, ppp: f32, pos: egui::Pos2) -> Option<[u32; 2]> {
    let (x, y) = ((pos.x - rect.left()) * ppp, (pos.y - rect.top()) * ppp);
    if x < 0.0 || y < 0.0 {
        return None;
    }
    let (x, y) = (x as u32, y as u32);
    let part = parts.iter().find(|p| {
        let [px, py, w, h] = p.area;
        (px..px + w).contains(&x) && (py..py + h).contains(&y)
    })?;
    // A split's views are whole-viewport images; the other parts start at their corner.
    let origin = if part.split { [0, 0] } else { [part.area[0], part.area[1]] };
    let pixel = [x - origin[0], y - origin[1]];
    (pixel[0] < part.render[0] && pixel[1] < part.render[1]).then_some(pixel)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn part(view: usize, area: [u32; 4]) -> ViewPart {
        ViewPart { view, area, render: [area[2], area[3]], split: false }
    }

    #[test]
    pub(super) fn a_pointer_maps_to_its_parts_pixel() {
        let rect = egui::Rect::from_min_size(egui::pos2(100.0, 50.0), egui::vec2(400.0, 300.0));
        let parts = [part(0, [0, 0, 200, 300]), part(1, [200, 0, 200, 300])];
        // Pixel 10,20 of view B (the right half) at 1 physical pixel per point.
        assert_eq!(pixel_at(&parts, rect, 1.0, egui::pos2(310.5, 70.5)), Some([10, 20]));
        assert_eq!(pixel_at(&parts, rect, 1.0, egui::pos2(110.5, 70.5)), Some([10, 20]));
        // Two physical pixels per point.
        assert_eq!(pixel_at(&parts, rect, 2.0, egui::pos2(110.5, 70.5)), Some([21, 41]));
        assert_eq!(pixel_at(&parts, rect, 1.0, egui::pos2(99.0, 70.0)), None);
        let split = [ViewPart { split: true, render: [400, 300], ..part(1, [150, 0, 250, 300]) }];
        assert_eq!(pixel_at(&split, rect, 1.0, egui::pos2(300.5, 70.5)), Some([200, 20]));
    }

    #[test]
    pub(super) fn ctrl_click_pins_up_to_four_and_unpins() {
        let mut p = Probing::default();
        for k in 0..MAX_PINS as u32 {
            assert_eq!(p.toggle_pin([k * 20, 5]), None);
        }
        assert!(p.toggle_pin([200, 5]).is_some_and(|m| m.contains("at most 4")));
        assert_eq!(p.pinned.len(), MAX_PINS);
        assert!(p.toggle_pin([21, 6]).is_some_and(|m| m.contains("unpinned")));
        assert_eq!(p.pinned, vec![[0, 5], [40, 5], [60, 5]]);
        p.current = Some([1, 1]);
        assert_eq!(p.pixels()[0], [1, 1]);
        assert_eq!((p.label(0), p.label(1)), ("·".to_string(), "1".to_string()));
    }
}
