// |A − B| of two views' stored codes as a heat map, composited like `composite.wgsl` (one
// texel per physical pixel). Composed after `lecture.wgsl` and `composite.wgsl`; the heat
// colours come from a 256-texel table filled from `figure::heat_color` (one definition).

struct Difference {
    a: vec4f,      // view A's output: target sRGB (0/1), encode (0 none, 1 pow, 2 sRGB), gamma
    b: vec4f,      // view B's, the same
    scale: vec4f,  // x: full scale of the heat map; y: 1 for 8-bit codes, 0 for linear light
}

@group(0) @binding(2) var image_b: texture_2d<f32>;
@group(0) @binding(3) var<uniform> difference: Difference;
@group(0) @binding(4) var heat: texture_2d<f32>;

// The linear light a stored code stands for: as `figure::code_to_linear`.
fn code_to_linear(stored: f32, o: vec4f) -> f32 {
    var written = stored;
    if o.x > 0.5 {
        written = srgb_to_linear(stored);
    }
    if o.y > 1.5 {
        return srgb_to_linear(written);
    }
    if o.y > 0.5 {
        return gamma_decode(written, o.z);
    }
    return written;
}

fn channel_difference(a: f32, b: f32) -> f32 {
    if difference.scale.y > 0.5 {
        return abs(round(a * 255.0) - round(b * 255.0));
    }
    return abs(code_to_linear(a, difference.a) - code_to_linear(b, difference.b));
}

@fragment
fn fs_difference(@builtin(position) position: vec4f) -> @location(0) vec4f {
    let size = vec2i(textureDimensions(image));
    let p = clamp(vec2i(floor((position.xy - composite.origin) / composite.scale)), vec2i(0), size - vec2i(1));
    let a = textureLoad(image, p, 0);
    let b = textureLoad(image_b, p, 0);
    let d = max(channel_difference(a.r, b.r), max(channel_difference(a.g, b.g), channel_difference(a.b, b.b)));
    let t = clamp(d / max(difference.scale.x, 1e-6), 0.0, 1.0);
    let c = textureLoad(heat, vec2i(i32(round(t * 255.0)), 0), 0);
    if composite.surface_srgb > 0.5 {
        return vec4f(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b), 1.0);
    }
    return vec4f(c.rgb, 1.0);
}
