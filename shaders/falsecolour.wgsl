// One false-colour term of a view (its float target: x the value, y = 1 on the scene) through
// the heat map's 256-texel table (filled from `figure::heat_color`, as `difference.wgsl`'s)
// over a stated range. Composed after `lecture.wgsl` and `composite.wgsl`.

struct TermRange {
    range: vec4f, // x: value at the bar's bottom, y: at its top, z: the background's code / 255
}

@group(0) @binding(2) var<uniform> term_range: TermRange;
@group(0) @binding(3) var term_heat: texture_2d<f32>;

@fragment
fn fs_false_colour(@builtin(position) position: vec4f) -> @location(0) vec4f {
    let size = vec2i(textureDimensions(image));
    let p = clamp(vec2i(floor((position.xy - composite.origin) / composite.scale)), vec2i(0), size - vec2i(1));
    let v = textureLoad(image, p, 0);
    var c = vec3f(term_range.range.z);
    if v.y > 0.5 {
        let r = term_range.range;
        let t = clamp((v.x - r.x) / max(r.y - r.x, 1e-12), 0.0, 1.0);
        c = textureLoad(term_heat, vec2i(i32(round(t * 255.0)), 0), 0).rgb;
    }
    if composite.surface_srgb > 0.5 {
        return vec4f(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b), 1.0);
    }
    return vec4f(c, 1.0);
}
