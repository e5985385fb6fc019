// Written differently: an if instead of select, the exponent as a constant of its own.
const ENCODE_EXPONENT: f32 = 0.41666666;

fn linear_to_srgb(x: f32) -> f32 {
    if x <= 0.0031308 {
        return 12.92 * max(x, 0.0);
    }
    return 1.055 * pow(x, ENCODE_EXPONENT) - 0.055;
}
