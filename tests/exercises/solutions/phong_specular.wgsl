// The reference solution as a student writes it: the built-in function with its helper inlined.
fn phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    let r = reflect(-l, n);
    return safe_pow(max(dot(v, r), 0.0), shininess);
}
