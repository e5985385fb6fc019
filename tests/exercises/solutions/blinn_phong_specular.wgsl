fn blinn_phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    let h = safe_normalize(l + v);
    return safe_pow(max(dot(n, h), 0.0), shininess);
}
