//! The built-in lecture on the GPU: every step's scene renders, and the probes of the cut-off
//! steps sit on either side of Phong's edge.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use shadelab::figure;
use shadelab::lecture::{self, Lecture};
use shadelab::presets::Preset;

use crate::common;

fn builtin() -> Lecture {
    lecture::load_any("advanced-lighting").unwrap()
}

fn render(scene: &Preset, w: u32, h: u32) -> image::RgbaImage {
    let mut renderer = common::renderer(common::gpu());
    match scene {
        Preset::Single(p) => renderer.render_image(p, w, h).unwrap(),
        Preset::Compare(c) => figure::render(c, w, h, &mut renderer).unwrap(),
    }
}

/// Pixels that are not the clear colour: a step whose scene is off camera has none.
fn lit_pixels(image: &image::RgbaImage) -> usize {
    let bg = shadelab::scene::BACKGROUND_CODE;
    image.pixels().filter(|p| p.0[..3] != [bg, bg, bg]).count()
}

#[test]
fn every_step_renders_a_visible_scene() {
    for (i, step) in builtin().steps.iter().enumerate() {
        let image = render(&step.params().unwrap(), 160, 120);
        assert_eq!(image.dimensions(), (160, 120), "step {}", i + 1);
        // At least a tenth of the image shows the scene (the smallest is the sphere's disc).
        let lit = lit_pixels(&image);
        assert!(lit > 160 * 120 / 10, "step {} '{}': {lit} pixels show the scene", i + 1, step.title);
    }
}

#[test]
fn a_step_looking_away_from_the_scene_would_fail_the_visibility_check() {
    // The check above can fail: the first step with the camera raised far above the floor, looking level.
    let mut step = builtin().steps[0].clone();
    step.camera = Some(shadelab::scene::Camera { target: [0.0, 50.0, 0.0], ..Default::default() });
    let image = render(&step.params().unwrap(), 160, 120);
    assert!(lit_pixels(&image) < 160 * 120 / 10, "{}", lit_pixels(&image));
}

#[test]
fn the_cut_off_probes_sit_on_either_side_of_the_edge() {
    // Step 2 shows only the specular term: beyond Phong's edge the floor is black. The edge
    // (R·V = 0 on the floor seen from (0, 0, 3), light at the origin) is at y = 417.5 in the
    // centre column; llvmpipe gives code 0 down to row 416, 4 at 418, 33 at 426.
    let lecture = builtin();
    let step = lecture.step(2).unwrap();
    let (w, h) = lecture::PROBE_SIZE;
    let image = render(&step.params().unwrap(), w, h);
    let [beyond, before] = [step.probes[0], step.probes[1]].map(|[x, y]| image.get_pixel(x, y).0);
    assert_eq!(beyond[..3], [0, 0, 0], "probe {:?} should be past the cut-off", step.probes[0]);
    assert!(before[..3].iter().all(|c| *c > 10), "probe {:?} should be lit: {before:?}", step.probes[1]);
    // Step 1 points its probes at the same pixels of the same plane.
    assert_eq!(lecture.step(1).unwrap().probes, step.probes);
}
