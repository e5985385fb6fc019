use super::*;
use crate::Params;
use crate::scene::{AttenuationMode, SpecularModel};

#[test]
fn phong_lobe_is_cut_off_at_90_degrees_blinn_is_not() {
    let mut p = Params::default();
    p.specular.phong_exponent = 1.0;
    p.specular.blinn_exponent = 1.0;
    let (phong, blinn) = specular_lobes(&p);
    let at = |pts: &[[f64; 2]], deg: f64| pts.iter().find(|q| q[0] >= deg).map(|q| q[1]).unwrap_or(-1.0);
    assert!(at(&phong, 89.0) > 0.0);
    assert_eq!(at(&phong, 91.0), 0.0);
    assert!(at(&blinn, 120.0) > 0.4);
}

#[test]
fn cel_staircase_has_num_steps() {
    let mut p = Params::default();
    p.cel.bands = 5;
    let mut levels: Vec<f64> = cel_curve(&p).iter().map(|q| q[1]).collect();
    levels.dedup();
    assert_eq!(levels, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
}

/// A pixel's cosine lands on the plotted lobe at the pixel's own specular factor.
#[test]
fn lobe_angle_puts_a_pixel_on_its_lobe() {
    let p = Params::default();
    let (s, cosine) = (&p.specular, 0.93_f64);
    let phong = lobe_value(&p, SpecularModel::Phong, lobe_angle_deg(SpecularModel::Phong, cosine)).unwrap();
    assert!((phong - cosine.powf(s.phong_exponent)).abs() < 1e-12, "{phong}");
    let blinn = lobe_value(&p, SpecularModel::BlinnPhong, lobe_angle_deg(SpecularModel::BlinnPhong, cosine)).unwrap();
    assert!((blinn - cosine.powf(s.blinn_exponent)).abs() < 1e-12, "{blinn}");
    assert_eq!(lobe_value(&p, SpecularModel::Off, 10.0), None);
}

#[test]
fn p_cycles_through_the_plots_and_back_to_none() {
    let mut k = None;
    let mut seen = Vec::new();
    for _ in 0..5 {
        k = PlotKind::cycle(k);
        seen.push(k);
    }
    let all = PlotKind::ALL.map(Some);
    assert_eq!(seen[..4], all);
    assert_eq!(seen[4], None);
}

/// Gamma on shows the law as computed; gamma off shows it darker (x^γ).
#[test]
fn the_seen_attenuation_follows_the_views_encode() {
    let mut p = Params::default();
    p.attenuation.mode = AttenuationMode::Linear;
    p.output.encode = crate::scene::Encode::Pow;
    let on = attenuation_seen_curve(&p, false);
    let computed = attenuation_curve(&p, AttenuationMode::Linear, false);
    assert!(on.iter().zip(&computed).all(|(a, b)| (a[1] - b[1]).abs() < 1e-9));
    p.output.encode = crate::scene::Encode::None;
    let off = attenuation_seen_curve(&p, false);
    assert!(off.iter().zip(&computed).all(|(a, b)| (a[1] - b[1].powf(p.output.gamma)).abs() < 1e-9));
}
