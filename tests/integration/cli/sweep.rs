//! `shadelab render --sweep`: a sweep from the command line, loading it back, and bad input
//! (one line, before any rendering: no file is written).
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use super::{shadelab, text, tmpdir};

#[test]
fn a_sweep_writes_an_apng_and_a_gif_whose_params_load_back() {
    let dir = tmpdir();
    let png = dir.path().join("sweep.png");
    let gif = dir.path().join("sweep.gif");
    for out in [&png, &gif] {
        let o = shadelab(&[
            "render",
            "--preset",
            "cel-5",
            "--sweep",
            "cel.bands=2..5",
            "--there-and-back",
            "--label",
            "--size",
            "96x72",
            "--fps",
            "12",
            "--out",
            text(out),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), text(out));
    }
    // 2, 3, 4, 5, 4, 3: the way back repeats neither end.
    let frames = crate::sweep::apng_frames(&png);
    assert_eq!(frames.len(), 6);
    assert_eq!(frames[1], frames[5]);
    assert_eq!(frames[0].dimensions(), (96, 72));
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(shadelab::gif_file::read_gif_frames(&bytes).unwrap().len(), 6);
    // --params of either file renders the first frame's scene: cel bands 2.
    let first = dir.path().join("first.png");
    let o = shadelab(&["render", "--preset", "cel-5", "--size", "96x72", "--out", text(&first)]);
    assert!(o.status.success());
    for file in [&png, &gif] {
        let p = shadelab::export::load_params_file(file).unwrap();
        assert_eq!(p.cel.bands, 2, "{}", file.display());
        let again = dir.path().join("again.png");
        let o = shadelab(&["render", "--params", text(file), "--size", "96x72", "--out", text(&again)]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    // The sweep itself is embedded beside the params.
    let texts = shadelab::gif_file::read_gif_texts(&gif, 1 << 20).unwrap();
    let sweep = texts.iter().find(|(k, _)| k == shadelab::sweep::SWEEP_KEYWORD).expect("the sweep record");
    assert!(sweep.1.contains("field: \"cel.bands\"") && sweep.1.contains("there_and_back: true"), "{}", sweep.1);
}

#[test]
fn bad_sweeps_fail_in_one_line_before_rendering() {
    let dir = tmpdir();
    let out = dir.path().join("x.png");
    let o = text(&out);
    let blinn = ["render", "--preset", "blinn-32"];
    let cases: &[(&[&str], &str)] = &[
        (&["--sweep", "specular.model=1..2", "--out", o], "specular.model is BlinnPhong, not a number"),
        (&["--sweep", "rim.enabled=0..1", "--out", o], "rim.enabled is false, not a number"),
        (&["--sweep", "specular.shine=1..2", "--out", o], "unknown field 'shine'; allowed: model, phong_exponent"),
        (&["--sweep", "specular.blinn_exponent=1..9000", "--out", o], "allowed 0.5 to 4096"),
        (&["--sweep", "cel.bands=0..5", "--out", o], "allowed 1 to 64"),
        (&["--sweep", "specular.blinn_exponent=1-256", "--out", o], "use FIELD=FROM..TO"),
        (&["--sweep", "output.gamma=1..2", "--frames", "0", "--out", o], "1 to 1000 frames"),
        (&["--sweep", "output.gamma=1..2", "--frames", "1001", "--out", o], "1 to 1000 frames"),
        (&["--sweep", "output.gamma=1..2", "--fps", "500", "--out", o], "allowed 0.5 to 60 frames per second"),
        (
            &["--sweep", "output.gamma=1..2", "--plot", "lobe", "--out", o],
            "unknown plot kind 'lobe'; allowed: lobes, rim-cel, transfer, attenuation",
        ),
        (&["--sweep", "output.gamma=1..2", "--out", "/tmp/x.mp4"], "must name a .png (animated PNG) or .gif file"),
        (
            &["--sweep", "output.gamma=1..2", "--out", "/nonexistent-folder/x.png"],
            "the folder /nonexistent-folder does not exist",
        ),
        (&["--sweep", "output.gamma=1..2", "--fps", "60", "--out", "/tmp/x-60.gif"], "a GIF plays at most 50"),
        (&["--sweep", "B.output.gamma=1..2", "--out", o], "names view B, but the scene has 1 view"),
    ];
    for (args, message) in cases {
        let all: Vec<&str> = blinn.iter().chain(args.iter()).copied().collect();
        let r = shadelab(&all);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{all:?} succeeded");
        assert!(err.contains(message), "{all:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{all:?}: not one line: {err}");
        assert!(!out.exists(), "{all:?} wrote a file");
    }
}

#[test]
fn a_lecture_step_sweeps_with_its_plot_beside_the_image() {
    let dir = tmpdir();
    let out = dir.path().join("step.png");
    let o = shadelab(&[
        "render",
        "--lecture",
        "advanced-lighting",
        "--step",
        "2",
        "--sweep",
        "output.gamma=1..2.6",
        "--frames",
        "3",
        "--ease",
        "smooth",
        "--plot",
        "transfer",
        "--label",
        "--size",
        "120x90",
        "--out",
        text(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let frames = crate::sweep::apng_frames(&out);
    assert_eq!(frames.len(), 3);
    // The image keeps --size; the plot's square panel is added to its right.
    assert_eq!(frames[0].dimensions(), (120 + 90, 90));
    // The plot changes with γ (its curve and marker move).
    let panel = |f: &image::RgbaImage| image::imageops::crop_imm(f, 120, 0, 90, 90).to_image();
    assert_ne!(panel(&frames[0]), panel(&frames[2]));
    assert!((shadelab::export::load_params_file(&out).unwrap().output.gamma - 1.0).abs() < 1e-12);
}
