//! The control panels, in the lecture's order, each with its formula (current values filled
//! in) and tooltips in the lecture's words.

use std::path::PathBuf;

use egui::{RichText, Slider, Ui};

use super::ShadelabApp;
use super::file_field::{PathKind, path_field_ui};
use super::formulas::{
    attenuation_formula, cel_formula, gamma_formula, lighting_formula, rim_formula, specular_formula, texture_formula,
};
use super::lecture_ui::Mark;
use super::sweep_export::sweep_slider;
use crate::Params;
use crate::scene::{
    AttenuationMode, BANDS_RANGE, Decode, Encode, GAMMA_RANGE, Light, MAX_LIGHTS, Object, RANGE_TABLE, RIM_POWER_RANGE,
    SHININESS_RANGE, SpecularModel, TargetFormat, TextureFormat, TextureSource,
};

fn formula(ui: &mut Ui, text: String) {
    ui.label(RichText::new(text).monospace().color(ui.visuals().strong_text_color()));
}

fn color_edit(ui: &mut Ui, label: &str, c: &mut [f64; 3], tip: &str) -> egui::Response {
    ui.horizontal(|ui| {
        let mut f = c.map(|x| x.clamp(0.0, 1.0) as f32);
        if egui::color_picker::color_edit_button_rgb(ui, &mut f).on_hover_text(tip).changed() {
            *c = f.map(f64::from);
        }
        ui.label(label).on_hover_text(tip);
    })
    .response
}

/// All panels, in the lecture's order.
pub fn controls_ui(app: &mut ShadelabApp, ui: &mut Ui) {
    // While comparing, a section whose values differ from another view's is marked.
    // An open lecture comes first; the section to open one, last.
    let lecture = app.lecture.is_some();
    if lecture {
        super::lecture_ui::lecture_section(app, ui);
    }
    super::lecture_ui::begin_marks(&app.lecture_highlight(), ui);
    let mark = super::multiview_ui::mark_ui;
    mark(app, ui, "Specular");
    specular_ui(&mut app.params, ui);
    mark(app, ui, "Rim");
    rim_ui(&mut app.params, ui);
    mark(app, ui, "Cel");
    cel_ui(&mut app.params, ui);
    mark(app, ui, "Gamma");
    gamma_ui(&mut app.params, ui);
    mark(app, ui, "Texture");
    texture_ui(app, ui);
    mark(app, ui, "Attenuation");
    attenuation_ui(&mut app.params, ui);
    mark(app, ui, "Lights");
    lights_ui(&mut app.params, ui);
    mark(app, ui, "Scene");
    scene_ui(app, ui);
    presets_ui(app, ui);
    super::multiview_ui::compare_ui(app, ui);
    if !lecture {
        super::lecture_ui::lecture_section(app, ui);
    }
}

fn specular_ui(p: &mut Params, ui: &mut Ui) {
    egui::CollapsingHeader::new("Specular: Phong vs Blinn-Phong").default_open(true).show(ui, |ui| {
        ui.horizontal(|ui| {
            let m = &mut p.specular.model;
            ui.selectable_value(m, SpecularModel::Off, "Off").on_hover_text("No specular term");
            ui.selectable_value(m, SpecularModel::Phong, "Phong").on_hover_text(
                "Specular between view and reflection direction; cut off where their angle passes 90° (key B)",
            );
            ui.selectable_value(m, SpecularModel::BlinnPhong, "Blinn-Phong").on_hover_text(
                "Blinn 1977: the halfway vector h = (l+v)/|l+v| against the normal; its angle never exceeds 90° (key B)",
            );
        }).mark(ui, "specular.model");
        let (lo, hi) = SHININESS_RANGE;
        sweep_slider(ui, &mut p.specular.phong_exponent, lo..=hi, "Phong exponent", "specular.phong_exponent", |s| s.logarithmic(true))
            .on_hover_text("Phong's shininess: low values give a large, rough highlight that is cut off at the edges")
            .mark(ui, "specular.phong_exponent");
        sweep_slider(ui, &mut p.specular.blinn_exponent, lo..=hi, "Blinn-Phong exponent", "specular.blinn_exponent", |s| s.logarithmic(true))
            .on_hover_text("Blinn-Phong's shininess: about 2-4× the Phong exponent gives a similar highlight")
            .mark(ui, "specular.blinn_exponent");
        sweep_slider(ui, &mut p.specular.strength, 0.0..=4.0, "Specular strength", "specular.strength", |s| s)
            .on_hover_text("Scales the specular term (0.3 in the lecture's floor, 0.5 in the default scene)")
            .mark(ui, "specular.strength");
        ui.checkbox(&mut p.specular.tinted, "Specular × material colour")
            .on_hover_text("Multiply the highlight by the texture/base colour, as the gamma-correction sample does")
            .mark(ui, "specular.tinted");
        sweep_slider(ui, &mut p.ambient, 0.0..=1.0, "Ambient", "ambient", |s| s)
            .on_hover_text("Ambient strength: light that reaches every surface").mark(ui, "ambient");
        ui.checkbox(&mut p.diffuse, "Diffuse max(n·l, 0)")
            .on_hover_text("Lambert: above 90° between normal and light the light is below the surface, so 0")
            .mark(ui, "diffuse");
        formula(ui, specular_formula(p));
        formula(ui, lighting_formula(p));
    });
}

fn rim_ui(p: &mut Params, ui: &mut Ui) {
    egui::CollapsingHeader::new("Rim lighting").default_open(true).show(ui, |ui| {
        ui.checkbox(&mut p.rim.enabled, "Rim on").on_hover_text(
            "Simulates a light behind the object: a bright rim where the view direction is perpendicular to the normal",
        ).mark(ui, "rim.enabled");
        color_edit(ui, "C_rim", &mut p.rim.color, "Colour of the rim light, e.g. white (1, 1, 1)")
            .mark(ui, "rim.color");
        let (lo, hi) = RIM_POWER_RANGE;
        sweep_slider(ui, &mut p.rim.power, lo..=hi, "Rim power", "rim.power", |s| s)
            .on_hover_text("r: higher powers keep the rim closer to the contour")
            .mark(ui, "rim.power");
        sweep_slider(ui, &mut p.rim.strength, 0.0..=4.0, "Rim strength", "rim.strength", |s| s)
            .on_hover_text("Scales the rim term, which is added to the lit colour")
            .mark(ui, "rim.strength");
        formula(ui, rim_formula(p));
    });
}

fn cel_ui(p: &mut Params, ui: &mut Ui) {
    egui::CollapsingHeader::new("Cel / toon shading").default_open(true).show(ui, |ui| {
        ui.checkbox(&mut p.cel.enabled, "Cel on")
            .on_hover_text("Non-photorealistic: shading quantised into a few constant colours; replaces the lit colour")
            .mark(ui, "cel.enabled");
        let (lo, hi) = BANDS_RANGE;
        sweep_slider(ui, &mut p.cel.bands, lo..=hi, "Bands", "cel.bands", |s| s)
            .on_hover_text("num, the number of colours used: the higher num, the more shading (lecture: 3, 5, 20)")
            .mark(ui, "cel.bands");
        color_edit(ui, "C_cel", &mut p.cel.color, "Colour of the cel shading, e.g. white (1, 1, 1)")
            .mark(ui, "cel.color");
        formula(ui, cel_formula(p));
    });
}

fn gamma_ui(p: &mut Params, ui: &mut Ui) {
    egui::CollapsingHeader::new("Gamma correction").default_open(true).show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.label("Shader encode");
            let e = &mut p.output.encode;
            ui.selectable_value(e, Encode::None, "none")
                .on_hover_text("Linear values straight to the monitor, which darkens them (γ ≈ 2.2)");
            ui.selectable_value(e, Encode::Pow, "pow(1/γ)")
                .on_hover_text("The lecture's manual correction: FragColor.rgb = pow(FragColor.rgb, vec3(1.0/gamma))");
            ui.selectable_value(e, Encode::Srgb, "exact sRGB")
                .on_hover_text("The exact sRGB curve (linear toe, then 1.055·L^(1/2.4) − 0.055)");
        })
        .mark(ui, "output.encode");
        ui.horizontal(|ui| {
            ui.label("Target");
            let t = &mut p.output.target;
            ui.selectable_value(t, TargetFormat::Unorm, "Unorm")
                .on_hover_text("The framebuffer stores what the shader writes");
            ui.selectable_value(t, TargetFormat::Srgb, "sRGB").on_hover_text(
                "GL_FRAMEBUFFER_SRGB: the hardware encodes on write; with a shader encode too, gamma is applied twice",
            );
        })
        .mark(ui, "output.target");
        let (lo, hi) = GAMMA_RANGE;
        sweep_slider(ui, &mut p.output.gamma, lo..=hi, "γ (output)", "output.gamma", |s| s)
            .on_hover_text("The monitor's gamma: 2.2 estimates most displays")
            .mark(ui, "output.gamma");
        formula(ui, gamma_formula(p));
    });
}

fn texture_ui(app: &mut ShadelabApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("sRGB textures").default_open(true).show(ui, |ui| {
        let p = &mut app.params;
        {
            let label = source_label(&p.texture.source, "none (base colour)");
            egui::ComboBox::from_label("Texture")
                .selected_text(label)
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut p.texture.source, None, "none (base colour)")
                        .on_hover_text("Use the linear base colour");
                    ui.selectable_value(&mut p.texture.source, Some(TextureSource::Wood), "wood")
                        .on_hover_text("The project's floor texture, painted in sRGB like any diffuse texture");
                })
                .mark(ui, "texture.source");
        }
        ui.horizontal(|ui| {
            ui.label("Format");
            let f = &mut p.texture.format;
            ui.selectable_value(f, TextureFormat::Unorm, "RGB")
                .on_hover_text("GL_RGB: colours read as they are stored (an sRGB texture is then never decoded)");
            ui.selectable_value(f, TextureFormat::Srgb, "sRGB")
                .on_hover_text("GL_SRGB: corrected to linear space in hardware as soon as it is sampled");
        })
        .mark(ui, "texture.format");
        ui.horizontal(|ui| {
            ui.label("Shader decode");
            let d = &mut p.texture.decode;
            ui.selectable_value(d, Decode::None, "none").on_hover_text("No shader decode");
            ui.selectable_value(d, Decode::Pow, "pow(γ)")
                .on_hover_text("diffuseColor = pow(texture(diffuse, texCoords).rgb, vec3(gamma)): after filtering");
        })
        .mark(ui, "texture.decode");
        let (lo, hi) = GAMMA_RANGE;
        sweep_slider(ui, &mut p.texture.gamma, lo..=hi, "γ (texture)", "texture.gamma", |s| s)
            .on_hover_text("γ of the shader decode pow(c, γ)")
            .mark(ui, "texture.gamma");
        formula(ui, texture_formula(p));
        ui.horizontal(|ui| {
            let chosen = path_field_ui(ui, "texture", &mut app.files.texture_field, PathKind::Texture);
            if ui.button("Load texture").on_hover_text("Or drop a PNG/JPEG on the window").clicked() | chosen.is_some()
            {
                let path = PathBuf::from(app.files.texture_field.trim());
                app.load_texture_file(&path);
            }
        });
        specular_map_ui(&mut app.params.specular_map, ui);
    });
}

fn source_label(source: &Option<TextureSource>, none: &str) -> String {
    match source {
        None => none.to_owned(),
        Some(TextureSource::Wood) => "wood".to_owned(),
        Some(TextureSource::WoodSpecular) => "wood specular".to_owned(),
        Some(TextureSource::Solid(c)) => format!("solid {c:?}"),
        Some(TextureSource::File(f)) => f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
    }
}

/// The specular map row: none / the built-in / a file, and its own format toggle, so that
/// the lecture's mistake (a data map stored as sRGB) can be made and seen.
fn specular_map_ui(m: &mut crate::scene::SpecularMap, ui: &mut Ui) {
    let label = source_label(&m.source, "none");
    egui::ComboBox::from_label("Specular map").selected_text(label).show_ui(ui, |ui| {
        ui.selectable_value(&mut m.source, None, "none").on_hover_text("The specular term is not scaled");
        ui.selectable_value(&mut m.source, Some(TextureSource::WoodSpecular), "wood specular")
            .on_hover_text("spec · map(uv).r: shiny planks, matte gaps (made by the project's own code)");
    });
    // Wrapped: the two long labels must not widen the side panel.
    ui.horizontal_wrapped(|ui| {
        ui.label("Map format");
        let f = &mut m.format;
        ui.selectable_value(f, TextureFormat::Unorm, "linear (right)")
            .on_hover_text("A specular map is data, not colour: its values are read as stored");
        ui.selectable_value(f, TextureFormat::Srgb, "sRGB (wrong for data)").on_hover_text(
            "The hardware decodes the values as if they were sRGB colours: 0.5 reads as 0.21, highlights darken",
        );
    });
    // The field's text and the last load error live in egui's memory (no app state needed).
    let (id, error_id) =
        (egui::Id::unique("shadelab specular map path"), egui::Id::unique("shadelab specular map error"));
    let mut field: String = ui.data_mut(|d| d.get_temp(id)).unwrap_or_default();
    let mut error: String = ui.data_mut(|d| d.get_temp(error_id)).unwrap_or_default();
    ui.horizontal(|ui| {
        let chosen = path_field_ui(ui, "specular map", &mut field, PathKind::SpecularMap);
        if ui.button("Load map").clicked() | chosen.is_some() {
            let path = PathBuf::from(field.trim());
            // Decoded now, as a texture is: a file that is no image must not become the map
            // (the renderer would then fail every frame; the soak test found it via the dialog).
            match crate::texture::load_file(&path) {
                Ok(_) => {
                    super::recent::with_recent(ui.ctx(), |r| r.push(PathKind::SpecularMap, &path));
                    (m.source, error) = (Some(TextureSource::File(path)), String::new());
                }
                Err(e) => error = e.to_string(),
            }
        }
    });
    if !error.is_empty() {
        ui.colored_label(ui.visuals().error_fg_color, &error);
    }
    ui.data_mut(|d| {
        d.insert_temp(id, field);
        d.insert_temp(error_id, error);
    });
}

fn attenuation_ui(p: &mut Params, ui: &mut Ui) {
    egui::CollapsingHeader::new("Attenuation").default_open(true).show(ui, |ui| {
        ui.horizontal(|ui| {
            let m = &mut p.attenuation.mode;
            ui.selectable_value(m, AttenuationMode::None, "none")
                .on_hover_text("Light does not fall off with distance");
            ui.selectable_value(m, AttenuationMode::Linear, "1/d")
                .on_hover_text("Looks right without gamma correction, because the monitor makes it (1/d)^2.2 (key L)");
            ui.selectable_value(m, AttenuationMode::Quadratic, "1/d²").on_hover_text(
                "Physically right; too strong without gamma correction: (1/d²)^2.2 on the monitor (key L)",
            );
            ui.selectable_value(m, AttenuationMode::ConstantLinearQuadratic, "Kc-Kl-Kq")
                .on_hover_text("The more advanced function of the lighting lecture: more control");
        })
        .mark(ui, "attenuation.mode");
        let a = &mut p.attenuation;
        sweep_slider(ui, &mut a.kc, 0.0..=4.0, "Kc", "attenuation.kc", |s| s)
            .on_hover_text(
                "Constant term: keeps the denominator at least 1 so the light never gets brighter than its colour",
            )
            .mark(ui, "attenuation.kc");
        sweep_slider(ui, &mut a.kl, 0.0..=2.0, "Kl", "attenuation.kl", |s| s.logarithmic(true).smallest_positive(1e-4))
            .on_hover_text("Linear term: reduces the intensity linearly with distance")
            .mark(ui, "attenuation.kl");
        sweep_slider(ui, &mut a.kq, 0.0..=4.0, "Kq", "attenuation.kq", |s| s.logarithmic(true).smallest_positive(1e-6))
            .on_hover_text("Quadratic term: takes over at larger distances, as physical light does")
            .mark(ui, "attenuation.kq");
        egui::ComboBox::from_label("Range table").selected_text("choose a range").show_ui(ui, |ui| {
            for [range, kc, kl, kq] in RANGE_TABLE {
                if ui.selectable_label(false, format!("{range:>5}: Kc {kc}, Kl {kl}, Kq {kq}")).clicked() {
                    (a.kc, a.kl, a.kq) = (kc, kl, kq);
                    a.mode = AttenuationMode::ConstantLinearQuadratic;
                }
            }
        });
        formula(ui, attenuation_formula(p));
    });
}

fn lights_ui(p: &mut Params, ui: &mut Ui) {
    egui::CollapsingHeader::new("Lights")
        .default_open(false)
        .show(ui, |ui| {
            let mut count = p.lights.len();
            ui.add(Slider::new(&mut count, 1..=MAX_LIGHTS).text("Light count"))
                .on_hover_text("Point lights (1 to 8); the gamma figure uses four grey ones")
                .mark(ui, "lights");
            while p.lights.len() < count {
                let i = p.lights.len() as f64;
                p.lights.push(Light { position: [2.0 - i, 2.0, 2.0], ..Light::default() });
            }
            p.lights.truncate(count.max(1));
            for (i, light) in p.lights.iter_mut().enumerate() {
                egui::CollapsingHeader::new(format!("Light {}", i + 1)).default_open(i == 0).show(ui, |ui| {
                    ui.horizontal(|ui| {
                        ui.label("position").on_hover_text("World position of the point light (x, y, z)");
                        for v in &mut light.position {
                            ui.add(egui::DragValue::new(v).speed(0.05).range(-100.0..=100.0))
                                .on_hover_text("Drag to move the light");
                        }
                    });
                    color_edit(ui, "colour", &mut light.color, "The light's colour (multiplies every term)")
                        .mark(ui, &format!("lights.{i}.color"));
                    sweep_slider(
                        ui,
                        &mut light.ambient,
                        0.0..=4.0,
                        &format!("Light {} ambient", i + 1),
                        &format!("lights.{i}.ambient"),
                        |s| s,
                    )
                    .on_hover_text("I_a: this light's ambient intensity (0.2 in LearnOpenGL's point light)")
                    .mark(ui, &format!("lights.{i}.ambient"));
                    sweep_slider(
                        ui,
                        &mut light.diffuse,
                        0.0..=4.0,
                        &format!("Light {} diffuse", i + 1),
                        &format!("lights.{i}.diffuse"),
                        |s| s,
                    )
                    .on_hover_text("I_d: this light's diffuse intensity (0.5 in LearnOpenGL's point light)")
                    .mark(ui, &format!("lights.{i}.diffuse"));
                    sweep_slider(
                        ui,
                        &mut light.specular,
                        0.0..=4.0,
                        &format!("Light {} specular", i + 1),
                        &format!("lights.{i}.specular"),
                        |s| s,
                    )
                    .on_hover_text("I_s: this light's specular intensity (1.0 in LearnOpenGL's point light)")
                    .mark(ui, &format!("lights.{i}.specular"));
                });
            }
        })
        .header_response
        .mark(ui, "lights");
}

fn scene_ui(app: &mut ShadelabApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("Scene").default_open(false).show(ui, |ui| {
        let p = &mut app.params;
        ui.horizontal(|ui| {
            let o = &mut p.scene.object;
            ui.selectable_value(o, Object::Sphere, "sphere")
                .on_hover_text("Unit sphere at the origin (the default scene)");
            ui.selectable_value(o, Object::Floor, "floor")
                .on_hover_text("LearnOpenGL's floor: a plane at y = −0.5, texture repeated 10×");
            ui.selectable_value(o, Object::Spheres, "row of spheres")
                .on_hover_text("Three spheres: rim and cel shading follow every contour");
            ui.selectable_value(o, Object::TorusKnot, "torus knot")
                .on_hover_text("The shipped (2,3) torus knot: contours inside the silhouette too");
        });
        if let Object::Model(path) = &p.scene.object {
            ui.label(format!("model: {}", path.display()));
        }
        super::model_load_ui::model_field_ui(app, ui);
        let p = &mut app.params;
        ui.add(Slider::new(&mut p.scene.sphere_segments, 4..=512).logarithmic(true).text("Sphere segments"))
            .on_hover_text("UV sphere tessellation: fewer segments show facets at the silhouette");
        ui.add(Slider::new(&mut p.scene.floor_subdivisions, 1..=256).logarithmic(true).text("Floor subdivisions"))
            .on_hover_text("Quads per side of the floor: matters for per-vertex (Gouraud) lighting");
        ui.horizontal(|ui| {
            let q = &mut p.quality;
            ui.selectable_value(&mut q.lighting, crate::scene::Lighting::PerFragment, "per fragment")
                .on_hover_text("Phong shading: the lecture's shaders light every fragment");
            ui.selectable_value(&mut q.lighting, crate::scene::Lighting::PerVertex, "per vertex")
                .on_hover_text("Gouraud shading: light at the vertices, interpolated (highlights smear)");
            ui.selectable_value(&mut q.msaa, 1, "MSAA 1").on_hover_text("One sample per pixel");
            ui.selectable_value(&mut q.msaa, 4, "MSAA 4").on_hover_text("Four samples per pixel: smoother silhouettes");
        });
        ui.horizontal(|ui| {
            use crate::scene::SphereDraw;
            let s = &mut p.quality.sphere;
            ui.selectable_value(s, SphereDraw::Analytic, "analytic sphere")
                .on_hover_text("Ray-cast per fragment: exact silhouette, normals and depth (per vertex uses the mesh)");
            ui.selectable_value(s, SphereDraw::Mesh, "sphere mesh")
                .on_hover_text("The UV sphere of 'Sphere segments': per vertex against per fragment on one mesh");
        });
        color_edit(ui, "base colour (linear)", &mut p.base_color, "The material colour where there is no texture")
            .mark(ui, "base_color");
        let c = &mut p.camera;
        sweep_slider(ui, &mut c.distance, 0.05..=50.0, "Camera distance", "camera.distance", |s| s.logarithmic(true))
            .on_hover_text("Distance from the orbit target (mouse wheel)")
            .mark(ui, "camera.distance");
        sweep_slider(ui, &mut c.yaw, -180.0..=180.0, "Yaw °", "camera.yaw", |s| s)
            .on_hover_text("Orbit around the vertical axis (left-drag)")
            .mark(ui, "camera.yaw");
        sweep_slider(ui, &mut c.pitch, -89.0..=89.0, "Pitch °", "camera.pitch", |s| s)
            .on_hover_text("Orbit up and down (left-drag)")
            .mark(ui, "camera.pitch");
        sweep_slider(ui, &mut c.fov_y, 10.0..=120.0, "Vertical FOV °", "camera.fov_y", |s| s)
            .on_hover_text("Field of view; the lecture uses 45°")
            .mark(ui, "camera.fov_y");
        if ui.button("Reset camera").on_hover_text("Also: double-click the viewport").clicked() {
            let preset = app.preset.as_deref().and_then(|n| crate::presets::load(n).ok());
            app.params.camera = preset.map(|p| p.camera).unwrap_or_default();
        }
    });
}

fn presets_ui(app: &mut ShadelabApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("Presets").default_open(true).show(ui, |ui| {
        if let Some(name) = &app.preset {
            ui.label(crate::presets::description(name));
        }
        ui.horizontal_wrapped(|ui| {
            for name in crate::presets::names() {
                if ui.small_button(name).on_hover_text(crate::presets::description(name)).clicked() {
                    app.apply_preset(name);
                }
            }
        });
        ui.horizontal(|ui| {
            let chosen = path_field_ui(ui, "params", &mut app.files.file_field, PathKind::Params);
            if ui.button("Load").on_hover_text("Or drop the file on the window").clicked() | chosen.is_some() {
                let path = PathBuf::from(app.files.file_field.trim());
                app.load_params_file(&path);
            }
        });
        ui.horizontal(|ui| {
            let chosen = path_field_ui(ui, "save params", &mut app.files.save_field, PathKind::SaveParams);
            if ui
                .button("Save as")
                .on_hover_text("Write the current settings as a params file (never overwrites)")
                .clicked()
                | chosen.is_some()
            {
                let path = PathBuf::from(app.files.save_field.trim());
                if app.files.save_field.trim().is_empty() {
                    app.window.status = Some(super::Status { text: "type a file name to save to".into(), error: true });
                } else {
                    app.save_params_file(&path);
                }
            }
        });
    });
}
