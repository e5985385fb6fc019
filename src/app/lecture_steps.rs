//! Going through a lecture in the window: opening one, going to a step (its scene, eased
//! in, and its probes), presenting, and the lecture's keys.

use super::lecture::{EASE_SECONDS, Easing, LectureState, lerp_params, smoothstep};
use super::{ShadelabApp, run_window_with};
use crate::lecture::{Lecture, PROBE_SIZE};
use crate::presets::Preset;
use crate::scene::Params;
use egui::{Key, Modifiers};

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
        self.pen.step_changed();
        self.presentation.big_plot = step.plot;
        let to = self.all_views();
        let easing = (ease && from.len() == to.len() && from != to).then(|| Easing {
            from,
            to: to.clone(),
            start: None,
            written: Vec::new(),
        });
        if let Some(l) = &mut self.lecture {
            (l.step, l.free_play, l.blank, l.arrived, l.page) = (index, false, false, to, 0);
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
        let Some([w, h]) = self.viewport.render_px else { return l.probes.is_empty() };
        let placed_here = l.placed.as_ref().is_some_and(|(size, _)| *size == [w, h]);
        let moved = l.placed.as_ref().is_some_and(|(_, pins)| *pins != self.inspector.probing.pinned);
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
        self.inspector.probing.pinned = pins.clone();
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
            if let Some(l) = &mut self.lecture {
                // The console's clock counts from here.
                l.presented_at = Some(std::time::Instant::now());
            }
        }
        self.presentation.on = true;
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
            self.next_page_or_step();
        }
        if previous {
            self.previous_page_or_step();
        }
        if f5 || shift_f5 {
            self.present_lecture(f5);
        }
        if dot && !next && !previous {
            self.toggle_blank();
        }
    }
}

/// `shadelab lecture`: the window at the start's step, the lecture open in it.
pub fn run_lecture_window(start: crate::lecture::WindowStart, options: super::WindowOptions) -> anyhow::Result<()> {
    super::window::check_display("`shadelab render --lecture …`")?;
    run_window_with(move |app| {
        options.apply(app);
        (app.params, app.preset) = (start.params, start.preset);
        app.single_view();
        if let Some((lecture, index)) = start.lecture {
            app.open_lecture(lecture, index);
        }
    })
}
