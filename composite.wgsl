// Composites the viewport's own render target into egui's pass: one texel per physical
// pixel by textureLoad (no filtering, no dithering), so the window shows exactly the codes
// `shadelab render` writes. Composed after `lecture.wgsl` (for srgb_to_linear).

struct Composite {
    origin: vec2f,      // top-left of the viewport in framebuffer pixels
    scale: f32,         // physical pixels per rendered pixel (> 1 while dragging on slow GPUs)
    surface_srgb: f32,  // 1 when egui's surface encodes on write
}

@group(0) @binding(0) var<uniform> composite: Composite;
// Whether egui's surface encodes on write, as a pipeline constant: a branch on the uniform's
// `surface_srgb` makes llvmpipe run both sides (three pows) for every viewport pixel.
override SURFACE_SRGB: bool = false;
@group(0) @binding(1) var image: texture_2d<f32>;

@vertex
fn vs_composite(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    // One triangle covering the viewport.
    let xy = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(xy * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_composite(@builtin(position) position: vec4f) -> @location(0) vec4f {
    let size = vec2i(textureDimensions(image));
    let p = vec2i(floor((position.xy - composite.origin) / composite.scale));
    let c = textureLoad(image, clamp(p, vec2i(0), size - vec2i(1)), 0);
    if SURFACE_SRGB {
        // Hand an sRGB surface linear values so that what it stores are our codes.
        return vec4f(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b), 1.0);
    }
    return vec4f(c.rgb, 1.0);
}
