//! Graded practice: the lecture's formulas written by the student and checked term by term
//! against the f64 reference (`assets/exercises/*.ron`). A code exercise's file is composed
//! in place of the built-in function of `lecture.wgsl` (the whole renderer then runs it); its
//! checks evaluate it on the GPU at every pixel's exact inputs and name the catalogued
//! mistake it matches. Measurement exercises grade the controls. No egui here; the window's
//! exercise mode and `shadelab exercise` build on it.

mod catalogue;
mod child;
mod compose;
mod error;
mod frame;
mod grade;
mod inputs;
mod load;
mod measure;
mod num;
mod progress;
mod report;

pub use catalogue::{Catalogue, Check, CheckScene, CodeExercise, EXERCISE_FILES, Exercise, Kind, Measure, Mistake};
pub use child::{ChildOutput, spawn_child, wait_child};
pub use compose::{check_rules, signature, stub, student_set};
pub use error::ExerciseError;
pub use frame::{first_scene, frame_ms};
pub use grade::{
    CheckResult, DIAGNOSIS_MATCH, DIAGNOSIS_MATCH_ALL, Diagnosis, Example, Grade, Grader, term, timed_out,
};
pub use inputs::{CheckImage, CheckInputs, SCENE_SIZE, channels, check_inputs, mode_name, named};
pub use measure::{HIGHLIGHT_LEVEL, KC_TOLERANCE, MEASURE_SIZE, RANGE_TABLE, grade_measure, highlight_pixels};
pub use num::{Args, Num, Value, short};
pub use progress::{Progress, utc};
pub use report::{check_text, text};
