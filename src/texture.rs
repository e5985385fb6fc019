//! Textures: the project's own wood, loading user images, mip chains, and the bilinear /
//! trilinear filtering that the reference uses to mirror the GPU sampler.

use std::path::{Path, PathBuf};

use glam::DVec3;
use image::RgbaImage;

use crate::files::FileError;
use crate::scene::{Decode, TextureFormat, TextureSource};
use crate::shading::{linear_to_srgb, srgb_to_linear};

#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("texture {path} is not a readable PNG or JPEG image: {reason}")]
    Decode { path: PathBuf, reason: String },
    #[error("texture {path} is {width}×{height}; allowed sizes are 1 to {max} pixels per side")]
    Size { path: PathBuf, width: u32, height: u32, max: u32 },
}

/// Side of the generated wood texture.
pub const WOOD_SIZE: u32 = 512;
/// The shipped floor texture, made by [`generate_wood`] (a test keeps the two equal).
pub const WOOD_PNG: &[u8] = include_bytes!("../assets/wood.png");
/// Side of the generated specular map (half the wood's: it only has to follow the planks).
pub const WOOD_SPECULAR_SIZE: u32 = 256;
/// The shipped specular map, made by [`generate_wood_specular`] (a test keeps the two equal).
pub const WOOD_SPECULAR_PNG: &[u8] = include_bytes!("../assets/textures/wood-specular.png");
/// Largest texture side accepted from a file (larger ones are refused with this limit named).
/// Refused from 16384 up: a 16384² texture is 1 GiB of RGBA before its mips, and no floor
/// at playground sizes shows more than a few thousand texels across.
pub const MAX_TEXTURE_SIDE: u32 = 8192;

/// Loads or makes the texture a source names, as RGBA8 (the stored 8-bit codes).
pub fn load(source: &TextureSource) -> Result<RgbaImage, TextureError> {
    match source {
        TextureSource::Wood => image::load_from_memory_with_format(WOOD_PNG, image::ImageFormat::Png)
            .map(|i| i.to_rgba8())
            .map_err(|e| TextureError::Decode { path: "assets/wood.png".into(), reason: e.to_string() }),
        TextureSource::WoodSpecular => image::load_from_memory_with_format(WOOD_SPECULAR_PNG, image::ImageFormat::Png)
            .map(|i| i.to_rgba8())
            .map_err(|e| TextureError::Decode {
                path: "assets/textures/wood-specular.png".into(),
                reason: e.to_string(),
            }),
        TextureSource::Solid(c) => Ok(RgbaImage::from_pixel(4, 4, image::Rgba([c[0], c[1], c[2], 255]))),
        TextureSource::File(path) => load_file(path),
    }
}

/// Reads a PNG or JPEG; grey, 16-bit and alpha images are converted to RGBA8 on load. The
/// file goes through the capped reader (at most 256 MiB, regular files only) and is decoded
/// under `image::Limits` of [`MAX_TEXTURE_SIDE`]² pixels.
pub fn load_file(path: &Path) -> Result<RgbaImage, TextureError> {
    use image::ImageDecoder as _;
    let bytes = crate::files::read(path, crate::files::Kind::Texture)?;
    let decode = |e: image::ImageError| TextureError::Decode { path: path.to_owned(), reason: e.to_string() };
    let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
        .with_guessed_format()
        .map_err(|e| TextureError::Decode { path: path.to_owned(), reason: e.to_string() })?;
    let mut decoder = reader.into_decoder().map_err(decode)?;
    // The header alone says the size: refused with the limit named before anything is decoded.
    let (width, height) = decoder.dimensions();
    if width == 0 || height == 0 || width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
        return Err(TextureError::Size { path: path.to_owned(), width, height, max: MAX_TEXTURE_SIDE });
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    // RGBA8 at the largest side, plus the decoder's own buffers.
    limits.max_alloc = Some(2 * 4 * u64::from(MAX_TEXTURE_SIDE) * u64::from(MAX_TEXTURE_SIDE));
    decoder.set_limits(limits).map_err(decode)?;
    Ok(image::DynamicImage::from_decoder(decoder).map_err(decode)?.to_rgba8())
}

/// Integer hash to [0, 1) for the wood's lattice noise (deterministic across machines).
fn hash(x: i64, y: i64, seed: i64) -> f64 {
    let mut h = (x.wrapping_mul(374_761_393) ^ y.wrapping_mul(668_265_263) ^ seed.wrapping_mul(2_147_483_647)) as u64;
    h = (h ^ (h >> 13)).wrapping_mul(1_274_126_177);
    h ^= h >> 16;
    (h & 0xFFFF_FFFF) as f64 / 4_294_967_296.0
}

/// Smooth value noise, periodic with `period` lattice cells so the texture tiles.
fn noise(x: f64, y: f64, period: i64, seed: i64) -> f64 {
    let (xi, yi) = (x.floor() as i64, y.floor() as i64);
    let (fx, fy) = (x - x.floor(), y - y.floor());
    let s = |t: f64| t * t * (3.0 - 2.0 * t);
    let h = |i: i64, j: i64| hash(i.rem_euclid(period), j.rem_euclid(period), seed);
    let a = h(xi, yi) + (h(xi + 1, yi) - h(xi, yi)) * s(fx);
    let b = h(xi, yi + 1) + (h(xi + 1, yi + 1) - h(xi, yi + 1)) * s(fx);
    a + (b - a) * s(fy)
}

/// The project's floor texture: four staggered wooden planks with grain, authored in sRGB
/// like any painted texture, seamless under repeat addressing.
pub fn generate_wood(size: u32) -> RgbaImage {
    let planks = 4u32;
    let light = DVec3::new(196.0, 146.0, 94.0);
    let dark = DVec3::new(128.0, 82.0, 46.0);
    let gap = DVec3::new(52.0, 34.0, 22.0);
    RgbaImage::from_fn(size, size, |x, y| {
        let (u, v) = (f64::from(x) / f64::from(size), f64::from(y) / f64::from(size));
        let plank = (v * f64::from(planks)).floor() as i64;
        let within = v * f64::from(planks) - plank as f64;
        // Plank ends staggered by half a length on alternate rows.
        let offset = if plank % 2 == 0 { 0.0 } else { 0.5 };
        let along = (u + offset).rem_euclid(1.0);
        let tone = 0.85 + 0.3 * hash(plank, 0, 7);
        let warp = noise(u * 8.0, v * 8.0, 8, 3 + plank) * 2.0 + noise(u * 32.0, v * 32.0, 32, 11) * 0.4;
        let grain = ((within * 6.0 + warp) * std::f64::consts::TAU).sin() * 0.5 + 0.5;
        let fine = noise(u * 128.0, v * 16.0, 128, 5 + plank);
        let t = (0.55 * grain + 0.45 * fine).clamp(0.0, 1.0);
        let mut c = (dark + (light - dark) * t) * tone;
        let edge = within.min(1.0 - within) * f64::from(size) / f64::from(planks);
        let end = along.min(1.0 - along) * f64::from(size);
        if edge < 1.5 || end < 1.5 {
            c = gap;
        }
        let c = c.clamp(DVec3::ZERO, DVec3::splat(255.0));
        image::Rgba([c.x.round() as u8, c.y.round() as u8, c.z.round() as u8, 255])
    })
}

/// The wood's specular map: grey, matte (0) in the plank gaps and shiny along the planks
/// with the grain (codes 64..=192, mid-greys on purpose: there an sRGB decode visibly darkens
/// them), aligned with [`generate_wood`] at the same UVs and seamless under repeat.
pub fn generate_wood_specular(size: u32) -> RgbaImage {
    let planks = 4.0;
    // Distances in the wood's texels, so the gaps line up at any size.
    let to_wood = f64::from(WOOD_SIZE);
    RgbaImage::from_fn(size, size, |x, y| {
        let (u, v) = ((f64::from(x) + 0.5) / f64::from(size), (f64::from(y) + 0.5) / f64::from(size));
        let plank = (v * planks).floor() as i64;
        let within = v * planks - plank as f64;
        let offset = if plank % 2 == 0 { 0.0 } else { 0.5 };
        let along = (u + offset).rem_euclid(1.0);
        let warp = noise(u * 8.0, v * 8.0, 8, 3 + plank) * 2.0;
        let grain = ((within * 6.0 + warp) * std::f64::consts::TAU).sin() * 0.5 + 0.5;
        let edge = within.min(1.0 - within) * to_wood / planks;
        let end = along.min(1.0 - along) * to_wood;
        let value = if edge < 2.0 || end < 2.0 { 0.0 } else { 64.0 + 128.0 * grain };
        let c = value.round().clamp(0.0, 255.0) as u8;
        image::Rgba([c, c, c, 255])
    })
}

/// Whether the params treat the texture's codes as sRGB-encoded, so its mips are averaged in
/// linear light (averaging sRGB codes darkens distant texture).
pub fn mips_in_linear_light(format: TextureFormat, decode: Decode) -> bool {
    format == TextureFormat::Srgb || decode != Decode::None
}

/// The full mip chain of `base`, each level a 2×2 box filter of the previous one.
pub fn mip_chain(base: &RgbaImage, linear_light: bool) -> Vec<RgbaImage> {
    let to_lin: Vec<f64> = (0..256)
        .map(|c| if linear_light { srgb_to_linear(f64::from(c) / 255.0) } else { f64::from(c) / 255.0 })
        .collect();
    let from_lin = |x: f64| -> u8 {
        let x = if linear_light { linear_to_srgb(x) } else { x };
        (x.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    let mut levels = vec![base.clone()];
    while let Some(prev) = levels.last() {
        let (w, h) = prev.dimensions();
        if w == 1 && h == 1 {
            break;
        }
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let next = RgbaImage::from_fn(nw, nh, |x, y| {
            let mut sum = [0.0f64; 4];
            let mut count = 0.0;
            for dy in 0..2 {
                for dx in 0..2 {
                    let (sx, sy) = ((2 * x + dx).min(w - 1), (2 * y + dy).min(h - 1));
                    let p = prev.get_pixel(sx, sy).0;
                    for c in 0..3 {
                        sum[c] += to_lin[usize::from(p[c])];
                    }
                    sum[3] += f64::from(p[3]) / 255.0;
                    count += 1.0;
                }
            }
            image::Rgba([
                from_lin(sum[0] / count),
                from_lin(sum[1] / count),
                from_lin(sum[2] / count),
                ((sum[3] / count).clamp(0.0, 1.0) * 255.0).round() as u8,
            ])
        });
        levels.push(next);
    }
    levels
}

/// One mip level as the sampler sees its texels: after the format's hardware decode.
#[derive(Debug, Clone)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<DVec3>,
}

/// A mip chain ready for filtering on the CPU, mirroring a repeat / linear / linear sampler.
#[derive(Debug, Clone)]
pub struct Sampled {
    pub levels: Vec<Level>,
}

impl Sampled {
    pub fn new(levels: &[RgbaImage], format: TextureFormat) -> Self {
        let decode: Vec<f64> = (0..256)
            .map(|c| {
                let x = f64::from(c) / 255.0;
                if format == TextureFormat::Srgb { srgb_to_linear(x) } else { x }
            })
            .collect();
        let levels = levels
            .iter()
            .map(|img| Level {
                width: img.width(),
                height: img.height(),
                texels: img
                    .pixels()
                    .map(|p| {
                        DVec3::new(decode[usize::from(p[0])], decode[usize::from(p[1])], decode[usize::from(p[2])])
                    })
                    .collect(),
            })
            .collect();
        Self { levels }
    }

    /// Bilinear filtering of one level with repeat addressing (texel centres at +0.5).
    pub fn bilinear(&self, level: usize, uv: [f64; 2]) -> DVec3 {
        let Some(lv) = self.levels.get(level.min(self.levels.len().saturating_sub(1))) else {
            return DVec3::ONE;
        };
        let (w, h) = (i64::from(lv.width), i64::from(lv.height));
        let x = uv[0] * w as f64 - 0.5;
        let y = uv[1] * h as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let texel = |i: i64, j: i64| lv.texels[(j.rem_euclid(h) * w + i.rem_euclid(w)) as usize];
        let (i, j) = (x0 as i64, y0 as i64);
        let a = texel(i, j).lerp(texel(i + 1, j), fx);
        let b = texel(i, j + 1).lerp(texel(i + 1, j + 1), fx);
        a.lerp(b, fy)
    }

    /// Trilinear filtering at level of detail `lod` (log2 of the footprint in base texels).
    pub fn trilinear(&self, uv: [f64; 2], lod: f64) -> DVec3 {
        let max = (self.levels.len() - 1) as f64;
        let lod = lod.clamp(0.0, max);
        let l0 = lod.floor();
        let f = lod - l0;
        let a = self.bilinear(l0 as usize, uv);
        if f == 0.0 {
            return a;
        }
        a.lerp(self.bilinear(l0 as usize + 1, uv), f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_light_mips_keep_brightness() {
        // A black/white checker averages to linear 0.5 = sRGB code 188, not code 128.
        let img = RgbaImage::from_fn(2, 2, |x, y| {
            let v = if (x + y) % 2 == 0 { 255 } else { 0 };
            image::Rgba([v, v, v, 255])
        });
        let lin = mip_chain(&img, true);
        let raw = mip_chain(&img, false);
        assert_eq!(lin.len(), 2);
        assert_eq!(lin[1].get_pixel(0, 0)[0], 188);
        assert_eq!(raw[1].get_pixel(0, 0)[0], 128);
    }

    #[test]
    fn wood_tiles_seamlessly_and_is_deterministic() {
        let a = generate_wood(64);
        assert_eq!(a, generate_wood(64));
        // Opposite edges are close (continuous under repeat addressing), ignoring plank gaps.
        let mut diff = 0.0;
        for y in 0..64 {
            let (l, r) = (a.get_pixel(0, y), a.get_pixel(63, y));
            diff += (f64::from(l[0]) - f64::from(r[0])).abs();
        }
        assert!(diff / 64.0 < 40.0, "mean edge difference {}", diff / 64.0);
    }

    /// `UPDATE_ASSETS=1 cargo test shipped_wood` rewrites the asset from the generator.
    #[test]
    fn shipped_wood_matches_generator() {
        let made = generate_wood(WOOD_SIZE);
        if std::env::var_os("UPDATE_ASSETS").is_some() {
            made.save(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/wood.png")).unwrap();
        }
        let shipped = load(&TextureSource::Wood).unwrap();
        assert!(shipped == made, "assets/wood.png differs from generate_wood(); run with UPDATE_ASSETS=1");
    }

    /// `UPDATE_ASSETS=1 cargo test shipped_wood_specular` rewrites the asset.
    #[test]
    fn shipped_wood_specular_matches_generator() {
        let made = generate_wood_specular(WOOD_SPECULAR_SIZE);
        if std::env::var_os("UPDATE_ASSETS").is_some() {
            // Stored grey (a quarter of the bytes); loading expands it to the same RGBA.
            let grey = image::DynamicImage::ImageRgba8(made.clone()).to_luma8();
            grey.save(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/textures/wood-specular.png")).unwrap();
        }
        let shipped = load(&TextureSource::WoodSpecular).unwrap();
        assert!(shipped.as_raw() == made.as_raw(), "wood-specular.png differs from generate_wood_specular()");
        // Mid-greys and matte gaps both present (the sRGB mistake needs values inside 0..1).
        let reds: Vec<u8> = made.pixels().map(|p| p[0]).collect();
        assert!(reds.contains(&0) && reds.iter().any(|&r| (100..160).contains(&r)));
        assert!(reds.iter().all(|&r| r == 0 || (64..=192).contains(&r)));
    }

    #[test]
    fn bilinear_repeats() {
        let img = RgbaImage::from_fn(2, 1, |x, _| image::Rgba([if x == 0 { 0 } else { 255 }, 0, 0, 255]));
        let s = Sampled::new(&[img], TextureFormat::Unorm);
        // At u = 0 the sample sits between texel 1 (wrapped) and texel 0.
        assert!((s.bilinear(0, [0.0, 0.5]).x - 0.5).abs() < 1e-12);
        assert!((s.bilinear(0, [0.25, 0.5]).x - 0.0).abs() < 1e-12);
    }
}
