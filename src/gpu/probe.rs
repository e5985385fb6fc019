//! One pixel as the GPU shaded it: what the probe variant of the scene shader (`fs_probe`,
//! override `PROBE`) writes into a storage buffer, decoded. The pixel inspector's GPU column;
//! never recomputed on the CPU.

/// One light's part of a probed pixel, in the GPU's f32.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProbeLight {
    /// Unit vector from the surface to the light.
    pub l: [f32; 3],
    pub distance: f32,
    /// `dot(n, l)` before any clamp (negative: the light is behind the surface).
    pub n_dot_l: f32,
    /// The specular model's cosine before any clamp: `dot(n, h)` (Blinn-Phong) or
    /// `dot(r, v)` (Phong); `None` with specular off.
    pub specular_cosine: Option<f32>,
    /// The attenuation factor k (1 with attenuation off).
    pub attenuation: f32,
    /// This light's diffuse and specular as they enter the sum (after light colour,
    /// intensity, attenuation and the material colour), linear light.
    pub diffuse: [f32; 3],
    pub specular: [f32; 3],
    /// The vector from the point to the light the terms start from: interpolated from the
    /// vertices for lights 1-4 (`with_vectors` in `render.wgsl`), position to light beyond.
    pub to_light: [f32; 3],
}

/// A probed pixel. Terms the scene does not have are `None`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GpuProbe {
    /// 0-based from the top-left of the full image.
    pub pixel: [u32; 2],
    /// A scene fragment covers the pixel centre (false: the background; every other field
    /// is then default).
    pub hit: bool,
    pub front_facing: bool,
    /// Which MSAA sample the values are from (`None` at MSAA 1).
    pub sample: Option<u32>,
    /// The interpolated inputs of the fragment.
    pub position: [f32; 3],
    /// The interpolated normal before normalisation, and `n` after it.
    pub normal_interpolated: [f32; 3],
    pub normal: [f32; 3],
    pub view: [f32; 3],
    /// The interpolated vector from the point to the eye, of which `view` is the unit one.
    pub to_eye: [f32; 3],
    /// `dot(n, v)` before any clamp.
    pub n_dot_v: f32,
    pub uv: [f32; 2],
    /// The filtered texel before the shader's decode (after a hardware sRGB decode where
    /// the texture format has one), and the material colour after it; `None` untextured.
    pub texel_raw: Option<[f32; 3]>,
    pub texel_decoded: Option<[f32; 3]>,
    /// The filtered specular map's value (red channel, after a hardware sRGB decode where
    /// its format has one) that scales the specular term; `None` without a map.
    pub specular_map: Option<f32>,
    /// Totals over the lights, linear light, as they enter the sum.
    pub ambient: Option<[f32; 3]>,
    pub diffuse: Option<[f32; 3]>,
    pub specular: Option<[f32; 3]>,
    pub rim: Option<[f32; 3]>,
    /// The cel colour and its band index (1..=bands) where cel replaces the lighting.
    pub cel: Option<[f32; 3]>,
    pub cel_band: Option<f32>,
    /// One per active light; empty where cel replaces the lighting or per-vertex lighting
    /// interpolates it (the totals are then the interpolated ones).
    pub lights: Vec<ProbeLight>,
    /// The sum, before the output encode.
    pub linear: [f32; 3],
    /// After the output encode (0..1 before the store).
    pub encoded: [f32; 3],
    /// The three codes the shader's value becomes in the target (for an sRGB target, after
    /// the hardware's encode): at MSAA 1 equal to the displayed pixel, byte for byte. A unorm
    /// target's code is computed by the probe shader, round(clamp(x, 0, 1) · 255), from the
    /// probed sample's fragment; an sRGB target's is the stored byte copied back (lavapipe's
    /// hardware encode differs from the exact formula by one code at some values), so at
    /// MSAA > 1 it is the resolved pixel's.
    pub code: [u8; 3],
}
