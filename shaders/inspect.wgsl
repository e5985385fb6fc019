// The pixel inspector's and false colour's entry points (`fs_probe`, `fs_term`): composed
// after `render.wgsl`, whose accumulation of terms (`Terms`, `light_point`) they read, with
// the same override constants, so they see exactly what `fs_main` computes.

// VertexOut and, for per-vertex lighting, the ambient part of surface_light and the rim part
// of added_light: the probe's and false colour's vertex output (`vs_probe`), so that the image
// pipelines carry no varyings they do not read.
struct ProbeVertexOut {
    @builtin(position) @invariant clip: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) surface_light: vec3f,
    @location(4) specular_light: vec3f,
    @location(5) added_light: vec3f,
    @location(6) to_eye: vec3f,
    @location(7) to_light0: vec3f,
    @location(8) to_light1: vec3f,
    @location(9) to_light2: vec3f,
    @location(10) to_light3: vec3f,
    @location(11) ambient_light: vec3f,
    @location(12) rim_light: vec3f,
}

@vertex
fn vs_probe(in: VertexIn) -> ProbeVertexOut {
    var split: VertexSplit;
    let v = vertex(in, &split);
    return ProbeVertexOut(
        v.clip, v.world, v.normal, v.uv, v.surface_light, v.specular_light, v.added_light,
        v.to_eye, v.to_light0, v.to_light1, v.to_light2, v.to_light3, split.ambient, split.rim,
    );
}

fn image_vertex(p: ProbeVertexOut) -> VertexOut {
    return VertexOut(
        p.clip, p.world, p.normal, p.uv, p.surface_light, p.specular_light, p.added_light,
        p.to_eye, p.to_light0, p.to_light1, p.to_light2, p.to_light3,
    );
}

// One probe's fixed slots in the storage buffer (`src/gpu/probe_layout.rs` is the Rust side,
// checked against these by `tests/integration/shaders.rs`). Slot HEADER: hit, front facing,
// n.v, lights written; slots with a term's colour carry 1 in w where the scene has the term.
const PROBE_HEADER: u32 = 0u;
const PROBE_POSITION: u32 = 1u;
const PROBE_NORMAL_INTERPOLATED: u32 = 2u;
const PROBE_NORMAL: u32 = 3u;
const PROBE_VIEW: u32 = 4u;
const PROBE_UV: u32 = 5u;           // uv, textured (z), cel (w)
const PROBE_TEXEL_RAW: u32 = 6u;
const PROBE_TEXEL_DECODED: u32 = 7u;
const PROBE_AMBIENT: u32 = 8u;
const PROBE_DIFFUSE: u32 = 9u;
const PROBE_SPECULAR: u32 = 10u;
const PROBE_RIM: u32 = 11u;
const PROBE_CEL: u32 = 12u;         // colour, band (w)
const PROBE_LINEAR: u32 = 13u;
const PROBE_ENCODED: u32 = 14u;
const PROBE_CODE: u32 = 15u;
const PROBE_SPECULAR_MAP: u32 = 16u; // the map's value (x), has a map (w)
const PROBE_TO_EYE: u32 = 17u;      // the interpolated vector to the eye (`with_vectors`)
const PROBE_LIGHTS: u32 = 18u;      // then PROBE_LIGHT_SLOTS per light:
const PROBE_LIGHT_SLOTS: u32 = 5u;  // l + distance; n.l, specular cosine, k, has specular;
                                    // diffuse; specular; the vector to the light
const PROBE_SLOTS: u32 = 58u;

fn largest(c: vec3f) -> f32 {
    return max(c.x, max(c.y, c.z));
}

// How many lights the fragment has its own values of (none where cel replaces the lighting
// or the vertices are lit).
fn fragment_lights() -> u32 {
    let cel = USE_CEL && flag(FLAG_CEL);
    return select(0u, min(globals.light_count, NUM_LIGHTS), !cel && !PER_VERTEX);
}

// The first light's factors (zero where the fragment has none).
fn first_light(in: VertexOut) -> LightTerms {
    var t: LightTerms;
    if fragment_lights() > 0u {
        t = light_terms(0u, to_light(in, 0u), safe_normalize(in.normal), safe_normalize(in.to_eye));
    }
    return t;
}

// The false-colour scalar of TERM_OUTPUT (per-vertex lighting has no per-light values: the
// attenuation and N.L are then 0).
fn term_value(in: VertexOut, split: VertexSplit) -> f32 {
    let t = fragment_terms(in, split);
    let base = material_base(in.uv);
    switch TERM_OUTPUT {
        case 1u: { return largest(t.diffuse * base); }
        case 2u: { return largest(mapped_specular(t.specular, base, specular_map_value(in.uv))); }
        case 3u: { return largest(t.rim); }
        case 4u: { return first_light(in).attenuation; }
        case 5u: { return first_light(in).n_dot_l; }
        default: { return dot(safe_normalize(in.normal), safe_normalize(in.to_eye)); }
    }
}

// False colour (TERM_OUTPUT != 0): the term's value, and 1 to mark a scene fragment.
@fragment
fn fs_term(p: ProbeVertexOut) -> @location(0) vec4f {
    return vec4f(term_value(image_vertex(p), VertexSplit(p.ambient_light, p.rim_light)), 1.0, 0.0, 1.0);
}

@group(1) @binding(0) var<storage, read_write> probe_out: array<vec4f, PROBE_SLOTS>;

fn probe_term(slot: u32, value: vec3f, present: bool) {
    probe_out[slot] = vec4f(value, select(0.0, 1.0, present));
}

// The 8-bit code the target stores for a shader output x: round(clamp(x, 0, 1) · 255), after
// the hardware's sRGB encode on an sRGB target.
fn probe_code(x: vec3f) -> vec3f {
    var c = clamp(x, vec3f(0.0), vec3f(1.0));
    if TARGET_SRGB {
        c = vec3f(linear_to_srgb(c.x), linear_to_srgb(c.y), linear_to_srgb(c.z));
    }
    return floor(c * 255.0 + 0.5);
}

// The probe variant of fs_main (PROBE = true, same specialisation): drawn over the main
// pass's depth (compare Equal) in a 1×1 scissor; writes the fragment's inputs and every term.
// Early depth test: a fragment hidden behind the visible one must not write the slots.
@fragment @early_depth_test(force)
fn fs_probe(p: ProbeVertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
    return probe_fragment(image_vertex(p), VertexSplit(p.ambient_light, p.rim_light), front);
}

// The probe of one fragment (fs_probe's, and the analytic sphere's `fs_sphere_probe`).
fn probe_fragment(in: VertexOut, split: VertexSplit, front: bool) -> vec4f {
    let t = fragment_terms(in, split);
    let texel = sample_texel(in.uv);
    let base = material_base(in.uv);
    let map = specular_map_value(in.uv);
    let tinted = mapped_specular(vec3f(1.0), base, map);
    let color = t.surface * base + mapped_specular(t.specular, base, map) + t.added;
    let n = safe_normalize(in.normal);
    let v = safe_normalize(in.to_eye);
    let model = specular_model();
    let cel = USE_CEL && flag(FLAG_CEL);
    let lit = !cel;
    let lights = fragment_lights();
    probe_out[PROBE_HEADER] = vec4f(1.0, select(0.0, 1.0, front), dot(n, v), f32(lights));
    probe_out[PROBE_POSITION] = vec4f(in.world, 0.0);
    probe_out[PROBE_NORMAL_INTERPOLATED] = vec4f(in.normal, 0.0);
    probe_out[PROBE_NORMAL] = vec4f(n, 0.0);
    probe_out[PROBE_VIEW] = vec4f(v, 0.0);
    probe_out[PROBE_TO_EYE] = vec4f(in.to_eye, 0.0);
    probe_out[PROBE_UV] = vec4f(in.uv, select(0.0, 1.0, textured()), select(0.0, 1.0, cel));
    probe_out[PROBE_TEXEL_RAW] = vec4f(texel, 0.0);
    probe_out[PROBE_TEXEL_DECODED] = vec4f(decode_texel(texel), 0.0);
    probe_term(PROBE_AMBIENT, t.ambient * base, lit && USE_AMBIENT && flag(FLAG_AMBIENT));
    probe_term(PROBE_DIFFUSE, t.diffuse * base, lit && USE_DIFFUSE && flag(FLAG_DIFFUSE));
    probe_term(PROBE_SPECULAR, mapped_specular(t.specular, base, map), lit && model != SPECULAR_OFF);
    probe_term(PROBE_SPECULAR_MAP, vec3f(map, 0.0, 0.0), USE_SPECULAR_MAP && flag(FLAG_SPECULAR_MAP));
    probe_term(PROBE_RIM, t.rim, USE_RIM && flag(FLAG_RIM));
    probe_out[PROBE_CEL] = vec4f(t.added - t.rim, t.cel_band);
    probe_out[PROBE_LINEAR] = vec4f(color, 0.0);
    let encoded = encode_output(color);
    probe_out[PROBE_ENCODED] = vec4f(encoded, 0.0);
    probe_out[PROBE_CODE] = vec4f(probe_code(encoded), 0.0);
    for (var i = 0u; i < lights; i++) {
        let to = to_light(in, i);
        let lt = light_terms(i, to, n, v);
        let s = PROBE_LIGHTS + i * PROBE_LIGHT_SLOTS;
        probe_out[s] = vec4f(lt.l, lt.distance);
        let has_specular = select(0.0, 1.0, model != SPECULAR_OFF);
        probe_out[s + 1u] = vec4f(lt.n_dot_l, lt.specular_cosine, lt.attenuation, has_specular);
        probe_out[s + 2u] = vec4f(light_diffuse(i, lt) * base, 0.0);
        probe_out[s + 3u] = vec4f(light_specular(i, lt) * tinted, 0.0);
        probe_out[s + 4u] = vec4f(to, 0.0);
    }
    return vec4f(color, 1.0);
}
