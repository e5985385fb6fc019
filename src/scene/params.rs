//! The scene's parameters: every knob of the lecture, as one serialisable [`Params`] value.

use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3};
use serde::{Deserialize, Serialize};

use super::error::ParamsError;
use super::object::Object;
use super::quality::SphereDraw;

/// The clear colour as an 8-bit code, the same in every output mode (LearnOpenGL's 0.1).
pub const BACKGROUND_CODE: u8 = 26;
/// Most point lights a scene may hold (the uniform array's length in `shaders/render.wgsl`).
pub const MAX_LIGHTS: usize = 8;
/// Height of LearnOpenGL's floor quad.
pub const FLOOR_Y: f64 = -0.5;
/// Half extent of the floor quad in x and z.
pub const FLOOR_HALF: f64 = 10.0;
/// Texture repeats per world unit on the floor (UV 0..10 over 20 units).
pub const FLOOR_UV_PER_UNIT: f64 = 0.5;
/// Radius and centres of the `spheres` row.
pub const ROW_RADIUS: f64 = 0.5;
pub const ROW_CENTRES: [f64; 3] = [-1.1, 0.0, 1.1];

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum SpecularModel {
    Off,
    Phong,
    #[default]
    BlinnPhong,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Specular {
    pub model: SpecularModel,
    /// Phong's exponent, kept separately so B toggles 8 <-> 32 as in the lecture's figure.
    pub phong_exponent: f64,
    pub blinn_exponent: f64,
    pub strength: f64,
    /// Multiply the specular term by the material colour (LearnOpenGL's gamma sample does).
    pub tinted: bool,
}

impl Default for Specular {
    fn default() -> Self {
        Self {
            model: SpecularModel::BlinnPhong,
            phong_exponent: 8.0,
            blinn_exponent: 32.0,
            strength: 0.5,
            tinted: false,
        }
    }
}

impl Specular {
    /// The exponent of the model in use.
    pub fn exponent(&self) -> f64 {
        match self.model {
            SpecularModel::Phong => self.phong_exponent,
            _ => self.blinn_exponent,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rim {
    pub enabled: bool,
    pub color: [f64; 3],
    pub power: f64,
    pub strength: f64,
}

impl Default for Rim {
    fn default() -> Self {
        Self { enabled: false, color: [1.0, 0.7, 0.7], power: 2.0, strength: 1.0 }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Cel {
    pub enabled: bool,
    /// The lecture's `num`: how many colours the shading is quantised into.
    #[serde(deserialize_with = "crate::scene::ints::bands")]
    pub bands: u32,
    pub color: [f64; 3],
}

impl Default for Cel {
    fn default() -> Self {
        Self { enabled: false, bands: 3, color: [1.0, 1.0, 1.0] }
    }
}

/// What the fragment shader does to the final colour before it is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Encode {
    None,
    /// `pow(c, 1/γ)`, the lecture's manual gamma correction.
    Pow,
    /// The exact IEC 61966-2-1 curve.
    #[default]
    Srgb,
}

/// The render target's format: `Srgb` encodes in hardware (`GL_FRAMEBUFFER_SRGB`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum TargetFormat {
    #[default]
    Unorm,
    Srgb,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Output {
    pub encode: Encode,
    pub target: TargetFormat,
    /// γ of `Encode::Pow`.
    pub gamma: f64,
}

impl Default for Output {
    fn default() -> Self {
        Self { encode: Encode::Srgb, target: TargetFormat::Unorm, gamma: 2.2 }
    }
}

/// The texture's format: `Srgb` decodes on sample in hardware (`GL_SRGB`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum TextureFormat {
    #[default]
    Unorm,
    Srgb,
}

/// A decode the fragment shader applies after filtering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Decode {
    #[default]
    None,
    /// `pow(c, γ)`, the lecture's manual decode.
    Pow,
}

/// Where the material's texture comes from.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TextureSource {
    /// The project's own wood texture, `assets/wood.png`.
    Wood,
    /// The wood's specular map, `assets/textures/wood-specular.png` (grey: shiny planks,
    /// matte gaps and grain), made by `texture::generate_wood_specular`.
    WoodSpecular,
    /// A single 8-bit colour (used to test lighting exactly on textured scenes).
    Solid([u8; 3]),
    /// A PNG or JPEG file.
    File(PathBuf),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Texture {
    /// `None` uses the material's base colour.
    pub source: Option<TextureSource>,
    pub format: TextureFormat,
    pub decode: Decode,
    /// γ of `Decode::Pow`.
    pub gamma: f64,
}

impl Default for Texture {
    fn default() -> Self {
        Self { source: None, format: TextureFormat::Unorm, decode: Decode::None, gamma: 2.2 }
    }
}

/// A map that scales the specular term per fragment, LearnOpenGL's `spec · texture(specular,
/// uv).r`: its **red channel** after the format's decode (grey maps have r = g = b). A map is
/// data, so it belongs in a linear format; `Srgb` is the lecture's mistake: the hardware
/// decodes the values and every mid-grey highlight gets darker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpecularMap {
    /// `None`: no map (the specular term is unscaled).
    pub source: Option<TextureSource>,
    pub format: TextureFormat,
}

impl Default for SpecularMap {
    fn default() -> Self {
        Self { source: None, format: TextureFormat::Unorm }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum AttenuationMode {
    #[default]
    None,
    /// `1/d`
    Linear,
    /// `1/d²`
    Quadratic,
    /// `1/(Kc + Kl·d + Kq·d²)`
    ConstantLinearQuadratic,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Attenuation {
    pub mode: AttenuationMode,
    pub kc: f64,
    pub kl: f64,
    pub kq: f64,
}

impl Default for Attenuation {
    fn default() -> Self {
        let [_, kc, kl, kq] = RANGE_TABLE[4];
        Self { mode: AttenuationMode::None, kc, kl, kq }
    }
}

/// The classic range table (Ogre wiki): range, Kc, Kl, Kq (`figures.md`).
pub const RANGE_TABLE: [[f64; 4]; 12] = [
    [7.0, 1.0, 0.7, 1.8],
    [13.0, 1.0, 0.35, 0.44],
    [20.0, 1.0, 0.22, 0.20],
    [32.0, 1.0, 0.14, 0.07],
    [50.0, 1.0, 0.09, 0.032],
    [65.0, 1.0, 0.07, 0.017],
    [100.0, 1.0, 0.045, 0.0075],
    [160.0, 1.0, 0.027, 0.0028],
    [200.0, 1.0, 0.022, 0.0019],
    [325.0, 1.0, 0.014, 0.0007],
    [600.0, 1.0, 0.007, 0.0002],
    [3250.0, 1.0, 0.0014, 0.000007],
];

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Light {
    pub position: [f64; 3],
    pub color: [f64; 3],
    pub ambient: f64,
    pub diffuse: f64,
    pub specular: f64,
}

impl Default for Light {
    fn default() -> Self {
        Self { position: [2.0, 2.0, 2.0], color: [1.0, 1.0, 1.0], ambient: 1.0, diffuse: 1.0, specular: 1.0 }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneGeometry {
    pub object: Object,
    /// UV sphere segments around the equator (stacks are half as many).
    #[serde(deserialize_with = "crate::scene::ints::sphere_segments")]
    pub sphere_segments: u32,
    /// Floor quads per side.
    #[serde(deserialize_with = "crate::scene::ints::floor_subdivisions")]
    pub floor_subdivisions: u32,
}

/// Sphere segments that keep the GPU within the accuracy bar at 640×480 (measured in
/// `tests/integration/gpu_vs_reference.rs`).
pub const DEFAULT_SPHERE_SEGMENTS: u32 = 128;

impl Default for SceneGeometry {
    fn default() -> Self {
        Self { object: Object::Sphere, sphere_segments: DEFAULT_SPHERE_SEGMENTS, floor_subdivisions: 1 }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Camera {
    pub target: [f64; 3],
    pub distance: f64,
    /// Degrees; yaw = pitch = 0 looks down −Z from +Z.
    pub yaw: f64,
    pub pitch: f64,
    /// Vertical field of view in degrees.
    pub fov_y: f64,
    pub near: f64,
    pub far: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Self { target: [0.0; 3], distance: 3.0, yaw: 0.0, pitch: 0.0, fov_y: 45.0, near: 0.1, far: 100.0 }
    }
}

impl Camera {
    pub fn eye(&self) -> DVec3 {
        let (y, p) = (self.yaw.to_radians(), self.pitch.to_radians());
        DVec3::from(self.target) + self.distance * DVec3::new(p.cos() * y.sin(), p.sin(), p.cos() * y.cos())
    }

    pub fn view_from_world(&self) -> DMat4 {
        DMat4::look_at_rh(self.eye(), DVec3::from(self.target), DVec3::Y)
    }

    /// Right-handed perspective with wgpu's 0..1 depth range.
    pub fn projection_from_view(&self, aspect: f64) -> DMat4 {
        DMat4::perspective_rh(self.fov_y.to_radians(), aspect, self.near, self.far)
    }
}

/// Where the lighting is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Lighting {
    /// Phong shading: every fragment (the lecture's shaders).
    #[default]
    PerFragment,
    /// Gouraud shading: at the vertices, interpolated across triangles.
    PerVertex,
}

/// How the material texture is filtered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Filtering {
    /// Bilinear on the full-size level only: aliasing in the distance.
    NoMips,
    /// Bilinear within and linear between mip levels (LearnOpenGL's floor).
    #[default]
    Trilinear,
    /// Trilinear with 16× anisotropic filtering.
    Anisotropic,
}

/// The knobs that trade run time for accuracy (benchmarked by `shadelab bench`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Quality {
    /// Samples per pixel: 1 or 4 (WebGPU allows no others).
    #[serde(deserialize_with = "crate::scene::ints::msaa")]
    pub msaa: u32,
    pub lighting: Lighting,
    pub filtering: Filtering,
    /// Specular `pow` by the Spherical Gaussian `exp(−n(1 − x))`.
    pub fast_pow: bool,
    /// Mesh or ray-cast spheres (absent in older params files: the default).
    pub sphere: SphereDraw,
}

/// The default quality, fixed before any benchmark ran: per-fragment lighting, no MSAA (so
/// the viewport shows exactly the reference-checked pixels), trilinear mips, exact pow; and
/// the analytic sphere (on the Pareto front: faster and more accurate than the
/// 128-segment mesh; per-vertex lighting still draws the mesh).
pub const DEFAULT_QUALITY: Quality = Quality {
    msaa: 1,
    lighting: Lighting::PerFragment,
    filtering: Filtering::Trilinear,
    fast_pow: false,
    sphere: SphereDraw::Analytic,
};

impl Default for Quality {
    fn default() -> Self {
        DEFAULT_QUALITY
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    pub specular: Specular,
    pub ambient: f64,
    pub diffuse: bool,
    pub rim: Rim,
    pub cel: Cel,
    pub output: Output,
    pub texture: Texture,
    /// Absent in older params files: no map.
    pub specular_map: SpecularMap,
    pub attenuation: Attenuation,
    pub lights: Vec<Light>,
    /// Linear base colour of the material, used when there is no texture.
    pub base_color: [f64; 3],
    pub scene: SceneGeometry,
    pub camera: Camera,
    pub quality: Quality,
}

impl Default for Params {
    /// The default scene, a fixed contract: unit sphere, camera at (0, 0, 3), one white light
    /// at (2, 2, 2), `0.1·base + max(N·L, 0)·base + 0.5·pow(max(N·H, 0), 32)`, exact sRGB.
    fn default() -> Self {
        Self {
            specular: Specular::default(),
            ambient: 0.1,
            diffuse: true,
            rim: Rim::default(),
            cel: Cel::default(),
            output: Output::default(),
            texture: Texture::default(),
            specular_map: SpecularMap::default(),
            attenuation: Attenuation::default(),
            lights: vec![Light::default()],
            base_color: [1.0, 0.5, 0.31],
            scene: SceneGeometry::default(),
            camera: Camera::default(),
            quality: DEFAULT_QUALITY,
        }
    }
}

impl Params {
    /// Parses a params file (RON) and validates it.
    pub fn from_ron(text: &str) -> Result<Self, ParamsError> {
        if text.trim().is_empty() {
            return Err(ParamsError::Empty);
        }
        if text.len() > MAX_PARAMS_BYTES {
            return Err(ParamsError::TooLarge { bytes: text.len(), max: MAX_PARAMS_BYTES });
        }
        let params: Params = ron::from_str(text).map_err(|e| ParamsError::Parse(e.to_string()))?;
        params.validate()?;
        Ok(params)
    }

    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(3).struct_names(false);
        // Serialising plain data with finite floats cannot fail; fall back to the compact form.
        ron::ser::to_string_pretty(self, config).unwrap_or_else(|e| format!("// {e}"))
    }

    /// Reads and validates a params file (through the capped, regular-file-only reader);
    /// relative texture paths in it are relative to the file's folder.
    pub fn load(path: &Path) -> Result<Self, ParamsError> {
        let text = crate::files::read_text(path, crate::files::Kind::Params)?;
        let mut params = Self::from_ron(&text).map_err(|e| e.in_file(path))?;
        params.resolve_paths(path)?;
        Ok(params)
    }

    /// Makes a relative texture path relative to the folder of `file` (the params file or
    /// PNG it came from), and checks that the texture can be opened, naming it if not.
    pub fn resolve_paths(&mut self, file: &Path) -> Result<(), ParamsError> {
        self.scene.object.resolve_path(file)?;
        for source in [&mut self.texture.source, &mut self.specular_map.source] {
            let Some(TextureSource::File(texture)) = source else { continue };
            if texture.is_relative() {
                let folder = file.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
                *texture = folder.join(&*texture);
            }
            crate::files::check_readable(texture, crate::files::Kind::Texture)
                .map_err(|error| ParamsError::MissingTexture { path: file.to_owned(), error })?;
        }
        Ok(())
    }

    /// The eye position in world space.
    pub fn eye(&self) -> DVec3 {
        self.camera.eye()
    }
}

/// A params file is a few kilobytes; anything this large is not one.
pub const MAX_PARAMS_BYTES: usize = crate::files::PARAMS_LIMIT as usize;
