//! Every integration test but the Xvfb smoke test and the soak test (which measures process
//! memory), in one binary: one link step after a library change instead of eleven, and one
//! GPU device (`common::gpu()`) for all of them instead of one per test.
//!
//! Run one group with its module path, e.g. `cargo test --test integration cli::`.

#[path = "../common/mod.rs"]
mod common;

mod app;
mod bench;
mod cli;
mod colour_vision;
mod compare_app;
mod dialogs;
mod dock_app;
mod egui_cost;
mod exercise;
mod exercise_app;
mod figure;
mod gpu_vs_reference;
mod handout;
mod history_app;
mod inspect;
mod inspector_app;
mod lecture;
mod lecture_app;
mod models;
mod params;
mod partial_redraw;
mod pen_app;
mod plot_files;
mod plots_app;
mod probe;
mod projector_app;
mod properties;
mod robustness;
mod shader_app;
mod shaders;
mod specialisation;
mod sphere;
mod stability;
mod sweep;
mod sweep_app;
mod tiling;
mod views;
mod window_painter;
