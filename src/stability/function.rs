//! The functions the harness checks, as `shaders/stability.wgsl` orders them, and one input.

/// The functions under test, in `shaders/stability.wgsl`'s order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SafePow,
    SafeNormalize,
    LambertDiffuse,
    PhongSpecular,
    BlinnPhongSpecular,
    RimLighting,
    CelShading,
    Attenuation,
    LinearToSrgb,
    SrgbToLinear,
    GammaEncode,
    GammaDecode,
    SphericalGaussianPow,
}

pub const FUNCTIONS: [Function; 13] = [
    Function::SafePow,
    Function::SafeNormalize,
    Function::LambertDiffuse,
    Function::PhongSpecular,
    Function::BlinnPhongSpecular,
    Function::RimLighting,
    Function::CelShading,
    Function::Attenuation,
    Function::LinearToSrgb,
    Function::SrgbToLinear,
    Function::GammaEncode,
    Function::GammaDecode,
    Function::SphericalGaussianPow,
];

/// One input: four vec4s, as the shader's `Input`.
pub type Input = [f32; 16];

impl Function {
    pub fn name(self) -> &'static str {
        match self {
            Function::SafePow => "safe_pow",
            Function::SafeNormalize => "safe_normalize",
            Function::LambertDiffuse => "lambert_diffuse",
            Function::PhongSpecular => "phong_specular",
            Function::BlinnPhongSpecular => "blinn_phong_specular",
            Function::RimLighting => "rim_lighting",
            Function::CelShading => "cel_shading",
            Function::Attenuation => "attenuation",
            Function::LinearToSrgb => "linear_to_srgb",
            Function::SrgbToLinear => "srgb_to_linear",
            Function::GammaEncode => "gamma_encode",
            Function::GammaDecode => "gamma_decode",
            Function::SphericalGaussianPow => "spherical_gaussian_pow",
        }
    }

    pub(super) fn index(self) -> u32 {
        FUNCTIONS.iter().position(|f| *f == self).unwrap_or(0) as u32
    }
}
