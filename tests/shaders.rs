//! Every `shaders/*.wgsl` parses and validates with naga (no GPU needed). Files other than
//! `lecture.wgsl` are validated as the renderer composes them: after `lecture.wgsl`.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::Path;

fn validate(name: &str, source: &str) {
    let module =
        naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    let mut validator =
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all());
    if let Err(e) = validator.validate(&module) {
        panic!("{name}: {}", e.emit_to_string(source));
    }
}

#[test]
fn every_shader_parses_and_validates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let lecture = std::fs::read_to_string(dir.join("lecture.wgsl")).expect("lecture.wgsl");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).expect("shaders/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "wgsl") {
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let text = std::fs::read_to_string(&path).expect("read");
            let source = if name == "lecture.wgsl" { text } else { format!("{lecture}\n{text}") };
            validate(&name, &source);
            count += 1;
        }
    }
    assert!(count >= 2, "found {count} shaders");
    // The renderer's own composition is the same text.
    validate("composed", &shadelab::gpu::render_shader_source());
}

#[test]
fn a_broken_shader_is_reported() {
    let broken = shadelab::gpu::render_shader_source().replace("fn safe_pow(", "fn safe_pow_typo(");
    assert!(naga::front::wgsl::parse_str(&broken).is_err());
}
