fn attenuation(mode: u32, distance: f32, kc: f32, kl: f32, kq: f32) -> f32 {
    let d = max(distance, MIN_LIGHT_DISTANCE);
    switch mode {
        case ATTENUATION_LINEAR: { return 1.0 / d; }
        case ATTENUATION_QUADRATIC: { return 1.0 / (d * d); }
        case ATTENUATION_CLQ: { return 1.0 / max(kc + kl * d + kq * d * d, MIN_ATTENUATION_DENOMINATOR); }
        default: { return 1.0; }
    }
}
