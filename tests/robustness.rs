//! Stress and bad input: every parameter at its extremes rendered into a float target (no
//! NaN/∞ before the clamp), broken textures, and exports that cannot be written.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

mod common;

use std::path::{Path, PathBuf};

use shadelab::scene::*;
use shadelab::{Params, export, presets, texture};

fn tmp() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadelab-robust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every numeric parameter at its minimum and maximum, one at a time, plus combinations.
fn extremes(base: &Params) -> Vec<(String, Params)> {
    let mut out = Vec::new();
    let mut push = |name: &str, f: &dyn Fn(&mut Params)| {
        let mut p = base.clone();
        f(&mut p);
        assert!(p.validate().is_ok(), "{name}: {:?}", p.validate());
        out.push((name.to_owned(), p));
    };
    let (s0, s1) = SHININESS_RANGE;
    let (g0, g1) = GAMMA_RANGE;
    let (r0, r1) = RIM_POWER_RANGE;
    let (c0, c1) = COLOR_RANGE;
    let (k0, k1) = STRENGTH_RANGE;
    for (tag, s) in [("min", s0), ("max", s1)] {
        push(&format!("phong exponent {tag}"), &|p| {
            p.specular.model = SpecularModel::Phong;
            p.specular.phong_exponent = s;
        });
        push(&format!("blinn exponent {tag}"), &|p| p.specular.blinn_exponent = s);
    }
    for g in [g0, g1] {
        push(&format!("gamma {g}"), &|p| {
            p.output.encode = Encode::Pow;
            p.output.gamma = g;
            p.texture.decode = Decode::Pow;
            p.texture.gamma = g;
        });
    }
    for r in [r0, r1] {
        push(&format!("rim power {r}"), &|p| {
            p.rim.enabled = true;
            p.rim.power = r;
            p.rim.color = [c1; 3];
            p.rim.strength = k1;
        });
    }
    for b in [BANDS_RANGE.0, BANDS_RANGE.1] {
        push(&format!("bands {b}"), &|p| {
            p.cel.enabled = true;
            p.cel.bands = b;
            p.cel.color = [c1, c0, c1];
        });
    }
    for k in [k0, k1] {
        push(&format!("strengths {k}"), &|p| {
            p.ambient = k;
            p.specular.strength = k;
            p.lights[0].ambient = k;
            p.lights[0].diffuse = k;
            p.lights[0].specular = k;
        });
    }
    push("huge light colour", &|p| p.lights[0].color = [c1; 3]);
    push("black light", &|p| p.lights[0].color = [c0; 3]);
    for mode in [AttenuationMode::Linear, AttenuationMode::Quadratic, AttenuationMode::ConstantLinearQuadratic] {
        push(&format!("{mode:?}, all constants 0"), &|p| {
            p.attenuation = Attenuation { mode, kc: 0.0, kl: 0.0, kq: 0.0 };
        });
        push(&format!("{mode:?}, all constants max"), &|p| {
            p.attenuation = Attenuation { mode, kc: 100.0, kl: 100.0, kq: 100.0 };
        });
    }
    // A light on the surface, inside the object, behind the camera, far away.
    for pos in [[0.0, 0.0, 1.0], [0.0, -0.5, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 50.0], [POSITION_LIMIT; 3]] {
        push(&format!("light at {pos:?}"), &|p| {
            p.lights[0].position = pos;
            p.attenuation.mode = AttenuationMode::Quadratic;
        });
    }
    push("eight lights", &|p| {
        p.lights = (0..8).map(|i| Light { position: [f64::from(i) - 4.0, 1.0, 1.0], ..Light::default() }).collect()
    });
    push("l = −v (light behind the surface point, eye in front)", &|p| p.lights[0].position = [0.0, 0.0, -3.0]);
    push("camera grazing and close", &|p| {
        p.camera.pitch = 89.0;
        p.camera.distance = 0.01;
        p.camera.near = 1e-3;
    });
    push("camera far, narrow", &|p| {
        p.camera.distance = 500.0;
        p.camera.fov_y = 1.0;
        p.camera.far = 10_000.0;
    });
    push("camera wide", &|p| p.camera.fov_y = 170.0);
    push("coarsest tessellation", &|p| {
        p.scene.sphere_segments = SEGMENTS_RANGE.0;
        p.scene.floor_subdivisions = SUBDIVISIONS_RANGE.0;
    });
    push("per-vertex, fast pow, MSAA", &|p| {
        p.quality =
            Quality { msaa: 4, lighting: Lighting::PerVertex, filtering: Filtering::Anisotropic, fast_pow: true };
    });
    out
}

#[test]
fn render_sweep_is_finite_before_the_clamp() {
    let ctx = common::gpu();
    let mut r = common::renderer(&ctx);
    let mut count = 0;
    for base in [Params::default(), presets::load("gamma-on-quadratic").unwrap(), presets::load("spheres-rim").unwrap()]
    {
        for (name, p) in extremes(&base) {
            let pixels = r.render_float(&p, 48, 36).unwrap_or_else(|e| panic!("{name}: {e}"));
            let bad = pixels.iter().filter(|px| px.iter().any(|c| !c.is_finite())).count();
            assert_eq!(bad, 0, "{name} ({:?}): {bad} non-finite pixels", p.scene.object);
            count += 1;
        }
    }
    println!("{count} extreme parameter sets rendered, all finite");
    assert!(count > 90);
}

fn png(path: &Path, img: image::DynamicImage) {
    img.save(path).unwrap();
}

#[test]
fn bad_textures_get_a_clear_message_and_the_renderer_keeps_working() {
    let dir = tmp();
    let good = dir.join("good.png");
    png(&good, image::DynamicImage::ImageRgb8(image::RgbImage::from_pixel(64, 64, image::Rgb([200, 100, 50]))));
    let bytes = std::fs::read(&good).unwrap();
    let truncated = dir.join("truncated.png");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let corrupt = dir.join("corrupt.png");
    let mut c = bytes.clone();
    for b in c.iter_mut().skip(40).step_by(7) {
        *b ^= 0x5A;
    }
    std::fs::write(&corrupt, &c).unwrap();
    let text = dir.join("notes.png");
    std::fs::write(&text, "this is not an image").unwrap();
    let empty = dir.join("empty.png");
    std::fs::write(&empty, b"").unwrap();
    // A header that claims 16384×16384 (refused before anything is decoded).
    let huge = dir.join("huge.png");
    {
        let mut enc = png::Encoder::new(std::fs::File::create(&huge).unwrap(), 16384, 16384);
        enc.set_color(png::ColorType::Rgb);
        let mut w = enc.write_header().unwrap();
        // A token of image data: far too little, but the header is what must be refused.
        w.write_chunk(png::chunk::IDAT, &[0x78, 0x9c]).unwrap();
    }

    let ctx = common::gpu();
    let mut r = common::renderer(&ctx);
    for (path, expect) in [
        (&truncated, "not a readable PNG or JPEG"),
        (&corrupt, "not a readable PNG or JPEG"),
        (&text, "not a readable PNG or JPEG"),
        (&empty, "not a readable PNG or JPEG"),
        (&huge, "16384×16384; allowed sizes are 1 to 8192"),
        (&dir.join("missing.png"), "cannot read texture"),
    ] {
        let e = texture::load_file(path).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains(expect) && e.contains(&path.display().to_string()), "{}: {e}", path.display());
        let mut p = presets::load("blinn-32").unwrap();
        p.texture.source = Some(TextureSource::File(path.clone()));
        let e = r.render_image(&p, 32, 24).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains(expect), "render with {}: {e}", path.display());
        // The renderer is still fine.
        r.render_image(&Params::default(), 32, 24).unwrap();
    }
}

#[test]
fn unusual_but_valid_textures_are_converted_on_load() {
    let dir = tmp();
    let cases: Vec<(&str, image::DynamicImage)> = vec![
        ("1x1.png", image::DynamicImage::ImageRgb8(image::RgbImage::from_pixel(1, 1, image::Rgb([10, 200, 30])))),
        ("grey.png", image::DynamicImage::ImageLuma8(image::GrayImage::from_pixel(8, 8, image::Luma([128])))),
        (
            "grey-alpha.png",
            image::DynamicImage::ImageLumaA8(image::GrayAlphaImage::from_pixel(8, 8, image::LumaA([128, 7]))),
        ),
        ("rgba.png", image::DynamicImage::ImageRgba8(image::RgbaImage::from_pixel(8, 8, image::Rgba([1, 2, 3, 0])))),
        (
            "16bit.png",
            image::DynamicImage::ImageRgb16(image::ImageBuffer::from_pixel(8, 8, image::Rgb([65535u16, 32768, 0]))),
        ),
        (
            "odd-size.jpg",
            image::DynamicImage::ImageRgb8(image::RgbImage::from_pixel(37, 11, image::Rgb([90, 90, 200]))),
        ),
    ];
    let ctx = common::gpu();
    let mut r = common::renderer(&ctx);
    for (name, img) in cases {
        let path = dir.join(name);
        png(&path, img);
        let loaded = texture::load_file(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(loaded.width() >= 1);
        let mut p = presets::load("srgb-texture-on").unwrap();
        p.texture.source = Some(TextureSource::File(path.clone()));
        let out = r.render_image(&p, 32, 24).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(out.dimensions(), (32, 24));
    }
    // 16-bit keeps its value in 8 bits: 65535 → 255, 32768 → 128.
    let px = texture::load_file(&dir.join("16bit.png")).unwrap().get_pixel(0, 0).0;
    assert_eq!(&px[..3], &[255, 128, 0]);
}

#[test]
fn exports_that_cannot_be_written_say_why() {
    let dir = tmp();
    let img = image::RgbaImage::from_pixel(4, 4, image::Rgba([26, 26, 26, 255]));
    let file = dir.join("a-file.txt");
    std::fs::write(&file, "x").unwrap();
    for (path, expect) in [
        (PathBuf::from("/nonexistent-folder/out.png"), "No such file or directory"),
        (file.join("out.png"), "Not a directory"),
        (PathBuf::from("/dev/full"), "No space left on device"),
    ] {
        let e =
            export::write_png(&path, &img, Some(&Params::default())).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains(expect) && e.contains(&path.display().to_string()), "{}: {e}", path.display());
    }
    // Never overwrite: the next free name is numbered.
    let first = dir.join("slide.png");
    export::write_png(&first, &img, None).unwrap();
    assert_eq!(export::unused_path(&first), dir.join("slide-2.png"));
}
