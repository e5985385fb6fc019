fn rim_lighting(n: vec3f, v: vec3f, rim_color: vec3f, rim_power: f32) -> vec3f {
    let res = clamp(1.0 - dot(n, v), 0.0, 1.0);
    return safe_pow(res, rim_power) * rim_color;
}
