// Written differently: its own reflection (r = 2(n·l)n − l) and plain pow with a clamp.
fn mirror(l: vec3f, n: vec3f) -> vec3f {
    return 2.0 * dot(n, l) * n - l;
}

fn phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    let cosine = clamp(dot(mirror(l, n), v), 0.0, 1.0);
    return pow(cosine, shininess);
}
