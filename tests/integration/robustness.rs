//! Stress and bad input: every parameter at its extremes rendered into a float target (no
//! NaN/∞ before the clamp), broken textures, and exports that cannot be written.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use std::path::{Path, PathBuf};

use shadelab::gpu::{DebugOutput, Renderer};
use shadelab::scene::*;
use shadelab::{Params, export, presets, texture};

/// A temporary folder, removed when the test ends (keep the guard alive).
fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// Every numeric parameter at its minimum and maximum, one at a time, plus combinations.
#[allow(clippy::too_many_lines)] // A table of cases, one per parameter extreme.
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
        p.quality = Quality {
            msaa: 4,
            lighting: Lighting::PerVertex,
            filtering: Filtering::Anisotropic,
            fast_pow: true,
            ..p.quality
        };
    });
    push("analytic sphere, MSAA", &|p| {
        p.quality = Quality { msaa: 4, sphere: SphereDraw::Analytic, ..p.quality };
    });
    out
}

/// Non-finite pixels of `p` in each float output: the image, the linear colour before the
/// encode, and the terms' raw inputs before any guard.
fn non_finite(r: &mut Renderer, p: &Params) -> Vec<(DebugOutput, usize)> {
    [DebugOutput::Image, DebugOutput::Linear, DebugOutput::Terms]
        .into_iter()
        .map(|output| {
            let pixels = r.render_float(p, 48, 36, output).unwrap_or_else(|e| panic!("{output:?}: {e}"));
            (output, pixels.iter().filter(|px| px.iter().any(|c| !c.is_finite())).count())
        })
        .collect()
}

#[test]
fn render_sweep_is_finite_before_the_clamp() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let mut count = 0;
    for base in [Params::default(), presets::load("gamma-on-quadratic").unwrap(), presets::load("spheres-rim").unwrap()]
    {
        for (name, p) in extremes(&base) {
            for (output, bad) in non_finite(&mut r, &p) {
                assert_eq!(bad, 0, "{name} ({:?}, {output:?}): {bad} non-finite pixels", p.scene.object);
            }
            count += 1;
        }
    }
    println!("{count} extreme parameter sets rendered, all finite in the image, the linear colour and the raw terms");
    assert!(count > 90);
}

#[test]
fn the_sweep_sees_a_nan_that_the_guards_hide() {
    // Planted: l becomes NaN wherever the light is behind the surface. There max(n.l, 0),
    // safe_pow and the encode's max(x, 0) turn it into 0, so the image alone looks fine.
    let source = shadelab::gpu::render_shader_source();
    let planted = source.replace(
        "let l = safe_normalize(to_light);",
        "let l = safe_normalize(to_light) * sqrt(sign(dot(normal, to_light)));",
    );
    assert_ne!(planted, source, "the planted line must exist");
    let ctx = common::gpu();
    let mut r = Renderer::with_shader_source(&ctx.device, &ctx.queue, &planted).unwrap();
    let counts = non_finite(&mut r, &Params::default());
    println!("planted NaN, non-finite pixels per output: {counts:?}");
    let terms = counts.iter().find(|(o, _)| *o == DebugOutput::Terms).map_or(0, |(_, n)| *n);
    assert!(terms > 100, "the raw-terms output must show the planted NaN: {counts:?}");
}

fn png(path: &Path, img: image::DynamicImage) {
    img.save(path).unwrap();
}

#[test]
fn bad_textures_get_a_clear_message_and_the_renderer_keeps_working() {
    let guard = tmp();
    let dir = guard.path();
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
    let mut r = common::renderer(ctx);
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
    let guard = tmp();
    let dir = guard.path();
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
    let mut r = common::renderer(ctx);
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
    let guard = tmp();
    let dir = guard.path();
    let img = image::RgbaImage::from_pixel(4, 4, image::Rgba([26, 26, 26, 255]));
    let file = dir.join("a-file.txt");
    std::fs::write(&file, "x").unwrap();
    for (path, expect) in [
        (PathBuf::from("/nonexistent-folder/out.png"), "the folder /nonexistent-folder does not exist"),
        (file.join("out.png"), "is a file, not a folder"),
        (dir.to_path_buf(), "it is a folder"),
        // Never written through: the atomic writer replaces only regular files.
        (PathBuf::from("/dev/full"), "it is a character device"),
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

#[test]
fn a_write_that_fails_midway_keeps_the_old_file_and_leaves_nothing() {
    let guard = tmp();
    let dir = guard.path();
    let target = dir.join("slide.png");
    std::fs::write(&target, b"the old slide").unwrap();
    // Half the bytes, then an error (a full disk, a crashed encoder).
    let e = shadelab::files::write_atomic(&target, |w| {
        w.write_all(&[7u8; 10_000])?;
        Err(std::io::Error::other("planted failure"))
    })
    .unwrap_err();
    assert!(e.to_string().contains("planted failure") && e.to_string().contains("slide.png"), "{e}");
    assert_eq!(std::fs::read(&target).unwrap(), b"the old slide");
    let left: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("slide.png")], "no temporary file is left");
    // A successful write replaces it whole, with nothing else left.
    shadelab::files::write_bytes(&target, b"new").unwrap();
    assert_eq!(std::fs::read(&target).unwrap(), b"new");
    assert_eq!(std::fs::read_dir(dir).unwrap().count(), 1);
}

#[test]
fn a_full_disk_keeps_the_old_png() {
    // A 64 KiB tmpfs that the new image cannot fit in; where mounting is not allowed (no
    // root, a container without CAP_SYS_ADMIN), say so rather than pass silently.
    let guard = tmp();
    let mnt = guard.path().join("full");
    std::fs::create_dir(&mnt).unwrap();
    let mounted = std::process::Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
        .arg(&mnt)
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        println!("skipped: cannot mount tmpfs");
        return;
    }
    struct Unmount<'a>(&'a Path);
    impl Drop for Unmount<'_> {
        fn drop(&mut self) {
            let _ = std::process::Command::new("umount").arg(self.0).status();
        }
    }
    let _unmount = Unmount(&mnt);
    let target = mnt.join("render.png");
    let small = image::RgbaImage::from_pixel(8, 8, image::Rgba([26, 26, 26, 255]));
    export::write_png(&target, &small, None).unwrap();
    let old = std::fs::read(&target).unwrap();
    // Noise does not compress: far more than 64 KiB of PNG.
    let mut state = 1u32;
    let noisy = image::RgbaImage::from_fn(256, 256, |_, _| {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        image::Rgba(state.to_le_bytes())
    });
    let e = export::write_png(&target, &noisy, Some(&Params::default())).unwrap_err();
    assert!(e.to_string().contains("No space left on device"), "{e}");
    assert_eq!(std::fs::read(&target).unwrap(), old, "the old file is intact");
    assert_eq!(std::fs::read_dir(&mnt).unwrap().count(), 1, "no partial file is left");
}
