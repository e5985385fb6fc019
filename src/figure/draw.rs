//! What a figure draws over the renders: label chips (egui's own font through ab_glyph, so no
//! system font lookup) and the heat map's colour bar.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use image::{Rgba, RgbaImage};

use super::Rect;

/// egui's own font: no system font lookup.
pub(crate) fn font() -> Option<FontRef<'static>> {
    FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).ok()
}

/// The text size for a part of this height: readable on a slide, never taller than a tenth
/// of the part.
pub fn text_px(part_height: u32) -> f32 {
    (part_height as f32 / 18.0).clamp(9.0, 40.0)
}

/// The rectangle a chip with `text` at `px` would cover, its top-left at (`x`, `y`).
pub fn chip_size(text: &str, px: f32) -> (u32, u32) {
    let Some(font) = font() else { return (0, 0) };
    let scaled = font.as_scaled(PxScale::from(px));
    let width: f32 = text.chars().map(|c| scaled.h_advance(scaled.glyph_id(c))).sum();
    let pad = px * 0.4;
    ((width + 2.0 * pad).ceil() as u32, (scaled.height() + pad).ceil() as u32)
}

/// Blends `color` with coverage `alpha` into pixel (x, y) if it lies in `clip`.
fn blend(image: &mut RgbaImage, clip: Rect, x: i64, y: i64, color: [u8; 3], alpha: f32) {
    if x < 0 || y < 0 || !clip.contains(x as u32, y as u32) || x >= i64::from(image.width()) {
        return;
    }
    let Some(p) = image.get_pixel_mut_checked(x as u32, y as u32) else { return };
    let a = alpha.clamp(0.0, 1.0);
    for (channel, c) in p.0.iter_mut().zip(color) {
        *channel = (f32::from(*channel) * (1.0 - a) + f32::from(c) * a).round() as u8;
    }
}

/// Draws `text` on a dark rounded box with its top-left at (`x`, `y`), clipped to `clip`;
/// returns the box.
pub fn chip(image: &mut RgbaImage, clip: Rect, x: u32, y: u32, text: &str, px: f32) -> Rect {
    let Some(font) = font() else { return Rect { x, y, width: 0, height: 0 } };
    let (w, h) = chip_size(text, px);
    let r = (h as f32 * 0.3).max(1.0);
    for dy in 0..h {
        for dx in 0..w {
            // Rounded corners: distance from the corner circle's centre.
            let (cx, cy) = ((dx as f32 + 0.5).clamp(r, w as f32 - r), (dy as f32 + 0.5).clamp(r, h as f32 - r));
            let d = ((dx as f32 + 0.5 - cx).powi(2) + (dy as f32 + 0.5 - cy).powi(2)).sqrt();
            let coverage = (r + 0.5 - d).clamp(0.0, 1.0) * 0.72;
            blend(image, clip, i64::from(x + dx), i64::from(y + dy), [16, 16, 20], coverage);
        }
    }
    let pad = px * 0.4;
    let ascent = font.as_scaled(PxScale::from(px)).ascent();
    draw_text(image, clip, (x as f32 + pad, y as f32 + pad * 0.5 + ascent), text, px, [245, 245, 245]);
    Rect { x, y, width: w, height: h }
}

/// Draws one line of `text` at `px` with its baseline starting at `origin`, clipped to `clip`
/// (the chips and the lecture's handout captions).
pub(crate) fn draw_text(image: &mut RgbaImage, clip: Rect, origin: (f32, f32), text: &str, px: f32, color: [u8; 3]) {
    let Some(font) = font() else { return };
    let scaled = font.as_scaled(PxScale::from(px));
    let mut caret = point(origin.0, origin.1);
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            caret.x += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(PxScale::from(px), caret);
        caret.x += scaled.h_advance(id);
        previous = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else { continue };
        let b = outline.px_bounds();
        outline.draw(|gx, gy, cov| {
            let (px_x, px_y) = (b.min.x as i64 + i64::from(gx), b.min.y as i64 + i64::from(gy));
            blend(image, clip, px_x, px_y, color, cov);
        });
    }
}

/// The bar's strip at the right edge of a `width × height` difference figure.
fn bar_rect(width: u32, height: u32) -> Rect {
    let bar = (width / 48).clamp(6, 40).min(width);
    let margin = (height / 24).clamp(2, 40).min(height / 4);
    Rect { x: width.saturating_sub(bar + margin), y: margin, width: bar, height: height.saturating_sub(2 * margin) }
}

/// The widest range text: the values are written with 3 decimals or as whole codes.
const WIDEST_RANGE: &str = "0.000 linear";

/// Everything the colour bar draws on (bar, values and their chips): the heat map shows
/// through everywhere else.
pub fn legend_rect(width: u32, height: u32) -> Rect {
    let bar = bar_rect(width, height);
    let (text, _) = chip_size(WIDEST_RANGE, text_px(height).min(24.0));
    let x = bar.x.saturating_sub(text + 2);
    Rect { x, y: 0, width: width - x, height }
}

/// Draws the colour bar (0 at the bottom, `range` at the top) in `colors`, and its two values.
pub(super) fn colour_bar(image: &mut RgbaImage, range: &str, unit: &str, colors: impl Fn(f64) -> Rgba<u8>) {
    let (w, h) = image.dimensions();
    let bar = bar_rect(w, h);
    let legend = legend_rect(w, h);
    for dy in 0..bar.height {
        let t = 1.0 - f64::from(dy) / f64::from(bar.height.saturating_sub(1).max(1));
        let c = colors(t);
        for dx in 0..bar.width {
            image.put_pixel(bar.x + dx, bar.y + dy, c);
        }
    }
    let px = text_px(h).min(24.0);
    for (text, top) in [(format!("{range} {unit}"), true), ("0".to_owned(), false)] {
        let (cw, ch) = chip_size(&text, px);
        let x = bar.x.saturating_sub(cw + 2);
        let y = if top { bar.y } else { (bar.y + bar.height).saturating_sub(ch) };
        chip(image, legend, x, y, &text, px);
    }
}
