//! The bench's Pareto gate for real, on the GPU: a default made slow by a planted shader is
//! reported off the front (the judging itself is tested with synthetic timings in
//! `src/bench/pareto.rs`).
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use shadelab::bench::{self, Config, Renderers, Verdict};
use shadelab::gpu::{Renderer, render_shader_source};

/// Size of the sweep's images: small enough for a debug build's f64 reference.
const SIZE: (u32, u32) = (320, 240);

/// Iterations of the planted busy loop per fragment: 5.7–6.0× the honest default's time at
/// 320×240 on llvmpipe with the mesh default (measured on the loaded 2-core machine), 4.6×
/// with the analytic sphere's (14.8 → 68.5 ms). The analytic MSAA 4 costs 1.4× the honest
/// default there (20.2 ms), so it beats the slow default by 3.4×, far beyond the 38–39 %
/// margins measured under load.
const BUSY_ITERATIONS: u32 = 400;

/// The scene shaders with a busy loop in the fragment shaders (the mesh's `fs_main` and the
/// analytic sphere's `fs_sphere`, which the default draws) that changes no pixel.
fn slow_shader() -> String {
    let mut planted = render_shader_source();
    for line in ["let base = material_base(in.uv);", "let base = material_base(s.vertex.uv);"] {
        assert!(planted.contains(line), "the planted line '{line}' is gone from the shaders");
        let slow = line.replace(");", ") + busy(in.clip.xy);");
        planted = planted.replacen(line, &slow, 1);
    }
    planted
        + &format!(
            "
// Planted by tests/integration/bench.rs: x stays in [0, 1), so this adds 0, but the compiler cannot know.
fn busy(p: vec2f) -> vec3f {{
    var x = fract(p.x * 0.001 + p.y * 0.0007);
    for (var i = 0u; i < {BUSY_ITERATIONS}u; i++) {{
        x = fract(x * 1.37 + 0.11);
    }}
    return vec3f(select(0.0, 1.0, x > 2.0));
}}
"
        )
}

/// The quick sweep with `sphere-default` drawn by the slow shader.
struct Planted {
    honest: Renderer,
    slow: Renderer,
}

impl Renderers for Planted {
    fn for_config(&mut self, config: &Config) -> &mut Renderer {
        if config.name == "sphere-default" { &mut self.slow } else { &mut self.honest }
    }
}

#[test]
fn a_planted_slow_default_is_reported_off_the_front() {
    let ctx = common::gpu();
    let slow = Renderer::with_shader_source(&ctx.device, &ctx.queue, &slow_shader()).unwrap();
    let mut planted = Planted { honest: common::renderer(ctx), slow };
    let (w, h) = SIZE;
    // The quick sweep's sphere group: what `bench --quick` judges the default sphere against.
    let mut configs: Vec<Config> = bench::configs(true).unwrap().into_iter().filter(|c| c.group == "sphere").collect();
    // The honest default, interleaved with the rest, measures what the plant costs (its
    // error equals the default's, so neither can push the other off the front).
    let twin = configs.iter().find(|c| c.is_default).unwrap().clone();
    configs.push(Config { name: "sphere-honest-default".into(), is_default: false, ..twin });
    let sweep = bench::sweep_configs(&mut planted, configs, w, h, 3, 4).unwrap();
    let ms = |name: &str| sweep.rows.iter().find(|r| r.config.name == name).unwrap().frame_ms;
    eprintln!("{}\nplanted ÷ honest default: {:.2}", sweep.table(), ms("sphere-default") / ms("sphere-honest-default"));
    let default = |rows: &[bench::Row]| rows.iter().find(|r| r.config.name == "sphere-default").unwrap().clone();
    let msaa = sweep.rows.iter().find(|r| r.config.name == "sphere-analytic-msaa4").unwrap();
    // The plant changes time only: the default's error is the honest one, which MSAA 4 beats.
    assert!(msaa.mean_code_err < default(&sweep.rows).mean_code_err - bench::ERROR_EPSILON);
    match sweep.verdict() {
        Verdict::Fail(f) => {
            assert!(f.contains(&"sphere-default is off the Pareto front".to_owned()), "{f:?}");
            assert!(!default(&sweep.rows).pareto);
        }
        // A machine this busy can judge nothing, and says so: the plant is never passed.
        // At the widest margin a pass may rest on, it is off the front.
        Verdict::TooNoisy { spread, .. } => {
            let mut rows = sweep.rows.clone();
            bench::mark_pareto(&mut rows, bench::MAX_NOISE_MARGIN);
            assert!(!default(&rows).pareto, "on the front at a 10 % margin:\n{}", sweep.table());
            eprintln!("too noisy to judge here (spread {:.0} %): checked at the 10 % margin", 100.0 * spread);
        }
        Verdict::Pass => panic!("the slow default passed:\n{}", sweep.table()),
    }
}
