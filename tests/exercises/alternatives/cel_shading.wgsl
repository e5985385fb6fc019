// Written differently: the lecture's GLSL (max only, no upper clamp), vec3 of the level.
fn cel_shading(n: vec3f, v: vec3f, cel_color: vec3f, bands: f32) -> vec3f {
    var res = max(dot(n, v), 0.0);
    res = ceil(res * bands) / bands;
    return cel_color * vec3f(res);
}
