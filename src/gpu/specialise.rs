//! Which terms a scene needs, as the override constants that compile the others out.

use super::{AttenuationCode, DecodeCode, EncodeCode, GENERAL, SpecularCode};
use crate::scene::{AttenuationMode, Decode, Encode, Lighting, MAX_LIGHTS, Params, Quality, SpecularModel};

/// Which terms the fragment shader computes: each becomes a pipeline-overridable constant,
/// so a disabled term is folded out before the backend compiles the shader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Features {
    pub specular_model: u32,
    pub diffuse: bool,
    pub ambient: bool,
    pub specular_tinted: bool,
    pub rim: bool,
    pub cel: bool,
    pub attenuation: u32,
    pub texture: bool,
    pub texture_decode: u32,
    /// The specular term is scaled by a specular map (only where there is a specular term).
    pub specular_map: bool,
    pub output_encode: u32,
    pub lights: u32,
    /// Some light's diffuse factor is not exactly 1 (else the multiply is compiled out).
    pub diffuse_factors: bool,
    /// Some light's specular scale (strength · factor) is not exactly 1.
    pub specular_scales: bool,
}

impl Features {
    /// Exactly what `params` needs: the specialised shader.
    pub fn of(params: &Params) -> Self {
        let lit = !params.cel.enabled;
        let specular_model = match params.specular.model {
            _ if !lit => SpecularCode::Off,
            SpecularModel::Off => SpecularCode::Off,
            SpecularModel::Phong => SpecularCode::Phong,
            SpecularModel::BlinnPhong => SpecularCode::BlinnPhong,
        } as u32;
        let ambient = lit && params.ambient > 0.0 && params.lights.iter().any(|l| l.ambient > 0.0);
        let diffuse = lit && params.diffuse;
        let tinted = specular_model != SpecularCode::Off as u32 && params.specular.tinted;
        let texture = params.texture.source.is_some() && (ambient || diffuse || tinted);
        // The factors of the lights the loop runs over, as the uniforms carry them (f32):
        // a product by exactly 1 is the identity, so leaving it out changes no bit.
        let active = &params.lights[..params.lights.len().min(MAX_LIGHTS)];
        let diffuse_factors = diffuse && active.iter().any(|l| l.diffuse as f32 != 1.0);
        let specular_scales = specular_model != SpecularCode::Off as u32
            && active.iter().any(|l| super::uniforms::specular_scale(params, l) != 1.0);
        Self {
            specular_model,
            diffuse,
            ambient,
            specular_tinted: tinted && texture,
            rim: params.rim.enabled,
            cel: params.cel.enabled,
            attenuation: match params.attenuation.mode {
                _ if !lit => AttenuationCode::None,
                AttenuationMode::None => AttenuationCode::None,
                AttenuationMode::Linear => AttenuationCode::Linear,
                AttenuationMode::Quadratic => AttenuationCode::Quadratic,
                AttenuationMode::ConstantLinearQuadratic => AttenuationCode::ConstantLinearQuadratic,
            } as u32,
            texture,
            texture_decode: if texture && params.texture.decode == Decode::Pow {
                DecodeCode::Pow
            } else {
                DecodeCode::None
            } as u32,
            specular_map: params.specular_map.source.is_some() && specular_model != SpecularCode::Off as u32,
            output_encode: match params.output.encode {
                Encode::None => EncodeCode::None,
                Encode::Pow => EncodeCode::Pow,
                Encode::Srgb => EncodeCode::Srgb,
            } as u32,
            // The loop runs over the active lights, and not at all when no term uses them.
            lights: if ambient || diffuse || specular_model != SpecularCode::Off as u32 {
                params.lights.len().clamp(1, MAX_LIGHTS) as u32
            } else {
                0
            },
            diffuse_factors,
            specular_scales,
        }
    }

    /// Every term on, every mode left to the uniforms: the general shader.
    pub fn general() -> Self {
        Self {
            specular_model: GENERAL,
            diffuse: true,
            ambient: true,
            specular_tinted: true,
            rim: true,
            cel: true,
            attenuation: GENERAL,
            texture: true,
            texture_decode: GENERAL,
            specular_map: true,
            output_encode: GENERAL,
            lights: MAX_LIGHTS as u32,
            diffuse_factors: true,
            specular_scales: true,
        }
    }

    /// The override constants of `shaders/render.wgsl`, quality knobs included.
    pub fn constants(&self, quality: &Quality) -> Vec<(&'static str, f64)> {
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        vec![
            ("SPECULAR_MODEL", f64::from(self.specular_model)),
            ("USE_DIFFUSE", b(self.diffuse)),
            ("USE_AMBIENT", b(self.ambient)),
            ("SPECULAR_TINTED", b(self.specular_tinted)),
            ("USE_RIM", b(self.rim)),
            ("USE_CEL", b(self.cel)),
            ("ATTENUATION_MODE", f64::from(self.attenuation)),
            ("USE_TEXTURE", b(self.texture)),
            ("TEXTURE_DECODE", f64::from(self.texture_decode)),
            ("USE_SPECULAR_MAP", b(self.specular_map)),
            ("OUTPUT_ENCODE", f64::from(self.output_encode)),
            ("NUM_LIGHTS", f64::from(self.lights)),
            ("USE_DIFFUSE_FACTORS", b(self.diffuse_factors)),
            ("USE_SPECULAR_SCALES", b(self.specular_scales)),
            ("PER_VERTEX", b(quality.lighting == Lighting::PerVertex)),
            ("FAST_POW", b(quality.fast_pow)),
            // The uniforms' flags and light count equal these constants (`globals::globals`)
            // in every pipeline but the general one, which alone must read them.
            ("SPECIALISED", b(*self != Self::general())),
        ]
    }
}

/// Which pipeline a render uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PipelineMode {
    /// The specialised pipeline, compiled on the spot if needed (headless renders, tests).
    Specialised,
    /// The general pipeline only (to measure what specialisation buys).
    General,
    /// The specialised pipeline when ready, else the general one while a worker thread
    /// compiles it: toggling a term never stalls a frame (the window).
    Async,
    /// A flat colour on the same geometry: the bound no shading can beat (benchmarks).
    Flat,
}

/// What a float render writes (`DEBUG_OUTPUT` in `shaders/render.wgsl`): the render sweep
/// checks the linear colour and the terms' raw inputs, where an 8-bit target's clamp, the
/// output encode's `max(x, 0)` or a `safe_pow` guard would hide a NaN.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DebugOutput {
    /// The image as any render writes it.
    #[default]
    Image = 0,
    /// The linear colour before the output encode, unclamped.
    Linear = 1,
    /// Σ n·l, Σ specular cosine (r·v or n·h), n·v and Σ attenuation, before any guard.
    Terms = 2,
}

/// One term of the image as false colour (`TERM_OUTPUT` in `shaders/render.wgsl`): a scalar
/// per pixel in a float target, shown through the heat map over [`TermOutput::range`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TermOutput {
    /// The image itself.
    #[default]
    Off = 0,
    /// The diffuse term's largest channel, linear light, as it enters the sum.
    Diffuse = 1,
    /// The specular term's largest channel (after the tint), linear light.
    Specular = 2,
    /// The rim term's largest channel, linear light.
    Rim = 3,
    /// The first light's attenuation factor k.
    Attenuation = 4,
    /// The first light's N·L before any clamp.
    NDotL = 5,
    /// n·v before any clamp.
    NDotV = 6,
}

impl TermOutput {
    /// Every term, in the selector's order.
    pub const ALL: [TermOutput; 6] =
        [Self::Diffuse, Self::Specular, Self::Rim, Self::Attenuation, Self::NDotL, Self::NDotV];

    pub fn label(self) -> &'static str {
        match self {
            Self::Off => "None",
            Self::Diffuse => "Diffuse",
            Self::Specular => "Specular",
            Self::Rim => "Rim",
            Self::Attenuation => "Attenuation (light 1)",
            Self::NDotL => "N·L (light 1)",
            Self::NDotV => "n·v",
        }
    }

    /// What the value is, for the legend.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Off => "",
            Self::Diffuse | Self::Specular | Self::Rim => "linear light, largest channel",
            Self::Attenuation => "factor k",
            Self::NDotL | Self::NDotV => "cosine",
        }
    }

    /// The heat map's range: fixed −1..1 for the cosines, 0..`max_seen` for the others.
    pub fn range(self, max_seen: f32) -> (f32, f32) {
        match self {
            Self::NDotL | Self::NDotV => (-1.0, 1.0),
            _ => (0.0, if max_seen.is_finite() && max_seen > 0.0 { max_seen } else { 1.0 }),
        }
    }
}
