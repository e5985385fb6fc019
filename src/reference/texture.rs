//! The reference's own texture sampling: a mip chain built here from the decoded base image
//! and kept in f64 (no 8-bit rounding between levels), filtered bilinearly within and
//! linearly between levels with repeat addressing. A second implementation on purpose:
//! `texture::mip_chain` and `texture::Sampled` are what the GPU path uses and what this checks.

use glam::DVec3;
use image::RgbaImage;

use crate::scene::{Decode, TextureFormat};
use crate::shading::{linear_to_srgb, srgb_to_linear};

/// Whether the params say the texture's codes are sRGB-encoded (an sRGB format or the
/// shader's pow decode), so that its mips must be averaged in linear light: averaging the
/// codes themselves darkens every texture with contrast in the distance.
pub fn mips_average_light(format: TextureFormat, decode: Decode) -> bool {
    matches!(format, TextureFormat::Srgb) || matches!(decode, Decode::Pow)
}

/// One level in the space its texels are averaged in (linear light or codes / 255).
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<DVec3>,
}

impl Level {
    fn at(&self, x: u32, y: u32) -> DVec3 {
        self.texels[(y * self.width + x) as usize]
    }

    /// The next smaller level: each texel the mean of the up to 2 × 2 texels it covers
    /// (sides halve, rounding down, to at least 1, as every GPU's mip sizes do).
    fn halved(&self) -> Level {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let xs: Vec<u32> = [2 * x, 2 * x + 1].into_iter().filter(|&i| i < self.width).collect();
                let ys: Vec<u32> = [2 * y, 2 * y + 1].into_iter().filter(|&j| j < self.height).collect();
                let sum: DVec3 =
                    ys.iter().flat_map(|&j| xs.iter().map(move |&i| (i, j))).map(|(i, j)| self.at(i, j)).sum();
                texels.push(sum / (xs.len() * ys.len()) as f64);
            }
        }
        Level { width: w, height: h, texels }
    }
}

/// A texture as the reference samples it.
#[derive(Debug, Clone)]
pub struct MipTexture {
    /// Level 0 is the base image; the last level is 1 × 1.
    levels: Vec<Level>,
    average_light: bool,
    format: TextureFormat,
}

impl MipTexture {
    /// The full chain of `base` (its stored RGBA8 codes), averaged in linear light when
    /// `average_light`, sampled through `format` (an sRGB format decodes each texel).
    pub fn new(base: &RgbaImage, format: TextureFormat, average_light: bool) -> Self {
        let to_space = |c: u8| {
            let x = f64::from(c) / 255.0;
            if average_light { srgb_to_linear(x) } else { x }
        };
        let texels = base.pixels().map(|p| DVec3::new(to_space(p[0]), to_space(p[1]), to_space(p[2]))).collect();
        let mut levels = vec![Level { width: base.width(), height: base.height(), texels }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = last.halved();
            levels.push(next);
        }
        Self { levels, average_light, format }
    }

    /// The levels in their averaging space.
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// The level's texel as a stored code in 0..1: what an RGBA8 mip level should hold.
    pub fn stored(&self, value: DVec3) -> DVec3 {
        let f = |x: f64| if self.average_light { linear_to_srgb(x) } else { x };
        DVec3::new(f(value.x), f(value.y), f(value.z))
    }

    /// What the sampler reads for one texel: the stored code through the format's decode.
    fn sampled(&self, value: DVec3) -> DVec3 {
        match (self.format, self.average_light) {
            // Linear light in, sRGB decode out: the two cancel.
            (TextureFormat::Srgb, true) => value,
            (TextureFormat::Srgb, false) => {
                DVec3::new(srgb_to_linear(value.x), srgb_to_linear(value.y), srgb_to_linear(value.z))
            }
            (TextureFormat::Unorm, _) => self.stored(value),
        }
    }

    /// Size of the base level in texels.
    pub fn size(&self) -> (f64, f64) {
        self.levels.first().map_or((1.0, 1.0), |l| (f64::from(l.width), f64::from(l.height)))
    }

    /// Bilinear filtering of one level with repeat addressing, texel centres at +0.5.
    pub fn bilinear(&self, level: usize, uv: [f64; 2]) -> DVec3 {
        let Some(lv) = self.levels.get(level.min(self.levels.len().saturating_sub(1))) else {
            return DVec3::ONE;
        };
        let (w, h) = (f64::from(lv.width), f64::from(lv.height));
        let (x, y) = (uv[0] * w - 0.5, uv[1] * h - 0.5);
        let (fx, fy) = (x - x.floor(), y - y.floor());
        let wrap = |i: f64, n: f64| i.rem_euclid(n) as u32;
        let (x0, y0) = (wrap(x.floor(), w), wrap(y.floor(), h));
        let (x1, y1) = (wrap(x.floor() + 1.0, w), wrap(y.floor() + 1.0, h));
        let t = |i, j| self.sampled(lv.at(i, j));
        let top = t(x0, y0) * (1.0 - fx) + t(x1, y0) * fx;
        let bottom = t(x0, y1) * (1.0 - fx) + t(x1, y1) * fx;
        top * (1.0 - fy) + bottom * fy
    }

    /// Trilinear filtering at level of detail `lod` (log2 of the footprint in base texels),
    /// clamped to the chain.
    pub fn trilinear(&self, uv: [f64; 2], lod: f64) -> DVec3 {
        let last = self.levels.len().saturating_sub(1) as f64;
        let lod = lod.clamp(0.0, last);
        let below = lod.floor();
        let f = lod - below;
        let a = self.bilinear(below as usize, uv);
        if f == 0.0 { a } else { a * (1.0 - f) + self.bilinear(below as usize + 1, uv) * f }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(side: u32) -> RgbaImage {
        RgbaImage::from_fn(side, side, |x, y| {
            let v = if (x + y) % 2 == 0 { 255 } else { 0 };
            image::Rgba([v, v, v, 255])
        })
    }

    #[test]
    fn a_checker_averages_to_half_the_light() {
        // Black and white average to linear 0.5 (sRGB code 187.5) in light, to code 127.5
        // when the codes are averaged.
        let light = MipTexture::new(&checker(4), TextureFormat::Srgb, true);
        let codes = MipTexture::new(&checker(4), TextureFormat::Unorm, false);
        assert_eq!(light.levels().len(), 3);
        for level in &light.levels()[1..] {
            assert!(level.texels.iter().all(|t| (light.stored(*t).x * 255.0 - 187.516).abs() < 1e-3));
        }
        assert!(codes.levels()[2].texels.iter().all(|t| (t.x * 255.0 - 127.5).abs() < 1e-12));
        // Through the sRGB format the sampler reads the light itself.
        assert!((light.trilinear([0.3, 0.7], 9.0).x - 0.5).abs() < 1e-12);
    }

    #[test]
    fn odd_sides_halve_down_and_bilinear_repeats() {
        let img = RgbaImage::from_fn(5, 3, |x, _| image::Rgba([if x == 0 { 0 } else { 255 }, 0, 0, 255]));
        let t = MipTexture::new(&img, TextureFormat::Unorm, false);
        let sides: Vec<(u32, u32)> = t.levels().iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sides, [(5, 3), (2, 1), (1, 1)]);
        // Between the last texel (wrapped) and the first: u = 0 is their midpoint.
        assert!((t.bilinear(0, [0.0, 0.5]).x - 0.5).abs() < 1e-12);
        assert!((t.bilinear(0, [0.1, 0.5]).x - 0.0).abs() < 1e-12);
    }
}
