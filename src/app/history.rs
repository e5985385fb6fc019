//! Undo and redo of the scene: what a change of the scene is ([`Snapshot`]: every view, how
//! they are shown, the preset, the lecture's step) and the history of them ([`History`]: at
//! most [`CAPACITY`] entries, the oldest dropped, in memory only). When an entry is made (a
//! drag is one, a key press one) is the app's side, `history_ui.rs`.

use std::collections::VecDeque;

use super::multiview::WindowLayout;
use crate::figure::{DifferenceSpace, LETTERS};
use crate::scene::{Encode, Params};

/// Undoable entries kept: the issue asks for at least 200; a snapshot is a few kilobytes.
pub const CAPACITY: usize = 256;

/// Wheel zooms closer together than this (seconds of egui time) are one entry: a wheel
/// sends a burst of small steps, and undo should take back the zoom, not one notch of it.
pub const MERGE_SECONDS: f64 = 1.0;

/// The scene as undo restores it. Not in it: the camera apart from the views' params (it is
/// in them), the inspector's probes, presentation mode, the UI scale, export settings and
/// exercise mode's own state (its open exercise, checks and progress).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Every view as shown (`ShadelabApp::all_views`: each through the shared camera).
    pub views: Vec<Params>,
    pub selected: usize,
    pub layout: WindowLayout,
    pub divider: f64,
    pub difference: DifferenceSpace,
    pub full_scale: [f32; 2],
    pub flipped: bool,
    pub labels: bool,
    pub preset: Option<String>,
    /// What Space turns gamma back on to: restored so that Space after an undo does what it
    /// did before.
    pub gamma_on_encode: Encode,
    /// The open lecture's name and step (from 0): a step change is an entry.
    pub lecture: Option<(String, usize)>,
}

/// What a new entry may merge with: the previous one, when it was the same kind of change
/// made moments before.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Merge {
    /// A camera-only change with no button down: the wheel.
    Wheel,
}

/// The scene's history: the states before each change (undo), the states undone (redo) and
/// the state the app was in at the last entry.
#[derive(Debug, Default)]
pub struct History {
    undo: VecDeque<Snapshot>,
    redo: Vec<Snapshot>,
    /// `None` until the first frame: the state the window opened with is no entry.
    current: Option<Snapshot>,
    /// The last entry's kind and egui time, when it may take the next one in.
    last: Option<(Merge, f64)>,
}

impl History {
    /// The last committed state.
    pub fn current(&self) -> Option<&Snapshot> {
        self.current.as_ref()
    }

    /// Takes `now` as the last committed state without an entry (after a restore, so that
    /// the restored scene is not itself a change).
    pub fn settle(&mut self, now: Snapshot) {
        self.current = Some(now);
    }

    /// Records `now` as the scene (at egui time `time`): a new entry when it differs from the
    /// last one (the redo list is cleared), merged into it when both are `merge` and close
    /// in time. Whether anything changed.
    pub fn commit(&mut self, now: Snapshot, merge: Option<Merge>, time: f64) -> bool {
        let Some(current) = self.current.take() else {
            self.current = Some(now);
            return false;
        };
        if current == now {
            self.current = Some(current);
            return false;
        }
        let merges = merge.is_some()
            && self.last.is_some_and(|(m, t)| Some(m) == merge && time - t < MERGE_SECONDS)
            && !self.undo.is_empty();
        if !merges {
            self.undo.push_back(current);
            if self.undo.len() > CAPACITY {
                self.undo.pop_front();
            }
        }
        self.redo.clear();
        self.current = Some(now);
        self.last = merge.map(|m| (m, time));
        true
    }

    /// Steps back: the state to restore and what was undone ("exponent 32 to 8").
    pub fn undo(&mut self) -> Option<(Snapshot, String)> {
        let before = self.undo.pop_back()?;
        let undone = self.current.replace(before.clone())?;
        let what = describe(&before, &undone);
        self.redo.push(undone);
        self.last = None;
        Some((before, what))
    }

    /// Steps forward again: the state to restore and what was redone.
    pub fn redo(&mut self) -> Option<(Snapshot, String)> {
        let after = self.redo.pop()?;
        let before = self.current.replace(after.clone())?;
        self.undo.push_back(before.clone());
        if self.undo.len() > CAPACITY {
            self.undo.pop_front();
        }
        self.last = None;
        Some((after.clone(), describe(&before, &after)))
    }

    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    pub fn redo_len(&self) -> usize {
        self.redo.len()
    }

    /// Every undoable change in words, oldest first (failure messages, a history list).
    pub fn descriptions(&self) -> Vec<String> {
        let states: Vec<&Snapshot> = self.undo.iter().chain(self.current.as_ref()).collect();
        states.windows(2).map(|w| describe(w[0], w[1])).collect()
    }

    /// What Undo would take back, for its hover text.
    pub fn undo_text(&self) -> Option<String> {
        Some(describe(self.undo.back()?, self.current.as_ref()?))
    }

    /// What Redo would bring back.
    pub fn redo_text(&self) -> Option<String> {
        Some(describe(self.current.as_ref()?, self.redo.last()?))
    }
}

/// Whether `a` and `b` differ only in the camera (a wheel zoom, not a control).
pub fn only_camera_differs(a: &Snapshot, b: &Snapshot) -> bool {
    let without_camera = |s: &Snapshot| {
        let mut s = s.clone();
        s.views.iter_mut().for_each(|v| v.camera = Default::default());
        s
    };
    a != b && without_camera(a) == without_camera(b)
}

/// The change from `a` to `b` in a few words: the step, the views, the layout, or the first
/// parameter that differs by its params path ("B: specular.blinn_exponent 32 to 8").
pub fn describe(a: &Snapshot, b: &Snapshot) -> String {
    if a.lecture != b.lecture {
        let step = |l: &Option<(String, usize)>| l.as_ref().map_or("none".into(), |(_, s)| (s + 1).to_string());
        return format!("lecture step {} to {}", step(&a.lecture), step(&b.lecture));
    }
    if a.views.len() != b.views.len() {
        return format!("views {} to {}", a.views.len(), b.views.len());
    }
    if a.preset != b.preset && b.preset.is_some() {
        return format!("preset {}", b.preset.as_deref().unwrap_or_default());
    }
    if a.layout != b.layout {
        return format!("layout {} to {}", a.layout.name(), b.layout.name());
    }
    let mut changes: Vec<String> = Vec::new();
    let mut camera = false;
    for (i, (va, vb)) in a.views.iter().zip(&b.views).enumerate() {
        let prefix = if a.views.len() > 1 { format!("{}: ", LETTERS[i]) } else { String::new() };
        changes.extend(param_changes(va, vb).into_iter().map(|c| format!("{prefix}{c}")));
        camera |= va.camera != vb.camera;
    }
    // Every view sees the shared camera: one camera change, not one per view.
    if camera {
        changes.push("camera".into());
    }
    let fields = [
        (a.selected != b.selected, format!("selected view {}", LETTERS[b.selected.min(LETTERS.len() - 1)])),
        (a.divider != b.divider, "divider".into()),
        (a.difference != b.difference, "difference space".into()),
        (a.full_scale != b.full_scale, "full scale".into()),
        (a.flipped != b.flipped, "flip".into()),
        (a.labels != b.labels, "labels".into()),
        (a.gamma_on_encode != b.gamma_on_encode, "gamma encode".into()),
    ];
    changes.extend(fields.into_iter().filter(|(d, _)| *d).map(|(_, t)| t));
    match changes.len() {
        0 => "preset".into(),
        1 => changes.swap_remove(0),
        n => format!("{} and {} more", changes[0], n - 1),
    }
}

/// The fields where two views' params differ, by params path, with their values; not the
/// camera's (the caller names it once for all views).
fn param_changes(a: &Params, b: &Params) -> Vec<String> {
    let (Ok(a), Ok(b)) = (serde_json::to_value(a), serde_json::to_value(b)) else { return vec!["params".into()] };
    let mut out = Vec::new();
    leaf_changes("", &a, &b, &mut out);
    out.retain(|c| !c.starts_with("camera."));
    out
}

fn leaf_changes(path: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
    use serde_json::Value;
    let join = |k: &str| if path.is_empty() { k.to_owned() } else { format!("{path}.{k}") };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) if x.keys().eq(y.keys()) => {
            for (k, va) in x {
                if let Some(vb) = y.get(k) {
                    leaf_changes(&join(k), va, vb, out);
                }
            }
        }
        // A colour or a position is one change, not one per component.
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() && x != y && x.iter().all(Value::is_number) => {
            out.push(format!("{path} {} to {}", value_text(a), value_text(b)));
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (va, vb)) in x.iter().zip(y).enumerate() {
                leaf_changes(&format!("{path}[{i}]"), va, vb, out);
            }
        }
        _ if a != b => out.push(format!("{path} {} to {}", value_text(a), value_text(b))),
        _ => {}
    }
}

/// A value short enough for a hover text: numbers to 3 decimals, strings bare.
fn value_text(v: &serde_json::Value) -> String {
    use serde_json::Value;
    match v {
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), short),
        Value::String(s) => s.clone(),
        Value::Array(items) => format!("[{}]", items.iter().map(value_text).collect::<Vec<_>>().join(", ")),
        Value::Null => "none".into(),
        other => {
            let text = other.to_string();
            if text.chars().count() > 40 { format!("{}…", text.chars().take(40).collect::<String>()) } else { text }
        }
    }
}

fn short(v: f64) -> String {
    let text = format!("{v:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".into() } else { text.into() }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn snapshot(exponent: f64) -> Snapshot {
        let mut p = Params::default();
        p.specular.blinn_exponent = exponent;
        Snapshot {
            views: vec![p],
            selected: 0,
            layout: WindowLayout::SideBySide,
            divider: 0.5,
            difference: DifferenceSpace::Linear,
            full_scale: [0.25, 64.0],
            flipped: false,
            labels: true,
            preset: None,
            gamma_on_encode: Encode::Pow,
            lecture: None,
        }
    }

    #[test]
    fn undo_and_redo_walk_the_entries_and_a_new_change_clears_redo() {
        let mut h = History::default();
        assert!(!h.commit(snapshot(1.0), None, 0.0), "the first state is no entry");
        assert!(!h.commit(snapshot(1.0), None, 0.0), "no change, no entry");
        for e in 2..=4 {
            assert!(h.commit(snapshot(f64::from(e)), None, 0.0));
        }
        assert_eq!((h.undo_len(), h.redo_len()), (3, 0));
        assert_eq!(h.undo_text().unwrap(), "specular.blinn_exponent 3 to 4");
        let (s, what) = h.undo().unwrap();
        assert_eq!((s, what.as_str()), (snapshot(3.0), "specular.blinn_exponent 3 to 4"));
        h.undo().unwrap();
        assert_eq!(h.current(), Some(&snapshot(2.0)));
        assert_eq!(h.redo_text().unwrap(), "specular.blinn_exponent 2 to 3");
        assert_eq!(h.redo().unwrap().0, snapshot(3.0));
        assert_eq!((h.undo_len(), h.redo_len()), (2, 1));
        assert!(h.commit(snapshot(9.0), None, 0.0));
        assert_eq!(h.redo_len(), 0, "a new change clears redo");
        assert!(h.redo().is_none());
        while h.undo().is_some() {}
        assert_eq!(h.current(), Some(&snapshot(1.0)));
    }

    #[test]
    fn the_oldest_entries_drop_past_the_capacity() {
        let mut h = History::default();
        for e in 0..300 {
            h.commit(snapshot(f64::from(e) + 1.0), None, 0.0);
        }
        assert_eq!(h.undo_len(), CAPACITY);
        let mut undone = 0;
        while h.undo().is_some() {
            undone += 1;
        }
        assert!(undone >= 200);
        assert_eq!(h.current(), Some(&snapshot(f64::from(300 - CAPACITY as u32))));
    }

    #[test]
    fn wheel_steps_close_in_time_merge_into_one_entry() {
        let mut h = History::default();
        h.commit(snapshot(1.0), None, 0.0);
        let mut zoomed = snapshot(1.0);
        for (k, t) in [(1, 0.0), (2, 0.1), (3, 0.2)] {
            zoomed.views[0].camera.distance = 3.0 + f64::from(k);
            h.commit(zoomed.clone(), Some(Merge::Wheel), t);
        }
        assert_eq!(h.undo_len(), 1);
        assert_eq!(h.undo_text().unwrap(), "camera");
        zoomed.views[0].camera.distance = 9.0;
        h.commit(zoomed, Some(Merge::Wheel), 5.0);
        assert_eq!(h.undo_len(), 2, "a zoom seconds later is its own entry");
        assert_eq!(h.undo().unwrap().0.views[0].camera.distance, 6.0);
        assert_eq!(h.undo().unwrap().0, snapshot(1.0));
    }

    #[test]
    fn descriptions_name_what_changed() {
        let a = snapshot(32.0);
        let mut b = a.clone();
        b.lecture = Some(("x".into(), 1));
        let mut a2 = a.clone();
        a2.lecture = Some(("x".into(), 0));
        assert_eq!(describe(&a2, &b), "lecture step 1 to 2");
        let mut c = a.clone();
        c.views.push(a.views[0].clone());
        assert_eq!(describe(&a, &c), "views 1 to 2");
        let mut d = c.clone();
        d.layout = WindowLayout::Grid;
        assert_eq!(describe(&c, &d), "layout side by side to 2×2 grid");
        let mut e = c.clone();
        e.views[1].specular.model = crate::scene::SpecularModel::Phong;
        e.views[1].ambient = 0.25;
        // Fields by name (serde_json's map is sorted), the view's letter before them.
        assert_eq!(describe(&c, &e), "B: ambient 0.1 to 0.25 and 1 more");
        let mut f = c.clone();
        f.views.iter_mut().for_each(|v| v.camera.yaw = 20.0);
        assert_eq!(describe(&c, &f), "camera", "the shared camera named once");
    }
}
