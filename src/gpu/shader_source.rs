//! The shader files a renderer compiles: the built-in ones, or a user's from a folder
//! (`--shader-dir`), and the map from a composed source back to each file, so that every
//! error is reported as `FILE:LINE:COL: message` in the file the user edits.

use std::path::{Path, PathBuf};

use crate::files::{FileError, Kind};

/// The lecture's formulas, composed in front of every shader that uses them.
pub const LECTURE_WGSL: &str = include_str!("../../shaders/lecture.wgsl");
/// The viewport's composite into egui's pass.
pub const COMPOSITE_WGSL: &str = include_str!("../../shaders/composite.wgsl");
/// The scene's vertex and fragment shaders.
pub const RENDER_WGSL: &str = include_str!("../../shaders/render.wgsl");
/// The pixel inspector's and false colour's entry points, composed after `render.wgsl`.
pub const INSPECT_WGSL: &str = include_str!("../../shaders/inspect.wgsl");
/// The analytic sphere's entry points, composed after `inspect.wgsl`.
pub const SPHERE_WGSL: &str = include_str!("../../shaders/sphere.wgsl");
/// The window's difference heat map (views A and B, or a view and its f64 reference),
/// composed after `composite.wgsl`.
pub const DIFFERENCE_WGSL: &str = include_str!("../../shaders/difference.wgsl");
/// The window's false colour: one term through the heat map, composed after `difference.wgsl`.
pub const FALSE_COLOUR_WGSL: &str = include_str!("../../shaders/falsecolour.wgsl");

/// The files a shader folder may hold, in the order they are composed.
pub const SHADER_FILES: [&str; 5] = [LECTURE_FILE, RENDER_FILE, INSPECT_FILE, SPHERE_FILE, COMPOSITE_FILE];
pub const LECTURE_FILE: &str = "lecture.wgsl";
pub const RENDER_FILE: &str = "render.wgsl";
/// The inspector's and false colour's entry points (composed after `render.wgsl`).
pub const INSPECT_FILE: &str = "inspect.wgsl";
/// The analytic sphere's entry points (composed after `inspect.wgsl`).
pub const SPHERE_FILE: &str = "sphere.wgsl";
pub const COMPOSITE_FILE: &str = "composite.wgsl";
/// The composite's built-in extras (never read from a shader folder): the difference map and
/// false colour, composed after `composite.wgsl`.
pub const DIFFERENCE_FILE: &str = "difference.wgsl";
pub const FALSE_COLOUR_FILE: &str = "falsecolour.wgsl";

/// The scene's shader, in the order it is composed (the one place that says so).
const RENDER_ORDER: [&str; 4] = [LECTURE_FILE, RENDER_FILE, INSPECT_FILE, SPHERE_FILE];
/// The viewport's composite (its composite, difference and false-colour pipelines), in order.
const COMPOSITE_ORDER: [&str; 4] = [LECTURE_FILE, COMPOSITE_FILE, DIFFERENCE_FILE, FALSE_COLOUR_FILE];

/// One shader file's text and where it came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShaderFile {
    pub name: &'static str,
    pub text: String,
    /// The user's file; `None` for the built-in text.
    pub path: Option<PathBuf>,
}

impl ShaderFile {
    fn builtin(name: &'static str) -> Self {
        Self { name, text: builtin_text(name).to_owned(), path: None }
    }
}

/// The built-in text of one of [`SHADER_FILES`] or the composite's extras (empty for any
/// other name).
pub fn builtin_text(name: &str) -> &'static str {
    match name {
        LECTURE_FILE => LECTURE_WGSL,
        RENDER_FILE => RENDER_WGSL,
        INSPECT_FILE => INSPECT_WGSL,
        SPHERE_FILE => SPHERE_WGSL,
        COMPOSITE_FILE => COMPOSITE_WGSL,
        DIFFERENCE_FILE => DIFFERENCE_WGSL,
        FALSE_COLOUR_FILE => FALSE_COLOUR_WGSL,
        _ => "",
    }
}

/// The shader files, built-in by default.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShaderSet {
    pub lecture: ShaderFile,
    pub render: ShaderFile,
    pub inspect: ShaderFile,
    pub sphere: ShaderFile,
    pub composite: ShaderFile,
    /// An exercise's function, composed in place of the built-in one of `lecture.wgsl`.
    pub exercise: Option<Replacement>,
}

/// A student's function composed in place of the built-in one of `lecture.wgsl`: the module
/// it is compiled into does not hold the built-in's body.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Replacement {
    /// The built-in function it replaces (`phong_specular`).
    pub function: String,
    /// The file's name as errors name it.
    pub file: String,
    pub text: String,
}

impl Default for ShaderSet {
    fn default() -> Self {
        Self::builtin()
    }
}

impl ShaderSet {
    pub fn builtin() -> Self {
        Self {
            lecture: ShaderFile::builtin(LECTURE_FILE),
            render: ShaderFile::builtin(RENDER_FILE),
            inspect: ShaderFile::builtin(INSPECT_FILE),
            sphere: ShaderFile::builtin(SPHERE_FILE),
            composite: ShaderFile::builtin(COMPOSITE_FILE),
            exercise: None,
        }
    }

    /// Each file found in `dir` (through the capped reader) replaces the built-in one; a
    /// missing file falls back to it. Any other read failure is an error.
    pub fn from_dir(dir: &Path) -> Result<Self, FileError> {
        let read = |name: &'static str| -> Result<ShaderFile, FileError> {
            let path = dir.join(name);
            match crate::files::read_text(&path, Kind::Shader) {
                Ok(text) => Ok(ShaderFile { name, text, path: Some(path) }),
                Err(FileError::Read { error, .. }) if error.kind() == std::io::ErrorKind::NotFound => {
                    Ok(ShaderFile::builtin(name))
                }
                Err(e) => Err(e),
            }
        };
        Ok(Self {
            lecture: read(LECTURE_FILE)?,
            render: read(RENDER_FILE)?,
            inspect: read(INSPECT_FILE)?,
            sphere: read(SPHERE_FILE)?,
            composite: read(COMPOSITE_FILE)?,
            exercise: None,
        })
    }

    /// Whether every file is the built-in one.
    pub fn is_builtin(&self) -> bool {
        self.exercise.is_none()
            && [&self.lecture, &self.render, &self.inspect, &self.sphere, &self.composite]
                .iter()
                .all(|f| f.path.is_none())
    }

    /// The scene's shader: `lecture.wgsl`, `render.wgsl`, `inspect.wgsl`, then `sphere.wgsl`.
    pub fn render_source(&self) -> Composed {
        self.compose(&RENDER_ORDER)
    }

    /// The viewport's composite: `lecture.wgsl`, `composite.wgsl`, then the built-in
    /// `difference.wgsl` and `falsecolour.wgsl`.
    pub fn composite_source(&self) -> Composed {
        self.compose(&COMPOSITE_ORDER)
    }

    /// `lecture.wgsl` with its exercise's function: the built-in one blanked (its lines kept,
    /// so errors still point at the right lines), the student's file after it.
    pub fn lecture_parts(&self) -> Vec<(&str, String)> {
        match &self.exercise {
            None => vec![(LECTURE_FILE, self.lecture.text.clone())],
            Some(r) => vec![
                (LECTURE_FILE, without_function(&self.lecture.text, &r.function)),
                (r.file.as_str(), r.text.clone()),
            ],
        }
    }

    /// The files named, in order: this set's text of each, the built-in one of the extras.
    fn compose(&self, order: &[&'static str]) -> Composed {
        let text = |name: &'static str| match name {
            LECTURE_FILE => self.lecture.text.as_str(),
            RENDER_FILE => &self.render.text,
            INSPECT_FILE => &self.inspect.text,
            SPHERE_FILE => &self.sphere.text,
            COMPOSITE_FILE => &self.composite.text,
            _ => builtin_text(name),
        };
        let mut owned: Vec<(&str, String)> = Vec::new();
        for &name in order {
            if name == LECTURE_FILE {
                owned.extend(self.lecture_parts());
            } else {
                owned.push((name, text(name).to_owned()));
            }
        }
        Composed::new(&owned)
    }
}

/// Writes the built-in files into `dir` (atomically, each), for a user to edit.
///
/// A file already in `dir` is kept (a user's edits are never replaced); returns how many
/// files were kept.
pub fn copy_builtin_to(dir: &Path) -> Result<usize, FileError> {
    let mut kept = 0;
    for name in SHADER_FILES {
        let path = dir.join(name);
        if std::fs::symlink_metadata(&path).is_ok() {
            kept += 1;
            continue;
        }
        crate::files::write_bytes(&path, builtin_text(name).as_bytes())?;
    }
    Ok(kept)
}

/// A shader error at a place in a user's file: `FILE:LINE:COL: message`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}")]
pub struct ShaderError {
    pub file: String,
    /// 1-based.
    pub line: u32,
    /// 1-based, in characters.
    pub column: u32,
    /// How many characters of the line the error's span covers (at least 1).
    pub len: u32,
    pub message: String,
}

/// `text` with the module-scope function `name` replaced by spaces (newlines kept); the
/// text unchanged when it has none. Its end is the brace that closes the first `{` after
/// `fn name(` (lecture.wgsl's bodies hold no braces in comments or strings).
pub fn without_function(text: &str, name: &str) -> String {
    let needle = format!("fn {name}(");
    let start = text.match_indices(&needle).map(|(i, _)| i).find(|&i| i == 0 || text[..i].ends_with('\n'));
    let Some(start) = start else { return text.to_owned() };
    let Some(open) = text[start..].find('{').map(|o| start + o) else { return text.to_owned() };
    let mut depth = 0usize;
    let mut end = text.len();
    for (i, c) in text[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    end = open + i + 1;
                    break;
                }
            }
            _ => {}
        }
    }
    let blank: String = text[start..end].chars().map(|c| if c == '\n' { '\n' } else { ' ' }).collect();
    format!("{}{blank}{}", &text[..start], &text[end..])
}

#[derive(Debug, Clone)]
struct Part {
    name: String,
    /// Byte range of the part in the composed source.
    start: usize,
    end: usize,
}

/// Several files composed into one source, one newline between each, with the map back.
#[derive(Debug, Clone)]
pub struct Composed {
    pub source: String,
    parts: Vec<Part>,
}

impl Composed {
    pub fn new<S: AsRef<str>>(files: &[(&str, S)]) -> Self {
        let mut source = String::new();
        let mut parts = Vec::with_capacity(files.len());
        for (i, (name, text)) in files.iter().enumerate() {
            if i > 0 {
                source.push('\n');
            }
            let start = source.len();
            source.push_str(text.as_ref());
            parts.push(Part { name: (*name).to_owned(), start, end: source.len() });
        }
        Self { source, parts }
    }

    /// The same source with every `pattern` replaced by spaces: same length, so the map
    /// back to the files still holds.
    pub fn blanked(&self, pattern: &str) -> Self {
        Self { source: self.source.replace(pattern, &" ".repeat(pattern.len())), parts: self.parts.clone() }
    }

    /// An error at byte range `span` of the composed source, placed in its file. A span on a
    /// separator is placed in the file before it.
    pub fn error_at(&self, span: std::ops::Range<usize>, message: String) -> ShaderError {
        let offset = span.start.min(self.source.len());
        let part = self.parts.iter().rev().find(|p| p.start <= offset).or(self.parts.first());
        let (name, start, end) = part.map_or(("shader", 0, self.source.len()), |p| (p.name.as_str(), p.start, p.end));
        let text = &self.source[start..end];
        let local = offset.saturating_sub(start).min(text.len());
        let local = (0..=local).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        let before = &text[..local];
        let line = before.matches('\n').count() as u32 + 1;
        let line_start = before.rfind('\n').map_or(0, |p| p + 1);
        let column = text[line_start..local].chars().count() as u32 + 1;
        let line_end = text[local..].find('\n').map_or(text.len(), |p| local + p);
        let span_end = span.end.saturating_sub(start).clamp(local, line_end);
        let span_end = (local..=span_end).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(local);
        let len = (text[local..span_end].chars().count() as u32).max(1);
        ShaderError { file: name.to_owned(), line, column, len, message }
    }

    /// An error about entry point `entry` (a pipeline error carries no span): placed at its
    /// `fn`, or at the start of the last file when it has none.
    pub fn error_at_entry(&self, entry: &str, message: String) -> ShaderError {
        let needle = format!("fn {entry}(");
        let at = self.source.find(&needle).map_or_else(|| self.parts.last().map_or(0, |p| p.start), |p| p + 3);
        self.error_at(at..at + entry.len(), message)
    }

    /// Parses and validates with naga: the module, or the first error in its user's file.
    pub fn validate(&self, capabilities: naga::valid::Capabilities) -> Result<naga::Module, ShaderError> {
        let module = naga::front::wgsl::parse_str(&self.source).map_err(|e| {
            let span = e.labels().next().map_or(0..0, |(s, _)| s.to_range().unwrap_or(0..0));
            let label = e.labels().next().map(|(_, l)| l.to_owned()).filter(|l| !l.is_empty());
            let message = match label {
                // naga's label often repeats its message: said once.
                Some(l) if !e.message().contains(&l) => format!("{}: {l}", e.message()),
                _ => e.message().to_owned(),
            };
            self.error_at(span, message)
        })?;
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities).validate(&module).map_err(
            |e| {
                let span = e.spans().next().and_then(|(s, _)| s.to_range()).unwrap_or(0..0);
                self.error_at(span, crate::error::chain(e.as_inner()))
            },
        )?;
        Ok(module)
    }
}

/// The names of the override constants `module` declares: only those are passed to a
/// pipeline (wgpu refuses a constant the module lacks, and an edited file may drop one).
pub fn declared_overrides(module: &naga::Module) -> std::collections::HashSet<String> {
    module.overrides.iter().filter_map(|(_, o)| o.name.clone()).collect()
}

/// Whether `module` has an entry point named `name`.
pub fn has_entry_point(module: &naga::Module, name: &str) -> bool {
    module.entry_points.iter().any(|e| e.name == name)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    /// A planted error at a known line of each file is reported in that file at that line
    /// (render.wgsl's not offset by lecture.wgsl's lines).
    #[test]
    fn errors_point_into_each_users_file() {
        let plant = |text: &str, line: usize| {
            let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
            lines.insert(line - 1, "    let broken = ;".into());
            lines.join("\n")
        };
        let caps = naga::valid::Capabilities::EARLY_DEPTH_TEST;
        let mut set = ShaderSet::builtin();
        assert!(set.render_source().validate(caps).is_ok(), "the built-in shaders validate");
        // Inside a function body of each file: lecture.wgsl's first function.
        let lecture_line = set.lecture.text.lines().position(|l| l.starts_with("fn ")).unwrap() + 2;
        set.lecture.text = plant(&set.lecture.text, lecture_line);
        let e = set.render_source().validate(caps).unwrap_err();
        assert_eq!((e.file.as_str(), e.line, e.column), (LECTURE_FILE, lecture_line as u32, 18), "{e}");
        let mut set = ShaderSet::builtin();
        let render_line = set.render.text.lines().position(|l| l.starts_with("fn vs_main")).unwrap() + 2;
        set.render.text = plant(&set.render.text, render_line);
        let e = set.render_source().validate(caps).unwrap_err();
        assert_eq!((e.file.as_str(), e.line, e.column), (RENDER_FILE, render_line as u32, 18), "{e}");
        assert!(e.to_string().starts_with(&format!("render.wgsl:{render_line}:18: ")), "{e}");
    }

    /// A validation error (not a parse error) is placed too: a call to a function that
    /// takes two arguments with one.
    #[test]
    fn validation_errors_are_placed() {
        let mut set = ShaderSet::builtin();
        let line = set.composite.text.lines().count() + 2;
        set.composite.text.push_str("\nfn planted() -> f32 { let x: f32 = 1u; return x; }\n");
        let e = set.composite_source().validate(naga::valid::Capabilities::all());
        let e = e.unwrap_err();
        assert_eq!((e.file.as_str(), e.line), (COMPOSITE_FILE, line as u32), "{e}");
    }

    #[test]
    fn a_missing_file_falls_back_and_a_present_one_replaces() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(LECTURE_FILE), "// mine\n").unwrap();
        let set = ShaderSet::from_dir(dir.path()).unwrap();
        assert_eq!(set.lecture.text, "// mine\n");
        assert_eq!(set.lecture.path.as_deref(), Some(dir.path().join(LECTURE_FILE).as_path()));
        assert_eq!(set.render, ShaderSet::builtin().render);
        assert!(!set.is_builtin());
        std::fs::create_dir(dir.path().join(RENDER_FILE)).unwrap();
        assert!(ShaderSet::from_dir(dir.path()).is_err(), "a folder named render.wgsl is not read");
    }

    #[test]
    fn spans_on_multibyte_lines_count_characters() {
        let c = Composed::new(&[("a.wgsl", "x\n"), ("b.wgsl", "// é\né = 1;")]);
        let at = c.source.rfind("= 1").unwrap();
        let e = c.error_at(at..at + 3, "m".into());
        assert_eq!((e.file.as_str(), e.line, e.column, e.len), ("b.wgsl", 2, 3, 3));
    }
}
