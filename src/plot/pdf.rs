//! A laid-out plot drawn onto a PDF page with krilla, as vector graphics: rectangles, lines and
//! circles as paths, text as text (embedded, subset fonts: selectable and searchable), egui's
//! own fonts (Ubuntu Light, Hack) so no system font is looked up. `shadelab plot --out x.pdf`
//! writes [`plot_pdf`]; the handout draws plots onto its pages with [`draw`].

use ab_glyph::{Font as _, FontRef, GlyphId as AbGlyphId};
use krilla::Document;
use krilla::color::rgb;
use krilla::geom::{Path, PathBuilder, Point, Rect, Size, Transform};
use krilla::num::NormalizedF32;
use krilla::page::PageSettings;
use krilla::paint::{Fill, FillRule, LineCap, LineJoin, Stroke, StrokeDash};
use krilla::surface::Surface;
use krilla::text::{Font, GlyphId, KrillaGlyph};

use super::model::{Dash, Rgb};
use super::shapes::{Anchor, Face, Laid, Shape};

/// Why a PDF could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PdfError {
    #[error("the built-in font {name} could not be read")]
    Font { name: &'static str },
    #[error("a page of {width}×{height} points is not a page (both must be positive and finite)")]
    PageSize { width: f32, height: f32 },
    #[error("the PDF could not be written: {0}")]
    Write(String),
}

/// One face: what krilla embeds and what ab_glyph measures, from the same bytes.
#[derive(Clone)]
struct FaceFont {
    pdf: Font,
    metrics: FontRef<'static>,
}

impl FaceFont {
    fn new(name: &'static str, bytes: &'static [u8]) -> Result<FaceFont, PdfError> {
        let pdf = Font::new(bytes.into(), 0).ok_or(PdfError::Font { name })?;
        let metrics = FontRef::try_from_slice(bytes).map_err(|_| PdfError::Font { name })?;
        Ok(FaceFont { pdf, metrics })
    }

    fn has(&self, c: char) -> bool {
        self.metrics.glyph_id(c).0 != 0
    }

    /// The advance of `id` in ems.
    fn advance(&self, id: AbGlyphId) -> f32 {
        let upem = self.metrics.units_per_em().unwrap_or(1000.0);
        self.metrics.h_advance_unscaled(id) / upem
    }
}

/// egui's two fonts, ready to embed and to measure. Each falls back on the other for a
/// character it lacks (Ubuntu Light has no ⟨ or ²; Hack has).
#[derive(Clone)]
pub struct Fonts {
    sans: FaceFont,
    mono: FaceFont,
}

impl std::fmt::Debug for Fonts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Fonts(Ubuntu Light, Hack)")
    }
}

/// A run of text in one font: the font's index (0 sans, 1 mono) and the byte range.
type Run = (bool, std::ops::Range<usize>);

impl Fonts {
    pub fn new() -> Result<Fonts, PdfError> {
        Ok(Fonts {
            sans: FaceFont::new("Ubuntu Light", epaint_default_fonts::UBUNTU_LIGHT)?,
            mono: FaceFont::new("Hack", epaint_default_fonts::HACK_REGULAR)?,
        })
    }

    fn pair(&self, face: Face) -> (&FaceFont, &FaceFont) {
        match face {
            Face::Sans => (&self.sans, &self.mono),
            Face::Mono => (&self.mono, &self.sans),
        }
    }

    /// `text` split into runs of the face, or of the other where the face lacks a character.
    fn runs(&self, face: Face, text: &str) -> Vec<Run> {
        let (own, other) = self.pair(face);
        let mut runs: Vec<Run> = Vec::new();
        for (i, c) in text.char_indices() {
            let fallback = !own.has(c) && other.has(c);
            match runs.last_mut() {
                Some((f, range)) if *f == fallback => range.end = i + c.len_utf8(),
                _ => runs.push((fallback, i..i + c.len_utf8())),
            }
        }
        runs
    }

    /// The width of `text` set in `face` at `size` points.
    pub fn width(&self, face: Face, size: f32, text: &str) -> f32 {
        let (own, other) = self.pair(face);
        text.chars()
            .map(|c| {
                let font = if !own.has(c) && other.has(c) { other } else { own };
                font.advance(font.metrics.glyph_id(c))
            })
            .sum::<f32>()
            * size
    }

    /// Draws `text` with its baseline's left end at `at`, in `face` at `size` points, filled
    /// with `colour`. One character, one glyph (no ligatures, no kerning: the lecture's text
    /// is Latin, and egui sets it the same way).
    pub fn draw_text(&self, surface: &mut Surface, face: Face, size: f32, at: [f32; 2], text: &str, colour: Rgb) {
        surface.set_fill(Some(fill(colour)));
        surface.set_stroke(None);
        let (own, other) = self.pair(face);
        let mut x = at[0];
        for (fallback, range) in self.runs(face, text) {
            let font = if fallback { other } else { own };
            let part = &text[range];
            let glyphs: Vec<KrillaGlyph> = part
                .char_indices()
                .map(|(i, c)| {
                    let id = font.metrics.glyph_id(c);
                    KrillaGlyph::new(
                        GlyphId::new(u32::from(id.0)),
                        font.advance(id),
                        0.0,
                        0.0,
                        0.0,
                        i..i + c.len_utf8(),
                        None,
                    )
                })
                .collect();
            surface.draw_glyphs(Point::from_xy(x, at[1]), &glyphs, font.pdf.clone(), part, size, false);
            x += glyphs.iter().map(|g| g.x_advance).sum::<f32>() * size;
        }
    }
}

/// An opaque fill of an sRGB colour.
pub fn fill(colour: Rgb) -> Fill {
    Fill {
        paint: rgb::Color::new(colour[0], colour[1], colour[2]).into(),
        opacity: NormalizedF32::ONE,
        rule: FillRule::NonZero,
    }
}

/// A stroke of `width` points in `colour`, dashed as every backend dashes `dash`
/// ([`super::shapes::dash_pattern`]).
pub fn stroke(colour: Rgb, width: f32, dash: Dash) -> Stroke {
    let pattern = super::shapes::dash_pattern(dash, width);
    Stroke {
        paint: rgb::Color::new(colour[0], colour[1], colour[2]).into(),
        width,
        line_cap: if pattern.is_some_and(|(_, round)| round) { LineCap::Round } else { LineCap::Butt },
        line_join: LineJoin::Round,
        dash: pattern.map(|(array, _)| StrokeDash { array: array.to_vec(), offset: 0.0 }),
        ..Stroke::default()
    }
}

/// A rectangle as a path (`None` for an empty or non-finite one).
pub fn rect_path(x: f32, y: f32, w: f32, h: f32) -> Option<Path> {
    let mut pb = PathBuilder::new();
    pb.push_rect(Rect::from_xywh(x, y, w, h)?);
    pb.finish()
}

/// A circle as four cubic Béziers (PDF has no circle operator).
fn circle_path(c: [f32; 2], r: f32) -> Option<Path> {
    const K: f32 = 0.552_284_8; // 4/3 · (√2 − 1): the control distance of a quarter circle
    let (x, y, k) = (c[0], c[1], r * K);
    let mut pb = PathBuilder::new();
    pb.move_to(x + r, y);
    pb.cubic_to(x + r, y + k, x + k, y + r, x, y + r);
    pb.cubic_to(x - k, y + r, x - r, y + k, x - r, y);
    pb.cubic_to(x - r, y - k, x - k, y - r, x, y - r);
    pb.cubic_to(x + k, y - r, x + r, y - k, x + r, y);
    pb.close();
    pb.finish()
}

/// The points are f64 in the layout (a file's curve stays within 1e-6 of its formula); PDF
/// paths are f32 here, 1e-7 relative: far below a printed dot.
fn polyline_path(points: &[[f64; 2]]) -> Option<Path> {
    let (first, rest) = points.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first[0] as f32, first[1] as f32);
    for p in rest {
        pb.line_to(p[0] as f32, p[1] as f32);
    }
    pb.finish()
}

/// Draws `laid` with its top-left corner at `origin` (points, y down as on the page).
pub fn draw(surface: &mut Surface, laid: &Laid, origin: [f32; 2], fonts: &Fonts) {
    surface.push_transform(&Transform::from_translate(origin[0], origin[1]));
    let mut clips = 0usize;
    for shape in &laid.shapes {
        draw_shape(surface, shape, fonts, &mut clips);
    }
    // A clip left open by the layout is closed here: krilla's pushes and pops must pair.
    for _ in 0..clips {
        surface.pop();
    }
    surface.pop();
}

fn draw_shape(surface: &mut Surface, shape: &Shape, fonts: &Fonts, clips: &mut usize) {
    match shape {
        Shape::Rect { x, y, w, h, fill: colour } => {
            if let Some(path) = rect_path(*x, *y, *w, *h) {
                surface.set_stroke(None);
                surface.set_fill(Some(fill(*colour)));
                surface.draw_path(&path);
            }
        }
        Shape::Polyline { points, colour, width, dash, .. } => {
            if let Some(path) = polyline_path(points) {
                surface.set_fill(None);
                surface.set_stroke(Some(stroke(*colour, *width, *dash)));
                surface.draw_path(&path);
            }
        }
        Shape::Circle { centre, radius, fill: colour, outline } => {
            if let Some(path) = circle_path(*centre, *radius) {
                surface.set_fill(Some(fill(*colour)));
                surface.set_stroke(outline.map(|(c, w)| stroke(c, w, Dash::Solid)));
                surface.draw_path(&path);
            }
        }
        Shape::Text { at, text, size, colour, anchor, face, rotated } => {
            let width = fonts.width(*face, *size, text);
            let shift = match anchor {
                Anchor::Start => 0.0,
                Anchor::Middle => -width / 2.0,
                Anchor::End => -width,
            };
            if *rotated {
                // A quarter turn counter-clockwise on the page (y down: −90°) about `at`.
                surface.push_transform(&Transform::from_rotate_at(-90.0, at[0], at[1]));
                fonts.draw_text(surface, *face, *size, [at[0] + shift, at[1]], text, *colour);
                surface.pop();
            } else {
                fonts.draw_text(surface, *face, *size, [at[0] + shift, at[1]], text, *colour);
            }
        }
        Shape::BeginClip { x, y, w, h } => {
            // An empty clip rectangle clips everything away: a zero-area path does that too.
            let path = rect_path(*x, *y, w.max(0.0), h.max(0.0)).or_else(|| rect_path(*x, *y, 0.001, 0.001));
            if let Some(path) = path {
                surface.push_clip_path(&path, &FillRule::NonZero);
                *clips += 1;
            }
        }
        Shape::EndClip => {
            if *clips > 0 {
                surface.pop();
                *clips -= 1;
            }
        }
    }
}

/// A one-page PDF of `laid`, the page exactly the plot's size (points).
pub fn plot_pdf(laid: &Laid) -> Result<Vec<u8>, PdfError> {
    let fonts = Fonts::new()?;
    let mut document = Document::new();
    let size =
        Size::from_wh(laid.width, laid.height).ok_or(PdfError::PageSize { width: laid.width, height: laid.height })?;
    let mut page = document.start_page_with(PageSettings::new(size));
    let mut surface = page.surface();
    draw(&mut surface, laid, [0.0, 0.0], &fonts);
    surface.finish();
    page.finish();
    document.finish().map_err(|e| PdfError::Write(format!("{e:?}")))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    /// A hand-made plot: every kind of shape, a clip, rotated and anchored text, both faces.
    pub(crate) fn sample() -> Laid {
        let grey = [90, 90, 90];
        Laid {
            width: 300.0,
            height: 200.0,
            area: [40.0, 20.0, 240.0, 150.0],
            x_range: [0.0, 1.0],
            y_range: [0.0, 1.0],
            shapes: vec![
                Shape::Rect { x: 0.0, y: 0.0, w: 300.0, h: 200.0, fill: [27, 27, 27] },
                Shape::Rect { x: 40.0, y: 20.0, w: 240.0, h: 150.0, fill: [10, 10, 10] },
                Shape::BeginClip { x: 40.0, y: 20.0, w: 240.0, h: 150.0 },
                Shape::Polyline {
                    points: vec![[40.0, 170.0], [160.0, 20.0], [400.0, 100.0]],
                    colour: [255, 34, 17],
                    width: 1.5,
                    dash: Dash::Solid,
                    class: "Phong".into(),
                },
                Shape::Polyline {
                    points: vec![[40.0, 100.0], [280.0, 100.0]],
                    colour: [153, 238, 255],
                    width: 1.0,
                    dash: Dash::Dashed,
                    class: "Blinn-Phong".into(),
                },
                Shape::Polyline {
                    points: vec![[40.0, 60.0], [280.0, 60.0]],
                    colour: grey,
                    width: 1.0,
                    dash: Dash::Dotted,
                    class: "cut-off".into(),
                },
                Shape::Circle {
                    centre: [160.0, 20.0],
                    radius: 4.0,
                    fill: [0, 136, 255],
                    outline: Some(([0, 0, 0], 1.0)),
                },
                Shape::EndClip,
                Shape::Text {
                    at: [160.0, 190.0],
                    text: "θ (degrees)".into(),
                    size: 10.0,
                    colour: [200, 200, 200],
                    anchor: Anchor::Middle,
                    face: Face::Sans,
                    rotated: false,
                },
                Shape::Text {
                    at: [14.0, 95.0],
                    text: "specular ⟨n, h⟩²".into(),
                    size: 10.0,
                    colour: [200, 200, 200],
                    anchor: Anchor::Middle,
                    face: Face::Sans,
                    rotated: true,
                },
                Shape::Text {
                    at: [280.0, 14.0],
                    text: "spec = pow(x, 32)".into(),
                    size: 8.0,
                    colour: [200, 200, 200],
                    anchor: Anchor::End,
                    face: Face::Mono,
                    rotated: false,
                },
            ],
        }
    }

    #[test]
    fn a_hand_made_plot_is_a_one_page_pdf() {
        let bytes = plot_pdf(&sample()).unwrap();
        assert!(bytes.starts_with(b"%PDF-"));
        let text = String::from_utf8_lossy(&bytes);
        assert_eq!(text.matches("/Type/Page/").count(), 1, "one page");
        assert!(text.contains("/MediaBox[0 0 300 200]"), "the page is the plot's size");
        // Both faces, embedded: the sample sets text in each.
        assert!(text.contains("+Ubuntu-Light") && text.contains("+Hack-Regular"));
        assert_eq!(text.matches("/FontFile2").count(), 2, "fonts are embedded");
    }

    #[test]
    fn widths_measure_the_face_and_fall_back() {
        let fonts = Fonts::new().unwrap();
        // Hack is monospaced: every character as wide as another.
        assert!((fonts.width(Face::Mono, 10.0, "iiii") - fonts.width(Face::Mono, 10.0, "MMMM")).abs() < 1e-4);
        assert!(fonts.width(Face::Sans, 10.0, "iiii") < fonts.width(Face::Sans, 10.0, "MMMM"));
        assert!(fonts.width(Face::Sans, 10.0, "⟨") > 0.0, "a character Ubuntu lacks is set in Hack");
        assert_eq!(fonts.runs(Face::Sans, "a⟨b").len(), 3);
    }

    #[test]
    fn an_empty_plot_is_refused_as_a_page() {
        let laid = Laid { width: 0.0, ..sample() };
        assert!(matches!(plot_pdf(&laid), Err(PdfError::PageSize { .. })));
    }
}
