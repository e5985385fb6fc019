//! Several views in one encoder: each view's own uniforms and bind group, so two different
//! views recorded into one encoder and submitted once give exactly the pixels of two
//! separate renders, and repeated frames create no bind groups.

use crate::common;

use shadelab::gpu::{RenderTarget, View, color_format};
use shadelab::presets;
use shadelab::scene::Params;

const SIZE: (u32, u32) = (160, 120);

fn target(ctx: &shadelab::gpu::GpuContext, p: &Params) -> RenderTarget {
    RenderTarget::with_samples(&ctx.device, SIZE.0, SIZE.1, color_format(p.output.target), p.quality.msaa)
}

fn preset(name: &str) -> Params {
    presets::load(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn two_views_in_one_encoder_equal_two_separate_renders() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    // Different everything: model, exponent, object, texture (the floor has one), and B seen
    // through A's camera, as compared views share one.
    let a = preset("phong-8");
    let b = preset("gamma-on-quadratic");
    let shared = a.camera.clone();
    let b_from_a = Params { camera: shared.clone(), ..b.clone() };
    let expected_a = renderer.render_image(&a, SIZE.0, SIZE.1).unwrap();
    let expected_b = renderer.render_image(&b_from_a, SIZE.0, SIZE.1).unwrap();
    assert_ne!(expected_a, expected_b, "the two views must differ for the test to mean anything");

    let (ta, tb) = (target(ctx, &a), target(ctx, &b));
    let (mut slot_a, mut slot_b) = (renderer.view_slot(), renderer.view_slot());
    let probes = [[0, 0], [SIZE.0 / 2, SIZE.1 / 2], [SIZE.0 - 1, SIZE.1 - 1]];
    let mut frame = |renderer: &mut shadelab::gpu::Renderer| {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let view_a = View { camera: &shared, ..View::new(&a, &ta) };
        let view_b = View { camera: &shared, probes: &probes, ..View::new(&b, &tb) };
        renderer.encode_view(&mut encoder, &view_a, &mut slot_a).unwrap();
        let encoded = renderer.encode_view(&mut encoder, &view_b, &mut slot_b).unwrap();
        ctx.queue.submit([encoder.finish()]);
        encoded.probes.expect("probes were asked for").wait(&ctx.device).unwrap()
    };
    let probed = frame(&mut renderer);
    let made = renderer.bind_groups_made();
    let (got_a, got_b) = (ta.read(&ctx.device, &ctx.queue).unwrap(), tb.read(&ctx.device, &ctx.queue).unwrap());
    assert!(got_a == expected_a, "view A in a shared encoder differs from its own render");
    assert!(got_b == expected_b, "view B in a shared encoder differs from its own render");
    for (p, bytes) in probes.iter().zip(&probed) {
        assert_eq!(bytes.as_slice(), &expected_b.get_pixel(p[0], p[1]).0, "probe {p:?}");
    }
    frame(&mut renderer);
    assert_eq!(renderer.bind_groups_made(), made, "an unchanged second frame made bind groups");

    // The bug per-view slots prevent: both views through one uniform buffer see the last
    // write, so A comes out with B's uniforms.
    let mut shared_slot = renderer.view_slot();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let view_a = View { camera: &shared, ..View::new(&a, &ta) };
    renderer.encode_view(&mut encoder, &view_a, &mut shared_slot).unwrap();
    renderer.encode_view(&mut encoder, &View { camera: &shared, ..View::new(&b, &tb) }, &mut shared_slot).unwrap();
    ctx.queue.submit([encoder.finish()]);
    assert!(ta.read(&ctx.device, &ctx.queue).unwrap() != expected_a, "one shared slot must break view A");
}

#[test]
fn a_probe_outside_the_target_is_refused_by_name() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let p = Params::default();
    let t = target(ctx, &p);
    let mut slot = renderer.view_slot();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let probes = [[SIZE.0, 0]];
    let Err(e) = renderer.encode_view(&mut encoder, &View { probes: &probes, ..View::new(&p, &t) }, &mut slot) else {
        panic!("a probe at x = width was accepted")
    };
    assert_eq!(e.to_string(), format!("probe ({}, 0) is outside the {}×{} target", SIZE.0, SIZE.0, SIZE.1));
}

/// Both window clocks hand back a render's time only after its submit, without a blocking
/// wait: GPU timestamps (lavapipe has them) and the work-done fallback.
#[test]
fn render_times_come_back_after_the_submit_without_waiting() {
    use shadelab::gpu::{PassTimer, WorkDoneTimer};
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let p = Params::default();
    let t = target(ctx, &p);
    let mut slot = renderer.view_slot();
    let poll_until = |mut done: Box<dyn FnMut() -> bool + '_>| {
        for _ in 0..2000 {
            let _ = ctx.device.poll(wgpu::PollType::Poll);
            if done() {
                return true;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        false
    };

    let mut timer = PassTimer::new(&ctx.device, &ctx.queue).expect("lavapipe has TIMESTAMP_QUERY");
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let timestamps = timer.writes();
    renderer.encode_view(&mut encoder, &View { timestamps, ..View::new(&p, &t) }, &mut slot).unwrap();
    timer.record(&mut encoder);
    assert!(timer.collect().is_empty() && timer.pending(), "nothing can be back before the submit");
    ctx.queue.submit([encoder.finish()]);
    timer.submitted();
    let mut times = Vec::new();
    assert!(poll_until(Box::new(|| {
        times.extend(timer.collect());
        !times.is_empty()
    })));
    assert!(times[0] > 0.0 && times[0] < 10_000.0, "{times:?}");
    assert!(!timer.pending());

    let mut work_done = WorkDoneTimer::default();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    renderer.encode_view(&mut encoder, &View::new(&p, &t), &mut slot).unwrap();
    work_done.record();
    assert_eq!(work_done.collect(), None);
    ctx.queue.submit([encoder.finish()]);
    work_done.submitted(&ctx.queue);
    let mut ms = None;
    assert!(poll_until(Box::new(|| {
        ms = work_done.collect();
        ms.is_some()
    })));
    assert!(ms.is_some_and(|ms| ms > 0.0) && !work_done.pending());
}
