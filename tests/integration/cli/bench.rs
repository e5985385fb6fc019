//! `shadelab bench`: sizes, counts and output paths refused before any work.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::time::Duration;

use super::{QUICK, refused_outputs, run_with, shadelab, stderr, text, tmpdir};

/// The sweep never started: "adapter:" is printed once the GPU is open, before any work.
fn bench_refused(args: &[&str], expect: &[&str]) {
    let r = run_with(args, &[], QUICK);
    let (out, e) = (String::from_utf8_lossy(&r.stdout), stderr(&r));
    assert!(!r.status.success(), "{args:?} succeeded: {out}");
    for must in expect {
        assert!(e.contains(must), "{args:?}: {must:?} missing from: {e}");
    }
    assert!(!e.contains("panicked") && !e.contains("internal error"), "{args:?}: {e}");
    assert!(!out.contains("| config |"), "{args:?} ran the sweep: {out}");
}

#[test]
fn bench_sizes_beyond_one_target_are_refused_with_the_limit_never_a_panic() {
    for (size, expect) in [
        // Wider than lavapipe's largest texture (16384): one timed frame is one render pass.
        ("20000x10", &["--size", "20000×10", "at most 16384 pixels per side"][..]),
        ("16385x16384", &["--size", "16384×16384"][..]),
        ("4097x4096", &["--size", "at most 16777216 pixels (4096×4096)"][..]),
    ] {
        let args = ["bench", "--quick", "--size", size];
        bench_refused(&args, expect);
        assert_eq!(run_with(&args, &[], QUICK).status.code(), Some(1), "{size}");
    }
}

#[test]
fn bench_counts_out_of_range_are_refused_naming_the_option_and_its_range() {
    for (option, value, range) in [
        ("--rounds", "0", "2..=100"),
        ("--rounds", "1", "2..=100"),
        ("--rounds", "1000000", "2..=100"),
        ("--frames", "0", "1..=1000"),
        ("--frames", "5000000000", "1..=1000"),
    ] {
        bench_refused(&["bench", "--quick", option, value], &[option, range]);
    }
}

#[test]
fn bench_output_paths_are_checked_before_the_sweep() {
    let dir = tmpdir();
    let outputs = refused_outputs(dir.path(), "csv");
    for option in ["--csv", "--plot"] {
        for (path, reason) in &outputs {
            let path = if option == "--plot" { path.with_extension("png") } else { path.clone() };
            if option == "--plot" && *reason == "it is a folder" {
                std::fs::create_dir_all(&path).unwrap();
            }
            // A full sweep at this size would take many minutes: refused at once instead.
            bench_refused(&["bench", "--size", "4096x4096", option, text(&path)], &[option, text(&path), reason]);
        }
    }
    bench_refused(&["bench", "--plot", text(&dir.path().join("plot.jpg"))], &["--plot", "must name a .png file"]);
}

#[test]
fn bench_csv_and_plot_are_written_whole_with_no_temporary_file_left() {
    let dir = tmpdir();
    let (csv, plot) = (dir.path().join("quick.csv"), dir.path().join("quick.png"));
    std::fs::write(&csv, "old").unwrap();
    let args = ["bench", "--quick", "--size", "160x120", "--rounds", "2", "--frames", "2"];
    let r =
        run_with(&[&args[..], &["--csv", text(&csv), "--plot", text(&plot)]].concat(), &[], Duration::from_secs(300));
    // At this size the gate may pass, fail or find the machine too noisy; the files are
    // written before the verdict either way.
    assert!(matches!(r.status.code(), Some(0..=2)), "{}", stderr(&r));
    let out = String::from_utf8_lossy(&r.stdout);
    assert!(out.contains(&format!("wrote {}", csv.display())), "{out}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert!(rows.starts_with(shadelab::bench::Sweep::CSV_HEADER), "{rows}");
    assert_eq!(rows.lines().count(), 1 + shadelab::bench::configs(true).unwrap().len(), "{rows}");
    assert_eq!(image::open(&plot).unwrap().to_rgba8().dimensions(), (1200, 520));
    let mut names: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["quick.csv", "quick.png"]);
}

#[test]
fn usage_errors_exit_1_so_that_2_only_means_too_noisy() {
    let r = shadelab(&["bench", "--rounds", "0"]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    let r = shadelab(&["render", "--no-such-option"]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    let r = shadelab(&["--help"]);
    assert_eq!(r.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&r.stdout).contains("render"));
}
