//! A save's run in the window: the verdict, the frame's time and the compile collected as
//! they come, the gate that lets the student's shader draw live, passes recorded, and the
//! measurement exercises checked from the controls.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use super::ShadelabApp;
use super::exercise::{FRAME_LIMIT_MS, MEASURE_DEBOUNCE_S, Run, parse_frame, parse_grade};
use super::shader_edit::{Loaded, LoadedShaders, ShaderProblem};
use crate::exercise::Kind;

impl ShadelabApp {
    /// Collects the run's parts; the verdict is shown as soon as it is in, the shader drawn
    /// live once the verdict, the frame's time and the compile all say it may be.
    pub(super) fn poll_exercise_run(&mut self) {
        let timeout = self.exercises.timeout();
        let room = &mut self.exercises;
        let Some(state) = room.open.as_mut() else { return };
        let Some(run) = state.run.as_mut() else { return };
        let mut passed = None;
        if let Some(out) = run.check.as_ref().and_then(|j| j.poll()) {
            run.check = None;
            state.checks_done += 1;
            match parse_grade(&out) {
                Ok(grade) => {
                    if let Some(at) = run.saved_at.take() {
                        room.verdict_ms.push(at.elapsed().as_secs_f64() * 1e3);
                        room.verdicts_timed += 1;
                    }
                    if grade.passed {
                        passed = Some(grade.exercise.clone());
                    }
                    run.grade = Some(grade.clone());
                    state.selected = grade.checks.iter().position(|c| !c.passed).unwrap_or(0);
                    state.image = 0;
                    state.mask_texture = None;
                    state.grade = Some(grade);
                }
                Err(e) => state.not_live = Some(format!("no verdict: {e}")),
            }
        }
        if let Some(out) = run.frame.as_ref().and_then(|j| j.poll()) {
            run.frame = None;
            run.frame_ms = Some(parse_frame(&out, timeout));
        }
        while let Some(message) = run.compile.as_ref().and_then(|rx| rx.try_recv().ok()) {
            match message {
                Loaded::Shaders(loaded) => {
                    let LoadedShaders { result, .. } = *loaded;
                    run.shaders = Some(result);
                }
                Loaded::More(Ok(more)) => run.more.push(more),
                // The general pipelines failing is reported as the shader's problem.
                Loaded::More(Err(problem)) => run.shaders = Some(Err(problem)),
            }
            if run.shaders.is_some() {
                break;
            }
        }
        let settled = run.check.is_none() && run.frame.is_none() && (run.compile.is_none() || run.shaders.is_some());
        if let Some(name) = passed {
            self.record_pass(&name);
        }
        if settled {
            self.exercise_gate();
        }
    }

    /// A finished run: its shader drawn live, or the reason it is not (the last good image
    /// stays until the next save).
    fn exercise_gate(&mut self) {
        let timeout = self.exercises.timeout();
        let Some(state) = self.exercises.open.as_mut() else { return };
        let Some(run) = state.run.take() else { return };
        let timed_out = run.grade.as_ref().is_some_and(|g| g.checks.iter().any(|c| c.term == "time"));
        let Run { generation, set, grade, frame_ms, shaders, more, compile, .. } = run;
        let mut installed = false;
        let reason = match (&grade, &frame_ms, shaders) {
            (None, _, _) => Some(state.not_live.clone().unwrap_or_else(|| "no verdict".into())),
            _ if timed_out => Some(format!("the checks did not finish in {} s", crate::exercise::short(timeout))),
            (_, None | Some(Err(_)), _) | (_, _, None) => {
                let why = match &frame_ms {
                    Some(Err(e)) => e.clone(),
                    _ => "it was not compiled".into(),
                };
                Some(why)
            }
            (_, Some(Ok(ms)), _) if *ms > FRAME_LIMIT_MS => {
                Some(format!("one frame took {ms:.0} ms, over the {FRAME_LIMIT_MS:.0} ms limit"))
            }
            (_, _, Some(Err(problem))) => Some(problem.text),
            (_, Some(Ok(_)), Some(Ok((render, composite)))) => {
                let done = self.viewport.paint.with(|res| {
                    res.install_shaders(render, composite, None);
                    for m in more {
                        res.add_pipelines(m);
                    }
                });
                installed = done.is_some();
                if installed { None } else { Some("the viewport has no renderer".into()) }
            }
        };
        let Some(state) = self.exercises.open.as_mut() else { return };
        match reason {
            None => {
                (state.live, state.not_live) = (Some(generation), None);
                // The loader's general pipelines still to come.
                state.later = compile;
            }
            Some(r) => state.not_live = Some(r),
        }
        if installed {
            // What draws now, for the shader folder's next edit to compare with; and "revert"
            // must compile the built-in shaders again.
            self.shader.installed = set;
            self.shader.requested = None;
        }
    }

    /// The live run's general pipelines, added as they come.
    pub(super) fn poll_exercise_later(&mut self) {
        let Some(state) = self.exercises.open.as_mut() else { return };
        let Some(rx) = state.later.as_ref() else { return };
        let mut more = Vec::new();
        loop {
            match rx.try_recv() {
                Ok(Loaded::More(Ok(m))) => more.push(m),
                Ok(Loaded::More(Err(problem))) => state.not_live = Some(problem.text),
                Ok(Loaded::Shaders(_)) => {}
                Err(mpsc::TryRecvError::Empty) => break,
                Err(mpsc::TryRecvError::Disconnected) => {
                    state.later = None;
                    break;
                }
            }
        }
        for m in more {
            self.viewport.paint.with(|res| res.add_pipelines(m));
        }
    }

    /// A pass: into the app's progress and, in a window with a settings file, saved now.
    fn record_pass(&mut self, name: &str) {
        let first = !self.exercises.progress.0.contains_key(name);
        self.exercises.progress.passed(name);
        if first {
            self.info(format!("{name} passed: well done"));
        }
        if self.window.last_saved.is_some() {
            let saved = self.saved();
            if let Err(e) = super::settings::save(&saved) {
                self.error(format!("the pass is not recorded in the settings file: {e}"));
            }
            self.window.last_saved = Some((saved, Instant::now()));
        }
    }

    /// Measurement exercises: checked once the controls have been still for
    /// [`MEASURE_DEBOUNCE_S`] (or on "Check"), on a thread; the result collected.
    pub(super) fn measure_frame(&mut self, ctx: &egui::Context) {
        let params = self.params.clone();
        let Some(state) = self.exercises.open.as_mut() else { return };
        let Kind::Measure(_) = state.exercise.kind else { return };
        if let Some((_, rx)) = &state.measure {
            match rx.try_recv() {
                Ok(result) => {
                    let graded = state.measure.take().map(|(p, _)| p);
                    state.checks_done += 1;
                    match result {
                        Ok(grade) => {
                            let passed = grade.passed.then(|| grade.exercise.clone());
                            (state.grade, state.measured, state.problem) = (Some(grade), graded, None);
                            if let Some(name) = passed {
                                self.record_pass(&name);
                            }
                        }
                        Err(e) => state.problem = Some(ShaderProblem { text: e, at: None }),
                    }
                }
                Err(mpsc::TryRecvError::Empty) => {}
                Err(mpsc::TryRecvError::Disconnected) => state.measure = None,
            }
            return;
        }
        if state.seen.as_ref() != Some(&params) {
            (state.seen, state.changed_at) = (Some(params.clone()), Some(Instant::now()));
        }
        let still = state.changed_at.is_some_and(|t| t.elapsed().as_secs_f64() >= MEASURE_DEBOUNCE_S);
        if state.measured.as_ref() != Some(&params) && ctx.dragged_id().is_none() {
            if still {
                self.start_measure();
            } else {
                ctx.request_repaint_after(Duration::from_secs_f64(MEASURE_DEBOUNCE_S / 3.0));
            }
        }
    }

    /// "Check": grades the current controls now, on a thread.
    pub fn start_measure(&mut self) {
        let params = self.params.clone();
        let Some(state) = self.exercises.open.as_mut() else { return };
        let Kind::Measure(m) = state.exercise.kind else { return };
        if state.measure.is_some() {
            return;
        }
        let (tx, rx) = mpsc::channel();
        let (exercise, job, waker) = (state.exercise.clone(), params.clone(), state.waker.clone());
        let spawned = std::thread::Builder::new().name("shadelab exercise measure".into()).spawn(move || {
            let result = crate::exercise::grade_measure(&exercise, m, &job).map_err(|e| crate::error::chain(&e));
            let _ = tx.send(result);
            if let Some(ctx) = waker.lock().ok().and_then(|c| c.clone()) {
                ctx.request_repaint();
            }
        });
        match spawned {
            Ok(_) => {
                state.measure = Some((params.clone(), rx));
                state.measured = Some(params);
            }
            Err(e) => state.problem = Some(ShaderProblem { text: format!("the check did not start: {e}"), at: None }),
        }
    }
}
