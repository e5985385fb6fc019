//! Specialised pipelines: a disabled term is not in the compiled shader, and specialised,
//! general and quality variants all draw what they should.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use std::collections::{BTreeSet, HashSet};

use naga::{Block, Expression, Function, Handle, Literal, Module, Statement};
use shadelab::gpu::{Features, PipelineMode, render_shader_source};
use shadelab::scene::{AttenuationMode, Filtering, Lighting, Quality, SpecularModel, TextureSource};
use shadelab::{Params, presets};

/// The lecture terms that a specialised shader must not reach when they are off, and the
/// texture sample.
const TERMS: &[&str] =
    &["rim_lighting", "cel_shading", "attenuation", "lambert_diffuse", "phong_specular", "blinn_phong_specular"];

/// What the entry points can reach once override constants are substituted: `if` on a
/// constant takes one branch only, and nothing after a `return` runs.
struct Reach<'m> {
    module: &'m Module,
    calls: BTreeSet<String>,
    samples_texture: bool,
    /// The textures the reachable samples read, by their WGSL names.
    images: BTreeSet<String>,
    seen: HashSet<Handle<Function>>,
}

impl<'m> Reach<'m> {
    fn constant_bool(&self, f: &Function, e: Handle<Expression>) -> Option<bool> {
        match &f.expressions[e] {
            Expression::Literal(Literal::Bool(b)) => Some(*b),
            Expression::Constant(c) => match &self.module.global_expressions[self.module.constants[*c].init] {
                Expression::Literal(Literal::Bool(b)) => Some(*b),
                _ => None,
            },
            _ => None,
        }
    }

    fn block(&mut self, f: &Function, block: &Block) {
        for stmt in block.iter() {
            match stmt {
                Statement::Emit(range) => {
                    for e in range.clone() {
                        if let Expression::ImageSample { image, .. } = f.expressions[e] {
                            self.samples_texture = true;
                            if let Expression::GlobalVariable(g) = f.expressions[image] {
                                self.images.extend(self.module.global_variables[g].name.clone());
                            }
                        }
                    }
                }
                Statement::If { condition, accept, reject } => match self.constant_bool(f, *condition) {
                    Some(true) => self.block(f, accept),
                    Some(false) => self.block(f, reject),
                    None => {
                        self.block(f, accept);
                        self.block(f, reject);
                    }
                },
                Statement::Block(b) => self.block(f, b),
                Statement::Loop { body, continuing, .. } => {
                    self.block(f, body);
                    self.block(f, continuing);
                }
                Statement::Switch { cases, .. } => {
                    for case in cases {
                        self.block(f, &case.body);
                    }
                }
                Statement::Call { function, .. } => self.function(*function),
                Statement::Return { .. } | Statement::Kill => return,
                _ => {}
            }
        }
    }

    fn function(&mut self, h: Handle<Function>) {
        let func = &self.module.functions[h];
        if let Some(name) = &func.name {
            self.calls.insert(name.clone());
        }
        if self.seen.insert(h) {
            self.block(func, &func.body);
        }
    }
}

/// Calls reachable from the entry points (the mesh's and the analytic sphere's) after
/// specialising for `params`.
fn reachable(params: &Params) -> (BTreeSet<String>, bool) {
    reachable_in(&render_shader_source(), params)
}

/// [`reachable`] in any composed source, given only the constants it declares (as the
/// renderer passes them to a user's edited shader).
fn reachable_in(source: &str, params: &Params) -> (BTreeSet<String>, bool) {
    let (calls, samples, _) = reach(source, params);
    (calls, samples)
}

/// [`reachable_in`] with the textures sampled.
fn reach(source: &str, params: &Params) -> (BTreeSet<String>, bool, BTreeSet<String>) {
    let module = naga::front::wgsl::parse_str(source).unwrap();
    let declared = shadelab::gpu::declared_overrides(&module);
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap();
    let mut constants = naga::back::PipelineConstants::default();
    for (name, value) in Features::of(params).constants(&params.quality) {
        if declared.contains(name) {
            constants.insert(name.to_owned(), value);
        }
    }
    let mut calls = BTreeSet::new();
    let mut samples = false;
    let mut images = BTreeSet::new();
    // The mesh's entry points and the analytic sphere's, which call the same terms.
    let entries = [
        (naga::ShaderStage::Vertex, "vs_main"),
        (naga::ShaderStage::Fragment, "fs_main"),
        (naga::ShaderStage::Vertex, "vs_sphere"),
        (naga::ShaderStage::Fragment, "fs_sphere"),
    ];
    for (stage, entry) in entries {
        if !shadelab::gpu::has_entry_point(&module, entry) {
            continue; // an edited shader without the analytic sphere
        }
        let (m, _) =
            naga::back::pipeline_constants::process_overrides(&module, &info, Some((stage, entry)), &constants)
                .expect("overrides");
        let ep = m.entry_points.iter().find(|e| e.name == entry).expect("entry point");
        let mut reach = Reach {
            module: &m,
            calls: BTreeSet::new(),
            samples_texture: false,
            images: BTreeSet::new(),
            seen: HashSet::new(),
        };
        reach.block(&ep.function, &ep.function.body);
        calls.extend(reach.calls);
        samples |= reach.samples_texture;
        images.extend(reach.images);
    }
    (calls, samples, images)
}

/// A scene without a specular map (or without a specular term) does not sample one: the
/// override `USE_SPECULAR_MAP` compiles it out. Shown to fail with the guard planted away.
#[test]
fn a_scene_without_a_specular_map_does_not_sample_one() {
    let source = render_shader_source();
    let images = |p: &Params| reach(&source, p).2;
    let with_map = presets::load("srgb-specular-map-srgb").unwrap();
    assert_eq!(images(&with_map), BTreeSet::from(["material_texture".into(), "specular_map".into()]));
    let without = presets::load("srgb-texture-on").unwrap();
    assert_eq!(without.specular_map.source, None);
    assert_eq!(images(&without), BTreeSet::from(["material_texture".to_owned()]));
    let mut no_specular = with_map.clone();
    no_specular.specular.model = SpecularModel::Off;
    assert!(!images(&no_specular).contains("specular_map"));
    // The planted bug: the override's guard gone, the map is sampled without a map.
    let guard = "    if USE_SPECULAR_MAP {\n        if flag(FLAG_SPECULAR_MAP) {";
    assert!(source.contains(guard));
    let planted = source.replacen(guard, "    if true {\n        if flag(FLAG_SPECULAR_MAP) {", 1);
    assert!(reach(&planted, &without).2.contains("specular_map"), "the walker misses a reachable sample");
}

#[test]
fn a_disabled_term_is_not_in_the_specialised_shader() {
    // Everything on: every term is reachable (the walker sees through the guards).
    let mut all = presets::load("gamma-on-quadratic").unwrap();
    all.rim.enabled = true;
    all.ambient = 0.1;
    let (calls, samples) = reachable(&all);
    for term in ["rim_lighting", "attenuation", "lambert_diffuse", "blinn_phong_specular"] {
        assert!(calls.contains(term), "{term} missing with everything on: {calls:?}");
    }
    assert!(!calls.contains("phong_specular"), "Phong reachable under Blinn-Phong: {calls:?}");
    assert!(samples, "texture not sampled with the texture on");
    // Then each term off on its own.
    type Off = fn(&mut Params);
    let cases: [(&str, Off); 4] = [
        ("rim_lighting", |p| p.rim.enabled = false),
        ("attenuation", |p| p.attenuation.mode = AttenuationMode::None),
        ("lambert_diffuse", |p| p.diffuse = false),
        ("blinn_phong_specular", |p| p.specular.model = SpecularModel::Off),
    ];
    for (term, off) in cases {
        let mut p = all.clone();
        off(&mut p);
        let (calls, _) = reachable(&p);
        assert!(!calls.contains(term), "{term} still reachable when off: {calls:?}");
    }
    // Cel replaces lighting: no lighting term at all; and no cel without cel.
    let (calls, samples) = reachable(&presets::load("cel-3").unwrap());
    for term in ["attenuation", "lambert_diffuse", "phong_specular", "blinn_phong_specular", "rim_lighting"] {
        assert!(!calls.contains(term), "{term} reachable under cel: {calls:?}");
    }
    assert!(calls.contains("cel_shading") && !samples);
    let (calls, samples) = reachable(&Params::default());
    assert!(!calls.contains("cel_shading") && !calls.contains("rim_lighting") && !samples, "{calls:?}");
    // Every term off.
    let mut none = Params::default();
    none.specular.model = SpecularModel::Off;
    none.diffuse = false;
    none.ambient = 0.0;
    let (calls, _) = reachable(&none);
    for term in TERMS {
        assert!(!calls.contains(*term), "{term} reachable with everything off: {calls:?}");
    }
}

#[test]
fn the_light_loop_runs_over_the_active_lights_only() {
    let p = presets::load("gamma-on-linear").unwrap();
    assert_eq!(Features::of(&p).lights, 4);
    assert_eq!(Features::of(&Params::default()).lights, 1);
    assert_eq!(Features::of(&presets::load("cel-3").unwrap()).lights, 0);
}

#[test]
fn general_and_specialised_shaders_draw_the_same_image() {
    let ctx = common::gpu();
    let mut specialised = common::renderer(ctx);
    let mut general = common::renderer(ctx);
    general.mode = PipelineMode::General;
    for name in presets::names() {
        let p = presets::load(name).unwrap();
        let a = specialised.render_image(&p, 160, 120).unwrap();
        let b = general.render_image(&p, 160, 120).unwrap();
        let stats = shadelab::compare::code_stats(&a, &b, None).expect("comparable images");
        assert!(stats.max_diff <= 1, "{name}: {stats}");
    }
}

#[test]
fn quality_variants_render_and_stay_close() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let mut p = presets::load("blinn-32").unwrap();
    p.texture.source = Some(TextureSource::Wood);
    let base = r.render_image(&p, 160, 120).unwrap();
    for quality in [
        Quality { msaa: 4, ..Quality::default() },
        Quality { lighting: Lighting::PerVertex, ..Quality::default() },
        Quality { filtering: Filtering::NoMips, ..Quality::default() },
        Quality { filtering: Filtering::Anisotropic, ..Quality::default() },
        Quality { fast_pow: true, ..Quality::default() },
    ] {
        let mut q = p.clone();
        q.quality = quality;
        if quality.lighting == Lighting::PerVertex {
            q.scene.floor_subdivisions = 64;
        }
        let img = r.render_image(&q, 160, 120).unwrap();
        let stats = shadelab::compare::code_stats(&img, &base, None).expect("comparable images");
        println!("{quality:?}: {stats}");
        // Each differs somewhere, but stays the same picture.
        assert!(stats.max_diff > 0, "{quality:?} changed nothing");
        assert!(stats.mean_diff < 8.0, "{quality:?}: {stats}");
    }
}

/// A user's render.wgsl that drops an override (FAST_POW made a constant): the overrides it
/// keeps still compile disabled terms out.
#[test]
fn an_edited_shader_still_compiles_out_disabled_terms() {
    let edited =
        render_shader_source().replacen("override FAST_POW: bool = false;", "const FAST_POW: bool = false;", 1);
    assert_ne!(edited, render_shader_source(), "the planted edit is there");
    let mut all = presets::load("gamma-on-quadratic").unwrap();
    all.rim.enabled = true;
    let (calls, _) = reachable_in(&edited, &all);
    assert!(calls.contains("rim_lighting") && calls.contains("lambert_diffuse"), "{calls:?}");
    let off = Params { diffuse: false, rim: shadelab::scene::Rim { enabled: false, ..all.rim.clone() }, ..all };
    let (calls, _) = reachable_in(&edited, &off);
    assert!(!calls.contains("rim_lighting") && !calls.contains("lambert_diffuse"), "{calls:?}");
}
