fn linear_to_srgb(x: f32) -> f32 {
    let c = max(x, 0.0);
    return select(1.055 * pow(max(c, MIN_POSITIVE), 1.0 / 2.4) - 0.055, 12.92 * c, c <= 0.0031308);
}
