//! criterion benches: a frame render (render pass only), the CPU reference, plot sampling.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // Benches: a panic is the report.

use criterion::{Criterion, criterion_group, criterion_main};
use shadelab::gpu::{GpuContext, RenderTarget, Renderer, color_format};
use shadelab::reference::{self, Sampling};
use shadelab::{Params, bench, presets};

fn frame(c: &mut Criterion) {
    let ctx = GpuContext::headless().expect("a GPU adapter (lavapipe: mesa-vulkan-drivers)");
    let mut renderer = Renderer::new(&ctx.device, &ctx.queue).unwrap();
    for name in ["default", "gamma-on-quadratic"] {
        let p = presets::load(name).unwrap();
        let target = RenderTarget::new(&ctx.device, 640, 480, color_format(p.output.target));
        bench::time_frames(&mut renderer, &p, &target, 2).unwrap();
        c.bench_function(&format!("frame 640x480 {name}"), |b| {
            b.iter(|| bench::time_frames(&mut renderer, &p, &target, 1).unwrap())
        });
    }
}

fn cpu_reference(c: &mut Criterion) {
    let p = Params::default();
    let mut g = c.benchmark_group("reference");
    g.sample_size(10);
    g.bench_function("centre 320x240 default", |b| {
        b.iter(|| reference::render(&p, 320, 240, Sampling::Centre).unwrap())
    });
    g.finish();
}

fn plots(c: &mut Criterion) {
    let p = presets::load("gamma-on-quadratic").unwrap();
    c.bench_function("plot sampling (all curves)", |b| {
        b.iter(|| {
            let lobes = shadelab::app::plots::specular_lobes(&p);
            let rim = shadelab::app::plots::rim_curve(&p);
            let cel = shadelab::app::plots::cel_curve(&p);
            let att = shadelab::app::plots::attenuation_curve(&p, p.attenuation.mode, true);
            (lobes, rim, cel, att)
        })
    });
}

criterion_group!(benches, frame, cpu_reference, plots);
criterion_main!(benches);
