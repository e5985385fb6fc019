//! Grading a student's function: every check's inputs through the student's function and
//! each catalogued mistake on the GPU (the harness composes them in place of the built-in
//! one), each result judged against the f64 formula at the same inputs, and the mistake whose
//! output the student's matches named.
//!
//! Tolerances are the stability harness's (`crate::stability`): f32 arithmetic and pow's
//! log2 error, measured on lavapipe against the built-in functions themselves; a result that
//! equals the formula's value anywhere within the dot-product band around its input (a cel
//! band's edge, Phong's cut-off) is right, as the inspector judges step edges on their inputs.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::catalogue::{CodeExercise, Exercise, Kind};
use super::compose::student_set;
use super::error::ExerciseError;
use super::inputs::{CheckInputs, channels, check_inputs, named};
use super::num::{Args, Num, Value};
use crate::stability::{Function, Input, Judged, harness_source, judge, run_function};

/// One pixel a check failed at, with what went in and what came out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Example {
    /// In the check's image (`image` names which one of a sweep).
    pub pixel: [u32; 2],
    pub image: Option<String>,
    /// The function's arguments by name.
    pub inputs: Args,
    pub yours: Value,
    pub reference: Value,
}

/// The mistake a failing check's output matches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnosis {
    pub mistake: String,
    pub advice: String,
    /// Of the check's pixels where either the output or the mistake is wrong, the fraction
    /// where the output equals the mistake's.
    pub matched: f64,
}

/// One check's verdict.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CheckResult {
    pub name: String,
    pub about: String,
    pub passed: bool,
    /// The term compared: specular, rim, cel, attenuation, encode or decode.
    pub term: String,
    pub pixels: usize,
    pub pixels_failed: usize,
    /// Of the failing pixels, those whose value is NaN or infinite.
    pub non_finite: usize,
    /// The largest |yours − reference| over the finite pixels (relative to the tolerance:
    /// the pixel whose error uses most of what is allowed there).
    pub max_error: Num,
    /// What is allowed at that pixel.
    pub tolerance: Num,
    pub example: Option<Example>,
    pub diagnosis: Option<Diagnosis>,
    /// Where it failed: per image, row by row, `x` failed and `.` passed or no surface (the
    /// window's mask; in the JSON only with `--masks`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mask: Vec<String>,
    #[serde(default)]
    pub width: u32,
    #[serde(default)]
    pub height: u32,
}

impl CheckResult {
    /// The mask of image `i` as booleans, row by row.
    pub fn failed_in(&self, i: usize) -> Vec<bool> {
        self.mask.get(i).map_or_else(Vec::new, |m| m.chars().map(|c| c == 'x').collect())
    }
}

/// An exercise's verdict.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Grade {
    pub exercise: String,
    pub passed: bool,
    pub checks: Vec<CheckResult>,
    /// The first failing check's diagnosis.
    pub diagnosis: Option<Diagnosis>,
    pub seconds: f64,
}

/// The term an exercise's function computes, as the inspector and false colour call it.
pub fn term(f: Function) -> &'static str {
    match f {
        Function::PhongSpecular | Function::BlinnPhongSpecular => "specular",
        Function::RimLighting => "rim",
        Function::CelShading => "cel",
        Function::Attenuation => "attenuation",
        Function::LinearToSrgb => "encode",
        Function::SrgbToLinear => "decode",
        _ => "value",
    }
}

/// Share of a check's wrong pixels (the student's or the mistake's) where the student's
/// output must equal a mistake's for it to be named.
pub const DIAGNOSIS_MATCH: f64 = 0.9;
/// The same share over every check: a mistake is systematic, so one that only happens to
/// agree on one scene (a blank stub and a mistake that is 0 there) is not named.
pub const DIAGNOSIS_MATCH_ALL: f64 = 0.75;

fn harness_function(code: &CodeExercise) -> Result<Function, ExerciseError> {
    code.harness_function().ok_or_else(|| ExerciseError::Invalid {
        file: String::new(),
        name: code.function.clone(),
        reason: "not a function of lecture.wgsl".into(),
    })
}

/// A mistake's outputs over every input, and where they are wrong.
struct MistakeRun {
    outputs: Vec<[f32; 4]>,
    failing: Vec<bool>,
}

/// Grades files for one code exercise: the inputs, the f64 references and (once something
/// fails) the mistakes' outputs are computed once and kept, so the window's regrade after a
/// save costs one dispatch of the student's function.
pub struct Grader {
    device: wgpu::Device,
    queue: wgpu::Queue,
    exercise: Exercise,
    code: CodeExercise,
    f: Function,
    inputs: Vec<CheckInputs>,
    flat: Vec<Input>,
    references: Vec<[f64; 3]>,
    mistakes: Option<Vec<MistakeRun>>,
    /// A mistake left out of the catalogue (the tests show each detector is needed).
    pub left_out: Option<usize>,
}

fn failing(j: &Judged) -> bool {
    matches!(j, Judged::Wrong { .. } | Judged::NonFinite)
}

impl Grader {
    /// Computes every check's inputs and their f64 references; fails when `exercise` is not a
    /// code exercise.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, exercise: &Exercise) -> Result<Self, ExerciseError> {
        let Kind::Code(code) = &exercise.kind else {
            return Err(ExerciseError::NotCode { name: exercise.name.clone() });
        };
        let f = harness_function(code)?;
        let inputs: Vec<CheckInputs> = code.checks.iter().map(|c| check_inputs(f, c)).collect::<Result<_, _>>()?;
        let flat: Vec<Input> =
            inputs.iter().flat_map(|c| c.images.iter().flat_map(|i| i.pixels.iter().flatten().copied())).collect();
        let references = flat.iter().map(|x| f.reference(x)).collect();
        Ok(Self {
            device: device.clone(),
            queue: queue.clone(),
            exercise: exercise.clone(),
            code: code.clone(),
            f,
            inputs,
            flat,
            references,
            mistakes: None,
            left_out: None,
        })
    }

    /// Every check's inputs.
    pub fn inputs(&self) -> &[CheckInputs] {
        &self.inputs
    }

    /// Runs the function of `text` (the file `file`) over every input.
    fn outputs(&self, file: &str, text: &str) -> Result<Vec<[f32; 4]>, ExerciseError> {
        let set = student_set(&self.code, file, text)?;
        let harness = harness_source(&set);
        harness.validate(naga::valid::Capabilities::empty())?;
        Ok(run_function(&self.device, &self.queue, &harness.source, self.f, &self.flat)?)
    }

    fn mistake_runs(&mut self) -> Result<(), ExerciseError> {
        if self.mistakes.is_some() {
            return Ok(());
        }
        let mut runs = Vec::with_capacity(self.code.mistakes.len());
        for m in &self.code.mistakes {
            let outputs = self.outputs(&format!("mistake '{}'", m.name), &m.wgsl)?;
            let failing = self
                .flat
                .iter()
                .zip(&outputs)
                .zip(&self.references)
                .map(|((x, out), r)| failing(&judge(self.f, x, out, r)))
                .collect();
            runs.push(MistakeRun { outputs, failing });
        }
        self.mistakes = Some(runs);
        Ok(())
    }

    /// Grades `text`, the student's file called `file` (as messages name it).
    pub fn grade(&mut self, file: &str, text: &str) -> Result<Grade, ExerciseError> {
        let start = Instant::now();
        let yours = self.outputs(file, text)?;
        let (f, flat, references) = (self.f, &self.flat, &self.references);
        let verdicts: Vec<Judged> =
            flat.iter().zip(&yours).zip(references).map(|((x, out), r)| judge(f, x, out, r)).collect();
        // Mistakes are run only once something fails: a right answer costs one dispatch.
        if verdicts.iter().any(failing) {
            self.mistake_runs()?;
        }
        let empty = Vec::new();
        let runs = self.mistakes.as_ref().unwrap_or(&empty);
        let diagnoser = Diagnoser::new(self, runs, &yours, &verdicts);
        let mut checks = Vec::with_capacity(self.code.checks.len());
        let mut offset = 0;
        for (check, ci) in self.code.checks.iter().zip(&self.inputs) {
            let (result, next) = self.check_result(check, ci, offset, &yours, &verdicts, &diagnoser);
            checks.push(result);
            offset = next;
        }
        let passed = checks.iter().all(|c| c.passed);
        let diagnosis = checks.iter().find(|c| !c.passed).and_then(|c| c.diagnosis.clone());
        Ok(Grade {
            exercise: self.exercise.name.clone(),
            passed,
            checks,
            diagnosis,
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// One check's verdict from the outputs of its inputs, which start at `offset` of the
    /// flat list; returns it and where the next check's start.
    fn check_result(
        &self,
        check: &super::catalogue::Check,
        ci: &CheckInputs,
        mut offset: usize,
        yours: &[[f32; 4]],
        verdicts: &[Judged],
        diagnoser: &Diagnoser<'_>,
    ) -> (CheckResult, usize) {
        let (f, references) = (self.f, &self.references);
        let ch = channels(f);
        let mut failed = Vec::with_capacity(ci.images.len());
        let (mut pixels, mut pixels_failed, mut non_finite) = (0, 0, 0);
        let (mut max_error, mut tolerance, mut worst_ratio) = (0.0f64, 0.0f64, -1.0f64);
        let mut example: Option<(f64, Example)> = None;
        let start_of_check = offset;
        for image in &ci.images {
            let mut mask = vec![false; image.pixels.len()];
            for (p, x) in image.pixels.iter().enumerate() {
                let Some(x) = x else { continue };
                let i = offset;
                offset += 1;
                pixels += 1;
                let (out, r) = (&yours[i], &references[i]);
                let finite = out.iter().all(|v| v.is_finite());
                // Each channel's error and tolerance; the pixel's ratio is its worst channel's
                // (a NaN is the worst of all).
                let errors: Vec<(f64, f64)> =
                    (0..ch).map(|c| ((f64::from(out[c]) - r[c]).abs(), f.tolerance(x, r[c]))).collect();
                let worst = errors.iter().copied().max_by(|a, b| (a.0 / a.1).total_cmp(&(b.0 / b.1)));
                let ratio = match worst {
                    Some((e, tol)) if finite => (e / tol).max(0.0),
                    _ => f64::INFINITY,
                };
                if let (true, Some((e, tol))) = (finite, worst)
                    && ratio > worst_ratio
                {
                    worst_ratio = ratio;
                    (max_error, tolerance) = (e, tol);
                }
                if !failing(&verdicts[i]) {
                    continue;
                }
                mask[p] = true;
                pixels_failed += 1;
                non_finite += usize::from(!finite);
                if example.as_ref().is_none_or(|(b, _)| ratio > *b) {
                    let w = ci.width as usize;
                    let e = Example {
                        pixel: [(p % w) as u32, (p / w) as u32],
                        image: image.label.clone(),
                        inputs: Args(named(f, x).into_iter().map(|(n, v)| (n.to_owned(), Value::of(&v))).collect()),
                        yours: Value::of(&out[..ch].iter().map(|&v| f64::from(v)).collect::<Vec<_>>()),
                        reference: Value::of(&r[..ch]),
                    };
                    example = Some((ratio, e));
                }
            }
            failed.push(mask.iter().map(|&m| if m { 'x' } else { '.' }).collect::<String>());
        }
        let diagnosis =
            if pixels_failed == 0 { None } else { diagnoser.diagnose(start_of_check..offset, self.left_out) };
        let result = CheckResult {
            name: check.name.clone(),
            about: check.about.clone(),
            passed: pixels_failed == 0,
            term: term(f).to_owned(),
            pixels,
            pixels_failed,
            non_finite,
            max_error: Num(max_error),
            tolerance: Num(tolerance),
            example: example.map(|(_, e)| e),
            diagnosis,
            mask: failed,
            width: ci.width,
            height: ci.height,
        };
        (result, offset)
    }
}

/// Names the mistake a student's outputs match: per check, among the catalogue's.
struct Diagnoser<'a> {
    grader: &'a Grader,
    runs: &'a [MistakeRun],
    yours: &'a [[f32; 4]],
    verdicts: &'a [Judged],
    /// Each mistake's score over every check.
    global: Vec<f64>,
}

impl<'a> Diagnoser<'a> {
    fn new(grader: &'a Grader, runs: &'a [MistakeRun], yours: &'a [[f32; 4]], verdicts: &'a [Judged]) -> Self {
        let mut d = Self { grader, runs, yours, verdicts, global: Vec::new() };
        d.global = (0..runs.len()).map(|k| d.score(k, 0..yours.len())).collect();
        d
    }

    /// The student's output at input `i` equals mistake `k`'s (both NaN or infinite, or
    /// within four times the tolerance at the mistake's value: two f32 computations of one
    /// formula, written differently).
    fn matches(&self, k: usize, i: usize) -> bool {
        let f = self.grader.f;
        let (s, m) = (&self.yours[i], &self.runs[k].outputs[i]);
        let finite = |o: &[f32; 4]| o.iter().all(|v| v.is_finite());
        match (finite(s), finite(m)) {
            (false, false) => true,
            (true, true) => (0..channels(f)).all(|c| {
                let mv = f64::from(m[c]);
                (f64::from(s[c]) - mv).abs() <= f.tolerance(&self.grader.flat[i], mv.abs()) * 4.0
            }),
            _ => false,
        }
    }

    /// Of the inputs in `range` where the student or mistake `k` is wrong, the fraction where
    /// the two agree: a blank stub that is 0 where a mistake is also 0 is not that mistake
    /// where the mistake is not 0 and the reference is.
    fn score(&self, k: usize, range: std::ops::Range<usize>) -> f64 {
        let (mut both, mut matched) = (0usize, 0usize);
        for i in range {
            if failing(&self.verdicts[i]) || self.runs[k].failing[i] {
                both += 1;
                matched += usize::from(self.matches(k, i));
            }
        }
        if both == 0 { 0.0 } else { matched as f64 / both as f64 }
    }

    /// The best-matching mistake over the inputs in `range` (global scores break ties).
    fn diagnose(&self, range: std::ops::Range<usize>, left_out: Option<usize>) -> Option<Diagnosis> {
        let mistakes = &self.grader.code.mistakes;
        (0..self.runs.len())
            .filter(|&k| Some(k) != left_out)
            .map(|k| (k, self.score(k, range.clone())))
            .filter(|(k, s)| *s >= DIAGNOSIS_MATCH && self.global[*k] >= DIAGNOSIS_MATCH_ALL)
            .max_by(|a, b| a.1.total_cmp(&b.1).then(self.global[a.0].total_cmp(&self.global[b.0])).then(b.0.cmp(&a.0)))
            .map(|(k, matched)| Diagnosis {
                mistake: mistakes[k].name.clone(),
                advice: mistakes[k].advice.clone(),
                matched,
            })
    }
}

/// The verdict on a check stopped after `budget` seconds: one failing check saying so.
pub fn timed_out(exercise: &Exercise, budget: f64, seconds: f64) -> Grade {
    let said = format!("did not finish in {} s", super::num::short(budget));
    let diagnosis = Diagnosis {
        mistake: said.clone(),
        advice: "an endless or very long loop? The check was stopped; every loop needs an end it reaches.".into(),
        matched: 1.0,
    };
    let check = CheckResult {
        name: "finishes in time".into(),
        about: format!("The whole check must finish within {} s (--timeout).", super::num::short(budget)),
        passed: false,
        term: "time".into(),
        pixels: 0,
        pixels_failed: 0,
        non_finite: 0,
        max_error: Num(seconds),
        tolerance: Num(budget),
        example: None,
        diagnosis: Some(diagnosis.clone()),
        mask: Vec::new(),
        width: 0,
        height: 0,
    };
    Grade { exercise: exercise.name.clone(), passed: false, checks: vec![check], diagnosis: Some(diagnosis), seconds }
}
