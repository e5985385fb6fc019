//! A laid-out plot drawn into pixels (sweep frames): every [`Shape`] with tiny-skia
//! (antialiased fills and strokes, dashes, clipping through a mask) and text with ab_glyph in
//! egui's own fonts, so a PNG shows the layout the SVG and PDF show.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use image::RgbaImage;
use tiny_skia::{FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, Stroke, StrokeDash, Transform};

use super::model::{Dash, Rgb};
use super::shapes::{Anchor, Face, Laid, Shape};

/// `laid` at its size (rounded up to whole pixels), one output unit per pixel.
pub fn draw(laid: &Laid) -> RgbaImage {
    let (w, h) = (laid.width.ceil().max(1.0) as u32, laid.height.ceil().max(1.0) as u32);
    let Some(mut pixmap) = Pixmap::new(w, h) else { return RgbaImage::new(w, h) };
    let mut clips: Vec<Mask> = Vec::new();
    for shape in &laid.shapes {
        let mask = clips.last();
        match shape {
            Shape::Rect { x, y, w, h, fill } => {
                if let Some(r) = tiny_skia::Rect::from_xywh(*x, *y, *w, *h) {
                    pixmap.fill_rect(r, &paint(*fill), Transform::identity(), mask);
                }
            }
            Shape::Polyline { points, colour, width, dash, .. } => {
                polyline(&mut pixmap, points, *colour, *width, *dash, mask)
            }
            Shape::Circle { centre, radius, fill, outline } => {
                let Some(path) = PathBuilder::from_circle(centre[0], centre[1], *radius) else { continue };
                pixmap.fill_path(&path, &paint(*fill), FillRule::Winding, Transform::identity(), mask);
                if let Some((colour, width)) = outline {
                    let stroke = Stroke { width: *width, ..Stroke::default() };
                    pixmap.stroke_path(&path, &paint(*colour), &stroke, Transform::identity(), mask);
                }
            }
            Shape::Text { at, text, size, colour, anchor, face, rotated } => {
                let style = TextStyle { size: *size, colour: *colour, anchor: *anchor, face: *face, rotated: *rotated };
                draw_text(&mut pixmap, *at, text, style, mask);
            }
            Shape::BeginClip { x, y, w: cw, h: ch } => {
                // The pixmap's size, never zero.
                let Some(mut clip) = Mask::new(w, h) else { continue };
                if let Some(r) = tiny_skia::Rect::from_xywh(*x, *y, *cw, *ch) {
                    clip.fill_path(&PathBuilder::from_rect(r), FillRule::Winding, false, Transform::identity());
                }
                clips.push(clip);
            }
            Shape::EndClip => {
                clips.pop();
            }
        }
    }
    // Every pixel is opaque where the plot's background covers it; demultiply for the rest.
    RgbaImage::from_raw(w, h, pixmap.take_demultiplied()).unwrap_or_else(|| RgbaImage::new(w, h))
}

fn paint(c: Rgb) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(c[0], c[1], c[2], 255);
    paint.anti_alias = true;
    paint
}

fn polyline(pixmap: &mut Pixmap, points: &[[f64; 2]], colour: Rgb, width: f32, dash: Dash, mask: Option<&Mask>) {
    let mut builder = PathBuilder::new();
    for (i, p) in points.iter().filter(|p| p[0].is_finite() && p[1].is_finite()).enumerate() {
        let (x, y) = (p[0] as f32, p[1] as f32);
        if i == 0 { builder.move_to(x, y) } else { builder.line_to(x, y) }
    }
    let Some(path) = builder.finish() else { return };
    let pattern = super::shapes::dash_pattern(dash, width);
    let stroke = Stroke {
        width,
        line_cap: if pattern.is_some_and(|(_, round)| round) { LineCap::Round } else { LineCap::Butt },
        line_join: LineJoin::Round,
        dash: pattern.and_then(|(array, _)| StrokeDash::new(array.to_vec(), 0.0)),
        ..Stroke::default()
    };
    pixmap.stroke_path(&path, &paint(colour), &stroke, Transform::identity(), mask);
}

#[derive(Clone, Copy)]
struct TextStyle {
    size: f32,
    colour: Rgb,
    anchor: Anchor,
    face: Face,
    rotated: bool,
}

fn face_font(face: Face) -> Option<FontRef<'static>> {
    match face {
        Face::Sans => crate::figure::font(),
        Face::Mono => FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR).ok(),
    }
}

/// One line of text with its baseline at `at`; `size` is the em, as SVG's font-size.
fn draw_text(pixmap: &mut Pixmap, at: [f32; 2], text: &str, style: TextStyle, mask: Option<&Mask>) {
    let Some(font) = face_font(style.face) else { return };
    // ab_glyph's scale is the font's ascent-to-descent height; the em is a part of it.
    let em_to_height = font.units_per_em().map_or(1.0, |upem| font.height_unscaled() / upem);
    let scale = PxScale::from(style.size * em_to_height);
    let scaled = font.as_scaled(scale);
    let width: f32 = text.chars().map(|c| scaled.h_advance(scaled.glyph_id(c))).sum();
    let start = match style.anchor {
        Anchor::Start => 0.0,
        Anchor::Middle => -width / 2.0,
        Anchor::End => -width,
    };
    let (pw, ph) = (pixmap.width() as i64, pixmap.height() as i64);
    let mut caret = point(start, 0.0);
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            caret.x += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(scale, caret);
        caret.x += scaled.h_advance(id);
        previous = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else { continue };
        let b = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            // (dx, dy) from the baseline's start; a quarter turn counter-clockwise (y down)
            // takes it to (dy, −dx).
            let (dx, dy) = (b.min.x + gx as f32, b.min.y + gy as f32);
            let (dx, dy) = if style.rotated { (dy, -dx - 1.0) } else { (dx, dy) };
            let (x, y) = ((at[0] + dx).round() as i64, (at[1] + dy).round() as i64);
            if x < 0 || y < 0 || x >= pw || y >= ph {
                return;
            }
            let i = (y * pw + x) as usize;
            let clip = mask.map_or(1.0, |m| f32::from(m.data()[i]) / 255.0);
            blend(pixmap, i, style.colour, coverage * clip);
        });
    }
}

/// Blends an opaque colour with coverage `alpha` into premultiplied pixel `i`.
fn blend(pixmap: &mut Pixmap, i: usize, colour: Rgb, alpha: f32) {
    let a = alpha.clamp(0.0, 1.0);
    let Some(px) = pixmap.pixels_mut().get_mut(i) else { return };
    let mix = |old: u8, new: u8| (f32::from(old) * (1.0 - a) + f32::from(new) * a).round() as u8;
    let alpha_out = mix(px.alpha(), 255);
    let (r, g, b) = (mix(px.red(), colour[0]), mix(px.green(), colour[1]), mix(px.blue(), colour[2]));
    // Premultiplied: no channel above alpha.
    if let Some(c) =
        tiny_skia::PremultipliedColorU8::from_rgba(r.min(alpha_out), g.min(alpha_out), b.min(alpha_out), alpha_out)
    {
        *px = c;
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    const BG: Rgb = [10, 20, 30];
    const RED: Rgb = [255, 0, 0];

    fn laid(shapes: Vec<Shape>) -> Laid {
        let mut all = vec![Shape::Rect { x: 0.0, y: 0.0, w: 100.0, h: 60.0, fill: BG }];
        all.extend(shapes);
        Laid {
            width: 100.0,
            height: 60.0,
            area: [0.0, 0.0, 100.0, 60.0],
            x_range: [0.0, 1.0],
            y_range: [0.0, 1.0],
            shapes: all,
        }
    }

    fn rgb(image: &RgbaImage, x: u32, y: u32) -> Rgb {
        let p = image.get_pixel(x, y).0;
        [p[0], p[1], p[2]]
    }

    fn line(dash: Dash) -> Shape {
        Shape::Polyline { points: vec![[0.0, 30.0], [100.0, 30.0]], colour: RED, width: 3.0, dash, class: "c".into() }
    }

    #[test]
    fn rects_lines_dashes_and_clips() {
        let image = draw(&laid(vec![line(Dash::Solid)]));
        assert_eq!(image.dimensions(), (100, 60));
        assert_eq!(rgb(&image, 5, 5), BG);
        assert!(image.pixels().all(|p| p.0[3] == 255));
        let row: Vec<Rgb> = (0..100).map(|x| rgb(&image, x, 30)).collect();
        assert!(row.iter().all(|c| *c == RED), "a solid line covers its row");
        let dashed = draw(&laid(vec![line(Dash::Dashed)]));
        let red = (0..100).filter(|x| rgb(&dashed, *x, 30) == RED).count();
        assert!((30..90).contains(&red), "a dashed line has gaps: {red} of 100 red");
        let dotted = draw(&laid(vec![line(Dash::Dotted)]));
        let red_dots = (0..100).filter(|x| rgb(&dotted, *x, 30)[0] > 128).count();
        assert!(red_dots < red, "dots cover less than dashes: {red_dots} vs {red}");
        // Clipped to the left half: nothing red right of it, and drawing resumes after EndClip.
        let clipped = draw(&laid(vec![
            Shape::BeginClip { x: 0.0, y: 0.0, w: 50.0, h: 60.0 },
            line(Dash::Solid),
            Shape::EndClip,
            Shape::Circle { centre: [80.0, 10.0], radius: 5.0, fill: RED, outline: None },
        ]));
        assert_eq!(rgb(&clipped, 25, 30), RED);
        assert_eq!(rgb(&clipped, 75, 30), BG);
        assert_eq!(rgb(&clipped, 80, 10), RED);
        assert_eq!(rgb(&clipped, 80, 20), BG);
    }

    fn text_bounds(image: &RgbaImage) -> Option<(u32, u32, u32, u32)> {
        let on: Vec<(u32, u32)> =
            image.enumerate_pixels().filter(|(_, _, p)| p.0[0] > 128 && p.0[1] < 100).map(|(x, y, _)| (x, y)).collect();
        let xs = on.iter().map(|p| p.0);
        let ys = on.iter().map(|p| p.1);
        Some((xs.clone().min()?, ys.clone().min()?, xs.max()?, ys.max()?))
    }

    fn text(anchor: Anchor, face: Face, rotated: bool) -> Shape {
        Shape::Text { at: [50.0, 40.0], text: "Blinn 32".into(), size: 14.0, colour: RED, anchor, face, rotated }
    }

    #[test]
    fn text_is_anchored_at_its_baseline_and_turns_a_quarter() {
        let (x0, y0, x1, y1) = text_bounds(&draw(&laid(vec![text(Anchor::Start, Face::Sans, false)]))).unwrap();
        assert!((49..=52).contains(&x0), "starts at x = 50: {x0}");
        assert!(y1 <= 41 && y0 >= 28, "above the baseline at y = 40, about an em high: {y0}..{y1}");
        let (w, h) = (x1 - x0, y1 - y0);
        assert!(w > 2 * h, "a line of text is wide: {w}×{h}");
        let (e0, _, e1, _) = text_bounds(&draw(&laid(vec![text(Anchor::End, Face::Sans, false)]))).unwrap();
        assert!((48..=51).contains(&e1) && e0 < 45, "ends at x = 50: {e0}..{e1}");
        let (m0, _, m1, _) = text_bounds(&draw(&laid(vec![text(Anchor::Middle, Face::Sans, false)]))).unwrap();
        assert!((m0 + m1) / 2 >= 48 && (m0 + m1) / 2 <= 52, "centred on x = 50: {m0}..{m1}");
        // Rotated: it runs upwards from (50, 40), left of x = 50 (the glyphs' tops point left).
        let (r0, ry0, r1, ry1) = text_bounds(&draw(&laid(vec![text(Anchor::Start, Face::Sans, true)]))).unwrap();
        assert!(ry1 - ry0 > 2 * (r1 - r0), "a turned line is tall: {}×{}", r1 - r0, ry1 - ry0);
        assert!(ry1 <= 41 && r1 <= 51 && r0 >= 36, "{r0},{ry0}..{r1},{ry1}");
        // Hack (monospace) gives an i the width of any letter; Ubuntu Light does not.
        let width_of = |face| {
            let shape = Shape::Text {
                at: [5.0, 40.0],
                text: "iiiiii".into(),
                size: 14.0,
                colour: RED,
                anchor: Anchor::Start,
                face,
                rotated: false,
            };
            let (a, _, b, _) = text_bounds(&draw(&laid(vec![shape]))).unwrap();
            b - a
        };
        assert!(
            width_of(Face::Mono) > 2 * width_of(Face::Sans),
            "{} vs {}",
            width_of(Face::Mono),
            width_of(Face::Sans)
        );
    }
}
