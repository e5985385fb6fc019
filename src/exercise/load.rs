//! Loading an exercise file and checking everything in it before it is used.

use serde::Deserialize;

use super::catalogue::{Catalogue, EXERCISE_FILES, Exercise, Kind};
use super::error::ExerciseError;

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
    /// exercise names a function of `lecture.wgsl`, has checks and at least four mistakes.
    /// Whether the mistakes compile is [`Catalogue::check_mistakes`] (a test runs it: naga
    /// over every variant costs most of a second, too much for each command).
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
            }
        }
        Ok(Self { file: file.to_owned(), exercises: parsed.exercises })
    }

    /// Every mistake of every code exercise composes (rules, naga, signature).
    pub fn check_mistakes(&self) -> Result<(), ExerciseError> {
        for e in &self.exercises {
            let Kind::Code(code) = &e.kind else { continue };
            for m in &code.mistakes {
                super::compose::student_set(code, &format!("mistake '{}'", m.name), &m.wgsl).map_err(|err| {
                    ExerciseError::Invalid {
                        file: self.file.clone(),
                        name: e.name.clone(),
                        reason: format!("mistake '{}' does not compose: {err}", m.name),
                    }
                })?;
            }
        }
        Ok(())
    }

    /// The exercise called `name`.
    pub fn get(&self, name: &str) -> Result<&Exercise, ExerciseError> {
        self.exercises.iter().find(|e| e.name == name).ok_or_else(|| ExerciseError::Unknown {
            name: name.to_owned(),
            available: self.exercises.iter().map(|e| e.name.as_str()).collect::<Vec<_>>().join(", "),
        })
    }
}
