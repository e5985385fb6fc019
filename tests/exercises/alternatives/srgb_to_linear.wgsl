// Written differently: an if, and exp2/log2 for the power.
fn srgb_to_linear(x: f32) -> f32 {
    let c = max(x, 0.0);
    if c <= 0.04045 {
        return c * (1.0 / 12.92);
    }
    return exp2(2.4 * log2((c + 0.055) / 1.055));
}
