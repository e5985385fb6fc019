// Scene shader: composed after `lecture.wgsl` at load time (see `gpu::render_shader_source`).
//
// Every term is guarded twice: by a pipeline-overridable constant (outer `if`), which the
// backend folds away when the term is off, and inside it by the uniform flag (a uniform
// branch). A *specialised* pipeline sets the constants to the scene's features, so a
// disabled term is not in the compiled shader; the *general* pipeline sets every constant
// to "on" (and GENERAL for the modes), so the uniforms alone decide: it is always ready
// while a specialised one compiles on a worker thread.

// The interface with the Rust side (`src/gpu/uniforms.rs`): every name, value and field
// offset below is checked against it by `tests/integration/shaders.rs`.
const GENERAL: u32 = 99u;
const SPECULAR_OFF: u32 = 0u;
const SPECULAR_PHONG: u32 = 1u;
const SPECULAR_BLINN_PHONG: u32 = 2u;
const ENCODE_NONE: u32 = 0u;
const ENCODE_POW: u32 = 1u;
const ENCODE_SRGB: u32 = 2u;
const DECODE_NONE: u32 = 0u;
const DECODE_POW: u32 = 1u;

override SPECULAR_MODEL: u32 = GENERAL;  // SPECULAR_*, or GENERAL: the uniform decides
override USE_DIFFUSE: bool = true;
override USE_AMBIENT: bool = true;
override SPECULAR_TINTED: bool = true;
override USE_RIM: bool = true;
override USE_CEL: bool = true;
override ATTENUATION_MODE: u32 = GENERAL; // ATTENUATION_* in lecture.wgsl, or GENERAL
override USE_TEXTURE: bool = true;
override TEXTURE_DECODE: u32 = GENERAL;   // DECODE_*, or GENERAL
override USE_SPECULAR_MAP: bool = true;   // spec · map(uv).r (general: a 1×1 white map)
override OUTPUT_ENCODE: u32 = GENERAL;    // ENCODE_*, or GENERAL
override NUM_LIGHTS: u32 = 8u;            // loop bound: the active lights (general: all 8)
// Off where every active light's factor is exactly 1 (a product by 1 changes no bit).
override USE_DIFFUSE_FACTORS: bool = true;
override USE_SPECULAR_SCALES: bool = true;
// Set by every specialised pipeline: its constants say what the uniform flags and light count
// say (`gpu::uniforms::globals` writes both from one `Features`), so those checks are left
// out. llvmpipe runs both sides of a branch under a mask even when its condition is uniform,
// and does not unroll a light loop that can break on a uniform: without them the loop unrolls
// to constant light indices (−33 % CPU per frame on phong-8, BENCHMARKS.md).
override SPECIALISED: bool = false;
// Quality knobs (always specialised, part of every pipeline's key).
override PER_VERTEX: bool = false;        // Gouraud: light at the vertices, interpolate
override FAST_POW: bool = false;          // specular pow by the Spherical Gaussian
// The analytic sphere's pipelines (`sphere.wgsl`): textures are sampled with its uv_gradient,
// since the hardware's derivatives of its uv jump to the smallest mip level across its seam.
override ANALYTIC_SPHERE: bool = false;
var<private> uv_gradient: vec4f; // d(uv)/dx, d(uv)/dy
// Debug output into a float target, for the render sweep (`gpu::DebugOutput`): 0 the image;
// 1 the linear colour before the output encode; 2 the raw inputs of the terms before any
// guard (sum of n.l, sum of the specular cosine, n.v, sum of attenuation), where a NaN that
// max(x, 0) or safe_pow would turn into 0 is still seen.
override DEBUG_OUTPUT: u32 = 0u;
// The pixel inspector's variant (`fs_probe`, `gpu::GpuProbe`): the same specialisation plus
// PROBE, which keeps the terms apart; TARGET_SRGB says the target encodes (for `code`).
override PROBE: bool = false;
override TARGET_SRGB: bool = false;
// False colour (`gpu::TermOutput`): one term as a scalar into a float target (x; y = 1 marks
// a scene fragment): 0 off; 1 diffuse, 2 specular, 3 rim, each its largest channel in linear
// light as it enters the sum; 4 attenuation and 5 N.L of the first light; 6 n.v.
override TERM_OUTPUT: u32 = 0u;
// The terms kept apart beyond what the image needs (the probe, false colour).
override KEEP_TERMS: bool = PROBE || TERM_OUTPUT != 0u;

override USE_PHONG: bool = SPECULAR_MODEL == SPECULAR_PHONG || SPECULAR_MODEL == GENERAL;
override USE_BLINN: bool = SPECULAR_MODEL == SPECULAR_BLINN_PHONG || SPECULAR_MODEL == GENERAL;
override USE_ATTENUATION: bool = ATTENUATION_MODE != ATTENUATION_NONE;

const MAX_LIGHTS: u32 = 8u;

// Bits of Globals.flags.
const FLAG_DIFFUSE: u32 = 1u;
const FLAG_AMBIENT: u32 = 2u;
const FLAG_TINTED: u32 = 4u;
const FLAG_RIM: u32 = 8u;
const FLAG_CEL: u32 = 16u;
const FLAG_TEXTURE: u32 = 32u;
const FLAG_SPECULAR_MAP: u32 = 64u;

struct Light {
    position: vec3f,
    ambient: f32,
    color: vec3f,
    diffuse: f32,
    specular: f32,
    ambient_scale: f32,  // Globals.ambient · ambient, multiplied on the CPU in f32
    specular_scale: f32, // Globals.specular_strength · specular, likewise
    _pad0: f32,
}

struct Globals {
    clip_from_world: mat4x4f,
    eye: vec3f,
    shininess: f32,
    base_color: vec3f,
    ambient: f32,
    rim_color: vec3f,
    rim_power: f32,
    cel_color: vec3f,
    cel_bands: f32,
    attenuation_k: vec3f, // Kc, Kl, Kq
    specular_strength: f32,
    rim_strength: f32,
    output_gamma: f32,
    texture_gamma: f32,
    flags: u32,           // FLAG_* bits
    specular_model: u32,  // SPECULAR_*
    attenuation_mode: u32, // ATTENUATION_*
    light_count: u32,
    texture_decode: u32,  // DECODE_*
    output_encode: u32,   // ENCODE_*
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    lights: array<Light, MAX_LIGHTS>,
}

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var material_texture: texture_2d<f32>;
@group(0) @binding(2) var material_sampler: sampler;
// A map is data: Rgba8Unorm reads it as stored, Rgba8UnormSrgb (the mistake) decodes it.
@group(0) @binding(3) var specular_map: texture_2d<f32>;

fn flag(bit: u32) -> bool {
    return SPECIALISED || (globals.flags & bit) != 0u;
}

struct VertexIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
}

struct VertexOut {
    // Invariant: the probe draw (depth compare Equal) must reproduce the main draw's depths.
    @builtin(position) @invariant clip: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    // Per-vertex lighting only: light on the surface colour, specular, and added light.
    @location(3) surface_light: vec3f,
    @location(4) specular_light: vec3f,
    @location(5) added_light: vec3f,
    // From the point to the eye and to lights 1-4 (`with_vectors`).
    @location(6) to_eye: vec3f,
    @location(7) to_light0: vec3f,
    @location(8) to_light1: vec3f,
    @location(9) to_light2: vec3f,
    @location(10) to_light3: vec3f,
}

// The parts of per-vertex lighting only the probe and false colour read.
struct VertexSplit {
    ambient: vec3f,
    rim: vec3f,
}

// One light's factors at a point (`light_terms`), shared by the sum (`light_point`) and the
// probe's per-light values; distance, n.l and the specular cosine only where KEEP_TERMS or
// DEBUG_OUTPUT 2 read them.
struct LightTerms {
    l: vec3f,
    distance: f32,
    n_dot_l: f32,
    specular_cosine: f32,
    attenuation: f32,
    ambient: f32,  // globals.ambient · light.ambient where the scene has ambient
    diffuse: f32,  // light.diffuse · max(n.l, 0) where it has diffuse
    specular: f32, // the specular model's lobe
}

// The lighting of one point, split so that the material colour can be applied per fragment:
// colour = surface · base + specular · (tinted ? base : 1) + added. The image, the probe and
// the debug outputs share this one accumulation; what only PROBE reads is written under it,
// so a specialised fs_main folds it away.
struct Terms {
    surface: vec3f,
    specular: vec3f,
    added: vec3f,
    raw: vec4f, // DEBUG_OUTPUT 2 only
    // KEEP_TERMS only: the ambient and diffuse parts of surface, the rim part of added, the
    // cel band. (Per light: `light_terms` again, which gives the very same values.)
    ambient: vec3f,
    diffuse: vec3f,
    rim: vec3f,
    cel_band: f32,
}

// The lecture's specular terms, or their cosines through the fast-math pow.
fn phong_term(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    if FAST_POW {
        return spherical_gaussian_pow(phong_cosine(n, l, v), shininess);
    }
    return phong_specular(n, l, v, shininess);
}

fn blinn_phong_term(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    if FAST_POW {
        return spherical_gaussian_pow(blinn_phong_cosine(n, l, v), shininess);
    }
    return blinn_phong_specular(n, l, v, shininess);
}

fn specular_cosine(n: vec3f, l: vec3f, v: vec3f, model: u32) -> f32 {
    return select(dot(n, safe_normalize(l + v)), dot(v, reflect(-l, n)), model == SPECULAR_PHONG);
}

fn specular_model() -> u32 {
    return select(SPECULAR_MODEL, globals.specular_model, SPECULAR_MODEL == GENERAL);
}

// The vectors from a point to the eye and to lights 1-4, set where a VertexOut is made: each
// is affine in the point, so the vertex shader's interpolate to the fragment's own (within
// rounding), and the fragment shader reads three uniforms fewer per vector, each a gather on
// lavapipe (~25 instructions per 8 fragments, BENCHMARKS.md). Lights 5-8: `to_light`.
fn with_vectors(v: VertexOut) -> VertexOut {
    var out = v;
    out.to_eye = globals.eye - v.world;
    out.to_light0 = globals.lights[0].position - v.world;
    out.to_light1 = globals.lights[1].position - v.world;
    out.to_light2 = globals.lights[2].position - v.world;
    out.to_light3 = globals.lights[3].position - v.world;
    return out;
}

// From the point to light i.
fn to_light(in: VertexOut, i: u32) -> vec3f {
    switch i {
        case 0u: { return in.to_light0; }
        case 1u: { return in.to_light1; }
        case 2u: { return in.to_light2; }
        case 3u: { return in.to_light3; }
        default: { return globals.lights[i].position - in.world; }
    }
}

// `normal` is the normalised n (named as light_point's parameter, which the robustness
// tests' planted lines use); `to_light` the vector from the point to light i.
fn light_terms(i: u32, to_light: vec3f, normal: vec3f, v: vec3f) -> LightTerms {
    let n = normal;
    let model = specular_model();
    let mode = select(ATTENUATION_MODE, globals.attenuation_mode, ATTENUATION_MODE == GENERAL);
    let light = globals.lights[i];
    var t: LightTerms;
    let l = safe_normalize(to_light);
    t.l = l;
    t.attenuation = 1.0;
    if USE_ATTENUATION {
        let kq = globals.attenuation_k;
        t.attenuation = attenuation(mode, length(to_light), kq.x, kq.y, kq.z);
    }
    if USE_AMBIENT {
        if flag(FLAG_AMBIENT) {
            t.ambient = light.ambient_scale;
        }
    }
    if USE_DIFFUSE {
        if flag(FLAG_DIFFUSE) {
            t.diffuse = lambert_diffuse(n, t.l);
            if USE_DIFFUSE_FACTORS {
                t.diffuse = light.diffuse * t.diffuse;
            }
        }
    }
    if USE_PHONG {
        if model == SPECULAR_PHONG {
            t.specular = phong_term(n, t.l, v, globals.shininess);
        }
    }
    if USE_BLINN {
        if model == SPECULAR_BLINN_PHONG {
            t.specular = blinn_phong_term(n, t.l, v, globals.shininess);
        }
    }
    if KEEP_TERMS || DEBUG_OUTPUT == 2u {
        t.distance = length(to_light);
        t.n_dot_l = dot(n, t.l);
        t.specular_cosine = specular_cosine(n, t.l, v, model);
    }
    return t;
}

// A light's diffuse and specular as they enter the sum, before the material colour.
fn light_diffuse(i: u32, t: LightTerms) -> vec3f {
    return t.attenuation * globals.lights[i].color * t.diffuse;
}

fn light_specular(i: u32, t: LightTerms) -> vec3f {
    let light = globals.lights[i];
    var specular = t.specular;
    if USE_SPECULAR_SCALES {
        specular = light.specular_scale * specular;
    }
    return t.attenuation * light.color * specular;
}

// The lighting at the point of `in` (its normal and vectors).
fn light_point(in: VertexOut) -> Terms {
    let n = safe_normalize(in.normal);
    let v = safe_normalize(in.to_eye);
    var out: Terms;
    if DEBUG_OUTPUT == 2u {
        out.raw.z = dot(n, v);
    }
    var lit = true;
    if USE_CEL {
        if flag(FLAG_CEL) {
            out.added = cel_shading(n, v, globals.cel_color, globals.cel_bands);
            lit = false;
            if KEEP_TERMS {
                // The band cel_shading quantises n.v to.
                out.cel_band = cel_band(n, v, globals.cel_bands);
            }
        }
    }
    if lit {
        for (var i = 0u; i < NUM_LIGHTS; i++) {
            if !SPECIALISED && i >= globals.light_count {
                break;
            }
            let t = light_terms(i, to_light(in, i), n, v);
            let k = t.attenuation;
            let color = globals.lights[i].color;
            var surface = t.ambient;
            if USE_DIFFUSE {
                if flag(FLAG_DIFFUSE) {
                    surface += t.diffuse;
                }
            }
            if DEBUG_OUTPUT == 2u {
                out.raw.x += t.n_dot_l;
                out.raw.y += t.specular_cosine;
                out.raw.w += k;
            }
            out.surface += k * color * surface;
            out.specular += light_specular(i, t);
            if KEEP_TERMS {
                out.ambient += k * color * t.ambient;
                out.diffuse += light_diffuse(i, t);
            }
        }
    }
    if USE_RIM {
        if flag(FLAG_RIM) {
            let rim = globals.rim_strength * rim_lighting(n, v, globals.rim_color, globals.rim_power);
            out.added += rim;
            if KEEP_TERMS {
                out.rim = rim;
            }
        }
    }
    return out;
}

// Both vertex entry points: the same clip position (invariant) and lighting.
fn vertex(in: VertexIn, split: ptr<function, VertexSplit>) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4f(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.uv = in.uv;
    out.surface_light = vec3f(0.0);
    out.specular_light = vec3f(0.0);
    out.added_light = vec3f(0.0);
    out = with_vectors(out);
    if PER_VERTEX {
        let lighting = light_point(out);
        out.surface_light = lighting.surface;
        out.specular_light = lighting.specular;
        out.added_light = lighting.added;
        if KEEP_TERMS {
            (*split).ambient = lighting.ambient;
            (*split).rim = lighting.rim;
        }
    }
    return out;
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var split: VertexSplit;
    return vertex(in, &split);
}

fn textured() -> bool {
    return USE_TEXTURE && flag(FLAG_TEXTURE);
}

// The filtered texel: a hardware sRGB decode (texture format) has already happened per
// texel; the shader decode applies after filtering, as the lecture's pow(texture(...), 2.2).
fn sample_texel(uv: vec2f) -> vec3f {
    if ANALYTIC_SPHERE {
        return textureSampleGrad(material_texture, material_sampler, uv, uv_gradient.xy, uv_gradient.zw).rgb;
    }
    return textureSample(material_texture, material_sampler, uv).rgb;
}

fn decode_texel(c: vec3f) -> vec3f {
    let decode = select(TEXTURE_DECODE, globals.texture_decode, TEXTURE_DECODE == GENERAL);
    if decode == DECODE_POW {
        return safe_pow3(c, globals.texture_gamma);
    }
    return c;
}

fn material_base(uv: vec2f) -> vec3f {
    if USE_TEXTURE {
        if flag(FLAG_TEXTURE) {
            return decode_texel(sample_texel(uv));
        }
    }
    return globals.base_color;
}

fn encode_output(c: vec3f) -> vec3f {
    let encode = select(OUTPUT_ENCODE, globals.output_encode, OUTPUT_ENCODE == GENERAL);
    if encode == ENCODE_POW {
        let g = globals.output_gamma;
        return vec3f(gamma_encode(c.x, g), gamma_encode(c.y, g), gamma_encode(c.z, g));
    } else if encode == ENCODE_SRGB {
        return vec3f(linear_to_srgb(c.x), linear_to_srgb(c.y), linear_to_srgb(c.z));
    }
    return c;
}

// A fragment's terms, lit per fragment or interpolated from the vertices (`split`: the
// interpolated parts the probe and false colour read).
fn fragment_terms(in: VertexOut, split: VertexSplit) -> Terms {
    if PER_VERTEX {
        var t: Terms;
        t.surface = in.surface_light;
        t.specular = in.specular_light;
        t.added = in.added_light;
        if KEEP_TERMS {
            t.ambient = split.ambient;
            t.diffuse = in.surface_light - split.ambient;
            t.rim = split.rim;
        }
        return t;
    }
    return light_point(in);
}

fn tinted_specular(specular: vec3f, base: vec3f) -> vec3f {
    if SPECULAR_TINTED {
        if flag(FLAG_TINTED) {
            return specular * base;
        }
    }
    return specular;
}

// The specular map's value at uv (its red channel), 1 without a map.
fn specular_map_value(uv: vec2f) -> f32 {
    if USE_SPECULAR_MAP {
        if flag(FLAG_SPECULAR_MAP) {
            if ANALYTIC_SPHERE {
                return textureSampleGrad(specular_map, material_sampler, uv, uv_gradient.xy, uv_gradient.zw).r;
            }
            return textureSample(specular_map, material_sampler, uv).r;
        }
    }
    return 1.0;
}

// The specular term as it enters the sum: tinted, then scaled by the map (`map`).
fn mapped_specular(specular: vec3f, base: vec3f, map: f32) -> vec3f {
    return tinted_specular(specular, base) * map;
}

// The image's value of a fragment lit by `lighting` at `uv`: material, map, sum, encode
// (`fs_main` and the analytic sphere's `fs_sphere`).
fn fragment_color(lighting: Terms, uv: vec2f) -> vec4f {
    if DEBUG_OUTPUT == 2u {
        return lighting.raw;
    }
    let base = material_base(uv);
    let map = specular_map_value(uv);
    let color = lighting.surface * base + mapped_specular(lighting.specular, base, map) + lighting.added;
    if DEBUG_OUTPUT == 1u {
        return vec4f(color, 1.0);
    }
    return vec4f(encode_output(color), 1.0);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    if DEBUG_OUTPUT == 2u {
        // Lit per fragment even under per-vertex lighting: the raw inputs are per fragment.
        return light_point(in).raw;
    }
    return fragment_color(fragment_terms(in, VertexSplit()), in.uv);
}

// The floor no shader can beat: the same geometry in one flat colour (`shadelab bench`).
@fragment
fn fs_flat(in: VertexOut) -> @location(0) vec4f {
    return vec4f(globals.base_color, 1.0);
}
