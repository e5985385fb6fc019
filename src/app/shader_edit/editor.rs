//! The in-app shader editor: WGSL highlighting (egui_extras has none), line numbers, the
//! error's span underlined with its message on hover, Ctrl+S saving atomically into the
//! shader folder, where the watcher picks the save up as it does an outside editor's.

use egui::text::LayoutJob;
use egui::{Color32, FontId, Stroke, TextFormat};

use crate::gpu::ShaderError;

/// One file open in the editor.
#[derive(Debug, Clone)]
pub struct Editor {
    pub file: &'static str,
    pub text: String,
    /// The text as last read or saved: an unmodified editor follows outside saves.
    pub disk: String,
}

impl Editor {
    /// An outside save of this file shows here unless the editor has unsaved changes.
    pub fn follow(&mut self, set: &crate::gpu::ShaderSet) {
        let on_disk = [&set.lecture, &set.render, &set.composite].into_iter().find(|f| f.name == self.file);
        if let Some(f) = on_disk
            && self.text == self.disk
            && f.text != self.disk
        {
            (self.text, self.disk) = (f.text.clone(), f.text.clone());
        }
    }
}

pub(super) const KEYWORDS: &[&str] = &[
    "fn",
    "let",
    "var",
    "const",
    "override",
    "struct",
    "return",
    "if",
    "else",
    "for",
    "while",
    "loop",
    "break",
    "continue",
    "switch",
    "case",
    "default",
    "discard",
    "alias",
    "true",
    "false",
    "uniform",
    "storage",
    "function",
    "private",
    "workgroup",
    "read",
    "write",
    "read_write",
];
pub(super) const TYPES: &[&str] = &[
    "f32",
    "f16",
    "i32",
    "u32",
    "bool",
    "vec2f",
    "vec3f",
    "vec4f",
    "vec2u",
    "vec3u",
    "vec4u",
    "vec2i",
    "vec3i",
    "vec4i",
    "vec2",
    "vec3",
    "vec4",
    "mat2x2f",
    "mat3x3f",
    "mat4x4f",
    "mat4x4",
    "array",
    "atomic",
    "sampler",
    "texture_2d",
    "texture_storage_2d",
    "ptr",
];

/// `text` as a highlighted layout job; the error's span (on its line) underlined in red.
pub fn highlight(text: &str, error: Option<&ShaderError>, font: &FontId) -> LayoutJob {
    let mut job = LayoutJob::default();
    let span = error.and_then(|e| error_range(text, e));
    let push = |job: &mut LayoutJob, range: std::ops::Range<usize>, color: Color32| {
        // Split at the error span's ends so only it is underlined.
        let mut cuts = vec![range.start, range.end];
        if let Some(s) = &span {
            cuts.extend([s.start, s.end].into_iter().filter(|c| range.contains(c)));
        }
        cuts.sort_unstable();
        for w in cuts.windows(2).filter(|w| w[0] < w[1]) {
            let under = span.as_ref().is_some_and(|s| s.start <= w[0] && w[1] <= s.end);
            let underline = if under { Stroke::new(2.0, Color32::RED) } else { Stroke::NONE };
            let format = TextFormat { font_id: font.clone(), color, underline, ..Default::default() };
            job.append(&text[w[0]..w[1]], 0.0, format);
        }
    };
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < text.len() {
        let rest = &text[i..];
        let c = rest.chars().next().unwrap_or(' ');
        let (len, color) = if rest.starts_with("//") {
            (rest.find('\n').unwrap_or(rest.len()), Color32::from_rgb(110, 150, 110))
        } else if c == '@' {
            (1 + word_len(&rest[1..]), Color32::from_rgb(200, 120, 220))
        } else if c.is_ascii_digit() {
            let n = rest.find(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '.' || ch == '_')).unwrap_or(rest.len());
            (n, Color32::from_rgb(220, 170, 100))
        } else if c.is_alphabetic() || c == '_' {
            let n = word_len(rest);
            let word = &rest[..n];
            let color = if KEYWORDS.contains(&word) {
                Color32::from_rgb(110, 160, 240)
            } else if TYPES.contains(&word) {
                Color32::from_rgb(90, 200, 190)
            } else {
                Color32::from_gray(220)
            };
            (n, color)
        } else {
            (c.len_utf8(), Color32::from_gray(200))
        };
        let len = len.max(1).min(bytes.len() - i);
        let end = (i + len..=text.len()).find(|&e| text.is_char_boundary(e)).unwrap_or(text.len());
        push(&mut job, i..end, color);
        i = end;
    }
    job
}

pub(super) fn word_len(s: &str) -> usize {
    s.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(s.len())
}

/// The byte range of `e`'s span in `text` (its line and column, `len` characters).
pub fn error_range(text: &str, e: &ShaderError) -> Option<std::ops::Range<usize>> {
    let line_start =
        if e.line <= 1 { 0 } else { text.match_indices('\n').nth(e.line as usize - 2).map(|(p, _)| p + 1)? };
    let line = &text[line_start..];
    let line = &line[..line.find('\n').unwrap_or(line.len())];
    let mut chars = line.char_indices().map(|(p, _)| p).chain([line.len()]);
    let start = chars.nth(e.column.saturating_sub(1) as usize)?;
    let end = line[start..].char_indices().nth(e.len as usize).map_or(line.len(), |(p, _)| start + p);
    Some(line_start + start..line_start + end.max(start))
}

pub(in crate::app) enum Action {
    EditIn,
    Revert,
    Open(&'static str),
    Save,
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    pub(super) fn the_error_span_is_underlined_and_only_it() {
        let text = "fn a() {\n    let x = ;\n}\n";
        let e = ShaderError { file: "lecture.wgsl".into(), line: 2, column: 13, len: 1, message: "m".into() };
        assert_eq!(error_range(text, &e), Some(21..22));
        let job = highlight(text, Some(&e), &FontId::monospace(13.0));
        let under: Vec<&str> = job
            .sections
            .iter()
            .filter(|s| s.format.underline != Stroke::NONE)
            .map(|s| &job.text[s.byte_range.start.0..s.byte_range.end.0])
            .collect();
        assert_eq!(under, [";"]);
        assert_eq!(job.text, text, "highlighting keeps the text");
    }
}
