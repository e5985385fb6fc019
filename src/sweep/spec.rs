//! A sweep: one numeric params field from one value to another over the frames of an
//! animation. Parsing `FIELD=FROM..TO`, every check before rendering, each frame's value and
//! scene.

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use crate::figure::{Comparison, LETTERS};
use crate::plot::PlotKind;
use crate::presets::Preset;
use crate::scene::{self, Params, Patch};

/// The most frames a sweep writes (after `there_and_back`).
pub const MAX_FRAMES: u32 = 1000;
/// The frame rates allowed, frames per second. GIF counts delays in hundredths of a second
/// and viewers slow anything under 2 of them down to 10, so GIF stops at 50.
pub const FPS_RANGE: (f64, f64) = (0.5, 60.0);
pub const GIF_MAX_FPS: f64 = 50.0;
/// Frames when `--frames` is not given for a field of real numbers (an integer field gets one
/// frame per integer).
pub const DEFAULT_FRAMES: u32 = 60;
pub const DEFAULT_FPS: f64 = 30.0;

/// One sweep; embedded in its file as RON ([`super::SWEEP_KEYWORD`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// The dotted params field (`specular.blinn_exponent`); `B.field` for view B only.
    pub field: String,
    pub from: f64,
    pub to: f64,
    /// Frames from `from` to `to`, both included (`there_and_back` adds the way back).
    pub frames: u32,
    pub fps: f64,
    pub ease: Ease,
    /// After `to`, back to `from` again without repeating either end (a seamless loop).
    pub there_and_back: bool,
    /// Draw the field's name and value on each frame.
    pub label: bool,
    /// The plot of each frame's params beside the image.
    pub plot: Option<PlotKind>,
}

/// How the value moves between the ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Ease {
    /// Evenly spaced values.
    #[default]
    Linear,
    /// Smoothstep: slow at both ends, so a loop does not jerk at the turn.
    Smooth,
}

impl Ease {
    pub fn name(self) -> &'static str {
        match self {
            Ease::Linear => "linear",
            Ease::Smooth => "smooth",
        }
    }

    /// The eased position `t` ∈ [0, 1].
    pub fn apply(self, t: f64) -> f64 {
        match self {
            Ease::Linear => t,
            Ease::Smooth => t * t * (3.0 - 2.0 * t),
        }
    }
}

impl Sweep {
    /// `field` from `from` to `to` with the defaults of `shadelab render --sweep`.
    pub fn new(field: &str, from: f64, to: f64) -> Self {
        let path = field.split_once('.').filter(|(h, _)| h.len() == 1 && LETTERS.iter().any(|l| h.starts_with(*l)));
        let frames = if is_integer_field(path.map_or(field, |(_, rest)| rest)) {
            // One frame per integer (at most the cap).
            ((to - from).abs().round() as u32).saturating_add(1).min(MAX_FRAMES)
        } else {
            DEFAULT_FRAMES
        };
        Sweep {
            field: field.to_owned(),
            from,
            to,
            frames,
            fps: DEFAULT_FPS,
            ease: Ease::Linear,
            there_and_back: false,
            label: false,
            plot: None,
        }
    }

    /// "specular.blinn_exponent=1..256" → (field, from, to); one-line errors.
    pub fn parse_range(arg: &str) -> Result<(String, f64, f64), SweepError> {
        let bad = |reason: &str| SweepError::Range { arg: arg.to_owned(), reason: reason.to_owned() };
        let (field, range) = arg.split_once('=').ok_or_else(|| bad("it has no '='"))?;
        let field = field.trim();
        if field.is_empty() {
            return Err(bad("the field before '=' is empty"));
        }
        let (from, to) = range.split_once("..").ok_or_else(|| bad("the range after '=' has no '..'"))?;
        let number = |s: &str, end: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("{end} '{}' is not a finite number", s.trim())))
        };
        Ok((field.to_owned(), number(from, "FROM")?, number(to, "TO")?))
    }

    /// Every check before any rendering: frames and fps, the field (exists in `start`,
    /// numeric, whole numbers for an integer field), and both ends inside its limits.
    pub fn check(&self, start: &Preset) -> Result<(), SweepError> {
        let total = self.frame_count();
        if !(1..=MAX_FRAMES).contains(&self.frames) || total > MAX_FRAMES as usize {
            return Err(SweepError::Frames { frames: self.frames, total, max: MAX_FRAMES });
        }
        if !self.fps.is_finite() || !(FPS_RANGE.0..=FPS_RANGE.1).contains(&self.fps) {
            return Err(SweepError::Fps { fps: self.fps, min: FPS_RANGE.0, max: FPS_RANGE.1 });
        }
        let (views, path) = self.target(start)?;
        let integer = is_integer_field(path);
        for p in &views {
            let text = scene::field_text(p, path).map_err(SweepError::Field)?;
            if text.parse::<f64>().is_err() {
                return Err(SweepError::NotNumeric { field: self.field.clone(), value: text });
            }
        }
        if integer && (self.from.fract() != 0.0 || self.to.fract() != 0.0) {
            return Err(SweepError::NotWhole { field: self.field.clone(), from: self.from, to: self.to });
        }
        for (end, value) in [("FROM", self.from), ("TO", self.to)] {
            self.with_value(start, value).map_err(|error| SweepError::Limit { end, error })?;
        }
        Ok(())
    }

    /// How many frames the file has: `frames`, or 2·frames − 2 there and back.
    pub fn frame_count(&self) -> usize {
        let n = self.frames as usize;
        if self.there_and_back && n > 2 { 2 * n - 2 } else { n }
    }

    /// The value of each frame (eased; there-and-back appends the way back without
    /// repeating the ends), integers for integer fields.
    pub fn values(&self) -> Vec<f64> {
        let n = self.frames.max(1) as usize;
        let integer = is_integer_field(self.field_path());
        let value = |k: usize| {
            let t = if n == 1 { 0.0 } else { k as f64 / (n - 1) as f64 };
            let e = self.ease.apply(t);
            // This form gives both ends exactly.
            let v = self.from * (1.0 - e) + self.to * e;
            if integer { v.round() } else { v }
        };
        let mut values: Vec<f64> = (0..n).map(value).collect();
        if self.there_and_back && n > 2 {
            values.extend((1..n - 1).rev().map(value));
        }
        values
    }

    /// The scene of frame `k` (start with the field patched through scene::patch).
    pub fn scene(&self, start: &Preset, k: usize) -> Result<Preset, SweepError> {
        let values = self.values();
        let value = *values.get(k).ok_or(SweepError::NoFrame { k, count: values.len() })?;
        self.with_value(start, value).map_err(SweepError::Field)
    }

    /// `start` with the field set to `value` in every view it names.
    pub fn with_value(&self, start: &Preset, value: f64) -> Result<Preset, scene::ParamsError> {
        let path = self.field_path();
        let text = if is_integer_field(path) { format!("{}", value.round() as i64) } else { format!("{value:?}") };
        let raw = ron::value::RawValue::from_boxed_ron(text.into_boxed_str())
            .map_err(|e| scene::ParamsError::Patch { path: self.field.clone(), reason: e.to_string() })?;
        let patch: Patch = [(path.to_owned(), raw)].into_iter().collect();
        let view = self.view();
        Ok(match start {
            Preset::Single(p) => Preset::Single(Box::new(scene::patch(p, &patch)?)),
            Preset::Compare(c) => {
                let views = c
                    .views
                    .iter()
                    .enumerate()
                    .map(|(i, p)| if view.is_none_or(|v| v == i) { scene::patch(p, &patch) } else { Ok(p.clone()) })
                    .collect::<Result<Vec<_>, _>>()?;
                Preset::Compare(Comparison { views, ..c.clone() })
            }
        })
    }

    /// The view a `B.field` names (0 = A), `None` for a plain field (every view).
    pub fn view(&self) -> Option<usize> {
        let (head, _) = self.field.split_once('.')?;
        LETTERS.iter().position(|l| head.len() == 1 && head.starts_with(*l))
    }

    /// The field without its view letter.
    pub fn field_path(&self) -> &str {
        match self.view() {
            Some(_) => self.field.split_once('.').map_or(self.field.as_str(), |(_, rest)| rest),
            None => &self.field,
        }
    }

    /// The views the field is set in, and its path inside them.
    fn target<'a>(&'a self, start: &'a Preset) -> Result<(Vec<&'a Params>, &'a str), SweepError> {
        let path = self.field_path();
        let views: Vec<&Params> = match start {
            Preset::Single(p) => vec![p.as_ref()],
            Preset::Compare(c) => c.views.iter().collect(),
        };
        match self.view() {
            None => Ok((views, path)),
            Some(i) if i < views.len() && matches!(start, Preset::Compare(_)) => Ok((vec![views[i]], path)),
            Some(i) => {
                Err(SweepError::NoSuchView { field: self.field.clone(), letter: LETTERS[i], count: views.len() })
            }
        }
    }
}

/// Whether the field at `path` holds a whole number (`cel.bands`, `quality.msaa`): read from
/// the default params, where every field has the type it has in any scene (a list index is
/// looked up at 0, as the default scene has one light).
pub fn is_integer_field(path: &str) -> bool {
    let path: Vec<&str> = path.split('.').map(|part| if part.parse::<usize>().is_ok() { "0" } else { part }).collect();
    scene::field_text(&Params::default(), &path.join("."))
        .is_ok_and(|t| !t.is_empty() && t.trim_start_matches('-').chars().all(|c| c.is_ascii_digit()))
}
