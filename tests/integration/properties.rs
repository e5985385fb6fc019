//! proptest properties of the f64 formulas, and a proptest-driven fuzzer over the params
//! parser and the PNG-metadata loader (bounded: a fixed number of cases).
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use glam::DVec3;
use proptest::prelude::*;
use shadelab::scene::*;
use shadelab::shading::*;
use shadelab::{Params, export, presets};

fn unit() -> impl Strategy<Value = DVec3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_filter_map("zero", |(x, y, z)| {
        let v = DVec3::new(x, y, z);
        (v.length() > 1e-6).then(|| v.normalize())
    })
}

fn edge_f64(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![Just(lo), Just(hi), lo..=hi]
}

fn color() -> impl Strategy<Value = [f64; 3]> {
    let (lo, hi) = COLOR_RANGE;
    [edge_f64(lo, hi), edge_f64(lo, hi), edge_f64(lo, hi)]
}

prop_compose! {
    /// Any params that validation accepts, extremes included.
    fn params()(
        model in prop_oneof![Just(SpecularModel::Off), Just(SpecularModel::Phong), Just(SpecularModel::BlinnPhong)],
        phong in edge_f64(SHININESS_RANGE.0, SHININESS_RANGE.1),
        blinn in edge_f64(SHININESS_RANGE.0, SHININESS_RANGE.1),
        strength in edge_f64(STRENGTH_RANGE.0, STRENGTH_RANGE.1),
        ambient in edge_f64(STRENGTH_RANGE.0, STRENGTH_RANGE.1),
        rim in any::<bool>(), rim_color in color(), rim_power in edge_f64(RIM_POWER_RANGE.0, RIM_POWER_RANGE.1),
        cel in any::<bool>(), bands in BANDS_RANGE.0..=BANDS_RANGE.1, cel_color in color(),
        mode in prop_oneof![Just(AttenuationMode::None), Just(AttenuationMode::Linear), Just(AttenuationMode::Quadratic), Just(AttenuationMode::ConstantLinearQuadratic)],
        k in [edge_f64(0.0, 100.0), edge_f64(0.0, 100.0), edge_f64(0.0, 100.0)],
        light_pos in [edge_f64(-POSITION_LIMIT, POSITION_LIMIT), edge_f64(-POSITION_LIMIT, POSITION_LIMIT), edge_f64(-POSITION_LIMIT, POSITION_LIMIT)],
        light_color in color(),
        gamma in edge_f64(GAMMA_RANGE.0, GAMMA_RANGE.1),
    ) -> Params {
        let mut p = Params::default();
        p.specular.model = model;
        p.specular.phong_exponent = phong;
        p.specular.blinn_exponent = blinn;
        p.specular.strength = strength;
        p.ambient = ambient;
        p.rim = Rim { enabled: rim, color: rim_color, power: rim_power, strength };
        p.cel = Cel { enabled: cel, bands, color: cel_color };
        p.attenuation = Attenuation { mode, kc: k[0], kl: k[1], kq: k[2] };
        p.lights[0].position = light_pos;
        p.lights[0].color = light_color;
        p.output.gamma = gamma;
        p
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn every_term_is_finite_and_within_its_bounds(p in params(), n in unit(), l in unit(), v in unit(),
                                                  pos in (-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0),
                                                  d in prop_oneof![Just(0.0), Just(1e-300), 0.0f64..1e4]) {
        prop_assert!(p.validate().is_ok());
        let e = p.specular.exponent();
        for s in [phong_specular(n, l, v, e), blinn_phong_specular(n, l, v, e), lambert_diffuse(n, l)] {
            prop_assert!(s.is_finite() && (0.0..=1.0).contains(&s), "{s}");
        }
        let rim = rim_lighting(n, v, DVec3::from(p.rim.color), p.rim.power);
        prop_assert!(rim.is_finite() && rim.cmpge(DVec3::ZERO).all() && rim.cmple(DVec3::from(p.rim.color)).all());
        let cel = cel_shading(n, v, DVec3::from(p.cel.color), f64::from(p.cel.bands));
        prop_assert!(cel.is_finite() && cel.cmpge(DVec3::ZERO).all() && cel.cmple(DVec3::from(p.cel.color)).all());
        let a = attenuation(p.attenuation.mode, d, p.attenuation.kc, p.attenuation.kl, p.attenuation.kq);
        prop_assert!(a.is_finite() && a > 0.0 && a <= 1e4, "{a}");
        let c = shade(&p, &Surface { position: DVec3::new(pos.0, pos.1, pos.2), normal: n, base: DVec3::new(1.0, 0.5, 0.31) });
        prop_assert!(c.is_finite() && c.cmpge(DVec3::ZERO).all(), "{c}");
        let out = encode_output(c, p.output.encode, p.output.gamma);
        prop_assert!(out.is_finite());
    }

    #[test]
    fn attenuation_never_increases_with_distance(mode in prop_oneof![Just(AttenuationMode::None), Just(AttenuationMode::Linear), Just(AttenuationMode::Quadratic), Just(AttenuationMode::ConstantLinearQuadratic)],
                                                 k in [0.0f64..100.0, 0.0f64..100.0, 0.0f64..100.0],
                                                 d0 in 0.0f64..1e4, dd in 0.0f64..1e3) {
        let a = |d| attenuation(mode, d, k[0], k[1], k[2]);
        prop_assert!(a(d0 + dd) <= a(d0));
    }

    #[test]
    fn transfer_curves_are_monotonic(x in 0.0f64..1.5, dx in 0.0f64..0.5, g in 1.0f64..3.0) {
        prop_assert!(linear_to_srgb(x + dx) >= linear_to_srgb(x));
        prop_assert!(srgb_to_linear(x + dx) >= srgb_to_linear(x));
        prop_assert!(gamma_encode(x + dx, g) >= gamma_encode(x, g));
        prop_assert!(gamma_decode(x + dx, g) >= gamma_decode(x, g));
    }

    #[test]
    fn cel_steps_are_monotonic_in_n_dot_v(a in -1.0f64..1.0, b in -1.0f64..1.0, bands in 1u32..=64) {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let at = |d: f64| cel_shading(DVec3::Z, DVec3::new((1.0 - d * d).max(0.0).sqrt(), 0.0, d), DVec3::ONE, f64::from(bands)).x;
        prop_assert!(at(hi) >= at(lo));
    }

    /// Fuzz: arbitrary text never panics the params parser; what it accepts is valid.
    #[test]
    fn fuzz_params_parser_with_arbitrary_text(text in ".{0,400}") {
        if let Ok(p) = Params::from_ron(&text) {
            prop_assert!(p.validate().is_ok());
        }
    }

    /// Fuzz: a preset with bytes deleted, replaced or inserted never panics the parser.
    #[test]
    fn fuzz_params_parser_with_mutated_presets(which in 0usize..16, edits in proptest::collection::vec((any::<usize>(), any::<u8>(), 0u8..3), 1..8)) {
        let names: Vec<&str> = presets::names().collect();
        let mut bytes = presets::source(names[which % names.len()]).unwrap().as_bytes().to_vec();
        for (at, byte, op) in edits {
            let i = at % bytes.len().max(1);
            match op {
                0 if !bytes.is_empty() => { bytes.remove(i); }
                1 if !bytes.is_empty() => bytes[i] = byte,
                _ => bytes.insert(i, byte),
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(p) = Params::from_ron(&text) {
            prop_assert!(p.validate().is_ok());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Fuzz: mutated PNGs (exported with params) never panic the metadata loader.
    #[test]
    fn fuzz_png_params_loader(edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..6), truncate in any::<u16>()) {
        let guard = tempfile::tempdir().unwrap();
        let dir = guard.path();
        let path = dir.join("seed.png");
        let img = image::RgbaImage::from_pixel(4, 3, image::Rgba([26, 26, 26, 255]));
        export::write_png(&path, &img, Some(&Params::default())).unwrap();
        let mut bytes = std::fs::read(&path).unwrap();
        for (at, b) in edits {
            let i = at % bytes.len();
            bytes[i] = b;
        }
        if truncate % 3 == 0 {
            bytes.truncate(usize::from(truncate) % bytes.len());
        }
        let case = dir.join("case.png");
        std::fs::write(&case, &bytes).unwrap();
        if let Ok(p) = export::read_png_params(&case) {
            prop_assert!(p.validate().is_ok());
        }
    }
}
