//! One view's uniforms: the specialised features as flag bits (so the general and the
//! specialised shader agree), the modes, the camera and the lights.

use bytemuck::Zeroable;
use glam::{DMat4, DVec3};

use super::specialise::Features;
use super::uniforms::{Globals, GpuLight, flag, specular_scale, v3};
use crate::scene::{Camera, MAX_LIGHTS, Params};

pub(super) fn globals(params: &Params, camera: &Camera, clip: DMat4) -> Globals {
    // The uniform flags carry exactly the specialised features, so both shaders agree.
    let f = Features::of(params);
    let bit = |on: bool, b: u32| if on { b } else { 0 };
    let flags = bit(f.diffuse, flag::DIFFUSE)
        | bit(f.ambient, flag::AMBIENT)
        | bit(f.specular_tinted, flag::TINTED)
        | bit(f.rim, flag::RIM)
        | bit(f.cel, flag::CEL)
        | bit(f.texture, flag::TEXTURE)
        | bit(f.specular_map, flag::SPECULAR_MAP);
    let mut lights = [GpuLight::zeroed(); MAX_LIGHTS];
    for (dst, l) in lights.iter_mut().zip(&params.lights) {
        *dst = GpuLight {
            position: v3(l.position),
            ambient: l.ambient as f32,
            color: v3(l.color),
            diffuse: l.diffuse as f32,
            specular: l.specular as f32,
            ambient_scale: params.ambient as f32 * l.ambient as f32,
            specular_scale: specular_scale(params, l),
            ..GpuLight::zeroed()
        };
    }
    let eye: DVec3 = camera.eye();
    Globals {
        clip_from_world: clip.as_mat4().to_cols_array_2d(),
        eye: v3(eye.to_array()),
        shininess: params.specular.exponent() as f32,
        base_color: v3(params.base_color),
        ambient: params.ambient as f32,
        rim_color: v3(params.rim.color),
        rim_power: params.rim.power as f32,
        cel_color: v3(params.cel.color),
        cel_bands: params.cel.bands as f32,
        attenuation_k: v3([params.attenuation.kc, params.attenuation.kl, params.attenuation.kq]),
        specular_strength: params.specular.strength as f32,
        rim_strength: params.rim.strength as f32,
        output_gamma: params.output.gamma as f32,
        texture_gamma: params.texture.gamma as f32,
        flags,
        specular_model: f.specular_model,
        attenuation_mode: f.attenuation,
        light_count: f.lights,
        texture_decode: f.texture_decode,
        output_encode: f.output_encode,
        lights,
        ..Globals::zeroed()
    }
}
