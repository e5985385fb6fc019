//! The lecture's WGSL functions over ≥ 10⁶ inputs each on the software GPU, against their
//! f64 twins (see `src/stability.rs` for the tolerances and why).
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use shadelab::stability::{self, FUNCTIONS};

const INPUTS: usize = 1 << 20;

#[test]
fn every_lecture_function_is_finite_and_within_tolerance() {
    let ctx = common::gpu();
    let reports = stability::run(&ctx.device, &ctx.queue, INPUTS).unwrap();
    println!("{}", stability::table(&reports));
    assert_eq!(reports.len(), FUNCTIONS.len());
    for r in &reports {
        assert_eq!(r.inputs, INPUTS);
        assert_eq!(r.non_finite, 0, "{}: NaN/∞ from {:?}", r.function.name(), r.first_failure);
        assert_eq!(r.failures, 0, "{}: first failure (input, gpu, f64) {:?}", r.function.name(), r.first_failure);
    }
}

#[test]
fn the_harness_catches_a_wrong_result() {
    // A planted error of 1e-4 in one output must be reported.
    let f = FUNCTIONS[8];
    let inputs = stability::inputs(f, 1000);
    let mut outputs: Vec<[f32; 4]> = inputs
        .iter()
        .map(|x| {
            let r = f.reference(x);
            [r[0] as f32, r[1] as f32, r[2] as f32, 0.0]
        })
        .collect();
    assert_eq!(stability::check(f, &inputs, &outputs).failures, 0);
    outputs[500][0] += 1e-4;
    outputs[501][0] = f32::NAN;
    let r = stability::check(f, &inputs, &outputs);
    assert_eq!((r.failures, r.non_finite), (1, 1));
}

#[test]
fn inputs_beyond_one_binding_run_in_chunks_with_the_same_results() {
    // Chunked dispatches (as for `--inputs` past the device's storage-binding limit) give
    // exactly the results of one dispatch.
    let ctx = common::gpu();
    let whole = stability::run_chunked(&ctx.device, &ctx.queue, 5000, usize::MAX).unwrap();
    let parts = stability::run_chunked(&ctx.device, &ctx.queue, 5000, 777).unwrap();
    for (a, b) in whole.iter().zip(&parts) {
        assert_eq!(a.inputs, 5000);
        assert_eq!((a.failures, a.non_finite, a.max_abs, a.max_rel), (b.failures, b.non_finite, b.max_abs, b.max_rel));
    }
    // The CLI's largest count fits the device only in several dispatches on lavapipe.
    let per = stability::chunk_len(&ctx.device);
    println!("inputs per dispatch on this device: {per}");
    assert!(per >= 64);
}
