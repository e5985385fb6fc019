//! Sizes over the device's texture limit render in tiles; a forced small limit must give the
//! same image as one pass. Sizes that would not fit in memory are refused.

mod common;

use shadelab::compare::code_stats;
use shadelab::presets;

#[test]
fn tiled_render_equals_untiled() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(&ctx);
    for name in ["default", "gamma-on-quadratic", "cel-5"] {
        let p = presets::load(name).expect("preset");
        let whole = renderer.render_image(&p, 333, 250).expect("untiled");
        renderer.max_tile = 64;
        let tiled = renderer.render_image(&p, 333, 250).expect("tiled");
        renderer.max_tile = u32::MAX;
        let stats = code_stats(&tiled, &whole, None);
        println!("{name}: tiled vs untiled: {stats}");
        assert_eq!(stats.max_diff, 0, "{name}: {stats}");
    }
}

#[test]
fn sizes_that_do_not_fit_are_refused_with_the_limit() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(&ctx);
    let p = shadelab::Params::default();
    let e = renderer.render_image(&p, 65535, 65535).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("65535×65535") && e.contains("268435456 pixels"), "{e}");
    let e = renderer.render_image(&p, 0, 10).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("at least 1"), "{e}");
}
