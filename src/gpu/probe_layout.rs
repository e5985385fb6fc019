//! The probe's storage layout, the Rust side of the `PROBE_*` constants in
//! `shaders/render.wgsl` (checked against them by `tests/integration/shaders.rs`): one probe
//! is [`SLOTS`] `vec4f` slots, decoded here into a [`GpuProbe`].

use super::{GpuProbe, ProbeLight};

pub const HEADER: u32 = 0;
pub const POSITION: u32 = 1;
pub const NORMAL_INTERPOLATED: u32 = 2;
pub const NORMAL: u32 = 3;
pub const VIEW: u32 = 4;
pub const UV: u32 = 5;
pub const TEXEL_RAW: u32 = 6;
pub const TEXEL_DECODED: u32 = 7;
pub const AMBIENT: u32 = 8;
pub const DIFFUSE: u32 = 9;
pub const SPECULAR: u32 = 10;
pub const RIM: u32 = 11;
pub const CEL: u32 = 12;
pub const LINEAR: u32 = 13;
pub const ENCODED: u32 = 14;
pub const CODE: u32 = 15;
/// The specular map's value (x), and 1 in w where the scene has a map.
pub const SPECULAR_MAP: u32 = 16;
/// The interpolated vector from the point to the eye.
pub const TO_EYE: u32 = 17;
pub const LIGHTS: u32 = 18;
pub const LIGHT_SLOTS: u32 = 5;
pub const SLOTS: u32 = 58;
/// Bytes of one probe's slots.
pub const PROBE_BYTES: u64 = SLOTS as u64 * 16;

/// Every `PROBE_*` constant as WGSL spells it.
pub const PROBE_LAYOUT: &[(&str, u32)] = &[
    ("PROBE_HEADER", HEADER),
    ("PROBE_POSITION", POSITION),
    ("PROBE_NORMAL_INTERPOLATED", NORMAL_INTERPOLATED),
    ("PROBE_NORMAL", NORMAL),
    ("PROBE_VIEW", VIEW),
    ("PROBE_UV", UV),
    ("PROBE_TEXEL_RAW", TEXEL_RAW),
    ("PROBE_TEXEL_DECODED", TEXEL_DECODED),
    ("PROBE_AMBIENT", AMBIENT),
    ("PROBE_DIFFUSE", DIFFUSE),
    ("PROBE_SPECULAR", SPECULAR),
    ("PROBE_RIM", RIM),
    ("PROBE_CEL", CEL),
    ("PROBE_LINEAR", LINEAR),
    ("PROBE_ENCODED", ENCODED),
    ("PROBE_CODE", CODE),
    ("PROBE_SPECULAR_MAP", SPECULAR_MAP),
    ("PROBE_TO_EYE", TO_EYE),
    ("PROBE_LIGHTS", LIGHTS),
    ("PROBE_LIGHT_SLOTS", LIGHT_SLOTS),
    ("PROBE_SLOTS", SLOTS),
];

/// One probe's slots, read from its bytes.
struct Slots<'a>(&'a [u8]);

impl Slots<'_> {
    fn get(&self, slot: u32) -> [f32; 4] {
        let at = slot as usize * 16;
        let f = |i: usize| {
            self.0.get(at + 4 * i..at + 4 * i + 4).map_or(0.0, |b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        };
        [f(0), f(1), f(2), f(3)]
    }

    fn v3(&self, slot: u32) -> [f32; 3] {
        let [x, y, z, _] = self.get(slot);
        [x, y, z]
    }

    /// A term's colour where its presence flag (w) is set.
    fn term(&self, slot: u32) -> Option<[f32; 3]> {
        (self.get(slot)[3] > 0.5).then(|| self.v3(slot))
    }

    fn light(&self, i: u32) -> ProbeLight {
        let s = LIGHTS + i * LIGHT_SLOTS;
        let [lx, ly, lz, distance] = self.get(s);
        let [n_dot_l, cosine, attenuation, has_specular] = self.get(s + 1);
        ProbeLight {
            l: [lx, ly, lz],
            distance,
            n_dot_l,
            specular_cosine: (has_specular > 0.5).then_some(cosine),
            attenuation,
            diffuse: self.v3(s + 2),
            specular: self.v3(s + 3),
            to_light: self.v3(s + 4),
        }
    }
}

/// Decodes one probe's bytes (`pixel`: the full-image pixel; `sample`: the probed sample).
pub(super) fn decode(bytes: &[u8], pixel: [u32; 2], sample: Option<u32>) -> GpuProbe {
    let s = Slots(bytes);
    let [hit, front, n_dot_v, lights] = s.get(HEADER);
    if hit < 0.5 {
        return GpuProbe { pixel, ..GpuProbe::default() };
    }
    let [u, v, textured, cel] = s.get(UV);
    let textured = textured > 0.5;
    let code = s.v3(CODE).map(|c| c.clamp(0.0, 255.0) as u8);
    let max_lights = (SLOTS - LIGHTS) / LIGHT_SLOTS;
    GpuProbe {
        pixel,
        hit: true,
        front_facing: front > 0.5,
        sample,
        position: s.v3(POSITION),
        normal_interpolated: s.v3(NORMAL_INTERPOLATED),
        normal: s.v3(NORMAL),
        view: s.v3(VIEW),
        to_eye: s.v3(TO_EYE),
        n_dot_v,
        uv: [u, v],
        texel_raw: textured.then(|| s.v3(TEXEL_RAW)),
        texel_decoded: textured.then(|| s.v3(TEXEL_DECODED)),
        specular_map: s.term(SPECULAR_MAP).map(|[m, _, _]| m),
        ambient: s.term(AMBIENT),
        diffuse: s.term(DIFFUSE),
        specular: s.term(SPECULAR),
        rim: s.term(RIM),
        cel: (cel > 0.5).then(|| s.v3(CEL)),
        cel_band: (cel > 0.5).then(|| s.get(CEL)[3]),
        lights: (0..(lights as u32).min(max_lights)).map(|i| s.light(i)).collect(),
        linear: s.v3(LINEAR),
        encoded: s.v3(ENCODED),
        code,
    }
}
