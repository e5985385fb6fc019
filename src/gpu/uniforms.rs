//! The Rust side of the shader interface: the uniform struct, the mode codes and the flag
//! bits of `shaders/render.wgsl`, written once here. The WGSL side declares the same names;
//! `tests/integration/shaders.rs` parses the WGSL with naga and checks every name, value, field offset
//! and size against the tables below, so the two cannot drift apart.

use bytemuck::{Pod, Zeroable};
use glam::DMat4;

use crate::scene::{Camera, MAX_LIGHTS, Params};

/// The value of a mode override constant that leaves the choice to the uniforms.
pub const GENERAL: u32 = 99;

/// `SPECULAR_*` in `render.wgsl`.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpecularCode {
    Off = 0,
    Phong = 1,
    BlinnPhong = 2,
}

/// `ATTENUATION_*` in `lecture.wgsl`.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AttenuationCode {
    None = 0,
    Linear = 1,
    Quadratic = 2,
    ConstantLinearQuadratic = 3,
}

/// `ENCODE_*` in `render.wgsl`: the output encode.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EncodeCode {
    None = 0,
    Pow = 1,
    Srgb = 2,
}

/// `DECODE_*` in `render.wgsl`: the texture decode after filtering.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DecodeCode {
    None = 0,
    Pow = 1,
}

/// Bits of [`Globals::flags`] (`FLAG_*` in `render.wgsl`).
pub mod flag {
    pub const DIFFUSE: u32 = 1;
    pub const AMBIENT: u32 = 2;
    pub const TINTED: u32 = 4;
    pub const RIM: u32 = 8;
    pub const CEL: u32 = 16;
    pub const TEXTURE: u32 = 32;
    pub const SPECULAR_MAP: u32 = 64;
}

/// Every named constant of the interface, as WGSL spells it.
pub const SHADER_CONSTANTS: &[(&str, u32)] = &[
    ("GENERAL", GENERAL),
    ("SPECULAR_OFF", SpecularCode::Off as u32),
    ("SPECULAR_PHONG", SpecularCode::Phong as u32),
    ("SPECULAR_BLINN_PHONG", SpecularCode::BlinnPhong as u32),
    ("ATTENUATION_NONE", AttenuationCode::None as u32),
    ("ATTENUATION_LINEAR", AttenuationCode::Linear as u32),
    ("ATTENUATION_QUADRATIC", AttenuationCode::Quadratic as u32),
    ("ATTENUATION_CLQ", AttenuationCode::ConstantLinearQuadratic as u32),
    ("ENCODE_NONE", EncodeCode::None as u32),
    ("ENCODE_POW", EncodeCode::Pow as u32),
    ("ENCODE_SRGB", EncodeCode::Srgb as u32),
    ("DECODE_NONE", DecodeCode::None as u32),
    ("DECODE_POW", DecodeCode::Pow as u32),
    ("FLAG_DIFFUSE", flag::DIFFUSE),
    ("FLAG_AMBIENT", flag::AMBIENT),
    ("FLAG_TINTED", flag::TINTED),
    ("FLAG_RIM", flag::RIM),
    ("FLAG_CEL", flag::CEL),
    ("FLAG_TEXTURE", flag::TEXTURE),
    ("FLAG_SPECULAR_MAP", flag::SPECULAR_MAP),
    ("MAX_LIGHTS", MAX_LIGHTS as u32),
];

/// One point light (`Light` in `render.wgsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct GpuLight {
    pub position: [f32; 3],
    pub ambient: f32,
    pub color: [f32; 3],
    pub diffuse: f32,
    pub specular: f32,
    /// `Globals::ambient · ambient` and `Globals::specular_strength · specular`, multiplied
    /// here in f32 (the product the shader took per fragment, bit for bit): each uniform the
    /// shader reads costs lavapipe a gather, ~25 instructions per 8 fragments (BENCHMARKS.md).
    pub ambient_scale: f32,
    pub specular_scale: f32,
    pub _pad0: f32,
}

/// The scene's uniforms (`Globals` in `render.wgsl`): a `vec3f` then a scalar fill one
/// 16-byte row, as WGSL lays them out.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Globals {
    pub clip_from_world: [[f32; 4]; 4],
    pub eye: [f32; 3],
    pub shininess: f32,
    pub base_color: [f32; 3],
    pub ambient: f32,
    pub rim_color: [f32; 3],
    pub rim_power: f32,
    pub cel_color: [f32; 3],
    pub cel_bands: f32,
    /// Kc, Kl, Kq.
    pub attenuation_k: [f32; 3],
    pub specular_strength: f32,
    pub rim_strength: f32,
    pub output_gamma: f32,
    pub texture_gamma: f32,
    /// [`flag`] bits.
    pub flags: u32,
    pub specular_model: u32,
    pub attenuation_mode: u32,
    pub light_count: u32,
    pub texture_decode: u32,
    pub output_encode: u32,
    pub _pad0: u32,
    pub _pad1: u32,
    pub _pad2: u32,
    pub lights: [GpuLight; MAX_LIGHTS],
}

macro_rules! layout {
    ($ty:ty: $($field:ident),* $(,)?) => {
        &[$((stringify!($field), std::mem::offset_of!($ty, $field))),*]
    };
}

/// Field names and byte offsets of [`Globals`], in order (checked against the WGSL).
pub const GLOBALS_LAYOUT: &[(&str, usize)] = layout!(Globals:
    clip_from_world, eye, shininess, base_color, ambient, rim_color, rim_power, cel_color, cel_bands,
    attenuation_k, specular_strength, rim_strength, output_gamma, texture_gamma, flags, specular_model,
    attenuation_mode, light_count, texture_decode, output_encode, _pad0, _pad1, _pad2, lights,
);

/// Field names and byte offsets of [`GpuLight`], in order.
pub const LIGHT_LAYOUT: &[(&str, usize)] =
    layout!(GpuLight: position, ambient, color, diffuse, specular, ambient_scale, specular_scale, _pad0);

pub(super) fn v3(v: [f64; 3]) -> [f32; 3] {
    [v[0] as f32, v[1] as f32, v[2] as f32]
}

/// Where a tile sits in the full image, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tile {
    pub full_width: u32,
    pub full_height: u32,
    pub x: u32,
    pub y: u32,
}

impl Tile {
    /// The whole image as one tile.
    pub fn whole(width: u32, height: u32) -> Self {
        Self { full_width: width, full_height: height, x: 0, y: 0 }
    }
}

/// `clip_from_world` for a `width × height` tile of the full image: the full projection
/// followed by a scale and shift in clip space, so pixel centres land exactly where the
/// untiled render puts them.
pub fn clip_from_world(camera: &Camera, tile: Tile, width: u32, height: u32) -> DMat4 {
    let (fw, fh) = (f64::from(tile.full_width), f64::from(tile.full_height));
    let (tw, th) = (f64::from(width), f64::from(height));
    let cx = (2.0 * f64::from(tile.x) + tw) / fw - 1.0;
    let cy = 1.0 - (2.0 * f64::from(tile.y) + th) / fh;
    let (sx, sy) = (fw / tw, fh / th);
    let tile_from_full = DMat4::from_cols_array(&[
        sx,
        0.0,
        0.0,
        0.0, //
        0.0,
        sy,
        0.0,
        0.0, //
        0.0,
        0.0,
        1.0,
        0.0, //
        -cx * sx,
        -cy * sy,
        0.0,
        1.0,
    ]);
    tile_from_full * camera.projection_from_view(fw / fh) * camera.view_from_world()
}

/// A light's specular factor times the scene's specular strength, in f32 as the shader
/// multiplies them (`Features` compiles the product out where it is exactly 1 for every light).
pub(super) fn specular_scale(params: &Params, light: &crate::scene::Light) -> f32 {
    params.specular.strength as f32 * light.specular as f32
}
