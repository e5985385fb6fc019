//! The exercise file (`assets/exercises/*.ron`): its format, loading and checking it.

use serde::Deserialize;

use super::error::ExerciseError;
use crate::scene::Patch;
use crate::stability::Function;

/// The built-in exercise files: name (the file stem) and text.
pub const EXERCISE_FILES: &[(&str, &str)] =
    &[("advanced-lighting", include_str!("../../assets/exercises/advanced-lighting.ron"))];

/// The exercises a window or a command works with, in the file's order.
#[derive(Debug, Clone)]
pub struct Catalogue {
    /// Where it came from, as messages name it.
    pub file: String,
    pub exercises: Vec<Exercise>,
}

/// One exercise.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "exercise")]
pub struct Exercise {
    pub name: String,
    pub title: String,
    /// The title of the lecture step it belongs to.
    pub step: String,
    /// Markdown; lines starting with "> " quote the lecture.
    pub task: String,
    /// A nudge, the idea, and close to the answer: exactly three.
    pub hints: Vec<String>,
    pub kind: Kind,
}

#[derive(Debug, Clone, Deserialize)]
pub enum Kind {
    /// The student writes one function of `lecture.wgsl`.
    Code(CodeExercise),
    /// Answered with the controls, graded by measurement.
    Measure(Measure),
}

/// A function to write: what checks it and what it is likely to get wrong.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "code")]
pub struct CodeExercise {
    /// The built-in function it replaces, same name and signature.
    pub function: String,
    /// Built-in helpers that hold the answer: the student's file may not call them.
    #[serde(default)]
    pub answer_helpers: Vec<String>,
    /// What the stub returns (a value of the function's type).
    pub neutral: String,
    pub checks: Vec<Check>,
    pub mistakes: Vec<Mistake>,
}

impl CodeExercise {
    /// The harness's function: the one this exercise replaces.
    pub fn harness_function(&self) -> Option<Function> {
        crate::stability::FUNCTIONS.into_iter().find(|f| f.name() == self.function)
    }
}

/// One check: a scene or a row of samples, every pixel's inputs computed in f64.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "check")]
pub struct Check {
    pub name: String,
    /// What it is for, in a sentence.
    pub about: String,
    pub scene: CheckScene,
}

/// Where a check's inputs come from.
#[derive(Debug, Clone, Deserialize)]
pub enum CheckScene {
    /// A preset with a patch; `each` sweeps one dotted field over values (one image each).
    Scene {
        preset: String,
        #[serde(default)]
        patch: Patch,
        #[serde(default)]
        each: Option<(String, Vec<f64>)>,
    },
    /// `count` values evenly from `from` to `to` (the transfer curves), one row.
    Ramp { from: f64, to: f64, count: u32 },
    /// Every attenuation mode at `count` log-spaced distances, each with every `k`
    /// (Kc, Kl, Kq): one row per mode and constants.
    Distances { from: f64, to: f64, count: u32, k: Vec<(f64, f64, f64)> },
}

/// A known mistake, as a shader variant of the function.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "mistake")]
pub struct Mistake {
    pub name: String,
    /// What to do about it, in a sentence.
    pub advice: String,
    /// The whole function with the mistake in it.
    pub wgsl: String,
}

/// A measurement exercise's criterion.
#[derive(Debug, Clone, Copy, Deserialize)]
pub enum Measure {
    /// The Blinn-Phong exponent whose highlight matches Phong's at `phong`: accepted between
    /// the highlights of `rule.0`× and `rule.1`× that exponent.
    BlinnMatchesPhong { phong: f64, rule: (f64, f64) },
    /// Kc, Kl, Kq of a light that reaches `range`, by the range table's neighbouring rows.
    AttenuationRange { range: f64 },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "exercises")]
struct File {
    exercises: Vec<Exercise>,
}

impl Catalogue {
    /// The built-in exercises of the Advanced Lighting lecture.
    pub fn builtin() -> Result<Self, ExerciseError> {
        let (name, text) = EXERCISE_FILES[0];
        Self::from_ron(&format!("assets/exercises/{name}.ron"), text)
    }

    /// Parses and checks an exercise file: every step exists in the lecture, every code
    /// exercise names a function of `lecture.wgsl`, has checks and at least four mistakes,
    /// and every mistake composes.
    pub fn from_ron(file: &str, text: &str) -> Result<Self, ExerciseError> {
        let options = ron::Options::default().with_default_extension(
            ron::extensions::Extensions::IMPLICIT_SOME | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
        );
        let parsed: File = options.from_str(text).map_err(|e| ExerciseError::Syntax {
            file: file.to_owned(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })?;
        let lecture = crate::lecture::load_any("advanced-lighting").map_err(|e| ExerciseError::Invalid {
            file: file.to_owned(),
            name: "*".into(),
            reason: format!("the lecture does not load: {e}"),
        })?;
        for (i, e) in parsed.exercises.iter().enumerate() {
            let invalid =
                |reason: String| ExerciseError::Invalid { file: file.to_owned(), name: e.name.clone(), reason };
            if parsed.exercises[..i].iter().any(|o| o.name == e.name) {
                return Err(invalid("the name is used twice".into()));
            }
            if e.hints.len() != 3 {
                return Err(invalid(format!(
                    "{} hints; an exercise has exactly 3 (a nudge, the idea, close to the answer)",
                    e.hints.len()
                )));
            }
            if !lecture.steps.iter().any(|s| s.title == e.step) {
                return Err(invalid(format!("no lecture step is titled '{}'", e.step)));
            }
            if let Kind::Code(code) = &e.kind {
                if code.harness_function().is_none() {
                    return Err(invalid(format!("'{}' is not a function of lecture.wgsl", code.function)));
                }
                if code.checks.is_empty() {
                    return Err(invalid("a code exercise needs checks".into()));
                }
                if code.mistakes.len() < 4 {
                    return Err(invalid(format!("{} mistakes; a code exercise needs at least 4", code.mistakes.len())));
                }
                for m in &code.mistakes {
                    super::compose::student_set(code, &format!("mistake '{}'", m.name), &m.wgsl)
                        .map_err(|err| invalid(format!("mistake '{}' does not compose: {err}", m.name)))?;
                }
            }
        }
        Ok(Self { file: file.to_owned(), exercises: parsed.exercises })
    }

    /// The exercise called `name`.
    pub fn get(&self, name: &str) -> Result<&Exercise, ExerciseError> {
        self.exercises.iter().find(|e| e.name == name).ok_or_else(|| ExerciseError::Unknown {
            name: name.to_owned(),
            available: self.exercises.iter().map(|e| e.name.as_str()).collect::<Vec<_>>().join(", "),
        })
    }
}
