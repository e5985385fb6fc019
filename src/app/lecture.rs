//! The guided lecture in the window: going to a step applies exactly
//! what the step says (its scene after the patch, camera, probes and plot; nothing from the
//! step before), its numbers eased in over [`EASE_SECONDS`] so that a change is seen as it
//! happens. Any change by the user afterwards is free play, undone by "back to this step".

use crate::lecture::Lecture;
use crate::scene::Params;

/// How long numeric parameters take to move from one step's values to the next's.
pub const EASE_SECONDS: f64 = 0.3;

/// What the overlay drew in the last frame (tests): its band and body text size, in points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverlayShown {
    pub band: egui::Rect,
    pub body_size: f32,
    /// The page shown (from 0) of the step's text, and how many it has at this size.
    pub page: usize,
    pub pages: usize,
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
    pub(super) arrived: Vec<Params>,
    /// The step's probes (at [`PROBE_SIZE`]), placed once the viewport's size is known, and
    /// the size and pixels they were placed at (a new size places them again).
    pub(super) probes: Vec<[u32; 2]>,
    pub(super) placed: Option<([u32; 2], Vec<[u32; 2]>)>,
    /// The rendered Markdown's cache (egui_commonmark's).
    pub(super) markdown: egui_commonmark::CommonMarkCache,
    /// The presentation overlay of the last frame.
    pub overlay: Option<OverlayShown>,
    /// When F5 started presenting (the console's clock).
    pub presented_at: Option<std::time::Instant>,
    /// The overlay's page of a long step text (from 0; past the last: the last).
    pub page: usize,
}

/// Numeric fields on their way from one step's values to the next's.
pub struct Easing {
    pub(super) from: Vec<Params>,
    pub(super) to: Vec<Params>,
    /// egui's input time of the first eased frame (`None` until then).
    pub(super) start: Option<f64>,
    /// The views as the last eased frame set them: anything else is the user's change.
    pub(super) written: Vec<Params>,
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
            presented_at: None,
            page: 0,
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

/// `from` moved to `to` by `t` (0 to 1): every f64 of the parameters (camera included)
/// interpolated, everything else (and lists whose lengths differ) `to`'s. Generic through
/// serde, so a new numeric field eases without being listed here.
pub fn lerp_params(from: &Params, to: &Params, t: f64) -> Params {
    let (Ok(a), Ok(b)) = (serde_json::to_value(from), serde_json::to_value(to)) else { return to.clone() };
    serde_json::from_value(mix(&a, b, t)).unwrap_or_else(|_| to.clone())
}

pub(super) fn mix(a: &serde_json::Value, b: serde_json::Value, t: f64) -> serde_json::Value {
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
pub(super) fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::scene::{Light, SpecularModel};

    #[test]
    pub(super) fn lerp_moves_every_f64_and_switches_the_rest() {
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
