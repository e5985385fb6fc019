// Scene shader: composed after `lecture.wgsl` at load time (see `gpu::shader_source`).
// Feature flags are pipeline-overridable constants, so a term the scene does not use is
// folded away before the backend compiles the shader.

override SPECULAR_MODEL: u32 = 2u;     // 0 off, 1 Phong, 2 Blinn-Phong
override USE_DIFFUSE: bool = true;
override USE_AMBIENT: bool = true;
override SPECULAR_TINTED: bool = false;
override USE_RIM: bool = false;
override USE_CEL: bool = false;
override ATTENUATION_MODE: u32 = 0u;   // ATTENUATION_* in lecture.wgsl
override USE_TEXTURE: bool = false;
override TEXTURE_DECODE: u32 = 0u;     // 0 none, 1 pow(c, gamma)
override OUTPUT_ENCODE: u32 = 2u;      // 0 none, 1 pow(c, 1/gamma), 2 exact sRGB
override NUM_LIGHTS: u32 = 1u;         // active lights: the loop runs over these only

const MAX_LIGHTS: u32 = 8u;

struct Light {
    position: vec4f,
    color: vec4f,
    intensity: vec4f, // ambient, diffuse, specular, unused
}

struct Globals {
    clip_from_world: mat4x4f,
    eye: vec4f,
    base_color: vec4f,
    rim: vec4f,           // rgb colour, w power
    cel: vec4f,           // rgb colour, w bands
    terms: vec4f,         // ambient, specular strength, rim strength, shininess
    attenuation_k: vec4f, // Kc, Kl, Kq, unused
    gamma: vec4f,         // output gamma, texture gamma, unused, unused
    lights: array<Light, MAX_LIGHTS>,
}

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var material_texture: texture_2d<f32>;
@group(0) @binding(2) var material_sampler: sampler;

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
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4f(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.uv = in.uv;
    return out;
}

fn material_base(uv: vec2f) -> vec3f {
    if USE_TEXTURE {
        // A hardware sRGB decode (texture format) has already happened per texel; the
        // shader decode applies after filtering, as the lecture's pow(texture(...), 2.2).
        let c = textureSample(material_texture, material_sampler, uv).rgb;
        if TEXTURE_DECODE == 1u {
            return safe_pow3(c, globals.gamma.y);
        }
        return c;
    }
    return globals.base_color.rgb;
}

fn shade(world: vec3f, normal: vec3f, base: vec3f) -> vec3f {
    let n = safe_normalize(normal);
    let v = safe_normalize(globals.eye.xyz - world);
    var color = vec3f(0.0);
    if USE_CEL {
        color = cel_shading(n, v, globals.cel.rgb, globals.cel.w);
    } else {
        for (var i = 0u; i < NUM_LIGHTS; i++) {
            let light = globals.lights[i];
            let to_light = light.position.xyz - world;
            let l = safe_normalize(to_light);
            var k = 1.0;
            if ATTENUATION_MODE != ATTENUATION_NONE {
                k = attenuation(ATTENUATION_MODE, length(to_light), globals.attenuation_k.x,
                    globals.attenuation_k.y, globals.attenuation_k.z);
            }
            var surface = 0.0;
            if USE_AMBIENT {
                surface += globals.terms.x * light.intensity.x;
            }
            if USE_DIFFUSE {
                surface += light.intensity.y * lambert_diffuse(n, l);
            }
            var spec = 0.0;
            if SPECULAR_MODEL == 1u {
                spec = phong_specular(n, l, v, globals.terms.w);
            } else if SPECULAR_MODEL == 2u {
                spec = blinn_phong_specular(n, l, v, globals.terms.w);
            }
            var specular = vec3f(globals.terms.y * light.intensity.z * spec);
            if SPECULAR_TINTED {
                specular *= base;
            }
            color += k * light.color.rgb * (surface * base + specular);
        }
    }
    if USE_RIM {
        color += globals.terms.z * rim_lighting(n, v, globals.rim.rgb, globals.rim.w);
    }
    return color;
}

fn encode_output(c: vec3f) -> vec3f {
    if OUTPUT_ENCODE == 1u {
        let g = globals.gamma.x;
        return vec3f(gamma_encode(c.x, g), gamma_encode(c.y, g), gamma_encode(c.z, g));
    } else if OUTPUT_ENCODE == 2u {
        return vec3f(linear_to_srgb(c.x), linear_to_srgb(c.y), linear_to_srgb(c.z));
    }
    return c;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    let base = material_base(in.uv);
    return vec4f(encode_output(shade(in.world, in.normal, base)), 1.0);
}
