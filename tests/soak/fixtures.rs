//! The files the soak loads (good and bad params and textures, export folders), made once.

use super::*;

impl Fixtures {
    pub(super) fn new() -> Self {
        let dir = tempfile::tempdir().expect("temporary folder");
        let p = |name: &str| dir.path().join(name);
        let cel5 = presets::load("cel-5").unwrap();
        let rim = presets::load("rim").unwrap();
        std::fs::write(p("cel.ron"), presets::source("cel-5").unwrap()).unwrap();
        std::fs::write(p("bands-0.ron"), "(cel: (bands: 0))").unwrap();
        std::fs::write(p("garbage.ron"), [0xff, 0xfe, b'(', 0]).unwrap();
        let img = image::RgbaImage::from_fn(16, 16, |x, y| image::Rgba([(x * 16) as u8, (y * 16) as u8, 90, 255]));
        shadelab::export::write_png(&p("slide.png"), &img, Some(&rim)).unwrap();
        img.save(p("tex.png")).unwrap();
        image::DynamicImage::ImageRgba8(img.clone()).to_rgb8().save(p("tex.jpg")).unwrap();
        let png = std::fs::read(p("tex.png")).unwrap();
        std::fs::write(p("truncated.png"), &png[..png.len() / 2]).unwrap();
        std::fs::write(p("empty.png"), b"").unwrap();
        // Over the texture cap without using the disk: a sparse file.
        std::fs::File::create(p("huge.png")).unwrap().set_len(shadelab::files::TEXTURE_LIMIT + 1).unwrap();
        std::fs::File::create(p("huge.ron")).unwrap().set_len(shadelab::files::PARAMS_LIMIT + 1).unwrap();
        std::fs::create_dir(p("folder.png")).unwrap();
        let ok = std::process::Command::new("mkfifo").args([p("fifo.ron"), p("fifo.png")]).status().expect("mkfifo");
        assert!(ok.success(), "mkfifo failed");
        std::fs::create_dir(p("exports")).unwrap();
        use Expect::{Params as P, Refused as R, Texture as T};
        let files = vec![
            (p("cel.ron"), P(Box::new(cel5)), R),
            (p("bands-0.ron"), R, R),
            (p("garbage.ron"), R, R),
            (p("slide.png"), P(Box::new(rim)), T),
            (p("tex.png"), R, T),
            (p("tex.jpg"), R, T),
            (p("truncated.png"), R, R),
            (p("empty.png"), R, R),
            (p("huge.png"), R, R),
            (p("huge.ron"), R, R),
            (p("folder.png"), R, R),
            (p("fifo.ron"), R, R),
            (p("fifo.png"), R, R),
            (p("missing.png"), R, R),
            (p("missing.ron"), R, R),
        ];
        let export_bad = vec![p("no-such-folder"), p("cel.ron"), PathBuf::from("/nonexistent/folder")];
        Self { export_ok: p("exports"), export_bad, files, dir }
    }
}
