//! Handout captions: the step's title and text (plain text of its Markdown, wrapped) drawn
//! under the rendered image with the figure chips' font.

use ab_glyph::{Font, PxScale, ScaleFont};
use image::{Rgba, RgbaImage};

use super::Step;
use super::text::Kind;
use crate::figure::{Rect, draw_text, font};

const PAPER: Rgba<u8> = Rgba([255, 255, 255, 255]);
const INK: [u8; 3] = [20, 20, 24];
/// Code lines in a lighter ink, so formulas in code stand apart from the prose.
const CODE_INK: [u8; 3] = [70, 70, 90];

/// The body text size for an image `width` pixels wide: 16 px at 800.
fn body_px(width: u32) -> f32 {
    (width as f32 / 50.0).clamp(8.0, 32.0)
}

/// Width of `text` at `px` in pixels (advances and kerning, as `draw_text` lays it out).
fn width_of(text: &str, px: f32) -> f32 {
    let Some(font) = font() else { return 0.0 };
    let scaled = font.as_scaled(PxScale::from(px));
    let mut previous = None;
    let mut w = 0.0;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            w += scaled.kern(p, id);
        }
        w += scaled.h_advance(id);
        previous = Some(id);
    }
    w
}

/// `text` broken into lines at most `max` pixels wide: at spaces, and inside a word only when
/// the word alone is wider. Leading spaces (code indentation) are kept on the first line.
pub(super) fn wrap(text: &str, px: f32, max: f32) -> Vec<String> {
    let indent: String = text.chars().take_while(|c| *c == ' ').collect();
    let mut lines = Vec::new();
    let mut line = indent.clone();
    for word in text.split_whitespace() {
        let candidate = if line.trim().is_empty() { format!("{line}{word}") } else { format!("{line} {word}") };
        if width_of(&candidate, px) <= max || (line.trim().is_empty() && width_of(word, px) <= max) {
            line = candidate;
            continue;
        }
        if !line.trim().is_empty() {
            lines.push(std::mem::take(&mut line));
        }
        // A word wider than the line: as many characters per line as fit (at least one).
        let mut rest = word;
        while width_of(rest, px) > max {
            let mut end = rest.char_indices().skip(1).map(|(i, _)| i).take_while(|i| width_of(&rest[..*i], px) <= max);
            let cut = end.by_ref().last().unwrap_or_else(|| rest.chars().next().map_or(rest.len(), char::len_utf8));
            lines.push(rest[..cut].to_owned());
            rest = &rest[cut..];
        }
        line = rest.to_owned();
    }
    if !line.trim().is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// `image` with the step's title and text drawn under it on white, for handouts.
pub fn caption(image: &RgbaImage, step: &Step) -> RgbaImage {
    let (w, h) = image.dimensions();
    let body = body_px(w);
    let title_px = body * 1.35;
    let margin = body.round().max(2.0);
    let max = (w as f32 - 2.0 * margin).max(1.0);
    let line_height = |px: f32| font().map_or(px, |f| f.as_scaled(PxScale::from(px)).height() * 1.15);
    let paragraphs = super::text::plain(&step.text);
    // Table cells sit in columns as wide as the widest cell (never wrapped: the clip cuts a
    // table wider than the image).
    let column = paragraphs
        .iter()
        .filter(|(_, k)| *k == Kind::Row)
        .flat_map(|(t, _)| t.split('\t').map(|c| width_of(c, body)).collect::<Vec<_>>())
        .fold(0.0, f32::max)
        + 2.0 * body;
    // (text, size, ink, space before, kind)
    let mut lines: Vec<(String, f32, [u8; 3], f32, Kind)> = Vec::new();
    for l in wrap(&step.title, title_px, max) {
        lines.push((l, title_px, INK, 0.0, Kind::Prose));
    }
    let mut previous = Kind::Prose;
    for (text, kind) in paragraphs {
        // Code lines and table rows run on without a paragraph gap.
        let gap = if kind != Kind::Prose && kind == previous { 0.0 } else { body * 0.5 };
        previous = kind;
        let ink = if kind == Kind::Code { CODE_INK } else { INK };
        let wrapped = if kind == Kind::Row { vec![text] } else { wrap(&text, body, max) };
        for (i, l) in wrapped.into_iter().enumerate() {
            lines.push((l, body, ink, if i == 0 { gap } else { 0.0 }, kind));
        }
    }
    let text_height: f32 = lines.iter().map(|(_, px, _, gap, _)| gap + line_height(*px)).sum();
    let extra = (text_height + 2.0 * margin).ceil() as u32;
    let mut out = RgbaImage::from_pixel(w, h + extra, PAPER);
    image::imageops::replace(&mut out, image, 0, 0);
    let clip = Rect { x: 0, y: h, width: w, height: extra };
    let mut y = h as f32 + margin;
    for (text, px, ink, gap, kind) in &lines {
        y += gap;
        let baseline = y + font().map_or(*px, |f| f.as_scaled(PxScale::from(*px)).ascent());
        if *kind == Kind::Row {
            for (i, cell) in text.split('\t').enumerate() {
                draw_text(&mut out, clip, (margin + i as f32 * column, baseline), cell, *px, *ink);
            }
        } else {
            draw_text(&mut out, clip, (margin, baseline), text, *px, *ink);
        }
        y += line_height(*px);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_fits_the_width_and_keeps_every_word() {
        let text = "The reason is that the angle between the view vector and the reflection vector is not allowed";
        let lines = wrap(text, 16.0, 200.0);
        assert!(lines.len() > 2, "{lines:?}");
        assert!(lines.iter().all(|l| width_of(l, 16.0) <= 200.0), "{lines:?}");
        assert_eq!(lines.join(" "), text);
        let long = wrap("abcdefghijklmnopqrstuvwxyz", 16.0, 40.0);
        assert!(long.len() > 3 && long.concat() == "abcdefghijklmnopqrstuvwxyz", "{long:?}");
        assert_eq!(wrap("    x = 1;", 16.0, 400.0), ["    x = 1;"]);
        // Narrower than one character: one per line, never an endless loop.
        assert_eq!(wrap("ab", 16.0, 1.0), ["a", "b"]);
    }
}
