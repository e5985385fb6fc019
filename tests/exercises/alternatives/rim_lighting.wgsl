// Written differently: the lecture's GLSL, line by line, with min/max for the clamp.
fn rim_lighting(n: vec3f, v: vec3f, rim_color: vec3f, rim_power: f32) -> vec3f {
    var res = 1.0 - dot(n, v);
    res = min(max(res, 0.0), 1.0);
    res = pow(res, rim_power);
    return rim_color * res;
}
