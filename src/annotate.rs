//! The lecturer's pen strokes as plain data, where they land on a view's image, and their
//! rasterisation onto an exported PNG (tiny-skia: antialiased, round caps and joins).
//!
//! A stroke's points are in *image coordinates*: the offset from the centre of its view's
//! render, in units of the render's height. The camera keeps its vertical field of view at
//! any aspect (`Camera::projection_from_view`), so a surface point's offset from the centre
//! scales with the height alone: the same image coordinates are the same surface point at
//! every render size, in the window after a resize, on a projector and in an export. Widths
//! are in the same unit, so a stroke keeps covering the same part of the image.

use image::RgbaImage;

/// A point on a view's image: (x, y) from the render's centre, in render heights (y down).
pub type ImagePoint = [f32; 2];

/// The dark rim every stroke is drawn with, so a colour reads on a bright highlight as on
/// the dark background.
pub const OUTLINE: [u8; 4] = [16, 16, 16, 255];

/// One pen stroke.
#[derive(Debug, Clone, PartialEq)]
pub struct Stroke {
    /// The viewport part it was drawn in (`ViewPart`/`figure::Part` order: A, B, …).
    pub part: usize,
    /// sRGB codes.
    pub colour: [u8; 3],
    /// The line's width in render heights.
    pub width: f32,
    pub points: Vec<ImagePoint>,
}

/// Where a view's render lies in an image (all in that image's pixels): the render's
/// top-left and size, and the rectangle its strokes are clipped to (the part's area).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub origin: [f32; 2],
    pub render: [u32; 2],
    /// x, y, width, height.
    pub clip: [u32; 4],
}

impl Placement {
    /// The pixel position (from the image's top-left, pixel centres at .5) of an image point.
    pub fn to_pixel(&self, p: ImagePoint) -> [f32; 2] {
        let h = self.render[1] as f32;
        [
            self.origin[0] + self.render[0] as f32 / 2.0 + p[0] * h,
            self.origin[1] + self.render[1] as f32 / 2.0 + p[1] * h,
        ]
    }

    /// The image point at a pixel position ([`Self::to_pixel`]'s inverse).
    pub fn to_image(&self, pixel: [f32; 2]) -> ImagePoint {
        let h = (self.render[1] as f32).max(1.0);
        [
            (pixel[0] - self.origin[0] - self.render[0] as f32 / 2.0) / h,
            (pixel[1] - self.origin[1] - self.render[1] as f32 / 2.0) / h,
        ]
    }

    /// A width in render heights as pixels.
    pub fn width_px(&self, width: f32) -> f32 {
        width * self.render[1] as f32
    }
}

/// The outline's total width around a line `width_px` wide: a rim of a fifth of the line on
/// each side, at least one pixel.
pub fn outline_width_px(width_px: f32) -> f32 {
    width_px + 2.0 * (width_px * 0.2).max(1.0)
}

/// Draws each stroke (outline, then colour) onto `image` where its placement puts it,
/// antialiased, clipped to the placement's rectangle. Strokes in a zero-sized placement draw
/// nothing.
pub fn draw(image: &mut RgbaImage, strokes: &[(&Stroke, Placement)]) {
    let (w, h) = image.dimensions();
    let Some(mut layer) = tiny_skia::Pixmap::new(w, h) else { return };
    // One layer per stroke, composited inside its clip: a part's strokes never spill into
    // the next part, and later strokes cover earlier ones.
    for (stroke, place) in strokes {
        layer.fill(tiny_skia::Color::TRANSPARENT);
        let points: Vec<[f32; 2]> = stroke.points.iter().map(|&p| place.to_pixel(p)).collect();
        let width = place.width_px(stroke.width);
        let [r, g, b] = stroke.colour;
        let [or, og, ob, oa] = OUTLINE;
        stroke_on(&mut layer, &points, outline_width_px(width), [or, og, ob, oa]);
        stroke_on(&mut layer, &points, width, [r, g, b, 255]);
        composite(image, &layer, place.clip);
    }
}

/// A polyline with round caps and joins (one point: a dot).
fn stroke_on(layer: &mut tiny_skia::Pixmap, points: &[[f32; 2]], width: f32, rgba: [u8; 4]) {
    let mut paint = tiny_skia::Paint::default();
    paint.set_color_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]);
    paint.anti_alias = true;
    let identity = tiny_skia::Transform::identity();
    if let [p] = points {
        if let Some(dot) = tiny_skia::PathBuilder::from_circle(p[0], p[1], width / 2.0) {
            layer.fill_path(&dot, &paint, tiny_skia::FillRule::Winding, identity, None);
        }
        return;
    }
    let mut path = tiny_skia::PathBuilder::new();
    for (k, p) in points.iter().enumerate() {
        if k == 0 { path.move_to(p[0], p[1]) } else { path.line_to(p[0], p[1]) }
    }
    let Some(path) = path.finish() else { return };
    let line = tiny_skia::Stroke {
        width,
        line_cap: tiny_skia::LineCap::Round,
        line_join: tiny_skia::LineJoin::Round,
        ..Default::default()
    };
    layer.stroke_path(&path, &paint, &line, identity, None);
}

/// The layer (premultiplied) over the image (straight alpha) inside `clip`.
fn composite(image: &mut RgbaImage, layer: &tiny_skia::Pixmap, clip: [u32; 4]) {
    let (w, h) = image.dimensions();
    let [cx, cy, cw, ch] = clip;
    for y in cy.min(h)..cy.saturating_add(ch).min(h) {
        for x in cx.min(w)..cx.saturating_add(cw).min(w) {
            let Some(src) = layer.pixel(x, y) else { continue };
            let a = u32::from(src.alpha());
            if a == 0 {
                continue;
            }
            let dst = image.get_pixel_mut(x, y);
            let s = [src.red(), src.green(), src.blue()];
            let da = u32::from(dst[3]);
            // Source over: colour = s + d (1 − a) in premultiplied terms, then straight again.
            let out_a = a + da * (255 - a) / 255;
            for c in 0..3 {
                let premul = u32::from(s[c]) * 255 + u32::from(dst[c]) * da * (255 - a) / 255;
                dst[c] = (premul / out_a.max(1)).min(255) as u8;
            }
            dst[3] = out_a.min(255) as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn place(w: u32, h: u32) -> Placement {
        Placement { origin: [0.0, 0.0], render: [w, h], clip: [0, 0, w, h] }
    }

    #[test]
    fn image_points_scale_with_the_height_about_the_centre() {
        let small = place(400, 200);
        let p = small.to_image([300.0, 50.0]);
        assert_eq!(p, [0.5, -0.25]);
        // Twice as high and wider: twice as far from the new centre.
        assert_eq!(place(1000, 400).to_pixel(p), [700.0, 100.0]);
        let offset = Placement { origin: [640.0, 10.0], ..small };
        assert_eq!(offset.to_image(offset.to_pixel(p)), p);
        assert_eq!(small.width_px(0.01), 2.0);
    }

    #[test]
    fn a_stroke_is_drawn_with_its_outline_inside_its_clip_only() {
        let grey = image::Rgba([128, 128, 128, 255]);
        let mut image = RgbaImage::from_pixel(100, 50, grey);
        let stroke = Stroke { part: 0, colour: [240, 228, 66], width: 0.1, points: vec![[-0.8, 0.01], [0.8, 0.01]] };
        // Clipped to the left half.
        let p = Placement { clip: [0, 0, 50, 50], ..place(100, 50) };
        draw(&mut image, &[(&stroke, p)]);
        // The line's centre row is the colour, its rim dark, the right half untouched.
        assert_eq!(image.get_pixel(30, 25).0, [240, 228, 66, 255]);
        let rim = image.get_pixel(30, 22).0;
        assert!(rim[0] < 60, "{rim:?}");
        assert_eq!(*image.get_pixel(70, 25), grey);
        assert_eq!(*image.get_pixel(30, 10), grey);
    }

    #[test]
    fn one_point_is_a_dot() {
        let mut image = RgbaImage::from_pixel(20, 20, image::Rgba([0, 0, 0, 255]));
        let stroke = Stroke { part: 0, colour: [255, 255, 255], width: 0.3, points: vec![[0.0, 0.0]] };
        draw(&mut image, &[(&stroke, place(20, 20))]);
        assert_eq!(image.get_pixel(10, 10).0, [255, 255, 255, 255]);
        assert_eq!(image.get_pixel(0, 0).0, [0, 0, 0, 255]);
    }
}
