//! NVIDIA's ꟻLIP between views A and B (the `nv-flip` crate): a perceptual error per pixel in
//! 0..1, shown in ꟻLIP's own magma colours. Computed from the codes as displayed (ꟻLIP takes
//! sRGB-encoded images, and the codes are what the screen shows), so it answers "how visible
//! is the change" where the heat maps answer "how large is it".

use std::sync::OnceLock;

use image::{Rgba, RgbaImage};

/// A ꟻLIP error map of two images of one size.
#[derive(Debug, Clone, PartialEq)]
pub struct FlipMap {
    pub width: u32,
    pub height: u32,
    /// Row-major from the top left, each in 0..1.
    pub values: Vec<f32>,
    /// The mean over the image (ꟻLIP's usual summary).
    pub mean: f64,
}

/// ꟻLIP of `test` against `reference` at the default 67 pixels per degree; `None` when the
/// sizes differ or an image is empty.
pub fn flip_map(reference: &RgbaImage, test: &RgbaImage) -> Option<FlipMap> {
    let (w, h) = reference.dimensions();
    if test.dimensions() != (w, h) || w == 0 || h == 0 {
        return None;
    }
    let rgb = |img: &RgbaImage| -> Vec<u8> { img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect() };
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(test));
    let error = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let values = error.to_vec();
    let mean = values.iter().map(|v| f64::from(*v)).sum::<f64>() / values.len() as f64;
    Some(FlipMap { width: w, height: h, values, mean })
}

/// ꟻLIP's magma table, 256 entries (made once; the C++ side builds it on each call).
fn magma() -> &'static [[u8; 3]] {
    static TABLE: OnceLock<Vec<[u8; 3]>> = OnceLock::new();
    TABLE.get_or_init(|| nv_flip::magma_lut().to_vec().chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// The magma colour of `t` in 0..1 (clamped), as ꟻLIP's own tool maps it.
pub fn magma_color(t: f64) -> Rgba<u8> {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 1.0 };
    let table = magma();
    let [r, g, b] = table[((t * 255.0).round() as usize).min(table.len() - 1)];
    Rgba([r, g, b, 255])
}

impl FlipMap {
    /// The map in magma colours.
    pub fn to_image(&self) -> RgbaImage {
        let mut out = RgbaImage::new(self.width, self.height);
        for (pixel, v) in out.pixels_mut().zip(&self.values) {
            *pixel = magma_color(f64::from(*v));
        }
        out
    }
}
