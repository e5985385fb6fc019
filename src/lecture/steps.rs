//! A lecture's steps: the file format, loading and checking it, and where the window starts.

use super::error::{LectureError, StepError};
use super::fields;
use crate::figure::{Comparison, LETTERS};
use crate::presets::{self, Preset};
use crate::scene::{Camera, Params, Patch};
use serde::Deserialize;
use std::path::Path;

/// The built-in lectures: name (the file stem) and text.
pub const LECTURES: &[(&str, &str)] =
    &[("advanced-lighting", include_str!("../../assets/lecture/advanced-lighting.ron"))];

/// The size the probes' pixels refer to (LearnOpenGL's window).
pub const PROBE_SIZE: (u32, u32) = (800, 600);

/// A step's scene after its patch: one view or a figure of several.
pub type StepScene = Preset;

/// The built-in lecture names.
pub fn names() -> impl Iterator<Item = &'static str> {
    LECTURES.iter().map(|(name, _)| *name)
}

/// The plot a step brings forward in the window (written by its file name, `rim_cel`).
pub use crate::plot::PlotKind as Plot;

/// One step of a lecture.
#[derive(Debug, Clone)]
pub struct Step {
    pub title: String,
    /// The lecture heading the step belongs to ("Blinn-Phong", "Gamma Correction").
    pub section: String,
    /// Markdown, with the slide's formula; lines starting with "> " quote the lecture.
    pub text: String,
    /// A single or compare preset name.
    pub preset: String,
    /// Dotted fields set on top of the preset; on a compare preset a field applies to every
    /// view, and "B.field" to view B only (applied after the shared ones).
    pub patch: Patch,
    /// The controls to mark, as dotted params fields ("specular.phong_exponent").
    pub highlight: Vec<String>,
    pub plot: Option<Plot>,
    /// Replaces the camera of every view.
    pub camera: Option<Camera>,
    /// Pinned inspector probes, pixels at [`PROBE_SIZE`] (in the figure for a comparison).
    pub probes: Vec<[u32; 2]>,
}

/// A lecture: its name (the file stem) and its steps, numbered from 1 in messages.
#[derive(Debug, Clone)]
pub struct Lecture {
    pub name: String,
    /// Where it came from, as messages name it ("assets/lecture/advanced-lighting.ron").
    pub file: String,
    pub steps: Vec<Step>,
}

// Renamed: serde's messages name the struct ("unexpected field in `step`").
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "lecture")]
struct LectureFile {
    steps: Vec<StepFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "step")]
struct StepFile {
    title: String,
    #[serde(default)]
    section: String,
    text: String,
    preset: String,
    #[serde(default)]
    patch: Patch,
    #[serde(default)]
    highlight: Vec<String>,
    #[serde(default)]
    plot: Option<String>,
    #[serde(default)]
    camera: Option<Camera>,
    /// `[x, y]` lists (a `[u32; 2]` would have to be written as a tuple `(x, y)` in RON).
    #[serde(default)]
    probes: Vec<Vec<u32>>,
}

/// A built-in lecture by name, or a lecture file by path (read through the capped reader).
pub fn load_any(name_or_path: &str) -> Result<Lecture, LectureError> {
    if let Some((name, text)) = LECTURES.iter().find(|(n, _)| *n == name_or_path) {
        return Lecture::from_ron(name, &format!("assets/lecture/{name}.ron"), text);
    }
    let path = Path::new(name_or_path);
    let looks_like_path = name_or_path.contains(std::path::MAIN_SEPARATOR) || path.extension().is_some();
    if !looks_like_path && !path.exists() {
        return Err(LectureError::Unknown {
            name: name_or_path.to_owned(),
            available: names().collect::<Vec<_>>().join(", "),
        });
    }
    load(path)
}

/// A lecture file; its name is the file's stem.
pub fn load(path: &Path) -> Result<Lecture, LectureError> {
    let text = crate::files::read_text(path, crate::files::Kind::Lecture)?;
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    Lecture::from_ron(&name, &path.display().to_string(), &text)
}

impl Lecture {
    /// Parses and checks a lecture; `file` is how messages name it.
    pub fn from_ron(name: &str, file: &str, text: &str) -> Result<Lecture, LectureError> {
        // `camera: (distance: 4.0)` and `plot: "lobes"` without `Some(…)`, as people write them.
        let options = ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let parsed: LectureFile = options.from_str(text).map_err(|e| LectureError::Syntax {
            file: file.to_owned(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })?;
        if parsed.steps.is_empty() {
            return Err(LectureError::NoSteps { file: file.to_owned() });
        }
        let mut steps = Vec::with_capacity(parsed.steps.len());
        for (i, s) in parsed.steps.into_iter().enumerate() {
            let in_step = |error| LectureError::Step {
                file: file.to_owned(),
                number: i + 1,
                title: s.title.clone(),
                error: Box::new(error),
            };
            let plot = match &s.plot {
                None => None,
                Some(p) => Some(Plot::from_file_name(p).ok_or_else(|| {
                    in_step(StepError::Plot { name: p.clone(), allowed: Plot::ALL.map(Plot::file_name).join(", ") })
                })?),
            };
            let probes = s
                .probes
                .iter()
                .map(|p| match p[..] {
                    [x, y] => Ok([x, y]),
                    _ => Err(in_step(StepError::ProbeShape { got: p.len() })),
                })
                .collect::<Result<Vec<_>, _>>()?;
            let step = Step {
                title: s.title.clone(),
                section: s.section,
                text: s.text,
                preset: s.preset,
                patch: s.patch,
                highlight: s.highlight,
                plot,
                camera: s.camera,
                probes,
            };
            step.check().map_err(in_step)?;
            steps.push(step);
        }
        Ok(Lecture { name: name.to_owned(), file: file.to_owned(), steps })
    }

    /// Step `number` (from 1), or an error naming the range.
    pub fn step(&self, number: usize) -> Result<&Step, LectureError> {
        number.checked_sub(1).and_then(|i| self.steps.get(i)).ok_or_else(|| LectureError::StepOutOfRange {
            name: self.name.clone(),
            number,
            count: self.steps.len(),
        })
    }

    /// The scene of step `number` (from 1) after its patch; errors name the step.
    pub fn scene(&self, number: usize) -> Result<StepScene, LectureError> {
        let step = self.step(number)?;
        step.build().map_err(|error| LectureError::Step {
            file: self.file.clone(),
            number,
            title: step.title.clone(),
            error: Box::new(error),
        })
    }

    /// "N<TAB>title", one step per line (`shadelab lecture --list`).
    pub fn list(&self) -> String {
        self.steps.iter().enumerate().map(|(i, s)| format!("{}\t{}\n", i + 1, s.title)).collect()
    }
}

impl Step {
    /// The step's scene: its preset with the patch (and camera) applied, validated. (A step
    /// does not know its number: [`Lecture::scene`] gives the same with the step named.)
    pub fn params(&self) -> Result<StepScene, LectureError> {
        self.build().map_err(|e| LectureError::Scene(Box::new(e)))
    }

    fn build(&self) -> Result<StepScene, StepError> {
        let preset = presets::load_any(&self.preset).map_err(|e| StepError::Preset(Box::new(e)))?;
        let (shared, per_view) = self.split_patch();
        let fix = |p: &Params, view: usize| -> Result<Params, StepError> {
            let mut p = crate::scene::patch(p, &shared).map_err(StepError::Patch)?;
            if let Some(own) = per_view.get(view).filter(|own| !own.is_empty()) {
                p = crate::scene::patch(&p, own).map_err(StepError::Patch)?;
            }
            if let Some(camera) = &self.camera {
                p.camera = camera.clone();
                p.validate().map_err(StepError::Camera)?;
            }
            Ok(p)
        };
        Ok(match preset {
            Preset::Single(p) => {
                if let Some(letter) = per_view.iter().position(|own| !own.is_empty()).map(|i| LETTERS[i]) {
                    return Err(StepError::ViewOfSingle { letter, preset: self.preset.clone() });
                }
                Preset::Single(Box::new(fix(&p, 0)?))
            }
            Preset::Compare(c) => {
                if let Some(extra) = per_view.iter().skip(c.views.len()).position(|own| !own.is_empty()) {
                    return Err(StepError::NoSuchView {
                        letter: LETTERS[c.views.len() + extra],
                        preset: self.preset.clone(),
                        count: c.views.len(),
                    });
                }
                let views = c.views.iter().enumerate().map(|(i, v)| fix(v, i)).collect::<Result<Vec<_>, _>>()?;
                let comparison = Comparison { views, ..c };
                comparison.validate().map_err(|e| StepError::Preset(Box::new(e)))?;
                Preset::Compare(comparison)
            }
        })
    }

    /// The patch's fields for every view, and those for view A, B, C, D ("B.rim.enabled").
    fn split_patch(&self) -> (Patch, [Patch; 4]) {
        let mut shared = Patch::new();
        let mut per_view: [Patch; 4] = Default::default();
        for (path, value) in &self.patch {
            let view = path.split_once('.').and_then(|(head, rest)| {
                let i = LETTERS.iter().position(|l| head.len() == 1 && head.starts_with(*l))?;
                Some((i, rest))
            });
            match view {
                Some((i, rest)) => per_view[i].insert(rest.to_owned(), value.clone()),
                None => shared.insert(path.clone(), value.clone()),
            };
        }
        (shared, per_view)
    }

    /// Every check of a loaded step: the scene builds, highlights name fields, probes fit.
    fn check(&self) -> Result<(), StepError> {
        let scene = self.build()?;
        let first = match &scene {
            Preset::Single(p) => p.as_ref(),
            Preset::Compare(c) => &c.views[0],
        };
        for name in &self.highlight {
            fields::check(first, name).map_err(|reason| StepError::Highlight { name: name.clone(), reason })?;
        }
        let (w, h) = PROBE_SIZE;
        if let Some([x, y]) = self.probes.iter().find(|[x, y]| *x >= w || *y >= h) {
            return Err(StepError::Probe { x: *x, y: *y, width: w, height: h });
        }
        Ok(())
    }

    /// The single view, or view A of a comparison, after the patch.
    pub fn first_view(&self) -> Result<Params, LectureError> {
        Ok(match self.params()? {
            Preset::Single(p) => *p,
            Preset::Compare(c) => c.views.into_iter().next().unwrap_or_default(),
        })
    }
}

/// What the window opens with for `shadelab lecture`: the step's first view (or single
/// params), the preset it came from, and the lecture with the step's index (from 0) for the
/// window's lecture mode to pick up.
#[derive(Debug, Clone)]
pub struct WindowStart {
    pub params: Params,
    pub preset: Option<String>,
    pub lecture: Option<(Lecture, usize)>,
}

impl WindowStart {
    /// The start at step `number` (from 1) of `lecture`, checked.
    pub fn at_step(lecture: Lecture, number: usize) -> Result<WindowStart, LectureError> {
        let params = match lecture.scene(number)? {
            Preset::Single(p) => *p,
            Preset::Compare(c) => c.views.into_iter().next().unwrap_or_default(),
        };
        let preset = Some(lecture.step(number)?.preset.clone());
        Ok(WindowStart { params, preset, lecture: Some((lecture, number - 1)) })
    }
}
