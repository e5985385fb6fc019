//! A student's file composed in place of the built-in function: the stub `exercise start`
//! writes, the rules the file must keep, and the shader sets it is compiled into.
//!
//! The file holds one function, the exercise's (same name and signature as the built-in
//! one), and helpers of its own. It is placed after `lecture.wgsl` with the built-in
//! function's body blanked out, so the module it compiles into does not hold the reference
//! solution; the built-in helpers that hold the answer (`phong_cosine` for Phong) may not be
//! called either.

use crate::gpu::{Composed, LECTURE_WGSL, Replacement, ShaderError, ShaderSet};

use super::catalogue::{CodeExercise, Exercise};

/// The signature of `function` as `lecture.wgsl` writes it: `fn name(…) -> T`.
pub fn signature(function: &str) -> Option<&'static str> {
    let needle = format!("fn {function}(");
    let line = LECTURE_WGSL.lines().find(|l| l.starts_with(&needle))?;
    Some(line.trim_end().trim_end_matches('{').trim_end())
}

/// What `exercise start` writes: the task as a comment, the signature, and a neutral return.
pub fn stub(exercise: &Exercise, code: &CodeExercise) -> String {
    let mut s =
        format!("// Exercise: {} (shadelab exercise check {} --shader FILE)\n//\n", exercise.title, exercise.name);
    for line in exercise.task.lines() {
        let line = line.trim_end();
        s.push_str(if line.is_empty() { "//\n" } else { "// " });
        if !line.is_empty() {
            s.push_str(line);
            s.push('\n');
        }
    }
    s.push_str(
        "//\n// This file holds only this function and helpers of your own; it replaces the built-in\n\
         // one in lecture.wgsl, whose other functions (safe_pow, safe_normalize, the constants) you\n\
         // may call.\n",
    );
    let sig = signature(&code.function).unwrap_or("fn exercise() -> f32");
    s.push_str(&format!("{sig} {{\n    return {};\n}}\n", code.neutral));
    s
}

/// `text` with comments replaced by spaces (newlines kept): same byte offsets.
fn without_comments(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                out[i] = b' ';
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < b.len() {
                if b[i..].starts_with(b"/*") {
                    depth += 1;
                    out[i] = b' ';
                    out[i + 1] = b' ';
                    i += 2;
                } else if b[i..].starts_with(b"*/") {
                    depth -= 1;
                    out[i] = b' ';
                    out[i + 1] = b' ';
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if b[i] != b'\n' {
                        out[i] = b' ';
                    }
                    i += 1;
                }
            }
        } else {
            i += 1;
        }
    }
    // Only ASCII bytes were replaced, each by a space: still UTF-8 (a multi-byte character
    // inside a comment becomes several spaces).
    let out: Vec<u8> = out.into_iter().map(|c| if c >= 0x80 { b' ' } else { c }).collect();
    String::from_utf8(out).unwrap_or_default()
}

/// Identifiers of `code` (comments removed) with their byte ranges.
fn identifiers(code: &str) -> Vec<(&str, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    let b = code.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_alphabetic() || b[i] == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((&code[start..i], start..i));
        } else if b[i].is_ascii_digit() {
            // A number's suffix (1u, 2.0f) is not an identifier.
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'.' || b[i] == b'_') {
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    out
}

/// The rules a student's file keeps, checked before it is compiled: one definition of the
/// exercise's function, no attributes, overrides or module variables (no entry points or
/// bindings), and no call of a built-in helper that holds the answer.
pub fn check_rules(code: &CodeExercise, file: &str, text: &str) -> Result<(), ShaderError> {
    let placed = Composed::new(&[(file, text)]);
    let clean = without_comments(text);
    let at = |range: std::ops::Range<usize>, message: String| placed.error_at(range, message);
    if let Some(p) = clean.find('@') {
        return Err(at(
            p..p + 1,
            "attributes (`@…`) are not allowed here: the file holds one function and its helpers, no entry points or bindings".into(),
        ));
    }
    let ids = identifiers(&clean);
    for (i, (id, range)) in ids.iter().enumerate() {
        if *id == "override" || (*id == "var" && clean[range.end..].trim_start().starts_with('<')) {
            return Err(at(
                range.clone(),
                format!(
                    "`{id}` declarations are not allowed here: keep values in the function's own `let`s and `var`s"
                ),
            ));
        }
        if code.answer_helpers.iter().any(|h| h == id) && ids.get(i.wrapping_sub(1)).is_none_or(|(p, _)| *p != "fn") {
            return Err(at(
                range.clone(),
                format!("`{id}` is the built-in solution's own helper and may not be called: compute it yourself"),
            ));
        }
    }
    let definitions: Vec<_> =
        ids.windows(2).filter(|w| w[0].0 == "fn" && w[1].0 == code.function).map(|w| w[1].1.clone()).collect();
    match definitions.len() {
        0 => Err(at(
            0..0,
            format!(
                "the file must define `{}`: {}",
                code.function,
                signature(&code.function).map_or(String::new(), |s| format!("`{s} {{ … }}`"))
            ),
        )),
        1 => Ok(()),
        _ => Err(at(definitions[1].clone(), format!("`{}` is defined more than once", code.function))),
    }
}

/// The built-in shaders with `text` (the file `file`) in place of the exercise's function,
/// checked: the rules, then the scene's and the composite's modules (naga), then the
/// function's signature against the built-in one.
pub fn student_set(code: &CodeExercise, file: &str, text: &str) -> Result<ShaderSet, ShaderError> {
    check_rules(code, file, text)?;
    let set = ShaderSet {
        exercise: Some(Replacement { function: code.function.clone(), file: file.to_owned(), text: text.to_owned() }),
        ..ShaderSet::builtin()
    };
    // lecture.wgsl with the student's function alone first: nothing in it calls the function,
    // so a wrong signature is reported as one, in the student's file, before the render
    // shader's calls would report it in render.wgsl.
    let parts = set.lecture_parts();
    let module = Composed::new(&parts).validate(naga::valid::Capabilities::empty())?;
    check_signature(code, file, text, &module)?;
    set.render_source().validate(naga::valid::Capabilities::EARLY_DEPTH_TEST)?;
    set.composite_source().validate(naga::valid::Capabilities::all())?;
    Ok(set)
}

/// The student's function takes and returns what the built-in one does.
fn check_signature(code: &CodeExercise, file: &str, text: &str, module: &naga::Module) -> Result<(), ShaderError> {
    // The built-in module, parsed once: every grading composes several files.
    static BUILTIN: std::sync::OnceLock<Option<naga::Module>> = std::sync::OnceLock::new();
    let reference = BUILTIN.get_or_init(|| naga::front::wgsl::parse_str(&crate::gpu::render_shader_source()).ok());
    let find = |m: &naga::Module| {
        m.functions.iter().find(|(_, f)| f.name.as_deref() == Some(&code.function)).map(|(_, f)| f.clone())
    };
    let Some(reference) = reference.as_ref() else { return Ok(()) };
    let (Some(theirs), Some(ours)) = (find(module), find(reference)) else { return Ok(()) };
    let types = |m: &naga::Module, f: &naga::Function| -> (Vec<naga::TypeInner>, Option<naga::TypeInner>) {
        (
            f.arguments.iter().map(|a| m.types[a.ty].inner.clone()).collect(),
            f.result.as_ref().map(|r| m.types[r.ty].inner.clone()),
        )
    };
    if types(module, &theirs) == types(reference, &ours) {
        return Ok(());
    }
    let needle = format!("fn {}", code.function);
    let at = without_comments(text).find(&needle).map_or(0..0, |p| p + 3..p + needle.len());
    let expected = signature(&code.function).unwrap_or_default();
    Err(Composed::new(&[(file, text)]).error_at(at, format!("the signature must be the built-in one's: `{expected}`")))
}
