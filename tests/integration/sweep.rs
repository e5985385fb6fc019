//! Sweeps (library): every frame of the file is the render of its value byte for byte, the
//! values, the embedded params, cancelling, and the GIF palette's error against the exact frames.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::Path;

use image::RgbaImage;
use shadelab::presets::{self, Preset};
use shadelab::scene::{self, Patch};
use shadelab::sweep::{self, Ease, Sweep, SweepError};
use shadelab::{Params, export, figure, gpu};

use crate::common;

/// Every frame of an APNG, decoded by the png crate (which reads APNG).
pub fn apng_frames(path: &Path) -> Vec<RgbaImage> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let frames = reader.info().animation_control.expect("an animated PNG").num_frames;
    let mut out = Vec::new();
    for _ in 0..frames {
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        out.push(RgbaImage::from_raw(info.width, info.height, buf).unwrap());
    }
    out
}

/// `params` with `field` set to `value`, built here from the patch text (not by the sweep).
fn patched(params: &Params, field: &str, value: &str) -> Params {
    let patch: Patch = [(field.to_owned(), ron::value::RawValue::from_boxed_ron(value.into()).unwrap())].into();
    scene::patch(params, &patch).unwrap()
}

fn single(name: &str) -> Params {
    match presets::load_any(name).unwrap() {
        Preset::Single(p) => *p,
        other => panic!("{other:?}"),
    }
}

fn export_to(s: &Sweep, start: &Preset, size: (u32, u32), out: &Path) -> Result<(), SweepError> {
    let mut renderer = common::renderer(common::gpu());
    sweep::export(s, start, size, out, &mut renderer, &mut |_, _| true)
}

#[test]
fn every_apng_frame_is_the_cli_render_of_its_value_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("blinn.png");
    let start = Preset::Single(Box::new(single("blinn-32")));
    let s = Sweep { frames: 5, ..Sweep::new("specular.blinn_exponent", 1.0, 256.0) };
    let (w, h) = (160, 120);
    export_to(&s, &start, (w, h), &out).unwrap();
    let frames = apng_frames(&out);
    assert_eq!(frames.len(), 5);
    let Preset::Single(p) = &start else { unreachable!() };
    for (k, frame) in frames.iter().enumerate() {
        // Evenly spaced from 1 to 256, written out here: 1, 64.75, 128.5, 192.25, 256.
        let value = 1.0 + 255.0 * k as f64 / 4.0;
        let expected = gpu::render_headless_with(
            &patched(p, "specular.blinn_exponent", &format!("{value:?}")),
            w,
            h,
            &gpu::ShaderSet::builtin(),
        )
        .unwrap();
        if *frame != expected {
            let dir = common::output_dir();
            frame.save(dir.join(format!("sweep-frame-{k}-actual.png"))).unwrap();
            expected.save(dir.join(format!("sweep-frame-{k}-expected.png"))).unwrap();
            panic!("frame {k} (exponent {value}) differs from `shadelab render` of that value");
        }
    }
    // Frames differ (the sweep changes the image), so equal bytes mean the right value.
    assert_ne!(frames[0], frames[4]);
    // For looking at: the first and last frames as decoded from the APNG.
    for k in [0, 4] {
        frames[k].save(common::output_dir().join(format!("sweep-apng-frame-{k}.png"))).unwrap();
    }
    // Loading the file restores the first frame's scene.
    assert_eq!(export::load_params_file(&out).unwrap(), patched(p, "specular.blinn_exponent", "1.0"));
}

#[test]
fn a_compare_sweep_of_view_b_is_figure_render_of_each_value() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figure.png");
    let Ok(Preset::Compare(c)) = presets::load_any("compare-phong-blinn") else { panic!("a compare preset") };
    let start = Preset::Compare(c.clone());
    let s = Sweep { frames: 3, ..Sweep::new("B.specular.blinn_exponent", 8.0, 64.0) };
    export_to(&s, &start, (200, 100), &out).unwrap();
    let frames = apng_frames(&out);
    let mut renderer = common::renderer(common::gpu());
    for (k, value) in ["8.0", "36.0", "64.0"].iter().enumerate() {
        let mut expected = c.clone();
        expected.views[1] = patched(&c.views[1], "specular.blinn_exponent", value);
        let image = figure::render(&expected, 200, 100, &mut renderer).unwrap();
        assert!(frames[k] == image, "frame {k}: view B at {value} differs from figure::render");
    }
    // View A is unchanged; the whole figure comes back from the file.
    let back = export::read_png_compare(&out).unwrap().expect("the compare chunk");
    assert_eq!(back.views[0], c.views[0]);
    assert_eq!(back.views[1], patched(&c.views[1], "specular.blinn_exponent", "8.0"));
}

#[test]
fn values_ease_step_through_integers_and_come_back() {
    let linear = Sweep { frames: 5, ..Sweep::new("output.gamma", 1.0, 3.0) };
    assert_eq!(linear.values(), [1.0, 1.5, 2.0, 2.5, 3.0]);
    let smooth = Sweep { ease: Ease::Smooth, ..linear.clone() };
    assert_eq!(smooth.values(), [1.0, 1.3125, 2.0, 2.6875, 3.0]);
    let back = Sweep { there_and_back: true, ..linear };
    assert_eq!(back.values(), [1.0, 1.5, 2.0, 2.5, 3.0, 2.5, 2.0, 1.5]);
    // An integer field: one frame per integer by default, integers with any frame count.
    let bands = Sweep::new("cel.bands", 1.0, 20.0);
    assert_eq!(bands.frames, 20);
    assert_eq!(bands.values(), (1..=20).map(f64::from).collect::<Vec<_>>());
    let few = Sweep { frames: 4, ..bands };
    assert_eq!(few.values(), [1.0, 7.0, 14.0, 20.0]);
    assert_eq!(Sweep { frames: 1, ..few }.values(), [1.0]);
}

#[test]
fn checks_refuse_bad_fields_ranges_and_counts_in_one_line() {
    let start = Preset::Single(Box::new(single("blinn-32")));
    let err = |s: Sweep| s.check(&start).unwrap_err().to_string();
    let e = err(Sweep::new("specular.model", 1.0, 2.0));
    assert!(e.contains("specular.model is BlinnPhong, not a number"), "{e}");
    let e = err(Sweep::new("rim.enabled", 0.0, 1.0));
    assert!(e.contains("rim.enabled is false, not a number"), "{e}");
    let e = err(Sweep::new("specular.shininess", 1.0, 2.0));
    assert!(e.contains("unknown field 'shininess'") && e.contains("blinn_exponent"), "{e}");
    let e = err(Sweep::new("specular.blinn_exponent", 1.0, 5000.0));
    assert!(e.contains("TO is outside") && e.contains("allowed 0.5 to 4096"), "{e}");
    let e = err(Sweep::new("cel.bands", 0.0, 5.0));
    assert!(e.contains("FROM is outside") && e.contains("cel.bands"), "{e}");
    let e = err(Sweep::new("cel.bands", 1.5, 5.0));
    assert!(e.contains("whole number"), "{e}");
    let e = err(Sweep::new("lights.0.position", 1.0, 2.0));
    assert!(e.contains("not a number"), "{e}");
    let e = err(Sweep::new("B.cel.bands", 1.0, 2.0));
    assert!(e.contains("names view B, but the scene has 1 view"), "{e}");
    for frames in [0, 1001] {
        let e = err(Sweep { frames, ..Sweep::new("output.gamma", 1.0, 2.0) });
        assert!(e.contains("1 to 1000 frames"), "{e}");
    }
    let e = err(Sweep { frames: 600, there_and_back: true, ..Sweep::new("output.gamma", 1.0, 2.0) });
    assert!(e.contains("600 frames make 1198"), "{e}");
    let e = err(Sweep { fps: 0.0, ..Sweep::new("output.gamma", 1.0, 2.0) });
    assert!(e.contains("allowed 0.5 to 60"), "{e}");
    // A list item sweeps; so does any view's field on a compare preset.
    Sweep::new("lights.0.specular", 0.0, 1.0).check(&start).unwrap();
    assert!(Sweep::parse_range("cel.bands=1..x").unwrap_err().to_string().contains("TO 'x' is not a finite number"));
    assert_eq!(Sweep::parse_range("output.gamma=2.2..1").unwrap(), ("output.gamma".into(), 2.2, 1.0));
    for e in [err(Sweep::new("specular.model", 1.0, 2.0)), Sweep::parse_range("x").unwrap_err().to_string()] {
        assert!(!e.contains('\n'), "{e}");
    }
}

#[test]
fn cancelling_writes_nothing_and_keeps_an_existing_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cancel.gif");
    std::fs::write(&out, b"old").unwrap();
    let start = Preset::Single(Box::default());
    let s = Sweep { frames: 6, ..Sweep::new("output.gamma", 1.0, 3.0) };
    let mut renderer = common::renderer(common::gpu());
    let mut calls = Vec::new();
    let r = sweep::export(&s, &start, (64, 48), &out, &mut renderer, &mut |done, total| {
        calls.push((done, total));
        done < 3
    });
    assert!(matches!(r, Err(SweepError::Cancelled)), "{r:?}");
    assert_eq!(calls, [(1, 6), (2, 6), (3, 6)]);
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // Cancelling at the very last frame writes nothing either.
    let r = sweep::export(&s, &start, (64, 48), &out, &mut renderer, &mut |done, total| done < total);
    assert!(matches!(r, Err(SweepError::Cancelled)), "{r:?}");
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
}

/// The GIF's frames against the exact frames: per channel mean and max of |GIF − exact| and
/// CIEDE2000 (printed: BENCHMARKS.md and the README quote them), bounded here.
#[test]
fn gif_frames_are_the_exact_frames_within_the_palettes_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("blinn.gif");
    let start = Preset::Single(Box::new(single("blinn-32")));
    let s = Sweep { frames: 4, ..Sweep::new("specular.blinn_exponent", 1.0, 256.0) };
    let size = (400, 300);
    export_to(&s, &start, size, &out).unwrap();
    let gif = shadelab::gif_file::read_gif_frames(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(gif.len(), 4);
    let mut renderer = common::renderer(common::gpu());
    let (mut sum, mut max, mut n) = ([0.0f64; 3], [0u8; 3], 0usize);
    let (mut de_sum, mut de_max) = (0.0f64, 0.0f64);
    for (k, frame) in gif.iter().enumerate() {
        let exact = sweep::render_scene(&s.scene(&start, k).unwrap(), size, &mut renderer).unwrap();
        for (a, b) in frame.pixels().zip(exact.pixels()) {
            for c in 0..3 {
                let d = a.0[c].abs_diff(b.0[c]);
                sum[c] += f64::from(d);
                max[c] = max[c].max(d);
            }
            let lab = |p: &image::Rgba<u8>| shadelab::colour_vision::lab([0, 1, 2].map(|c| f64::from(p.0[c]) / 255.0));
            let de = shadelab::colour_vision::ciede2000(lab(a), lab(b));
            de_sum += de;
            de_max = de_max.max(de);
            n += 1;
        }
    }
    let mean = sum.map(|s| s / n as f64);
    eprintln!(
        "GIF palette error (blinn-32 sweep, 4 frames 400×300): mean |Δ| R {:.2} G {:.2} B {:.2}, max {max:?}; \
         CIEDE2000 mean {:.2} max {:.2}",
        mean[0],
        mean[1],
        mean[2],
        de_sum / n as f64,
        de_max
    );
    assert!(mean.iter().all(|m| *m < 2.0), "mean error {mean:?}");
    let de_mean = de_sum / n as f64;
    assert!(de_mean < 1.5, "mean ΔE2000 {de_mean}");
    // Loading the GIF restores the first frame's scene.
    let Preset::Single(p) = &start else { unreachable!() };
    assert_eq!(export::load_params_file(&out).unwrap(), patched(p, "specular.blinn_exponent", "1.0"));
}
