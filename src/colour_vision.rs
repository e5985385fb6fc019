//! How far apart two colours look, to normal vision and to the three dichromacies: the
//! simulation of Machado, Oliveira and Fernandes (2009) at severity 1.0 in linear RGB, sRGB
//! → XYZ (D65) → CIELAB, and the CIEDE2000 difference as Sharma, Wu and Dalal (2005) write
//! it. The window's palette (`app::palette`) is measured with it; pure f64, no GPU.

use crate::shading::{linear_to_srgb, srgb_to_linear};

/// A kind of colour vision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vision {
    Normal,
    /// No L cones (red-blind).
    Protanopia,
    /// No M cones (green-blind).
    Deuteranopia,
    /// No S cones (blue-blind).
    Tritanopia,
}

/// Machado et al. 2009, table of severity 1.0, rows applied to linear RGB.
const PROTANOPIA: [[f64; 3]; 3] =
    [[0.152_286, 1.052_583, -0.204_868], [0.114_503, 0.786_281, 0.099_216], [-0.003_882, -0.048_116, 1.051_998]];
const DEUTERANOPIA: [[f64; 3]; 3] =
    [[0.367_322, 0.860_646, -0.227_968], [0.280_085, 0.672_501, 0.047_413], [-0.011_820, 0.042_940, 0.968_881]];
const TRITANOPIA: [[f64; 3]; 3] =
    [[1.255_528, -0.076_749, -0.178_779], [-0.078_411, 0.930_809, 0.147_602], [0.004_733, 0.691_367, 0.303_900]];

impl Vision {
    pub const ALL: [Vision; 4] = [Self::Normal, Self::Protanopia, Self::Deuteranopia, Self::Tritanopia];

    pub fn name(self) -> &'static str {
        match self {
            Self::Normal => "normal",
            Self::Protanopia => "protanopia",
            Self::Deuteranopia => "deuteranopia",
            Self::Tritanopia => "tritanopia",
        }
    }

    fn matrix(self) -> Option<&'static [[f64; 3]; 3]> {
        match self {
            Self::Normal => None,
            Self::Protanopia => Some(&PROTANOPIA),
            Self::Deuteranopia => Some(&DEUTERANOPIA),
            Self::Tritanopia => Some(&TRITANOPIA),
        }
    }

    /// An 8-bit sRGB colour as this vision sees it, as sRGB in 0..1 (the simulated linear
    /// values clamped to the gamut, as a display would show them).
    pub fn simulate(self, srgb: [u8; 3]) -> [f64; 3] {
        let linear = srgb.map(|c| srgb_to_linear(f64::from(c) / 255.0));
        let seen = match self.matrix() {
            None => linear,
            Some(m) => m.map(|row| (row[0] * linear[0] + row[1] * linear[1] + row[2] * linear[2]).clamp(0.0, 1.0)),
        };
        seen.map(linear_to_srgb)
    }

    /// CIEDE2000 between two 8-bit sRGB colours as this vision sees them.
    pub fn delta_e(self, a: [u8; 3], b: [u8; 3]) -> f64 {
        ciede2000(lab(self.simulate(a)), lab(self.simulate(b)))
    }
}

/// The closest pair of `colours` to `vision`: its CIEDE2000 and the pair's indices
/// (infinite with fewer than two colours).
pub fn closest_pair(vision: Vision, colours: &[[u8; 3]]) -> (f64, usize, usize) {
    let mut best = (f64::INFINITY, 0, 0);
    for (i, &a) in colours.iter().enumerate() {
        for (j, &b) in colours.iter().enumerate().skip(i + 1) {
            let d = vision.delta_e(a, b);
            if d < best.0 {
                best = (d, i, j);
            }
        }
    }
    best
}

/// CIELAB (D65 white) of an sRGB colour in 0..1, through linear RGB and XYZ (IEC 61966-2-1's
/// matrix).
pub fn lab(srgb: [f64; 3]) -> [f64; 3] {
    let [r, g, b] = srgb.map(srgb_to_linear);
    let x = 0.412_456_4 * r + 0.357_576_1 * g + 0.180_437_5 * b;
    let y = 0.212_672_9 * r + 0.715_152_2 * g + 0.072_175_0 * b;
    let z = 0.019_333_9 * r + 0.119_192_0 * g + 0.950_304_1 * b;
    // The white point is the matrix's own row sums, so sRGB white is exactly L 100, a = b = 0.
    let white = [0.950_47, 1.0, 1.088_83];
    let f = |t: f64| {
        let d = 6.0 / 29.0;
        if t > d * d * d { t.cbrt() } else { t / (3.0 * d * d) + 4.0 / 29.0 }
    };
    let (fx, fy, fz) = (f(x / white[0]), f(y / white[1]), f(z / white[2]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// Hue angle in degrees, 0..360 (0 for a neutral colour, as Sharma et al. define it).
fn hue_deg(b: f64, a: f64) -> f64 {
    if a == 0.0 && b == 0.0 { 0.0 } else { b.atan2(a).to_degrees().rem_euclid(360.0) }
}

/// The CIEDE2000 colour difference of two CIELAB colours (kL = kC = kH = 1), following
/// Sharma, Wu and Dalal 2005, equations 2–22, including their hue conventions for a neutral
/// colour and for hues 180° apart.
pub fn ciede2000(lab1: [f64; 3], lab2: [f64; 3]) -> f64 {
    let ([l1, a1, b1], [l2, a2, b2]) = (lab1, lab2);
    let seventh = |c: f64| {
        let c7 = c.powi(7);
        (c7 / (c7 + 25f64.powi(7))).sqrt()
    };
    let c_bar = (a1.hypot(b1) + a2.hypot(b2)) / 2.0;
    let g = 0.5 * (1.0 - seventh(c_bar));
    let (a1p, a2p) = ((1.0 + g) * a1, (1.0 + g) * a2);
    let (c1p, c2p) = (a1p.hypot(b1), a2p.hypot(b2));
    let (h1p, h2p) = (hue_deg(b1, a1p), hue_deg(b2, a2p));
    let neutral = c1p * c2p == 0.0;
    let dh = h2p - h1p;
    let dhp = if neutral {
        0.0
    } else if dh.abs() <= 180.0 {
        dh
    } else if dh > 180.0 {
        dh - 360.0
    } else {
        dh + 360.0
    };
    let (dl, dc) = (l2 - l1, c2p - c1p);
    let dh_big = 2.0 * (c1p * c2p).sqrt() * (dhp / 2.0).to_radians().sin();
    let (l_bar, cp_bar) = ((l1 + l2) / 2.0, (c1p + c2p) / 2.0);
    let hp_bar = if neutral {
        h1p + h2p
    } else if (h1p - h2p).abs() <= 180.0 {
        (h1p + h2p) / 2.0
    } else if h1p + h2p < 360.0 {
        (h1p + h2p + 360.0) / 2.0
    } else {
        (h1p + h2p - 360.0) / 2.0
    };
    let cos = |deg: f64| deg.to_radians().cos();
    let t = 1.0 - 0.17 * cos(hp_bar - 30.0) + 0.24 * cos(2.0 * hp_bar) + 0.32 * cos(3.0 * hp_bar + 6.0)
        - 0.20 * cos(4.0 * hp_bar - 63.0);
    let d_theta = 30.0 * (-((hp_bar - 275.0) / 25.0).powi(2)).exp();
    let rc = 2.0 * seventh(cp_bar);
    let l50 = (l_bar - 50.0).powi(2);
    let sl = 1.0 + 0.015 * l50 / (20.0 + l50).sqrt();
    let sc = 1.0 + 0.045 * cp_bar;
    let sh = 1.0 + 0.015 * cp_bar * t;
    let rt = -(2.0 * d_theta).to_radians().sin() * rc;
    let (x, y, z) = (dl / sl, dc / sc, dh_big / sh);
    (x * x + y * y + z * z + rt * y * z).sqrt()
}

/// WCAG 2 contrast ratio of two 8-bit sRGB colours (1..21).
pub fn contrast_ratio(a: [u8; 3], b: [u8; 3]) -> f64 {
    let luminance = |c: [u8; 3]| {
        let [r, g, b] = c.map(|v| srgb_to_linear(f64::from(v) / 255.0));
        0.2126 * r + 0.7152 * g + 0.0722 * b
    };
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sharma, Wu and Dalal 2005, table 1: all 34 pairs (L, a, b of each, and ΔE00 to 4
    /// decimals).
    const SHARMA: [([f64; 3], [f64; 3], f64); 34] = [
        ([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485], 2.0425),
        ([50.0, 3.1571, -77.2803], [50.0, 0.0, -82.7485], 2.8615),
        ([50.0, 2.8361, -74.0200], [50.0, 0.0, -82.7485], 3.4412),
        ([50.0, -1.3802, -84.2814], [50.0, 0.0, -82.7485], 1.0000),
        ([50.0, -1.1848, -84.8006], [50.0, 0.0, -82.7485], 1.0000),
        ([50.0, -0.9009, -85.5211], [50.0, 0.0, -82.7485], 1.0000),
        ([50.0, 0.0, 0.0], [50.0, -1.0, 2.0], 2.3669),
        ([50.0, -1.0, 2.0], [50.0, 0.0, 0.0], 2.3669),
        ([50.0, 2.4900, -0.0010], [50.0, -2.4900, 0.0009], 7.1792),
        ([50.0, 2.4900, -0.0010], [50.0, -2.4900, 0.0010], 7.1792),
        ([50.0, 2.4900, -0.0010], [50.0, -2.4900, 0.0011], 7.2195),
        ([50.0, 2.4900, -0.0010], [50.0, -2.4900, 0.0012], 7.2195),
        ([50.0, -0.0010, 2.4900], [50.0, 0.0009, -2.4900], 4.8045),
        ([50.0, -0.0010, 2.4900], [50.0, 0.0010, -2.4900], 4.8045),
        ([50.0, -0.0010, 2.4900], [50.0, 0.0011, -2.4900], 4.7461),
        ([50.0, 2.5, 0.0], [50.0, 0.0, -2.5], 4.3065),
        ([50.0, 2.5, 0.0], [73.0, 25.0, -18.0], 27.1492),
        ([50.0, 2.5, 0.0], [61.0, -5.0, 29.0], 22.8977),
        ([50.0, 2.5, 0.0], [56.0, -27.0, -3.0], 31.9030),
        ([50.0, 2.5, 0.0], [58.0, 24.0, 15.0], 19.4535),
        ([50.0, 2.5, 0.0], [50.0, 3.1736, 0.5854], 1.0000),
        ([50.0, 2.5, 0.0], [50.0, 3.2972, 0.0], 1.0000),
        ([50.0, 2.5, 0.0], [50.0, 1.8634, 0.5757], 1.0000),
        ([50.0, 2.5, 0.0], [50.0, 3.2592, 0.3350], 1.0000),
        ([60.2574, -34.0099, 36.2677], [60.4626, -34.1751, 39.4387], 1.2644),
        ([63.0109, -31.0961, -5.8663], [62.8187, -29.7946, -4.0864], 1.2630),
        ([61.2901, 3.7196, -5.3901], [61.4292, 2.2480, -4.9620], 1.8731),
        ([35.0831, -44.1164, 3.7933], [35.0232, -40.0716, 1.5901], 1.8645),
        ([22.7233, 20.0904, -46.6940], [23.0331, 14.9730, -42.5619], 2.0373),
        ([36.4612, 47.8580, 18.3852], [36.2715, 50.5065, 21.2231], 1.4146),
        ([90.8027, -2.0831, 1.4410], [91.1528, -1.6435, 0.0447], 1.4441),
        ([90.9257, -0.5406, -0.9208], [88.6381, -0.8985, -0.7239], 1.5381),
        ([6.7747, -0.2908, -2.4247], [5.8714, -0.0985, -2.2286], 0.6377),
        ([2.0776, 0.0795, -1.1350], [0.9033, -0.0636, -0.5514], 0.9082),
    ];

    #[test]
    fn ciede2000_matches_sharmas_34_pairs_both_ways() {
        for (k, (a, b, want)) in SHARMA.iter().enumerate() {
            for got in [ciede2000(*a, *b), ciede2000(*b, *a)] {
                assert!((got - want).abs() < 1e-4, "pair {}: {got:.6}, Sharma {want}", k + 1);
            }
        }
    }

    #[test]
    fn lab_of_white_black_and_srgb_red() {
        let near = |x: [f64; 3], y: [f64; 3]| x.iter().zip(y).all(|(p, q)| (p - q).abs() < 0.01);
        assert!(near(lab([1.0, 1.0, 1.0]), [100.0, 0.0, 0.0]), "{:?}", lab([1.0; 3]));
        assert!(near(lab([0.0; 3]), [0.0, 0.0, 0.0]));
        // sRGB red in CIELAB D65 (Bruce Lindbloom's calculator): 53.24, 80.09, 67.20.
        assert!(near(lab([1.0, 0.0, 0.0]), [53.24, 80.09, 67.20]), "{:?}", lab([1.0, 0.0, 0.0]));
    }

    #[test]
    fn the_simulations_confuse_what_they_should() {
        let (red, green, blue, yellowish) = ([200, 60, 40], [80, 140, 40], [40, 60, 200], [200, 200, 40]);
        // Red and green differ to normal vision and far less without L or M cones.
        let normal = Vision::Normal.delta_e(red, green);
        for v in [Vision::Protanopia, Vision::Deuteranopia] {
            assert!(v.delta_e(red, green) < normal / 2.0, "{}: {}", v.name(), v.delta_e(red, green));
        }
        // White stays white; a tritan loses blue-yellow, not red-green.
        for v in Vision::ALL {
            assert!(v.simulate([255; 3]).iter().all(|c| (c - 1.0).abs() < 0.01), "{}", v.name());
        }
        assert!(Vision::Tritanopia.delta_e(red, green) > 0.6 * normal);
        assert!(Vision::Tritanopia.delta_e(blue, yellowish) < Vision::Normal.delta_e(blue, yellowish));
    }

    #[test]
    fn contrast_of_black_on_white_is_21() {
        assert!((contrast_ratio([0; 3], [255; 3]) - 21.0).abs() < 1e-9);
    }
}
