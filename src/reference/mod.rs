//! The f64 reference renderer: ray-casts the exact shapes (analytic spheres and plane, exact
//! normals) through the pixel centres the rasteriser uses, coloured by [`crate::shading`].
//! No wgpu here.
//!
//! An oracle must not share the code it checks: the rays come from the camera's definition
//! ([`camera`], no view or projection matrix), the UVs from the shapes' definitions
//! ([`shapes`], not `mesh.rs`), the mips and the filter from the decoded base image
//! ([`texture`], not `texture::mip_chain` or `texture::Sampled`). Only the lecture's formulas
//! (`shading.rs`, checked on their own by the stability harness and hand-computed pixels),
//! the scene's constants and the image loader are shared with the GPU path.

pub mod bvh;
pub mod camera;
mod error;
pub mod exact;
pub mod shapes;
pub mod texture;

pub use camera::Rays;
pub use error::ReferenceError;

use glam::DVec3;
use image::RgbaImage;

use crate::scene::{BACKGROUND_CODE, Object, Params, ROW_CENTRES, ROW_RADIUS, SpecularModel, TargetFormat};
use crate::shading::{self, Surface, decode_texture, encode_output, linear_to_srgb, srgb_to_linear};
use texture::MipTexture;

/// How each pixel is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// One ray through the pixel centre (the shading tests).
    Centre,
    /// The mean of `n × n` rays on a regular grid inside the pixel (silhouettes, MSAA and
    /// texture filtering).
    Supersampled(u32),
}

/// A reference image with what the tests need to judge a GPU image against it.
#[derive(Debug, Clone)]
pub struct ReferenceImage {
    pub width: u32,
    pub height: u32,
    /// The stored value in code units (0..255) before rounding, per pixel and channel.
    pub values: Vec<[f64; 3]>,
    /// Which piece of the image each pixel centre belongs to: object, cel band, Phong's
    /// cut-off side. A change between neighbours marks a discontinuity.
    pub region: Vec<u32>,
    /// The view depth of each pixel centre's hit (infinite on the background): a model
    /// occluding itself has silhouettes inside one object, found as depth steps.
    pub depth: Vec<f64>,
    /// Depth per pixel width at unit depth (`2 tan(fov_y / 2) / height`).
    pub footprint: f64,
}

impl ReferenceImage {
    /// The 8-bit image the reference says a GPU should write.
    pub fn to_rgba(&self) -> RgbaImage {
        RgbaImage::from_fn(self.width, self.height, |x, y| {
            let v = self.values[(y * self.width + x) as usize];
            let c = |x: f64| x.round().clamp(0.0, 255.0) as u8;
            image::Rgba([c(v[0]), c(v[1]), c(v[2]), 255])
        })
    }

    /// Pixels whose centre lies within `radius` pixels of a boundary between two regions for
    /// which `differ(a, b)` holds; the boundary runs midway between neighbouring centres.
    fn edge_mask(&self, radius: u32, differ: impl Fn(usize, usize) -> bool) -> Vec<bool> {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        let r = i64::from(radius);
        let at = |x: i64, y: i64| (y * w + x) as usize;
        let mut edge = vec![false; self.region.len()];
        let mut mark = |x0: i64, x1: i64, y0: i64, y1: i64| {
            for yy in y0.max(0)..=y1.min(h - 1) {
                for xx in x0.max(0)..=x1.min(w - 1) {
                    edge[(yy * w + xx) as usize] = true;
                }
            }
        };
        for y in 0..h {
            for x in 0..w {
                let c = at(x, y);
                // An edge between x and x + 1 is 0.5 px from both centres: centres up to
                // `radius` away are x − radius + 1 ..= x + radius.
                if x + 1 < w && differ(at(x + 1, y), c) {
                    mark(x - r + 1, x + r, y - r + 1, y + r - 1);
                }
                if y + 1 < h && differ(at(x, y + 1), c) {
                    mark(x - r + 1, x + r - 1, y - r + 1, y + r);
                }
            }
        }
        edge
    }

    /// Pixels within `radius` pixels of a silhouette (object against background or another
    /// object), where the tessellated mesh and the exact shape legitimately disagree.
    pub fn silhouette_mask(&self, radius: u32) -> Vec<bool> {
        self.edge_mask(radius, |a, b| {
            let (ra, rb) = (self.region[a], self.region[b]);
            ra / REGION_OBJECT != rb / REGION_OBJECT || (ra / REGION_OBJECT == MODEL_ID && self.depth_step(a, b))
        })
    }

    /// Whether neighbouring centres `a` and `b` see depths more than [`DEPTH_STEP`] pixel
    /// footprints apart: one surface in front of another, or a surface seen at over 72° from
    /// face-on (next to a fold of the surface, where the rasteriser's snapped vertices and
    /// the exact ray may pick different sheets).
    fn depth_step(&self, a: usize, b: usize) -> bool {
        let (da, db) = (self.depth[a], self.depth[b]);
        (da - db).abs() > DEPTH_STEP * self.footprint * da.min(db)
    }

    /// Pixels within `radius` pixels of a discontinuity inside one object (cel band edges,
    /// Phong's cut-off): there a pixel is right if it lands on either side.
    pub fn internal_edge_mask(&self, radius: u32) -> Vec<bool> {
        self.edge_mask(radius, |a, b| {
            let (a, b) = (self.region[a], self.region[b]);
            a / REGION_OBJECT == b / REGION_OBJECT && a != b
        })
    }
}

/// Region ids are `object · REGION_OBJECT + sub-region`.
pub const REGION_OBJECT: u32 = 1024;
/// The object id of a model (the spheres of the row are 1 to 3, the floor 1).
pub const MODEL_ID: u32 = 4;
/// Depth steps between neighbouring pixel centres larger than this many pixel footprints
/// are silhouettes of a model in front of itself (tan 72° ≈ 3). Measured on the knot: at 10
/// one pixel at a fold of the tube's inner side (a 3.3-footprint step) differed by 2 codes.
pub const DEPTH_STEP: f64 = 3.0;

struct Hit {
    t: f64,
    position: DVec3,
    normal: DVec3,
    uv: [f64; 2],
    id: u32,
}

/// Ray setup and scene intersection, shared by every sample.
struct Caster<'a> {
    params: &'a Params,
    rays: Rays,
    /// Shared, so the inspector's exact rays keep it between frames (`exact::ExactRays`).
    texture: Option<std::sync::Arc<MipTexture>>,
    /// The specular map, its mips averaged in the space its format samples (decoded for sRGB).
    specular_map: Option<std::sync::Arc<MipTexture>>,
    /// A model's triangles (the same as the GPU's, from `model::for_object`).
    model: Option<std::sync::Arc<bvh::Bvh>>,
}

impl<'a> Caster<'a> {
    fn new(params: &'a Params, width: u32, height: u32) -> Result<Self, ReferenceError> {
        let texture = match &params.texture.source {
            Some(source) => {
                let t = &params.texture;
                // Loading is shared with the GPU path (it is not what is checked); the mips
                // and the filter are the reference's own.
                let base = crate::texture::load(source)?;
                Some(std::sync::Arc::new(MipTexture::new(
                    &base,
                    t.format,
                    texture::mips_average_light(t.format, t.decode),
                )))
            }
            None => None,
        };
        let specular_map = specular_map(params)?;
        let model = crate::model::for_object(&params.scene.object)?.map(|m| std::sync::Arc::new(bvh::Bvh::new(&m)));
        Ok(Self { params, rays: Rays::new(&params.camera, width, height), texture, specular_map, model })
    }

    /// The nearest hit between the near and far planes through image point (px, py); with
    /// `bounded` false the floor's plane extends past the quad (for texture derivatives).
    fn cast(&self, px: f64, py: f64, bounded: bool) -> Option<Hit> {
        let origin = self.rays.eye;
        let dir = self.rays.direction(px, py);
        let visible = |t: f64| t >= 0.0 && self.rays.visible(origin + t * dir);
        let mut best: Option<Hit> = None;
        let mut consider = |t: f64, normal: DVec3, uv: [f64; 2], id: u32| {
            if best.as_ref().is_none_or(|b| t < b.t) {
                best = Some(Hit { t, position: origin + t * dir, normal, uv, id });
            }
        };
        if let Some(model) = &self.model {
            let hit = model.cast(origin, dir, visible)?;
            let (normal, uv) = model.attributes(&hit);
            // Normalised as the fragment shader normalises the interpolated normal.
            consider(hit.t, shading::safe_normalize(normal), uv, MODEL_ID);
            return best;
        }
        match self.params.scene.object {
            // A model without its triangles cannot be (`new` loads them).
            Object::TorusKnot | Object::Model(_) => {}
            Object::Sphere | Object::Spheres => {
                let spheres: Vec<(DVec3, f64)> = if self.params.scene.object == Object::Sphere {
                    vec![(DVec3::ZERO, 1.0)]
                } else {
                    ROW_CENTRES.iter().map(|x| (DVec3::new(*x, 0.0, 0.0), ROW_RADIUS)).collect()
                };
                for (i, (c, r)) in spheres.into_iter().enumerate() {
                    // The nearer visible root: past the near plane, the sphere's far side.
                    let Some(t) =
                        shapes::sphere_hits(origin, dir, c, r).and_then(|ts| ts.into_iter().find(|t| visible(*t)))
                    else {
                        continue;
                    };
                    let n = ((origin + t * dir) - c) / r;
                    consider(t, n, shapes::sphere_uv(n), 1 + i as u32);
                }
            }
            Object::Floor => {
                if let Some(t) = shapes::floor_hit(origin, dir).filter(|t| visible(*t)) {
                    let p = origin + t * dir;
                    if shapes::on_floor(p) || !bounded {
                        consider(t, DVec3::Y, shapes::floor_uv(p), 1);
                    }
                }
            }
        }
        best
    }

    /// The texture's level of detail for a sample of `scale` pixels' footprint, from the
    /// analytic UVs one footprint to the right and below (what the GPU estimates from
    /// neighbouring fragments), the larger of the two as in isotropic filtering.
    fn lod(&self, tex: &MipTexture, px: f64, py: f64, uv: [f64; 2], scale: f64) -> f64 {
        let (w, h) = tex.size();
        let wraps = matches!(self.params.scene.object, Object::Sphere | Object::Spheres);
        let d = |ox: f64, oy: f64| -> f64 {
            let Some(hit) = self.cast(px + ox, py + oy, false) else { return 0.0 };
            let du = hit.uv[0] - uv[0];
            // Across the sphere's seam u jumps by 1; the mesh repeats the seam's vertices.
            let du = if wraps { du - du.round() } else { du };
            let dv = hit.uv[1] - uv[1];
            ((du * w).powi(2) + (dv * h).powi(2)).sqrt() / scale
        };
        let rho = d(scale, 0.0).max(d(0.0, scale));
        if rho > 0.0 { rho.log2() } else { 0.0 }
    }

    /// The filtered texel at a hit before the shader's decode (after the format's), or
    /// `None` untextured; `scale` is the sample's footprint in pixels.
    fn texel(&self, hit: &Hit, px: f64, py: f64, scale: f64) -> Option<DVec3> {
        let tex = self.texture.as_ref()?;
        let lod = self.lod(tex, px, py, hit.uv, scale);
        Some(tex.trilinear(hit.uv, lod))
    }

    /// The specular map's value at a hit (its red channel after the format's decode), or
    /// `None` without a map.
    fn specular_map(&self, hit: &Hit, px: f64, py: f64, scale: f64) -> Option<f64> {
        let map = self.specular_map.as_ref()?;
        let lod = self.lod(map, px, py, hit.uv, scale);
        Some(map.trilinear(hit.uv, lod).x)
    }

    /// The stored value (0..1, in the target's encoding before quantisation) and the region
    /// of one sample; `scale` is the sample's footprint in pixels.
    fn sample(&self, px: f64, py: f64, scale: f64) -> (DVec3, u32, f64) {
        let p = self.params;
        let Some(hit) = self.cast(px, py, true) else {
            let bg = f64::from(BACKGROUND_CODE) / 255.0;
            let bg = match p.output.target {
                TargetFormat::Unorm => bg,
                TargetFormat::Srgb => srgb_to_linear(bg),
            };
            return (DVec3::splat(bg), 0, f64::INFINITY);
        };
        let base = match self.texel(&hit, px, py, scale) {
            Some(raw) => decode_texture(raw, p.texture.decode, p.texture.gamma),
            None => DVec3::from(p.base_color),
        };
        let surface = Surface { position: hit.position, normal: hit.normal, base };
        let map = self.specular_map(&hit, px, py, scale).unwrap_or(1.0);
        let linear = shading::shade_terms_mapped(p, &surface, map).linear;
        let color = encode_output(linear, p.output.encode, p.output.gamma);
        let stored = color.clamp(DVec3::ZERO, DVec3::ONE);
        (stored, hit.id * REGION_OBJECT + self.sub_region(&hit), self.rays.depth(hit.position))
    }

    /// Cel band and Phong cut-off side at a hit: the discontinuities inside one object.
    fn sub_region(&self, hit: &Hit) -> u32 {
        let p = self.params;
        let v = shading::safe_normalize(self.rays.eye - hit.position);
        let n = hit.normal;
        if p.cel.enabled {
            return shading::cel_band(n, v, f64::from(p.cel.bands)) as u32;
        }
        if p.specular.model == SpecularModel::Phong {
            let mut bits = 0;
            for (i, light) in p.lights.iter().enumerate() {
                let l = shading::safe_normalize(DVec3::from(light.position) - hit.position);
                if shading::phong_r_dot_v(n, l, v) > 0.0 {
                    bits |= 1 << i;
                }
            }
            return 64 + bits;
        }
        0
    }
}

/// The reference's own chain of the params' specular map: a map is data, so a Unorm map's
/// mips average the stored values and an sRGB one's the decoded values, as the hardware's
/// sampler sees them.
fn specular_map(params: &Params) -> Result<Option<std::sync::Arc<MipTexture>>, crate::texture::TextureError> {
    let Some(source) = &params.specular_map.source else { return Ok(None) };
    let format = params.specular_map.format;
    let base = crate::texture::load(source)?;
    Ok(Some(std::sync::Arc::new(MipTexture::new(&base, format, format == crate::scene::TextureFormat::Srgb))))
}

/// Renders `params` at `width × height` on the CPU.
pub fn render(params: &Params, width: u32, height: u32, sampling: Sampling) -> Result<ReferenceImage, ReferenceError> {
    crate::scene::check_size(width, height)?;
    params.validate()?;
    let caster = Caster::new(params, width, height)?;
    let n = match sampling {
        Sampling::Centre => 1,
        Sampling::Supersampled(n) => n.max(1),
    };
    let encode_target = params.output.target == TargetFormat::Srgb;
    let pixel = |x: u32, y: u32| -> ([f64; 3], u32, f64) {
        let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        let (centre, region, depth) = caster.sample(px, py, 1.0);
        let value = if n == 1 {
            centre
        } else {
            // Averaged where the hardware resolve averages: in the target's own space.
            let mut sum = DVec3::ZERO;
            let step = 1.0 / f64::from(n);
            for j in 0..n {
                for i in 0..n {
                    let sx = f64::from(x) + (f64::from(i) + 0.5) * step;
                    let sy = f64::from(y) + (f64::from(j) + 0.5) * step;
                    sum += caster.sample(sx, sy, step).0;
                }
            }
            sum / f64::from(n * n)
        };
        let code = |c: f64| if encode_target { linear_to_srgb(c) } else { c } * 255.0;
        ([code(value.x), code(value.y), code(value.z)], region, depth)
    };
    let mut values = vec![[0.0; 3]; (width * height) as usize];
    let mut region = vec![0u32; (width * height) as usize];
    let mut depth = vec![0.0; (width * height) as usize];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(16);
    let rows_per = (height as usize).div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        let rows = rows_per * width as usize;
        let chunks = values.chunks_mut(rows).zip(region.chunks_mut(rows)).zip(depth.chunks_mut(rows));
        for (chunk, ((vals, regs), depths)) in chunks.enumerate() {
            let pixel = &pixel;
            scope.spawn(move || {
                let y0 = chunk * rows_per;
                for (i, ((v, r), d)) in vals.iter_mut().zip(regs.iter_mut()).zip(depths.iter_mut()).enumerate() {
                    let (x, y) = ((i % width as usize) as u32, (y0 + i / width as usize) as u32);
                    (*v, *r, *d) = pixel(x, y);
                }
            });
        }
    });
    let footprint = 2.0 * (params.camera.fov_y.to_radians() / 2.0).tan() / f64::from(height);
    Ok(ReferenceImage { width, height, values, region, depth, footprint })
}
