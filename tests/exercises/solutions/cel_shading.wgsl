fn cel_shading(n: vec3f, v: vec3f, cel_color: vec3f, bands: f32) -> vec3f {
    let band = ceil(clamp(dot(n, v), 0.0, 1.0) * bands);
    return cel_color * (band / bands);
}
