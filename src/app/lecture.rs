//! The guided lecture in the window (issue 10, section 1): going to a step applies exactly
//! what the step says (its scene after the patch, camera, probes and plot; nothing from the
//! step before), its numbers eased in over [`EASE_SECONDS`] so that a change is seen as it
//! happens. Any change by the user afterwards is free play, undone by "back to this step".

use egui::{Key, Modifiers};

use super::{ShadelabApp, plots, run_window_with};
use crate::lecture::{Lecture, PROBE_SIZE, Plot};
use crate::presets::Preset;
use crate::scene::Params;

/// How long numeric parameters take to move from one step's values to the next's.
pub const EASE_SECONDS: f64 = 0.3;

/// What the overlay drew in the last frame (tests): its band and body text size, in points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverlayShown {
    pub band: egui::Rect,
    pub body_size: f32,
}

/// The lecture the window is showing.
pub struct LectureState {
    /// Has at least one step: a lecture without steps does not load (`LectureError::NoSteps`),
    /// which the indexing here relies on.
    pub lecture: Lecture,
    /// The step shown, from 0.
    pub step: usize,
    /// The user changed the parameters or the camera since the step was shown.
    pub free_play: bool,
    pub easing: Option<Easing>,
    /// "." blanked the viewport (black) until "." again or a step key.
    pub blank: bool,
    /// Every view exactly as the step sets it: what free play is measured against.
    arrived: Vec<Params>,
    /// The step's probes (at [`PROBE_SIZE`]), placed once the viewport's size is known, and
    /// the size and pixels they were placed at (a new size places them again).
    probes: Vec<[u32; 2]>,
    placed: Option<([u32; 2], Vec<[u32; 2]>)>,
    /// The rendered Markdown's cache (egui_commonmark's).
    pub(super) markdown: egui_commonmark::CommonMarkCache,
    /// The presentation overlay of the last frame.
    pub overlay: Option<OverlayShown>,
}

/// Numeric fields on their way from one step's values to the next's.
pub struct Easing {
    from: Vec<Params>,
    to: Vec<Params>,
    /// egui's input time of the first eased frame (`None` until then).
    start: Option<f64>,
    /// The views as the last eased frame set them: anything else is the user's change.
    written: Vec<Params>,
}

impl LectureState {
    pub fn new(lecture: Lecture) -> Self {
        Self {
            lecture,
            step: 0,
            free_play: false,
            easing: None,
            blank: false,
            arrived: Vec::new(),
            probes: Vec::new(),
            placed: None,
            markdown: Default::default(),
            overlay: None,
        }
    }

    pub fn current(&self) -> &crate::lecture::Step {
        &self.lecture.steps[self.step.min(self.lecture.steps.len() - 1)]
    }

    /// "N/M", numbered from 1.
    pub fn counter(&self) -> String {
        format!("{}/{}", self.step + 1, self.lecture.steps.len())
    }
}

/// `shadelab lecture`: the window at the start's step, the lecture open in it.
pub fn run_lecture_window(
    start: crate::lecture::WindowStart,
    shader_dir: Option<std::path::PathBuf>,
) -> anyhow::Result<()> {
    run_window_with(move |app| {
        if let Some(dir) = shader_dir {
            app.set_shader_dir(dir);
        }
        (app.params, app.preset) = (start.params, start.preset);
        app.single_view();
        if let Some((lecture, index)) = start.lecture {
            app.open_lecture(lecture, index);
        }
    })
}

/// The plots panel's kind for a lecture's plot name.
pub fn plot_kind(plot: Plot) -> plots::PlotKind {
    match plot {
        Plot::Lobes => plots::PlotKind::Lobes,
        Plot::RimCel => plots::PlotKind::RimCel,
        Plot::Transfer => plots::PlotKind::Transfer,
        Plot::Attenuation => plots::PlotKind::Attenuation,
    }
}

/// `from` moved to `to` by `t` (0 to 1): every f64 of the parameters (camera included)
/// interpolated, everything else (and lists whose lengths differ) `to`'s. Generic through
/// serde, so a new numeric field eases without being listed here.
pub fn lerp_params(from: &Params, to: &Params, t: f64) -> Params {
    let (Ok(a), Ok(b)) = (serde_json::to_value(from), serde_json::to_value(to)) else { return to.clone() };
    serde_json::from_value(mix(&a, b, t)).unwrap_or_else(|_| to.clone())
}

fn mix(a: &serde_json::Value, b: serde_json::Value, t: f64) -> serde_json::Value {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) if x.is_f64() && y.is_f64() => {
            let (x, y) = (x.as_f64().unwrap_or(0.0), y.as_f64().unwrap_or(0.0));
            serde_json::Number::from_f64(x + (y - x) * t).map_or(Value::Null, Value::Number)
        }
        (Value::Object(x), Value::Object(mut y)) => {
            for (k, v) in &mut y {
                if let Some(old) = x.get(k) {
                    *v = mix(old, v.take(), t);
                }
            }
            Value::Object(y)
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            Value::Array(x.iter().zip(y).map(|(old, new)| mix(old, new, t)).collect())
        }
        (_, b) => b,
    }
}

/// Slow in, slow out: the change is seen, and it lands without a jolt.
fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl ShadelabApp {
    /// Opens `lecture` at step `index` (from 0, clamped), without easing.
    pub fn open_lecture(&mut self, lecture: Lecture, index: usize) {
        self.lecture = Some(LectureState::new(lecture));
        self.show_step(index, false);
        if let Some(l) = &self.lecture {
            let text = format!("lecture {}: step {} {}", l.lecture.name, l.counter(), l.current().title);
            self.info(text);
        }
    }

    /// Opens a built-in lecture by name or a lecture file by path at step 1; a bad one is
    /// reported (at file:line:column) and the window keeps what it shows.
    pub fn open_lecture_named(&mut self, name_or_path: &str) {
        match crate::lecture::load_any(name_or_path) {
            Ok(lecture) => self.open_lecture(lecture, 0),
            Err(e) => self.error(format!("lecture not opened: {e}")),
        }
    }

    /// Goes to step `index` (from 0, clamped to the lecture), easing numeric fields.
    pub fn go_to_step(&mut self, index: usize) {
        self.show_step(index, true);
    }

    /// The next (+1) or previous (−1) step; stays at the ends.
    pub fn step_by(&mut self, delta: isize) {
        if let Some(l) = &self.lecture {
            self.go_to_step(l.step.saturating_add_signed(delta));
        }
    }

    /// "Back to this step": the step's own values again after free play.
    pub fn back_to_step(&mut self) {
        if let Some(l) = &self.lecture {
            self.go_to_step(l.step);
        }
    }

    fn show_step(&mut self, index: usize, ease: bool) {
        let Some(l) = &self.lecture else { return };
        let index = index.min(l.lecture.steps.len().saturating_sub(1));
        let step = l.lecture.steps[index].clone();
        let scene = match l.lecture.scene(index + 1) {
            Ok(scene) => scene,
            // Checked when the lecture loaded; a preset file changed since then can still fail.
            Err(e) => return self.error(format!("step not shown: {e}")),
        };
        let from = self.all_views();
        match scene {
            Preset::Single(p) => {
                self.params = *p;
                self.single_view();
            }
            Preset::Compare(c) => self.open_comparison(&c),
        }
        self.preset = Some(step.preset.clone());
        self.clear_probes();
        self.big_plot = step.plot.map(plot_kind);
        let to = self.all_views();
        let easing = (ease && from.len() == to.len() && from != to).then(|| Easing {
            from,
            to: to.clone(),
            start: None,
            written: Vec::new(),
        });
        if let Some(l) = &mut self.lecture {
            (l.step, l.free_play, l.blank, l.arrived) = (index, false, false, to);
            (l.probes, l.placed, l.easing) = (step.probes, None, easing);
        }
        self.ease_frame(None);
    }

    /// Each frame: the easing's next values, the probes placed at the viewport's size, free
    /// play noticed. Asks for the next frame only while easing.
    pub(super) fn lecture_frame(&mut self, ctx: &egui::Context) {
        if self.lecture.is_none() {
            return;
        }
        let now = ctx.input(|i| i.time);
        if self.ease_frame(Some(now)) {
            ctx.request_repaint();
        }
        if !self.place_probes() {
            // The viewport's size comes with the first frame that draws it.
            ctx.request_repaint();
        }
        let views = self.all_views();
        if let Some(l) = &mut self.lecture
            && l.easing.is_none()
            && !l.free_play
            && views != l.arrived
        {
            l.free_play = true;
        }
    }

    /// Writes the eased views for time `now` (`None`: the start); whether easing goes on.
    fn ease_frame(&mut self, now: Option<f64>) -> bool {
        let Some(e) = self.lecture.as_mut().and_then(|l| l.easing.take()) else { return false };
        let mut e = e;
        if !e.written.is_empty() && self.all_views() != e.written {
            // The user moved something mid-way: their value wins, the rest lands now.
            self.set_views(&e.to);
            if let Some(l) = &mut self.lecture {
                l.free_play = true;
            }
            return false;
        }
        let start = match (e.start, now) {
            (Some(s), _) => s,
            (None, Some(now)) => *e.start.insert(now),
            (None, None) => f64::INFINITY,
        };
        let t = now.map_or(0.0, |now| ((now - start) / EASE_SECONDS).max(0.0));
        if t >= 1.0 {
            self.set_views(&e.to);
            return false;
        }
        let k = smoothstep(t);
        let eased: Vec<Params> = e.from.iter().zip(&e.to).map(|(a, b)| lerp_params(a, b, k)).collect();
        self.set_views(&eased);
        e.written = self.all_views();
        if let Some(l) = &mut self.lecture {
            l.easing = Some(e);
        }
        true
    }

    /// Every view's values (the camera is view A's: the views share it).
    fn set_views(&mut self, views: &[Params]) {
        for (i, v) in views.iter().enumerate() {
            if i == self.compare.selected {
                self.params = v.clone();
            } else if let Some(slot) = self.compare.views.get_mut(i) {
                *slot = v.clone();
            }
        }
        if let Some(a) = views.first() {
            self.params.camera = a.camera.clone();
        }
    }

    /// The step's probes, from [`PROBE_SIZE`] (the figure's size for a comparison) to the
    /// pixels of the viewport's parts; again when the viewport's size changes (presentation
    /// mode) unless the user moved them. `false` while they wait for the viewport's size.
    fn place_probes(&mut self) -> bool {
        let Some(l) = &self.lecture else { return true };
        let Some([_, _, w, h]) = self.viewport_px else { return l.probes.is_empty() };
        let placed_here = l.placed.as_ref().is_some_and(|(size, _)| *size == [w, h]);
        let moved = l.placed.as_ref().is_some_and(|(_, pins)| *pins != self.probing.pinned);
        if placed_here || moved {
            return true;
        }
        let (fw, fh) = PROBE_SIZE;
        let (figure, window) = (self.view_parts(fw, fh), self.view_parts(w, h));
        let pins: Vec<[u32; 2]> = l
            .probes
            .iter()
            .filter_map(|&[x, y]| {
                let k = figure.iter().position(|p| {
                    let [px, py, pw, ph] = p.area;
                    (px..px + pw).contains(&x) && (py..py + ph).contains(&y)
                })?;
                let (f, win) = (&figure[k], window.get(k)?);
                let origin = if f.split { [0, 0] } else { [f.area[0], f.area[1]] };
                let scale =
                    |v: u32, from: u32, to: u32| ((u64::from(v) * u64::from(to)) / u64::from(from.max(1))) as u32;
                let px = scale(x - origin[0], f.render[0], win.render[0]).min(win.render[0].saturating_sub(1));
                let py = scale(y - origin[1], f.render[1], win.render[1]).min(win.render[1].saturating_sub(1));
                Some([px, py])
            })
            .collect();
        // A comparison's probes in different parts at the same place are one probe: every
        // view is probed at each.
        let mut pins = pins;
        let mut seen = std::collections::HashSet::new();
        pins.retain(|p| seen.insert(*p));
        self.probing.pinned = pins.clone();
        if let Some(l) = &mut self.lecture {
            l.placed = Some(([w, h], pins));
        }
        true
    }

    /// F5: presentation mode from step 1; Shift+F5: from the step shown.
    pub fn present_lecture(&mut self, from_start: bool) {
        if self.lecture.is_none() {
            return;
        }
        if from_start {
            self.go_to_step(0);
        }
        self.presentation = true;
    }

    /// ".": blanks the viewport, or shows it again.
    pub fn toggle_blank(&mut self) {
        if let Some(l) = &mut self.lecture {
            l.blank = !l.blank;
        }
    }

    /// The status file's line: "lecture_step N/M\n" while a lecture is open.
    pub(super) fn lecture_status_line(&self) -> String {
        self.lecture.as_ref().map(|l| format!("lecture_step {}\n", l.counter())).unwrap_or_default()
    }

    /// The lecture keys, with a lecture open. While a text field has focus, none (they type).
    /// While another widget has focus (a button just clicked), PageDown / PageUp, F5 and "."
    /// still act (a clicker must keep working), but not the arrows: they move a focused
    /// slider or egui's focus.
    pub(super) fn lecture_keys(&mut self, ctx: &egui::Context, focused: bool) {
        if self.lecture.is_none() || ctx.text_edit_focused() {
            return;
        }
        let (next, previous, f5, shift_f5, dot) = ctx.input_mut(|i| {
            let mut any = |keys: &[Key]| {
                // Every one consumed (no short circuit): two at once still count as one step.
                keys.iter().filter(|&&k| i.consume_key(Modifiers::NONE, k)).count() > 0
            };
            let next = any(&[Key::PageDown]) | (!focused && any(&[Key::ArrowRight, Key::ArrowDown]));
            let previous = any(&[Key::PageUp]) | (!focused && any(&[Key::ArrowLeft, Key::ArrowUp]));
            let shift_f5 = i.consume_key(Modifiers::SHIFT, Key::F5);
            let dot = i.consume_key(Modifiers::NONE, Key::Period)
                || i.events.iter().any(|e| matches!(e, egui::Event::Text(t) if t == "."));
            (next, previous, i.consume_key(Modifiers::NONE, Key::F5), shift_f5, dot)
        });
        if next {
            self.step_by(1);
        }
        if previous {
            self.step_by(-1);
        }
        if f5 || shift_f5 {
            self.present_lecture(f5);
        }
        if dot && !next && !previous {
            self.toggle_blank();
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::scene::{Light, SpecularModel};

    #[test]
    fn lerp_moves_every_f64_and_switches_the_rest() {
        let a = Params::default();
        let mut b = Params { ambient: 0.5, ..Default::default() };
        b.camera.yaw = 40.0;
        b.rim.color = [0.0, 1.0, 0.0];
        b.specular.model = SpecularModel::Phong;
        b.cel.bands = 20;
        let m = lerp_params(&a, &b, 0.5);
        assert!((m.ambient - (a.ambient + 0.5) / 2.0).abs() < 1e-12, "{}", m.ambient);
        assert!((m.camera.yaw - (a.camera.yaw + 40.0) / 2.0).abs() < 1e-12);
        assert!((m.rim.color[1] - (a.rim.color[1] + 1.0) / 2.0).abs() < 1e-12);
        // A model and a count are not numbers to move through: they switch at once.
        assert_eq!((m.specular.model, m.cel.bands), (SpecularModel::Phong, 20));
        assert_eq!(lerp_params(&a, &b, 1.0), b);
        assert_eq!(lerp_params(&a, &b, 0.0).ambient, a.ambient);
        // Lists of another length are the new list.
        let mut c = b.clone();
        c.lights.push(Light::default());
        assert_eq!(lerp_params(&a, &c, 0.5).lights, c.lights);
    }
}
