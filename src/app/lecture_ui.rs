//! The lecture's panel section (open a lecture, the step's text in Markdown, previous / next,
//! back to this step, the step list), its presentation overlay and the marked plot.

use egui::text::{LayoutJob, TextFormat};
use egui::{Color32, FontId, Rect, RichText, Ui};

use super::ShadelabApp;
use super::lecture::OverlayShown;
use crate::lecture::text::{Kind, plain};

/// The overlay's text and panel: white on 85 % black, so that even over a white viewport the
/// contrast is [`overlay_contrast`] (≈ 14:1, WCAG asks ≥ 7:1 for AAA).
pub const OVERLAY_TEXT: Color32 = Color32::WHITE;
pub const OVERLAY_PANEL_ALPHA: u8 = 217;
/// The overlay's body text height as a share of the window's height (at least 3 %, legible from the back of a lecture hall).
pub const OVERLAY_BODY: f32 = 0.034;
/// The least body text size a long step text shrinks to before it continues on a second page
/// (above the 3 % that reads from the back of a hall).
pub const OVERLAY_LEAST_BODY: f32 = 0.031;
/// The overlay band's bottom at most, as a share of the viewport's height: the centre stays free.
pub const OVERLAY_MAX_HEIGHT: f32 = 0.36;
/// The colour of marked controls and of the step's plot.
pub const MARK: Color32 = Color32::from_rgb(245, 190, 40);

/// WCAG 2 relative luminance of an sRGB colour.
fn luminance(c: Color32) -> f64 {
    let lin = |v: u8| crate::shading::srgb_to_linear(f64::from(v) / 255.0);
    0.2126 * lin(c.r()) + 0.7152 * lin(c.g()) + 0.0722 * lin(c.b())
}

/// The overlay's worst contrast: its text against its panel over a white viewport (over a
/// darker one the panel is darker and the contrast higher).
pub fn overlay_contrast() -> f64 {
    let a = f64::from(OVERLAY_PANEL_ALPHA) / 255.0;
    let panel = ((1.0 - a) * 255.0).round() as u8;
    let (text, back) = (luminance(OVERLAY_TEXT), luminance(Color32::from_gray(panel)));
    (text.max(back) + 0.05) / (text.min(back) + 0.05)
}

enum Action {
    Open(String),
    Close,
    Go(usize),
    Back,
}

/// The "Lecture" section at the top of the controls.
pub fn lecture_section(app: &mut ShadelabApp, ui: &mut Ui) {
    let mut action = None;
    egui::CollapsingHeader::new("Lecture").default_open(true).show(ui, |ui| {
        open_row(app.lecture.is_some(), ui, &mut action);
        let Some(l) = &mut app.lecture else { return };
        let step = l.current().clone();
        ui.label(RichText::new(format!("Step {}: {}", l.counter(), step.title)).strong());
        if !step.section.is_empty() {
            ui.label(RichText::new(&step.section).weak());
        }
        ui.horizontal(|ui| {
            let last = l.lecture.steps.len() - 1;
            if ui.add_enabled(l.step > 0, egui::Button::new("< previous")).on_hover_text("PageUp, Left, Up").clicked() {
                action = Some(Action::Go(l.step - 1));
            }
            if ui
                .add_enabled(l.step < last, egui::Button::new("next >"))
                .on_hover_text("PageDown, Right, Down")
                .clicked()
            {
                action = Some(Action::Go(l.step + 1));
            }
            let back = egui::Button::new("back to this step");
            if ui.add_enabled(l.free_play, back).on_hover_text("the step's own values again").clicked() {
                action = Some(Action::Back);
            }
        });
        egui::ScrollArea::vertical().id_salt("lecture text").max_height(280.0).show(ui, |ui| {
            markdown_ui(ui, &mut l.markdown, &step.text);
        });
        egui::CollapsingHeader::new(format!("Steps ({})", l.lecture.steps.len())).default_open(false).show(ui, |ui| {
            for (i, s) in l.lecture.steps.iter().enumerate() {
                if ui.selectable_label(i == l.step, format!("{:>2}  {}", i + 1, s.title)).clicked() {
                    action = Some(Action::Go(i));
                }
            }
        });
    });
    match action {
        Some(Action::Open(name)) => {
            app.open_lecture_named(&name);
            // A lecture file that opened (not a built-in name) becomes a recent one.
            if !crate::lecture::names().any(|n| n == name) && app.window.status.as_ref().is_some_and(|s| !s.error) {
                app.remember(super::file_field::PathKind::Lecture, std::path::Path::new(&name));
            }
        }
        Some(Action::Close) => {
            app.lecture = None;
            app.info("lecture closed");
        }
        Some(Action::Go(i)) => app.go_to_step(i),
        Some(Action::Back) => app.back_to_step(),
        None => {}
    }
}

/// The step's Markdown: prose through egui_commonmark, fenced code blocks as monospace
/// labels (egui_commonmark's copy button is an emoji glyph egui's default font lacks).
pub(super) fn markdown_ui(ui: &mut Ui, cache: &mut egui_commonmark::CommonMarkCache, text: &str) {
    for (k, chunk) in text.split("```").enumerate() {
        if k % 2 == 1 {
            // The fence's info string ("glsl") is on its first line.
            let code = chunk.split_once('\n').map_or(chunk, |(_, code)| code);
            ui.label(RichText::new(code.trim_end()).monospace());
        } else if !chunk.trim().is_empty() {
            egui_commonmark::CommonMarkViewer::new().show_with_id(
                egui::Id::unique(("lecture md", k)),
                ui,
                cache,
                chunk,
            );
        }
    }
}

fn open_row(open: bool, ui: &mut Ui, action: &mut Option<Action>) {
    ui.horizontal_wrapped(|ui| {
        for name in crate::lecture::names() {
            if ui.small_button(name).on_hover_text("the built-in lecture, from step 1").clicked() {
                *action = Some(Action::Open(name.to_owned()));
            }
        }
        if open && ui.small_button("close").clicked() {
            *action = Some(Action::Close);
        }
    });
    ui.horizontal(|ui| {
        let id = egui::Id::unique("shadelab lecture path");
        let mut path = ui.data(|d| d.get_temp::<String>(id)).unwrap_or_default();
        let chosen = super::file_field::path_field_ui(ui, "lecture", &mut path, super::file_field::PathKind::Lecture);
        if ui.button("Open lecture").on_hover_text("a lecture file (RON), from step 1").clicked() | chosen.is_some() {
            *action = Some(Action::Open(path.trim().to_owned()));
        }
        ui.data_mut(|d| d.insert_temp(id, path));
    });
}

fn highlight_id() -> egui::Id {
    egui::Id::unique("shadelab lecture highlight")
}

fn marked_id() -> egui::Id {
    egui::Id::unique("shadelab lecture marked")
}

/// The step's highlight list for this frame's controls; forgets the last frame's marks.
pub fn begin_marks(highlight: &[String], ui: &Ui) {
    ui.data_mut(|d| {
        d.insert_temp(highlight_id(), std::sync::Arc::new(highlight.to_vec()));
        d.insert_temp(marked_id(), std::sync::Arc::new(Vec::<String>::new()));
    });
}

/// Whether a highlighted params path names the control at `path`, a field inside it, or
/// the section around it ("lights.0.color" marks the Lights header too).
fn related(highlighted: &str, path: &str) -> bool {
    let inside = |a: &str, b: &str| a.strip_prefix(b).is_some_and(|rest| rest.starts_with('.'));
    highlighted == path || inside(highlighted, path) || inside(path, highlighted)
}

/// Marking a control by its params path: `ui.add(slider).mark(ui, "specular.phong_exponent")`.
pub trait Mark {
    /// Frames the control when the lecture step highlights `path` (or a field around or
    /// inside it).
    fn mark(self, ui: &Ui, path: &str);
}

impl Mark for egui::Response {
    fn mark(self, ui: &Ui, path: &str) {
        mark_rect(ui, self.rect, path);
    }
}

impl<R> Mark for egui::InnerResponse<R> {
    fn mark(self, ui: &Ui, path: &str) {
        mark_rect(ui, self.response.rect, path);
    }
}

fn mark_rect(ui: &Ui, rect: Rect, path: &str) {
    super::status_file::watch_widget(ui, rect, path);
    let list: Option<std::sync::Arc<Vec<String>>> = ui.data(|d| d.get_temp(highlight_id()));
    if !list.is_some_and(|l| l.iter().any(|h| related(h, path))) {
        return;
    }
    let (fill, stroke) = (MARK.gamma_multiply(0.12), egui::Stroke::new(2.0, MARK));
    ui.painter().rect(rect.expand(2.0), 3.0, fill, stroke, egui::StrokeKind::Outside);
    ui.data_mut(|d| {
        let marked = d.get_temp_mut_or_default::<std::sync::Arc<Vec<String>>>(marked_id());
        std::sync::Arc::make_mut(marked).push(path.to_owned());
    });
}

/// The params paths of the controls marked in the last frame (tests).
pub fn marked_controls(ctx: &egui::Context) -> Vec<String> {
    ctx.data(|d| d.get_temp::<std::sync::Arc<Vec<String>>>(marked_id())).map(|m| m.to_vec()).unwrap_or_default()
}

/// A frame around the step's plot in the plots panel.
pub fn mark_plot(ui: &Ui, kind: Option<super::plots::PlotKind>) {
    if let Some(rect) = kind.and_then(|k| super::plots::plot_frame(ui.ctx(), k)) {
        ui.painter().rect_stroke(rect.expand(3.0), 4.0, egui::Stroke::new(3.0, MARK), egui::StrokeKind::Outside);
    }
}

impl ShadelabApp {
    /// The plot to mark in the plots panel: the lecture step's.
    pub(super) fn lecture_plot(&self) -> Option<super::plots::PlotKind> {
        self.lecture.as_ref().and_then(|l| l.current().plot)
    }

    /// The highlight list of the step shown (empty without a lecture).
    pub fn lecture_highlight(&self) -> Vec<String> {
        self.lecture.as_ref().map(|l| l.current().highlight.clone()).unwrap_or_default()
    }

    /// Presentation mode with a lecture: the step's title and text large in a band along the
    /// viewport's top or bottom (the centre stays free), with "N / M". A long text shrinks to
    /// fit, down to [`OVERLAY_LEAST_BODY`], and past that continues on pages ("1/2"), whole rows
    /// each: never cut.
    pub(super) fn lecture_overlay(&mut self, ui: &Ui, rect: Rect) {
        let Some(l) = &self.lecture else { return };
        let step = l.current();
        let window = ui.ctx().content_rect().height();
        let (mut body, least) = ((window * OVERLAY_BODY).max(12.0), (window * OVERLAY_LEAST_BODY).max(12.0));
        let painter = ui.painter_at(rect);
        // Below the compare views' chips, if any.
        let top = |body: f32| if self.view_count() > 1 { body * 0.8 + 2.6 * body } else { body * 0.8 };
        let max_height = |body: f32| rect.height() * OVERLAY_MAX_HEIGHT - top(body) - 2.0 * body * 0.6;
        let mut galley = painter.layout_job(overlay_job(step, body, rect.width()));
        while galley.size().y > max_height(body) && body > least {
            body = (body * 0.96).max(least);
            galley = painter.layout_job(overlay_job(step, body, rect.width()));
        }
        let (margin, pad) = (body * 0.8, body * 0.6);
        let rows: Vec<(f32, f32)> = galley.rows.iter().map(|r| (r.rect().top(), r.rect().bottom())).collect();
        let pages = super::lecture_pages_ui::pages(&rows, max_height(body));
        let page = l.page.min(pages.len() - 1);
        let (from, to) = pages[page];
        let size = egui::vec2(galley.size().x, to - from) + egui::vec2(2.0 * pad, 2.0 * pad);
        // The top by default (the floor scenes' highlight is in the lower half); the bottom
        // when a probe of the step is in the upper half (the rim steps probe the top contour).
        let low = step.probes.iter().any(|p| p[1] < crate::lecture::PROBE_SIZE.1 / 2);
        let y = if low { rect.bottom() - margin - size.y } else { rect.top() + top(body) };
        let band =
            Rect::from_min_size(egui::pos2(rect.left() + margin, y), egui::vec2(rect.width() - 2.0 * margin, size.y));
        painter.rect_filled(band, 6.0, Color32::from_black_alpha(OVERLAY_PANEL_ALPHA));
        // This page's rows: the galley moved up by the pages before, clipped to the band.
        let text = band.shrink(pad);
        painter.with_clip_rect(text.intersect(rect)).galley(text.min - egui::vec2(0.0, from), galley, OVERLAY_TEXT);
        let corner = |pos: egui::Pos2, align: egui::Align2, text: String| {
            painter.text(pos, align, text, FontId::proportional(body), OVERLAY_TEXT);
        };
        corner(
            band.right_top() + egui::vec2(-pad, pad),
            egui::Align2::RIGHT_TOP,
            format!("{} / {}", l.step + 1, l.lecture.steps.len()),
        );
        if pages.len() > 1 {
            let mark = format!("{}/{}", page + 1, pages.len());
            corner(band.right_bottom() + egui::vec2(-pad, -pad), egui::Align2::RIGHT_BOTTOM, mark);
        }
        if let Some(l) = &mut self.lecture {
            l.page = page;
            l.overlay = Some(OverlayShown { band, body_size: body, page, pages: pages.len() });
        }
    }
}

/// The overlay's text at body size `body` in a viewport `width` wide: the title, then the
/// step's text as plain lines (code in monospace), wrapped beside the "N / M" counter.
fn overlay_job(step: &crate::lecture::Step, body: f32, width: f32) -> LayoutJob {
    let (margin, pad) = (body * 0.8, body * 0.6);
    let text_format = |size: f32, mono: bool| TextFormat {
        font_id: if mono { FontId::monospace(size) } else { FontId::proportional(size) },
        color: OVERLAY_TEXT,
        ..Default::default()
    };
    let mut job = LayoutJob::default();
    job.append(&step.title, 0.0, text_format(body * 1.25, false));
    for (line, kind) in plain(&step.text) {
        let line = if kind == Kind::Row { line.replace('\t', "   ") } else { line };
        job.append(&format!("\n{line}"), 0.0, text_format(body, kind == Kind::Code));
    }
    job.wrap.max_width = (width - 2.0 * margin - 2.0 * pad - 4.0 * body).max(40.0);
    job
}
