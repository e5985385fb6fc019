//! The projector window's room: whether it is open, where it goes (a monitor, full screen,
//! the placement it had last time), its size, and the monitors winit reports. What the app
//! draws in it and in the lecturer's console is `projector_ui.rs`.

use serde::{Deserialize, Serialize};

/// The projector window's size the first time it opens (points).
pub const PROJECTOR_SIZE: [f32; 2] = [1280.0, 720.0];

/// A monitor as winit reports it (physical pixels).
#[derive(Debug, Clone, PartialEq)]
pub struct Monitor {
    pub name: String,
    pub position: [i32; 2],
    pub size: [u32; 2],
    pub scale: f64,
}

impl Monitor {
    /// "HDMI-1 1920×1080 at 1920,0".
    pub fn describe(&self) -> String {
        format!("{} {}×{} at {},{}", self.name, self.size[0], self.size[1], self.position[0], self.position[1])
    }

    /// Its top-left corner in egui points (where a window is placed to go full screen on it).
    pub fn origin_points(&self) -> [f32; 2] {
        let s = self.scale.max(0.1);
        [(f64::from(self.position[0]) / s) as f32, (f64::from(self.position[1]) / s) as f32]
    }
}

/// The monitors winit reports through the main window (none in tests).
pub fn monitors_of(window: &winit::window::Window) -> Vec<Monitor> {
    window
        .available_monitors()
        .enumerate()
        .map(|(k, m)| Monitor {
            name: m.name().unwrap_or_else(|| format!("monitor {}", k + 1)),
            position: [m.position().x, m.position().y],
            size: [m.size().width, m.size().height],
            scale: m.scale_factor(),
        })
        .collect()
}

/// Where the projector window goes, remembered across starts (the settings file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Placement {
    /// Its outer top-left in points, as last seen (`None`: the system places it).
    pub position: Option<[f32; 2]>,
    /// Its inner size in points.
    pub size: [f32; 2],
    pub fullscreen: bool,
    /// The monitor chosen for it, by name (`None`: wherever it is).
    pub monitor: Option<String>,
}

impl Default for Placement {
    fn default() -> Self {
        Self { position: None, size: PROJECTOR_SIZE, fullscreen: false, monitor: None }
    }
}

impl Placement {
    /// Sizes a window manager could not have given (a minimised window's zero) are not kept.
    pub fn remember(&mut self, outer: Option<egui::Rect>, inner: Option<egui::Rect>, fullscreen: Option<bool>) {
        if let Some(fullscreen) = fullscreen {
            self.fullscreen = fullscreen;
        }
        if self.fullscreen {
            // A full-screen window's rectangle is the monitor's: the windowed one is kept.
            return;
        }
        if let Some(r) = outer.filter(|r| r.width() >= 1.0 && r.height() >= 1.0) {
            self.position = Some([r.min.x, r.min.y]);
        }
        if let Some(r) = inner.filter(|r| r.width() >= 100.0 && r.height() >= 100.0) {
            self.size = [r.width(), r.height()];
        }
    }
}

/// The projector window: open or not, its placement and what its last frame reported.
#[derive(Debug, Default)]
pub struct Projector {
    pub open: bool,
    pub placement: Placement,
    /// The monitors as winit reported them when the window opened (empty: the current one).
    pub monitors: Vec<Monitor>,
    /// Asked for once when it opens (winit's list is read through the main window).
    pub(super) monitors_wanted: bool,
    /// Its viewport's rectangle in its window's physical pixels (x, y, w, h) in its last
    /// frame: the top-left, or left of the big plot; in a test's embedded window, where that
    /// window is. Its size is the size every view renders at while it is open.
    pub viewport_px: Option<[u32; 4]>,
    /// The camera is being dragged in it (the console keeps the drag's reduced resolution).
    pub dragging: bool,
    /// Sent once after opening: the full-screen command on the chosen monitor.
    pub(super) placed: bool,
    /// The window's builder, made once when it opens (egui applies any change to it, so one
    /// made from the placement each frame would chase the window as it moves).
    pub(super) builder: Option<egui::ViewportBuilder>,
    /// The next step (from 0) and its first view, for the console's thumbnail.
    pub(super) thumbnail: Option<(usize, Option<crate::Params>)>,
}

impl Projector {
    /// The size the views render at while the projector is open and has drawn.
    pub fn render_size(&self) -> Option<[u32; 2]> {
        self.viewport_px.map(|[_, _, w, h]| [w, h]).filter(|s| self.open && s[0] > 0 && s[1] > 0)
    }

    pub fn set_open(&mut self, open: bool) {
        if open != self.open {
            (self.open, self.viewport_px, self.placed, self.dragging) = (open, None, false, false);
            (self.builder, self.thumbnail, self.monitors_wanted) = (None, None, open);
        }
    }

    /// The monitor chosen for it, if winit still reports it.
    pub fn chosen_monitor(&self) -> Option<Monitor> {
        let name = self.placement.monitor.as_ref()?;
        self.monitors.iter().find(|m| &m.name == name).cloned()
    }

    /// The status file's line: "projector W H" or "projector none".
    pub fn status_line(&self) -> String {
        match self.render_size() {
            Some([w, h]) => format!("projector {w} {h}\n"),
            None => "projector none\n".to_owned(),
        }
    }
}

/// The rectangle of aspect `w`:`h` that fits in `area`, centred (the console's preview).
pub fn fit(area: egui::Rect, [w, h]: [u32; 2]) -> egui::Rect {
    let aspect = w.max(1) as f32 / h.max(1) as f32;
    let size = if area.width() / area.height().max(1e-3) > aspect {
        egui::vec2(area.height() * aspect, area.height())
    } else {
        egui::vec2(area.width(), area.width() / aspect)
    };
    egui::Rect::from_center_size(area.center(), size)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_keeps_the_aspect_inside_the_area() {
        let area = egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(800.0, 300.0));
        let r = fit(area, [1920, 1080]);
        assert!((r.width() / r.height() - 16.0 / 9.0).abs() < 1e-4);
        assert!(area.contains_rect(r) && (r.height() - 300.0).abs() < 1e-4);
        let tall = fit(area, [100, 1000]);
        assert!((tall.height() - 300.0).abs() < 1e-4 && (tall.width() - 30.0).abs() < 1e-4);
    }

    #[test]
    fn placement_keeps_the_windowed_rectangle_while_full_screen() {
        let mut p = Placement::default();
        let r = egui::Rect::from_min_size(egui::pos2(50.0, 60.0), egui::vec2(900.0, 500.0));
        p.remember(Some(r), Some(r), Some(false));
        assert_eq!((p.position, p.size), (Some([50.0, 60.0]), [900.0, 500.0]));
        let screen = egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(1920.0, 1080.0));
        p.remember(Some(screen), Some(screen), Some(true));
        assert_eq!((p.position, p.size, p.fullscreen), (Some([50.0, 60.0]), [900.0, 500.0], true));
        p.remember(None, Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(0.0, 0.0))), Some(false));
        assert_eq!(p.size, [900.0, 500.0]);
    }

    #[test]
    fn the_status_line_names_the_size_only_while_open() {
        let mut p = Projector::default();
        assert_eq!(p.status_line(), "projector none\n");
        p.set_open(true);
        p.viewport_px = Some([0, 0, 1280, 720]);
        assert_eq!(p.status_line(), "projector 1280 720\n");
        p.set_open(false);
        assert_eq!(p.status_line(), "projector none\n");
    }
}
