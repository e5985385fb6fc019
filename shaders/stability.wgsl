// Numerical-stability harness: runs one function of `lecture.wgsl` (composed before this
// file, the very text the render pipeline uses) over a buffer of inputs.

struct Input {
    a: vec4f,
    b: vec4f,
    c: vec4f,
    d: vec4f,
}

override FUNCTION: u32 = 0u;

@group(0) @binding(0) var<storage, read> inputs: array<Input>;
@group(0) @binding(1) var<storage, read_write> outputs: array<vec4f>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if i >= arrayLength(&inputs) {
        return;
    }
    let x = inputs[i];
    var r = vec4f(0.0);
    switch FUNCTION {
        case 0u: { r.x = safe_pow(x.a.x, x.a.y); }
        case 1u: { r = vec4f(safe_normalize(x.a.xyz), 0.0); }
        case 2u: { r.x = lambert_diffuse(x.a.xyz, x.b.xyz); }
        case 3u: { r.x = phong_specular(x.a.xyz, x.b.xyz, x.c.xyz, x.d.x); }
        case 4u: { r.x = blinn_phong_specular(x.a.xyz, x.b.xyz, x.c.xyz, x.d.x); }
        case 5u: { r = vec4f(rim_lighting(x.a.xyz, x.b.xyz, x.c.xyz, x.d.x), 0.0); }
        case 6u: { r = vec4f(cel_shading(x.a.xyz, x.b.xyz, x.c.xyz, x.d.x), 0.0); }
        case 7u: { r.x = attenuation(u32(x.a.y), x.a.x, x.b.x, x.b.y, x.b.z); }
        case 8u: { r.x = linear_to_srgb(x.a.x); }
        case 9u: { r.x = srgb_to_linear(x.a.x); }
        case 10u: { r.x = gamma_encode(x.a.x, x.a.y); }
        case 11u: { r.x = gamma_decode(x.a.x, x.a.y); }
        case 12u: { r.x = spherical_gaussian_pow(x.a.x, x.a.y); }
        default: {}
    }
    outputs[i] = r;
}
