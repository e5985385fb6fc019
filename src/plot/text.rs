//! Text widths in the plots' two fonts (egui's own, so no system font lookup): the layout
//! wraps the key and places labels with them, and every backend draws with the same fonts.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};

use super::shapes::Face;

/// The font of `face`: Ubuntu Light or Hack, as the window draws them.
pub fn font(face: Face) -> Option<FontRef<'static>> {
    match face {
        Face::Sans => crate::figure::font(),
        Face::Mono => FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR).ok(),
    }
}

/// The font file's bytes of `face` (for embedding).
pub fn font_data(face: Face) -> &'static [u8] {
    match face {
        Face::Sans => epaint_default_fonts::UBUNTU_LIGHT,
        Face::Mono => epaint_default_fonts::HACK_REGULAR,
    }
}

/// How wide `text` is at `size` (the em) in `face`; an estimate of half an em a character
/// if the font cannot be read (it is compiled in, so it can).
pub fn width(text: &str, size: f32, face: Face) -> f32 {
    let Some(font) = font(face) else { return 0.5 * size * text.chars().count() as f32 };
    // ab_glyph's scale is the font's height (ascent − descent), not its em.
    let scale = PxScale::from(size * font.height_unscaled() / font.units_per_em().unwrap_or(1000.0));
    let scaled = font.as_scaled(scale);
    text.chars().map(|c| scaled.h_advance(scaled.glyph_id(c))).sum()
}
