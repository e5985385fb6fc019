//! Commands of the `shadelab` binary that live outside `main.rs`.

pub mod args;
pub mod bench;
pub mod exercise;
pub mod figure;
pub mod handout;
pub mod inspect;
pub mod lecture;
pub mod model;
pub mod plot;
pub mod shaders;
pub mod sweep;
