//! Commands of the `shadelab` binary that live outside `main.rs`.

pub mod lecture;
