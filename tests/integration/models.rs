//! Models against the f64 reference: the shipped knot (built in and from its file) and the
//! same knot as GLB and glTF, GPU against the BVH ray caster, within 1 code of the reference
//! outside a 1-pixel band around silhouettes (the band includes a model's silhouettes in
//! front of itself: depth steps between neighbouring centres). Each comparison is shown to
//! fail on a planted bug: flat normals, a swapped index.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::fmt::Write as _;
use std::path::Path;

use crate::common;

use shadelab::compare::{CodeStats, reference_stats, write_failure_images};
use shadelab::gpu::Renderer;
use shadelab::mesh::Mesh;
use shadelab::reference::{self, Sampling};
use shadelab::scene::Object;
use shadelab::{Params, model, presets};

const W: u32 = 640;
const H: u32 = 480;
/// Band around silhouettes left out, in pixels: 1 (the built-in scenes use 2, for their
/// tessellation; a model's triangles are the reference's own).
const BAND: u32 = 1;
/// Measured on lavapipe (llvmpipe, LLVM 15.0.6, 256 bits): at most 1 code everywhere
/// outside the band; the band is 2.2–3.1 % of the image (see the table printed).
const MAX_CODE_DIFF: u8 = 1;
const MAX_EXCLUDED: f64 = 0.035;

fn stats(renderer: &mut Renderer, name: &str, gpu_params: &Params, ref_params: &Params) -> (CodeStats, bool) {
    let gpu = renderer.render_image(gpu_params, W, H).unwrap_or_else(|e| panic!("{name}: {e}"));
    let reference = reference::render(ref_params, W, H, Sampling::Centre).unwrap_or_else(|e| panic!("{name}: {e}"));
    let stats = reference_stats(&gpu, &reference, BAND).expect("comparable images");
    let ok = stats.max_diff <= MAX_CODE_DIFF && stats.over_1 == 0 && stats.excluded_fraction() <= MAX_EXCLUDED;
    if !ok {
        let expected = reference.to_rgba();
        let mask = reference.silhouette_mask(BAND);
        for (i, (a, b)) in gpu.pixels().zip(expected.pixels()).enumerate() {
            let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
            if d > 1 && !mask[i] {
                let (x, y) = (i as u32 % W, i as u32 / W);
                eprintln!("  ({x}, {y}): GPU {:?}, reference {:?}, region {}", a.0, b.0, reference.region[i]);
            }
        }
        let files = write_failure_images(&common::output_dir(), name, &gpu, &expected);
        eprintln!("{name}: outside the bar: {stats}\n  images: {}", files.join(", "));
    }
    (stats, ok)
}

fn knot_file() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(model::TORUS_KNOT_PATH)
}

fn with_object(name: &str, object: Object) -> Params {
    let mut p = presets::load(name).expect("preset");
    p.scene.object = object;
    p
}

/// The knot mesh written back as OBJ: positions, UVs and (if `flat`) one normal per face.
fn obj_of(mesh: &Mesh, flat: bool) -> String {
    let mut text = String::new();
    for v in &mesh.vertices {
        let [x, y, z] = v.position;
        let _ = writeln!(text, "v {x:e} {y:e} {z:e}\nvt {:e} {:e}", v.uv[0], 1.0 - v.uv[1]);
    }
    for (f, t) in mesh.indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| glam::Vec3::from(mesh.vertices[i as usize].position));
        let n = (b - a).cross(c - a).normalize();
        if flat {
            let _ = writeln!(text, "vn {:e} {:e} {:e}", n.x, n.y, n.z);
            let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
            let n = f + 1;
            let _ = writeln!(text, "f {a}/{a}/{n} {b}/{b}/{n} {c}/{c}/{n}");
        } else {
            let _ = writeln!(text, "f {}/{} {}/{} {}/{}", t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1);
        }
    }
    text
}

fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in bytes.chunks(3) {
        let n =
            (u32::from(c[0]) << 16) | (u32::from(*c.get(1).unwrap_or(&0)) << 8) | u32::from(*c.get(2).unwrap_or(&0));
        for i in 0..=c.len() {
            out.push(char::from(ABC[(n >> (18 - 6 * i) & 63) as usize]));
        }
    }
    while !out.len().is_multiple_of(4) {
        out.push('=');
    }
    out
}

/// The mesh as one glTF buffer (positions, normals, UVs, u32 indices) and its JSON, with a
/// node that scales and moves it (the loader scales it back into the unit sphere).
fn gltf_of(mesh: &Mesh, uri: Option<&str>) -> (String, Vec<u8>) {
    let mut bin = Vec::new();
    let n = mesh.vertices.len();
    for v in &mesh.vertices {
        bin.extend(v.position.iter().flat_map(|x| x.to_le_bytes()));
    }
    for v in &mesh.vertices {
        bin.extend(v.normal.iter().flat_map(|x| x.to_le_bytes()));
    }
    for v in &mesh.vertices {
        bin.extend(v.uv.iter().flat_map(|x| x.to_le_bytes()));
    }
    bin.extend(mesh.indices.iter().flat_map(|i| i.to_le_bytes()));
    let (lo, hi) = mesh.vertices.iter().fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), v| {
        (std::array::from_fn(|k| lo[k].min(v.position[k])), std::array::from_fn(|k| hi[k].max(v.position[k])))
    });
    let uri = uri.map(|u| format!(r#","uri":"{u}""#)).unwrap_or_default();
    let view = |offset: usize, len: usize| format!(r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{len}}}"#);
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
"nodes":[{{"mesh":0,"scale":[3,3,3],"translation":[5,-2,1]}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2}},"indices":3}}]}}],
"buffers":[{{"byteLength":{len}{uri}}}],
"bufferViews":[{v0},{v1},{v2},{v3}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{n},"type":"VEC3","min":{lo:?},"max":{hi:?}}},
{{"bufferView":1,"componentType":5126,"count":{n},"type":"VEC3"}},
{{"bufferView":2,"componentType":5126,"count":{n},"type":"VEC2"}},
{{"bufferView":3,"componentType":5125,"count":{ni},"type":"SCALAR"}}]}}"#,
        len = bin.len(),
        v0 = view(0, 12 * n),
        v1 = view(12 * n, 12 * n),
        v2 = view(24 * n, 8 * n),
        v3 = view(32 * n, 4 * mesh.indices.len()),
        ni = mesh.indices.len(),
    );
    (json, bin)
}

fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut json = json.as_bytes().to_vec();
    json.resize(json.len().next_multiple_of(4), b' ');
    let mut bin = bin.to_vec();
    bin.resize(bin.len().next_multiple_of(4), 0);
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = b"glTF".to_vec();
    for x in [2, total as u32, json.len() as u32, 0x4E4F_534A] {
        out.extend(x.to_le_bytes());
    }
    out.extend(&json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(0x004E_4942u32.to_le_bytes());
    out.extend(&bin);
    out
}

#[test]
fn gltf_glb_and_obj_files_load_as_the_shipped_knot() {
    let knot = model::shipped_knot().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (json, bin) = gltf_of(&knot, None);
    let glb_path = dir.path().join("knot.glb");
    std::fs::write(&glb_path, glb(&json, &bin)).unwrap();
    let (json, _) = gltf_of(&knot, Some(&format!("data:application/octet-stream;base64,{}", base64(&bin))));
    std::fs::write(dir.path().join("data.gltf"), json).unwrap();
    let (json, _) = gltf_of(&knot, Some("knot.bin"));
    std::fs::write(dir.path().join("external.gltf"), json).unwrap();
    std::fs::write(dir.path().join("knot.bin"), &bin).unwrap();
    for name in ["knot.glb", "data.gltf", "external.gltf"] {
        let mesh = model::load(&dir.path().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(mesh.indices, knot.indices, "{name}");
        for (a, b) in mesh.vertices.iter().zip(&knot.vertices) {
            let d = (glam::Vec3::from(a.position) - glam::Vec3::from(b.position)).length();
            let dn = (glam::Vec3::from(a.normal) - glam::Vec3::from(b.normal)).length();
            // The node's scale and move, undone by the scaling into the unit sphere: f32 rounding.
            assert!(d < 1e-6 && dn < 1e-6 && a.uv == b.uv, "{name}: {a:?} {b:?}");
        }
    }
    let file = model::load(&knot_file()).unwrap();
    assert_eq!((&file.vertices, &file.indices), (&knot.vertices, &knot.indices));
}

#[test]
fn models_match_the_reference_one_pixel_from_silhouettes() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    println!("adapter: {}", ctx.describe());
    let dir = tempfile::tempdir().unwrap();
    let glb_path = dir.path().join("knot.glb");
    let (json, bin) = gltf_of(&model::shipped_knot().unwrap(), None);
    std::fs::write(&glb_path, glb(&json, &bin)).unwrap();
    let mut turned = with_object("cel-model", Object::Model(glb_path.clone()));
    (turned.camera.yaw, turned.camera.pitch, turned.cel.bands) = (70.0, -30.0, 5);
    let mut gouraud = presets::load("rim-model").unwrap();
    gouraud.quality.lighting = shadelab::scene::Lighting::PerVertex;
    let mut phong = with_object("default", Object::Model(knot_file()));
    phong.specular.model = shadelab::scene::SpecularModel::Phong;
    let cases = [
        ("rim-model".to_owned(), presets::load("rim-model").unwrap()),
        ("cel-model".to_owned(), presets::load("cel-model").unwrap()),
        ("knot file, Phong 8".to_owned(), phong),
        ("knot GLB, cel 5, turned".to_owned(), turned),
        ("knot GLB, default".to_owned(), with_object("default", Object::Model(glb_path))),
    ];
    let mut failures = Vec::new();
    for (name, p) in &cases {
        let (stats, ok) = stats(&mut renderer, name, p, p);
        println!("{name:26} {stats}");
        if !ok {
            failures.push(name.clone());
        }
    }
    assert!(failures.is_empty(), "models outside the bar: {failures:?}");
}

#[test]
fn the_model_comparison_catches_planted_bugs() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let knot = model::shipped_knot().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let reference = presets::load("rim-model").unwrap();
    // Flat normals (one per face) where the reference interpolates the vertices'.
    let flat = dir.path().join("flat.obj");
    std::fs::write(&flat, obj_of(&knot, true)).unwrap();
    // The same mesh written back (the control: it must pass), then with one corner of one
    // triangle swapped with a corner of a triangle on the next ring of the tube.
    let same = dir.path().join("same.obj");
    std::fs::write(&same, obj_of(&knot, false)).unwrap();
    let mut swapped = (*knot).clone();
    let (a, b) = (3 * 2400, 3 * (2400 + 2 * model::KNOT_RING_SEGMENTS as usize) + 1);
    swapped.indices.swap(a, b);
    let swapped_path = dir.path().join("swapped.obj");
    std::fs::write(&swapped_path, obj_of(&swapped, false)).unwrap();
    let run = |r: &mut Renderer, name: &str, path: &Path| {
        let gpu = Params {
            scene: shadelab::scene::SceneGeometry { object: Object::Model(path.to_owned()), ..reference.scene.clone() },
            ..reference.clone()
        };
        let (stats, ok) = stats(r, name, &gpu, &reference);
        println!("{name:26} {stats}");
        ok
    };
    assert!(run(&mut renderer, "written back", &same), "the control fails");
    assert!(!run(&mut renderer, "planted: flat normals", &flat), "flat normals went unnoticed");
    assert!(!run(&mut renderer, "planted: swapped index", &swapped_path), "a swapped index went unnoticed");
}

#[test]
fn the_inspector_explains_a_model_pixel() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let p = presets::load("cel-model").unwrap();
    let (w, h) = (160, 120);
    let rays = reference::exact::ExactRays::new(&p, w, h).unwrap();
    let mut explained = 0;
    // Every 16th pixel of the middle row: through the knot's strands and its holes.
    for pixel in (0..w).step_by(16).map(|x| [x, h / 2]) {
        let probe = renderer.probe_pixels(&p, w, h, &[pixel]).unwrap().remove(0);
        let i = shadelab::inspect::inspect_with(&rays, &probe).unwrap();
        let exact = rays.pixel(pixel[0], pixel[1]).unwrap();
        assert_eq!(exact.is_some(), probe.hit, "{pixel:?}");
        if let Some(hit) = exact {
            assert_eq!(hit.shape, reference::exact::Shape::Model);
            assert!((hit.normal.length() - 1.0).abs() < 1e-12);
            assert_eq!(i.surface, shadelab::inspect::SurfaceKind::Model, "{pixel:?}");
            explained += 1;
        }
    }
    assert!(explained >= 3, "{explained} of the pixels meet the knot");
}

/// Paints frames until the model load in flight is done (at most 500 frames).
fn settle_model(h: &mut egui_kittest::Harness<'static, shadelab::app::ShadelabApp>) {
    for _ in 0..500 {
        if !h.state().model.pending() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.step();
    }
    assert!(!h.state().model.pending(), "the model never loaded");
    h.run();
}

#[test]
fn a_dropped_model_is_shown_and_a_bad_one_changes_nothing() {
    let mut h = crate::app::harness(Params::default());
    let before = h.render().unwrap();
    h.state_mut().open_dropped(&knot_file());
    settle_model(&mut h);
    let status = h.state().window.status.as_ref().map(|s| (s.error, s.text.clone()));
    assert!(status.as_ref().is_some_and(|(e, t)| !e && t.contains("7680 triangles")), "{status:?}");
    let knot = std::path::absolute(knot_file()).unwrap();
    assert_eq!(h.state().params.scene.object, Object::Model(knot));
    let after = h.render().unwrap();
    let changed = before.pixels().zip(after.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 20_000, "the viewport did not change: {changed} pixels");
    // What it shows is the knot: the pixels `render` writes for the same params.
    let [x, y, w, vh] = h.state().viewport.viewport_px.expect("viewport");
    let shown = image::imageops::crop_imm(&after, x, y, w, vh).to_image();
    let rendered = common::renderer(common::gpu()).render_image(&h.state().params, w, vh).unwrap();
    let stats = shadelab::compare::code_stats(&shown, &rendered, None).unwrap();
    assert!(stats.max_diff <= 1, "the viewport is not the knot's render: {stats}");
    let lit = shown.pixels().filter(|p| p.0 != [26, 26, 26, 255]).count();
    assert!(lit > 20_000, "the viewport shows {lit} pixels of the knot");
    // A bad model: the error is shown, the params and the picture stay as they were.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.glb");
    std::fs::write(&bad, b"glTF not really").unwrap();
    let params = h.state().params.clone();
    h.state_mut().open_dropped(&bad);
    settle_model(&mut h);
    let status = h.state().window.status.clone().unwrap();
    assert!(
        status.error && status.text.contains("model not loaded, scene kept") && status.text.contains("bad.glb"),
        "{}",
        status.text
    );
    assert_eq!(h.state().params, params);
    let kept = h.render().unwrap();
    let changed = after.pixels().zip(kept.pixels()).filter(|(a, b)| a != b).count();
    // Only the status line changed.
    assert!(changed < 20_000, "{changed} pixels changed");
    // A model past the node limit: the worker's answer is the loader's error, the scene stays.
    let hostile = shared_tree(dir.path());
    h.state_mut().open_dropped(&hostile);
    settle_model(&mut h);
    let status = h.state().window.status.clone().unwrap();
    assert!(status.error && status.text.contains("scene kept") && status.text.contains(LIMIT), "{}", status.text);
    assert_eq!(h.state().params, params);
}

/// What a refused node tree's message says.
const LIMIT: &str = "doubled.gltf: its node tree instances more than 1000000 nodes (limit 1000000)";

/// A 2 KB glTF (and its 36-byte `.bin`) whose 40 levels of nodes each list the next twice:
/// 2⁴⁰ instances of one triangle.
fn shared_tree(dir: &Path) -> std::path::PathBuf {
    let bin: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|x| x.to_le_bytes()).collect();
    std::fs::write(dir.join("doubled.bin"), bin).unwrap();
    let mut nodes: Vec<String> = (1..=40).map(|i| format!(r#"{{"children":[{i},{i}]}}"#)).collect();
    nodes.push(r#"{"mesh":0}"#.into());
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],"buffers":[{{"byteLength":36,"uri":"doubled.bin"}}],
"bufferViews":[{{"buffer":0,"byteLength":36}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}]}}"#,
        nodes.join(",")
    );
    let path = dir.join("doubled.gltf");
    std::fs::write(&path, json).unwrap();
    assert!(std::fs::metadata(&path).unwrap().len() < 2048);
    path
}

fn shadelab(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(args)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run shadelab")
}

#[test]
fn model_sets_the_object_of_render_and_inspect() {
    let dir = tempfile::tempdir().unwrap();
    let knot = knot_file();
    let knot = knot.to_str().unwrap();
    let out = dir.path().join("knot.png");
    let run = shadelab(&[
        "render",
        "--preset",
        "cel-5",
        "--model",
        knot,
        "--size",
        "160x120",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let embedded = shadelab::export::load_params_file(&out).unwrap();
    assert_eq!(embedded.scene.object, Object::Model(knot.into()));
    assert_eq!(embedded.cel, presets::load("cel-5").unwrap().cel);
    let run = shadelab(&["inspect", "--model", knot, "--size", "160x120", "--pixel", "46,60", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).expect("json");
    assert_eq!(json["surface"], "model", "{json}");
    let bad = dir.path().join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\n").unwrap();
    let run = shadelab(&["render", "--model", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && err.contains("bad.obj has no triangles"), "{err}");
}

#[test]
fn render_refuses_a_model_whose_shared_nodes_pass_the_limit_quickly_and_small() {
    let dir = tempfile::tempdir().unwrap();
    let model = shared_tree(dir.path());
    let out = dir.path().join("out.png");
    // In 1 GiB of address space: the walk that ran past 60 s grew by 1 GB every 5 s.
    let start = std::time::Instant::now();
    let run = std::process::Command::new("sh")
        .args(["-c", r#"ulimit -v 1048576 && exec "$0" "$@""#, env!("CARGO_BIN_EXE_shadelab"), "render", "--model"])
        .arg(&model)
        .arg("--out")
        .arg(&out)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run shadelab");
    let took = start.elapsed();
    let err = String::from_utf8_lossy(&run.stderr);
    println!("refused in {took:?}: {err}");
    assert!(!run.status.success() && err.contains(LIMIT), "{:?}: {err}", run.status);
    assert!(!out.exists());
    // A process start, then milliseconds; generous for a loaded machine.
    assert!(took < std::time::Duration::from_secs(10), "{took:?}");
}
