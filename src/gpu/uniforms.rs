//! The Rust side of the shader interface: the uniform struct, the mode codes and the flag
//! bits of `shaders/render.wgsl`, written once here. The WGSL side declares the same names;
//! `tests/shaders.rs` parses the WGSL with naga and checks every name, value, field offset
//! and size against the tables below, so the two cannot drift apart.

use bytemuck::{Pod, Zeroable};

use crate::scene::MAX_LIGHTS;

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
    pub _pad0: f32,
    pub _pad1: f32,
    pub _pad2: f32,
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
    layout!(GpuLight: position, ambient, color, diffuse, specular, _pad0, _pad1, _pad2);
