//! Every `shaders/*.wgsl` parses and validates with naga (no GPU needed). Files other than
//! `lecture.wgsl` are validated as the renderer composes them: after `lecture.wgsl` (and
//! `difference.wgsl` and `falsecolour.wgsl` after `composite.wgsl` too, as the window
//! composes them, `inspect.wgsl` after `render.wgsl`, and `sphere.wgsl` after both).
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
            let source = match name.as_str() {
                "lecture.wgsl" => text,
                "difference.wgsl" | "falsecolour.wgsl" => {
                    let composite = std::fs::read_to_string(dir.join("composite.wgsl")).expect("composite.wgsl");
                    format!("{lecture}\n{composite}\n{text}")
                }
                // The inspector's entry points read the render shader's terms.
                "inspect.wgsl" => {
                    let render = std::fs::read_to_string(dir.join("render.wgsl")).expect("render.wgsl");
                    format!("{lecture}\n{render}\n{text}")
                }
                // The analytic sphere calls the render shader's and the inspector's functions.
                "sphere.wgsl" => {
                    let read = |f: &str| std::fs::read_to_string(dir.join(f)).expect(f);
                    format!("{lecture}\n{}\n{}\n{text}", read("render.wgsl"), read("inspect.wgsl"))
                }
                _ => format!("{lecture}\n{text}"),
            };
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

/// A struct's members (name, offset) and size in the composed render shader.
fn wgsl_struct(module: &naga::Module, name: &str) -> (Vec<(String, usize)>, usize) {
    let (_, ty) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).expect(name);
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name} is not a struct") };
    let fields = members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize)).collect();
    (fields, *span as usize)
}

fn rust_layout(table: &[(&str, usize)]) -> Vec<(String, usize)> {
    table.iter().map(|(n, o)| ((*n).to_owned(), *o)).collect()
}

/// The `u32` value of every named WGSL constant.
fn wgsl_constants(module: &naga::Module) -> std::collections::HashMap<String, u32> {
    module
        .constants
        .iter()
        .filter_map(|(_, c)| match module.global_expressions[c.init] {
            naga::Expression::Literal(naga::Literal::U32(v)) => Some((c.name.clone()?, v)),
            _ => None,
        })
        .collect()
}

fn check_interface(source: &str) -> Result<(), String> {
    use shadelab::gpu::{GLOBALS_LAYOUT, Globals, GpuLight, LIGHT_LAYOUT, SHADER_CONSTANTS};
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    for (name, rust, size) in [
        ("Globals", GLOBALS_LAYOUT, std::mem::size_of::<Globals>()),
        ("Light", LIGHT_LAYOUT, std::mem::size_of::<GpuLight>()),
    ] {
        let (fields, span) = wgsl_struct(&module, name);
        if fields != rust_layout(rust) {
            return Err(format!("{name}: WGSL fields {fields:?} differ from Rust {rust:?}"));
        }
        if span != size {
            return Err(format!("{name}: WGSL size {span} differs from Rust size {size}"));
        }
    }
    let constants = wgsl_constants(&module);
    let probe = shadelab::gpu::probe_layout::PROBE_LAYOUT;
    for (name, value) in SHADER_CONSTANTS.iter().chain(probe) {
        match constants.get(*name) {
            Some(v) if v == value => {}
            other => return Err(format!("{name}: Rust {value}, WGSL {other:?}")),
        }
    }
    // Every interface-looking WGSL constant is known to Rust.
    for name in constants.keys() {
        let interface =
            ["FLAG_", "SPECULAR_", "ATTENUATION_", "ENCODE_", "DECODE_", "PROBE_"].iter().any(|p| name.starts_with(p));
        if interface && !SHADER_CONSTANTS.iter().chain(probe).any(|(n, _)| n == name) {
            return Err(format!("{name} is in the WGSL but not in gpu::SHADER_CONSTANTS or gpu::probe_layout"));
        }
    }
    check_probe_storage(&module)
}

/// The probe storage is `array<vec4f, PROBE_SLOTS>`, and the per-light slots fit in it.
fn check_probe_storage(module: &naga::Module) -> Result<(), String> {
    use shadelab::gpu::probe_layout::{LIGHT_SLOTS, LIGHTS, PROBE_BYTES, SLOTS};
    let (_, var) =
        module.global_variables.iter().find(|(_, v)| v.name.as_deref() == Some("probe_out")).ok_or("no probe_out")?;
    let size = module.types[var.ty].inner.size(module.to_ctx()) as u64;
    if size != PROBE_BYTES {
        return Err(format!("probe_out: WGSL size {size}, Rust {PROBE_BYTES}"));
    }
    let lights = shadelab::scene::MAX_LIGHTS as u32;
    if LIGHTS + lights * LIGHT_SLOTS > SLOTS {
        return Err(format!("{lights} lights of {LIGHT_SLOTS} slots from slot {LIGHTS} overflow {SLOTS} slots"));
    }
    Ok(())
}

#[test]
fn the_shader_interface_matches_the_rust_side() {
    let source = shadelab::gpu::render_shader_source();
    check_interface(&source).unwrap();
    // Planted drifts are caught: a moved field, a changed flag value, a new mode constant.
    for (from, to) in [
        ("    shininess: f32,\n    base_color: vec3f,", "    base_color: vec3f,\n    shininess: f32,"),
        ("const FLAG_CEL: u32 = 16u;", "const FLAG_CEL: u32 = 64u;"),
        ("const ENCODE_SRGB: u32 = 2u;", "const ENCODE_SRGB: u32 = 2u;\nconst ENCODE_PQ: u32 = 3u;"),
        ("    _pad0: f32,\n}", "    _pad0: f32,\n    extra: f32,\n}"),
        ("const PROBE_RIM: u32 = 11u;", "const PROBE_RIM: u32 = 12u;"),
        ("const PROBE_CODE: u32 = 15u;", "const PROBE_CODE: u32 = 15u;\nconst PROBE_FLAGS: u32 = 47u;"),
        ("const PROBE_SLOTS: u32 = 58u;", "const PROBE_SLOTS: u32 = 57u;"),
        ("const PROBE_SPECULAR_MAP: u32 = 16u;", "const PROBE_SPECULAR_MAP: u32 = 17u;"),
        ("const FLAG_SPECULAR_MAP: u32 = 64u;", "const FLAG_SPECULAR_MAP: u32 = 128u;"),
    ] {
        let planted = source.replacen(from, to, 1);
        assert_ne!(planted, source, "planted text {from:?} not found");
        let e = check_interface(&planted).expect_err(from);
        println!("planted drift caught: {e}");
    }
}

/// Source files allowed past the limit: data tables only (none today).
const LONG_FILES_ALLOWED: &[&str] = &[];
/// No file under `src/` over this many lines: one job per file.
const MAX_LINES: usize = 500;

#[test]
fn no_source_file_is_over_500_lines() {
    fn walk(dir: &Path, out: &mut Vec<(String, usize)>) {
        for entry in std::fs::read_dir(dir).expect("src/") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let lines = std::fs::read_to_string(&path).expect("read").lines().count();
                out.push((path.display().to_string(), lines));
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    walk(&root.join("src"), &mut files);
    assert!(files.len() > 20, "found only {} files", files.len());
    let long: Vec<_> =
        files.iter().filter(|(f, n)| *n > MAX_LINES && !LONG_FILES_ALLOWED.iter().any(|a| f.ends_with(a))).collect();
    assert!(long.is_empty(), "over {MAX_LINES} lines: {long:?}");
}
