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
override OUTPUT_ENCODE: u32 = GENERAL;    // ENCODE_*, or GENERAL
override NUM_LIGHTS: u32 = 8u;            // loop bound: the active lights (general: all 8)
// Quality knobs (always specialised, part of every pipeline's key).
override PER_VERTEX: bool = false;        // Gouraud: light at the vertices, interpolate
override FAST_POW: bool = false;          // specular pow by the Spherical Gaussian
// Debug output into a float target, for the render sweep (`gpu::DebugOutput`): 0 the image;
// 1 the linear colour before the output encode; 2 the raw inputs of the terms before any
// guard (sum of n.l, sum of the specular cosine, n.v, sum of attenuation), where a NaN that
// max(x, 0) or safe_pow would turn into 0 is still seen.
override DEBUG_OUTPUT: u32 = 0u;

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

struct Light {
    position: vec3f,
    ambient: f32,
    color: vec3f,
    diffuse: f32,
    specular: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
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

fn flag(bit: u32) -> bool {
    return (globals.flags & bit) != 0u;
}

struct VertexIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
}

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    // Per-vertex lighting only: light on the surface colour, specular, and added light.
    @location(3) surface_light: vec3f,
    @location(4) specular_light: vec3f,
    @location(5) added_light: vec3f,
}

// The lighting of one point, split so that the material colour can be applied per fragment:
// colour = surface · base + specular · (tinted ? base : 1) + added.
struct Lighting {
    surface: vec3f,
    specular: vec3f,
    added: vec3f,
    raw: vec4f, // DEBUG_OUTPUT 2 only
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

fn light_point(world: vec3f, normal: vec3f) -> Lighting {
    let n = safe_normalize(normal);
    let v = safe_normalize(globals.eye - world);
    var out = Lighting(vec3f(0.0), vec3f(0.0), vec3f(0.0), vec4f(0.0));
    if DEBUG_OUTPUT == 2u {
        out.raw.z = dot(n, v);
    }
    var lit = true;
    if USE_CEL {
        if flag(FLAG_CEL) {
            out.added = cel_shading(n, v, globals.cel_color, globals.cel_bands);
            lit = false;
        }
    }
    if lit {
        let model = select(SPECULAR_MODEL, globals.specular_model, SPECULAR_MODEL == GENERAL);
        let mode = select(ATTENUATION_MODE, globals.attenuation_mode, ATTENUATION_MODE == GENERAL);
        for (var i = 0u; i < NUM_LIGHTS; i++) {
            if i >= globals.light_count {
                break;
            }
            let light = globals.lights[i];
            let to_light = light.position - world;
            let l = safe_normalize(to_light);
            var k = 1.0;
            if USE_ATTENUATION {
                let kq = globals.attenuation_k;
                k = attenuation(mode, length(to_light), kq.x, kq.y, kq.z);
            }
            var surface = 0.0;
            if USE_AMBIENT {
                if flag(FLAG_AMBIENT) {
                    surface += globals.ambient * light.ambient;
                }
            }
            if USE_DIFFUSE {
                if flag(FLAG_DIFFUSE) {
                    surface += light.diffuse * lambert_diffuse(n, l);
                }
            }
            var spec = 0.0;
            if USE_PHONG {
                if model == SPECULAR_PHONG {
                    spec = phong_term(n, l, v, globals.shininess);
                }
            }
            if USE_BLINN {
                if model == SPECULAR_BLINN_PHONG {
                    spec = blinn_phong_term(n, l, v, globals.shininess);
                }
            }
            if DEBUG_OUTPUT == 2u {
                out.raw.x += dot(n, l);
                out.raw.y += select(dot(n, safe_normalize(l + v)), dot(v, reflect(-l, n)), model == SPECULAR_PHONG);
                out.raw.w += k;
            }
            out.surface += k * light.color * surface;
            out.specular += k * light.color * (globals.specular_strength * light.specular * spec);
        }
    }
    if USE_RIM {
        if flag(FLAG_RIM) {
            out.added += globals.rim_strength * rim_lighting(n, v, globals.rim_color, globals.rim_power);
        }
    }
    return out;
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4f(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.uv = in.uv;
    out.surface_light = vec3f(0.0);
    out.specular_light = vec3f(0.0);
    out.added_light = vec3f(0.0);
    if PER_VERTEX {
        let lighting = light_point(in.position, in.normal);
        out.surface_light = lighting.surface;
        out.specular_light = lighting.specular;
        out.added_light = lighting.added;
    }
    return out;
}

fn material_base(uv: vec2f) -> vec3f {
    if USE_TEXTURE {
        if flag(FLAG_TEXTURE) {
            // A hardware sRGB decode (texture format) has already happened per texel; the
            // shader decode applies after filtering, as the lecture's pow(texture(...), 2.2).
            let c = textureSample(material_texture, material_sampler, uv).rgb;
            let decode = select(TEXTURE_DECODE, globals.texture_decode, TEXTURE_DECODE == GENERAL);
            if decode == DECODE_POW {
                return safe_pow3(c, globals.texture_gamma);
            }
            return c;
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

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    if DEBUG_OUTPUT == 2u {
        return light_point(in.world, in.normal).raw;
    }
    var lighting = Lighting(in.surface_light, in.specular_light, in.added_light, vec4f(0.0));
    if !PER_VERTEX {
        lighting = light_point(in.world, in.normal);
    }
    let base = material_base(in.uv);
    var specular = lighting.specular;
    if SPECULAR_TINTED {
        if flag(FLAG_TINTED) {
            specular *= base;
        }
    }
    let color = lighting.surface * base + specular + lighting.added;
    if DEBUG_OUTPUT == 1u {
        return vec4f(color, 1.0);
    }
    return vec4f(encode_output(color), 1.0);
}

// The floor no shader can beat: the same geometry in one flat colour (`shadelab bench`).
@fragment
fn fs_flat(in: VertexOut) -> @location(0) vec4f {
    return vec4f(globals.base_color, 1.0);
}
