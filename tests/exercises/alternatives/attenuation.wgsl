// Written differently: if/else on the mode, the polynomial in Horner form.
fn attenuation(mode: u32, distance: f32, kc: f32, kl: f32, kq: f32) -> f32 {
    let d = max(distance, MIN_LIGHT_DISTANCE);
    var k = 1.0;
    if mode == 1u {
        k = 1.0 / d;
    } else if mode == 2u {
        k = 1.0 / d / d;
    } else if mode == 3u {
        k = 1.0 / max(kc + d * (kl + kq * d), MIN_ATTENUATION_DENOMINATOR);
    }
    return k;
}
