//! Sizes over the device's texture limit render in tiles; a forced small limit must give the
//! same image as one pass. Sizes that would not fit in memory are refused.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use shadelab::compare::code_stats;
use shadelab::presets;

#[test]
fn tiled_render_equals_untiled() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    for name in ["default", "gamma-on-quadratic", "cel-5"] {
        let p = presets::load(name).expect("preset");
        let whole = renderer.render_image(&p, 333, 250).expect("untiled");
        renderer.max_tile = 64;
        let tiled = renderer.render_image(&p, 333, 250).expect("tiled");
        renderer.max_tile = u32::MAX;
        let stats = code_stats(&tiled, &whole, None).expect("comparable images");
        let differing = tiled.pixels().zip(whole.pixels()).filter(|(a, b)| a != b).count();
        println!("{name}: tiled vs untiled: {differing} pixels differ; {stats}");
        // Tiles interpolate from other vertex positions in clip space, so a value that lies
        // on a rounding boundary may round the other way: measured on lavapipe 0, 1 and 29
        // of 83 250 pixels, by 1 code. Bound: 1 code on at most 0.1% of the pixels.
        assert!(stats.max_diff <= 1 && differing <= 83, "{name}: {differing} differ; {stats}");
    }
}

#[test]
fn sizes_that_do_not_fit_are_refused_with_the_limit() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let p = shadelab::Params::default();
    let e = renderer.render_image(&p, 65535, 65535).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("65535×65535") && e.contains("268435456 pixels"), "{e}");
    let e = renderer.render_image(&p, 0, 10).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("at least 1"), "{e}");
}
