//! The exercise file's format (`assets/exercises/*.ron`); `load.rs` reads and checks it.

use serde::Deserialize;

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
