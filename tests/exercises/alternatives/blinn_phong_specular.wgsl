// Written differently: the halfway vector normalised by hand, the lecture's max and pow.
fn blinn_phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    let sum = l + v;
    let len = length(sum);
    if len < 1e-6 {
        return 0.0;
    }
    let h = sum / len;
    return pow(max(dot(h, n), 0.0), shininess);
}
