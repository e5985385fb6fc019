//! The viewport's long-lived GPU state: one target per view slot, the composite pipelines,
//! the frame timer, and the recording of every view that changed into egui's encoder.

use super::falsecolour::ViewTerm;
use super::flip::FlipState;
use super::pipelines::{CompositeBuilder, CompositePipelines, Pipelines};
use super::reference::ReferenceTexture;
use super::reload_clock::ReloadClock;
use super::types::{CompositeUniform, EXPORT_TILE, Job, ProbeResult, SharedReport, THUMBNAIL_SLOT, uniform_buffer};
use crate::RenderError;
use crate::gpu::{
    FLOAT_FORMAT, FrameTimer, InspectReadback, MorePipelines, NewShaders, PipelineMode, RenderTarget, Renderer,
    ShaderBuilder, TermOutput, View, ViewSlot, color_format,
};

/// One view's GPU state: its target, slot, what it last drew, its composite uniform and bind
/// group (made only when the target changes, never per frame).
pub(super) struct ViewState {
    slot: ViewSlot,
    pub(super) target: Option<RenderTarget>,
    /// The job it last drew.
    last: Option<Job>,
    last_specialised: bool,
    /// The last render's inspector probes on their way back: started after its submit.
    inspecting: Option<Inspecting>,
    pub(super) term: ViewTerm,
    pub(super) uniform: wgpu::Buffer,
    pub(super) bind_group: Option<wgpu::BindGroup>,
}

/// One render's probes: the readback, whether it was started, the target's size.
struct Inspecting {
    readback: InspectReadback,
    started: bool,
    size: [u32; 2],
}

/// Long-lived GPU state of the viewport, kept in egui_wgpu's callback resources.
pub struct PaintResources {
    renderer: Renderer,
    timer: FrameTimer,
    pub(super) views: Vec<ViewState>,
    pub(super) pipelines: Pipelines,
    /// The ꟻLIP map of views A and B, made after they settle.
    pub(super) flip: FlipState,
    /// egui's surface format (the composite pipelines are built for it).
    pub(super) surface_format: wgpu::TextureFormat,
    pub(super) report: SharedReport,
    /// "Error vs f64": view A's uploaded reference.
    pub(super) reference: Option<ReferenceTexture>,
    /// The newest live shader edit on its way to the screen.
    reload: ReloadClock,
    /// The view slots the last frame drew (a live edit compiles their pipelines first).
    drawn: Vec<usize>,
}

impl PaintResources {
    fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        surface_format: wgpu::TextureFormat,
        report: SharedReport,
    ) -> Result<Self, RenderError> {
        let mut renderer = Renderer::new(device, queue)?;
        // Never stall a frame on a shader compile: the general shader draws meanwhile.
        renderer.mode = PipelineMode::Async;
        let pipelines = Pipelines::new(device, queue, surface_format);
        let views = (0..=THUMBNAIL_SLOT)
            .map(|_| ViewState {
                slot: renderer.view_slot(),
                target: None,
                last: None,
                last_specialised: false,
                inspecting: None,
                term: ViewTerm::new(device),
                uniform: uniform_buffer(device, std::mem::size_of::<CompositeUniform>()),
                bind_group: None,
            })
            .collect();
        let timer = FrameTimer::new(device, queue);
        report.lock().unwrap_or_else(std::sync::PoisonError::into_inner).clock = timer.describe();
        let flip = FlipState::new(device);
        Ok(Self {
            renderer,
            timer,
            views,
            pipelines,
            flip,
            surface_format,
            report,
            reference: None,
            reload: ReloadClock::Idle,
            drawn: Vec::new(),
        })
    }

    /// Records every job whose view changed into egui's `encoder` (one encoder, no waits),
    /// and collects the time of earlier renders without waiting. The timer's pair spans the
    /// frame's views: the first pass writes the beginning, the last the end.
    pub(super) fn update_all(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        jobs: &[Job],
    ) {
        // Every encoder recorded in an earlier frame has been submitted by egui: its probes'
        // copies can start, and the poll in `begin_frame` may already finish them.
        for state in &mut self.views {
            if let Some(i) = state.inspecting.as_mut().filter(|i| !i.started) {
                i.readback.start();
                i.started = true;
            }
        }
        let timed = self.timer.begin_frame(device, queue);
        let reloaded = self.reload.begin_frame(device, queue);
        self.collect_probes();
        for v in &mut self.views {
            v.term.collect();
        }
        // A part squeezed to no pixels (a tiny window split in several) has nothing to render: a
        // zero-sized target is a wgpu validation error.
        let drawable = |j: &&Job| j.slot <= THUMBNAIL_SLOT && j.size[0] > 0 && j.size[1] > 0;
        self.drawn = jobs.iter().filter(drawable).map(|j| j.slot).collect();
        let todo: Vec<&Job> = jobs.iter().filter(drawable).filter(|j| self.needs_render(j)).collect();
        for job in &todo {
            self.ensure_target(device, job);
        }
        let mut results = Vec::with_capacity(todo.len());
        let writes = match &mut self.timer {
            FrameTimer::Gpu(t) if !todo.is_empty() => t.writes(),
            _ => None,
        };
        let timestamps = |k: usize| {
            // A pass in the middle writes neither (wgpu refuses a pair of `None`s).
            let (first, last) = (k == 0, k + 1 == todo.len());
            writes.as_ref().filter(|_| first || last).map(|w| wgpu::RenderPassTimestampWrites {
                query_set: w.query_set,
                beginning_of_pass_write_index: w.beginning_of_pass_write_index.filter(|_| first),
                end_of_pass_write_index: w.end_of_pass_write_index.filter(|_| last),
            })
        };
        for (k, job) in todo.iter().enumerate() {
            let state = &mut self.views[job.slot];
            let Some(target) = state.target.as_ref() else { continue };
            let view = View {
                timestamps: timestamps(k),
                inspect: &job.inspect,
                term: job.term,
                ..View::new(&job.params, target)
            };
            let result = self.renderer.encode_view(encoder, &view, &mut state.slot).map(|encoded| {
                if let Some(readback) = encoded.inspected {
                    state.inspecting = Some(Inspecting { readback, started: false, size: job.size });
                }
            });
            state.last_specialised = self.renderer.last_specialised;
            if result.is_ok() {
                state.last = Some((*job).clone());
                if job.term != TermOutput::Off {
                    state.term.record(device, encoder, target);
                }
            }
            results.push(result);
        }
        let all_ok = results.len() == todo.len() && results.iter().all(Result::is_ok);
        match &mut self.timer {
            // A failed encode may have left a timestamp unwritten: nothing to resolve.
            FrameTimer::Gpu(t) if !all_ok => t.cancel(),
            FrameTimer::Gpu(t) => t.record(encoder),
            FrameTimer::WorkDone(t) if !todo.is_empty() => t.record(),
            FrameTimer::WorkDone(_) => {}
        }
        if all_ok {
            self.reload.drawn();
        }
        self.report_state(timed, results);
        let mut report = self.report.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(ms) = reloaded {
            report.shader_reload.push(ms);
            report.shader_reloads += 1;
        }
        // Also the frame that timed it: one more frame writes its time to the status file.
        report.reload_pending = self.reload.pending() || reloaded.is_some();
        report.sizes = jobs.iter().map(|j| (j.slot, j.size)).collect();
    }

    /// Whether a job's target does not hold it yet (or its specialised shader just arrived:
    /// the same image is drawn again with it).
    fn needs_render(&mut self, job: &Job) -> bool {
        let state = &self.views[job.slot];
        let unchanged = state.last.as_ref() == Some(job);
        let missing = state.target.is_none();
        !unchanged || missing || self.upgrade_ready(job, self.views[job.slot].last_specialised)
    }

    /// Whether `job`, drawn with the general shader (`specialised` false), has its
    /// specialised one ready: it is drawn again with it.
    fn upgrade_ready(&mut self, job: &Job, specialised: bool) -> bool {
        let params = &job.params;
        let (format, samples) = match job.term {
            TermOutput::Off => (color_format(params.output.target), params.quality.msaa),
            _ => (FLOAT_FORMAT, 1),
        };
        !specialised && self.renderer.specialised_term_ready(params, format, samples, job.term)
    }

    /// Whether the first `n` views hold their final images (after this frame's renders): no
    /// specialised shader compiling, none ready that a view was not drawn with yet. A copy
    /// taken before would compare the general shader's image with the specialised one's.
    pub(super) fn views_final(&mut self, n: usize) -> bool {
        if self.renderer.compiling() {
            return false;
        }
        let drawn: Vec<(Job, bool)> =
            self.views.iter().take(n).filter_map(|v| v.last.clone().map(|j| (j, v.last_specialised))).collect();
        drawn.len() == n && !drawn.iter().any(|(job, specialised)| self.upgrade_ready(job, *specialised))
    }

    /// A target of the job's size, format and samples (a new one only when they change).
    fn ensure_target(&mut self, device: &wgpu::Device, job: &Job) {
        let (mut format, mut samples, size) =
            (color_format(job.params.output.target), job.params.quality.msaa, job.size);
        if job.term != TermOutput::Off {
            // False colour is a scalar per pixel: a float target, single-sampled.
            (format, samples) = (FLOAT_FORMAT, 1);
        }
        let fits = self.views[job.slot]
            .target
            .as_ref()
            .is_some_and(|t| [t.width, t.height] == size && t.format == format && t.samples == samples);
        if !fits {
            let target = RenderTarget::with_samples(device, size[0], size[1], format, samples);
            self.set_target(device, job.slot, target);
        }
    }

    /// The composite's bind groups follow the targets: made only when a target changes.
    fn set_target(&mut self, device: &wgpu::Device, slot: usize, target: RenderTarget) {
        let state = &mut self.views[slot];
        state.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab composite"),
            layout: &self.pipelines.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: state.uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&target.codes_view) },
            ],
        }));
        state.target = Some(target);
        state.term.group = None;
        if let Some(r) = self.reference.as_mut().filter(|_| slot == 0) {
            r.group = None;
        }
        if slot < 2 {
            self.pipelines.difference_group = None;
        }
    }

    /// Takes the probes that are back (never waits) into the report.
    fn collect_probes(&mut self) {
        let mut report = self.report.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        for (slot, state) in self.views.iter_mut().enumerate() {
            let Some(i) = state.inspecting.as_mut().filter(|i| i.started) else { continue };
            let Some(result) = i.readback.try_take() else { continue };
            match result {
                Ok(probes) => {
                    if let Some(p) = report.probes.get_mut(slot) {
                        *p = Some(ProbeResult { size: i.size, probes });
                    }
                }
                Err(e) => report.error = Some(crate::error::chain(&e)),
            }
            state.inspecting = None;
        }
        report.probes_pending = self.views.iter().any(|s| s.inspecting.is_some());
    }

    /// Tells the app what happened: renders (and their results), a time that came back, a
    /// shader still compiling.
    fn report_state(&self, timed: Option<f64>, rendered: Vec<Result<(), RenderError>>) {
        let mut report = self.report.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        report.compiling = self.renderer.compiling();
        report.timing_pending = self.timer.pending();
        report.term_pending = self.views.iter().any(|v| v.term.pending());
        report.term_max = self.term_max();
        if let Some(ms) = timed {
            report.last_render_ms = Some(ms);
        }
        for result in rendered {
            report.renders += 1;
            match result {
                Ok(()) => {
                    report.specialised = self.views.iter().filter(|v| v.last.is_some()).all(|v| v.last_specialised);
                    report.error = None;
                }
                Err(e) => report.error = Some(crate::error::chain(&e)),
            }
        }
    }
}

impl PaintResources {
    /// The largest false-colour value seen over the views drawn in false colour.
    pub(super) fn term_max(&self) -> Option<f32> {
        let drawn = |v: &&ViewState| v.last.as_ref().is_some_and(|l| l.term != TermOutput::Off);
        self.views.iter().filter(drawn).filter_map(|v| v.term.max_seen).reduce(f32::max)
    }
}

/// The window's way in: everything the UI asks of the resources kept in egui_wgpu's renderer.
impl PaintResources {
    /// Makes the resources and keeps them in `rs`'s callback resources.
    pub(super) fn install(rs: &egui_wgpu::RenderState, report: SharedReport) -> Result<(), RenderError> {
        let res = Self::new(&rs.device, &rs.queue, rs.target_format, report)?;
        rs.renderer.write().callback_resources.insert(res);
        Ok(())
    }

    /// Runs `f` on the resources installed in `rs` (`None` when they did not start).
    pub(super) fn with<T>(rs: &egui_wgpu::RenderState, f: impl FnOnce(&mut Self) -> T) -> Option<T> {
        rs.renderer.write().callback_resources.get_mut::<Self>().map(f)
    }

    /// Runs `f` with the viewport's renderer, its tiles at most [`EXPORT_TILE`] (large exports
    /// reuse a few targets, as a single view's export does).
    pub fn with_export_renderer<T>(&mut self, f: impl FnOnce(&mut Renderer) -> T) -> T {
        let max_tile = self.renderer.max_tile;
        self.renderer.max_tile = max_tile.min(EXPORT_TILE);
        let result = f(&mut self.renderer);
        self.renderer.max_tile = max_tile;
        result
    }

    /// What a live edit's loading thread compiles with: the scene's builder (for the pipelines
    /// the views on screen drew with) when `render`, the composite's when `composite`.
    pub fn shader_builders(
        &self,
        device: &wgpu::Device,
        render: bool,
        composite: bool,
    ) -> (Option<ShaderBuilder>, Option<CompositeBuilder>) {
        let slots = self.drawn.iter().filter_map(|&slot| self.views.get(slot)).map(|v| &v.slot);
        let render = render.then(|| self.renderer.shader_builder(slots));
        (render, composite.then(|| self.pipelines.builder(device, self.surface_format)))
    }

    /// A live edit's compiled shaders replace the current ones (either part may be unchanged);
    /// with a new scene module every view draws again. `since`: when the change was seen, for
    /// `shader_reload_ms` (`None`: not timed).
    pub fn install_shaders(
        &mut self,
        render: Option<NewShaders>,
        composite: Option<CompositePipelines>,
        since: Option<std::time::Instant>,
    ) {
        if let Some(new) = render {
            self.renderer.install_shaders(new);
            for state in &mut self.views {
                state.last = None;
                state.inspecting = None;
            }
        }
        if let Some(built) = composite {
            self.pipelines.install(built);
        }
        if let Some(since) = since {
            self.reload.installed(since);
        }
    }

    /// The general pipelines a loading thread compiled after its shaders were installed.
    pub fn add_pipelines(&mut self, more: MorePipelines) {
        self.renderer.add_pipelines(more);
    }

    /// What the window shows for ꟻLIP generation `generation`.
    pub fn flip_status(&self, generation: u64) -> super::FlipStatus {
        self.flip.status(generation)
    }
}
