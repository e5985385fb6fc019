//! `shadelab exercise list|start|check`: graded practice. A check's GPU work runs in a child
//! process (this binary again, `--worker`) that is killed when it passes its budget: a
//! software rasteriser cannot be interrupted, and a student's loop may never end.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use shadelab::exercise::{self, Catalogue, ExerciseError, Grade, Kind};

/// Exit status of a check whose file does not compile or breaks a rule.
pub const EXIT_SHADER: i32 = 2;
/// Exit status of a check that failed (or did not finish).
pub const EXIT_FAILED: i32 = 1;
/// A check's budget when `--timeout` is not given, in seconds.
pub const DEFAULT_TIMEOUT_S: f64 = 20.0;

#[derive(clap::Subcommand)]
pub enum ExerciseCommand {
    /// Print the exercises as "NAME<TAB>title", one per line (with the date of a first pass).
    List,
    /// Write DIR/NAME.wgsl (the function's signature, the task as a comment and a neutral
    /// return; an existing file is kept) and open the window in exercise mode on it.
    Start {
        name: String,
        /// Where the file goes; default: the exercises folder of shadelab's data folder.
        #[arg(long, value_name = "DIR")]
        dir: Option<PathBuf>,
        /// Only write the file and print its path (no window).
        #[arg(long)]
        no_window: bool,
    },
    /// Grade a student's file (a code exercise) or a params file (a measurement exercise).
    /// Exit status 0: every check passed; 1: a check failed or did not finish in time;
    /// 2: the file does not compile or breaks a rule (`FILE:LINE:COL: message`).
    Check(CheckArgs),
}

#[derive(clap::Args, Clone)]
pub struct CheckArgs {
    name: String,
    /// The student's WGSL file (code exercises).
    #[arg(long, value_name = "FILE", conflicts_with = "params")]
    shader: Option<PathBuf>,
    /// A params file, or a PNG exported by shadelab (measurement exercises).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Print one JSON object (the fields are in the README).
    #[arg(long)]
    json: bool,
    /// Seconds the check may run before it is stopped and reported as not finished.
    #[arg(long, default_value_t = DEFAULT_TIMEOUT_S, value_parser = parse_timeout)]
    timeout: f64,
    /// Also write each check's mask of failing pixels into the JSON (the window's).
    #[arg(long, hide = true)]
    masks: bool,
    /// Run the check in this process (the child the parent starts).
    #[arg(long, hide = true)]
    worker: bool,
    /// With --worker: instead of grading, time one frame of the exercise's first scene at
    /// WIDTHxHEIGHT with the student's function and print `{"frame_ms": …}` (the window's
    /// gate before it draws a student's shader live).
    #[arg(long, hide = true, value_name = "WxH", value_parser = parse_size, requires = "worker")]
    frame_ms: Option<(u32, u32)>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("'{s}' is not a size: give WIDTHxHEIGHT, each 1 to 8192");
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    match (w.parse::<u32>(), h.parse::<u32>()) {
        (Ok(w), Ok(h)) if (1..=8192).contains(&w) && (1..=8192).contains(&h) => Ok((w, h)),
        _ => Err(bad()),
    }
}

fn parse_timeout(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && (0.1..=3600.0).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not a timeout: give seconds from 0.1 to 3600")),
    }
}

/// Runs a command; returns the exit status.
pub fn run(command: ExerciseCommand) -> Result<i32> {
    let catalogue = Catalogue::builtin()?;
    match command {
        ExerciseCommand::List => {
            let progress = shadelab::app::settings::load().ok().flatten().map(|s| s.exercises).unwrap_or_default();
            for e in &catalogue.exercises {
                match progress.when(&e.name) {
                    Some(at) => println!("{}\t{}\t(passed {at})", e.name, e.title),
                    None => println!("{}\t{}", e.name, e.title),
                }
            }
            Ok(0)
        }
        ExerciseCommand::Start { name, dir, no_window } => {
            let exercise = catalogue.get(&name)?.clone();
            let file = match &exercise.kind {
                Kind::Code(code) => {
                    let dir = match dir {
                        Some(d) => d,
                        None => default_dir().context("no data folder: set HOME or XDG_DATA_HOME, or give --dir")?,
                    };
                    Some(write_stub(&dir, &exercise, code)?)
                }
                Kind::Measure(_) => None,
            };
            if no_window {
                if let Some(f) = &file {
                    println!("{}", f.display());
                }
                return Ok(0);
            }
            shadelab::app::run_exercise_window(exercise, file)?;
            Ok(0)
        }
        ExerciseCommand::Check(args) => check(&catalogue, &args),
    }
}

/// `$XDG_DATA_HOME/shadelab/exercises` (or the platform's data folder).
pub fn default_dir() -> Option<PathBuf> {
    shadelab::app::settings::path().and_then(|p| p.parent().map(|d| d.join("exercises")))
}

/// Writes the stub unless the file exists (a student's work is never replaced).
fn write_stub(dir: &Path, exercise: &exercise::Exercise, code: &exercise::CodeExercise) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("could not create the folder {}", dir.display()))?;
    let path = dir.join(format!("{}.wgsl", exercise.name));
    if std::fs::symlink_metadata(&path).is_ok() {
        eprintln!("shadelab: {} exists: kept as it is", path.display());
        return Ok(path);
    }
    shadelab::files::write_bytes(&path, exercise::stub(exercise, code).as_bytes())?;
    Ok(path)
}

fn check(catalogue: &Catalogue, args: &CheckArgs) -> Result<i32> {
    let exercise = catalogue.get(&args.name)?;
    let grade = match (&exercise.kind, &args.shader, &args.params) {
        (Kind::Code(code), Some(file), _) => {
            let text = shadelab::files::read_text(file, shadelab::files::Kind::Shader)?;
            let shown = file.display().to_string();
            // The rules and naga first, here: no GPU is needed to say it does not compile.
            if let Err(e) = exercise::student_set(code, &shown, &text) {
                eprintln!("{e}");
                return Ok(EXIT_SHADER);
            }
            if let (true, Some(size)) = (args.worker, args.frame_ms) {
                let gpu = shadelab::gpu::GpuContext::headless()?;
                let params = exercise::first_scene(exercise);
                let ms = exercise::frame_ms(&gpu.device, &gpu.queue, exercise, &shown, &text, &params, size)?;
                println!("{}", serde_json::json!({ "frame_ms": ms }));
                return Ok(0);
            }
            if args.worker {
                let gpu = shadelab::gpu::GpuContext::headless()?;
                exercise::Grader::new(&gpu.device, &gpu.queue, exercise)?.grade(&shown, &text).map_err(|e| match e {
                    ExerciseError::Shader(at) => anyhow::anyhow!("{at}"),
                    e => e.into(),
                })?
            } else {
                return in_child(args, exercise);
            }
        }
        (Kind::Code(_), None, _) => return Err(ExerciseError::NotMeasure { name: exercise.name.clone() }.into()),
        (Kind::Measure(m), _, Some(file)) => {
            let params = shadelab::export::load_params_file(file)?;
            exercise::grade_measure(exercise, *m, &params)?
        }
        (Kind::Measure(_), _, None) => {
            return Err(ExerciseError::NotCode { name: exercise.name.clone() }.into());
        }
    };
    print_grade(&grade, args)?;
    if grade.passed && !args.worker {
        record_pass(&exercise.name);
    }
    Ok(if grade.passed { 0 } else { EXIT_FAILED })
}

fn print_grade(grade: &Grade, args: &CheckArgs) -> Result<()> {
    if args.json {
        let mut g = grade.clone();
        if !args.masks {
            for c in &mut g.checks {
                c.mask.clear();
            }
        }
        println!("{}", serde_json::to_string_pretty(&g)?);
    } else {
        print!("{}", exercise::text(grade));
    }
    Ok(())
}

/// Notes the pass in the settings file; a settings file that cannot be written is said, not
/// fatal (the verdict stands).
fn record_pass(name: &str) {
    let mut saved = match shadelab::app::settings::load() {
        Ok(s) => s.unwrap_or_default(),
        Err(e) => {
            eprintln!("shadelab: the pass is not recorded: {e}");
            return;
        }
    };
    saved.exercises.passed(name);
    if let Err(e) = shadelab::app::settings::save(&saved) {
        eprintln!("shadelab: the pass is not recorded: {e}");
    }
}

/// Runs the check in a child process under the budget; its output is passed through.
fn in_child(args: &CheckArgs, exercise: &exercise::Exercise) -> Result<i32> {
    let start = Instant::now();
    let exe = std::env::current_exe().context("could not find this program to run the check")?;
    let mut cmd = Command::new(exe);
    cmd.args(["exercise", "check", &args.name, "--worker", "--json", "--masks"]);
    if let Some(s) = &args.shader {
        cmd.arg("--shader").arg(s);
    }
    let child = exercise::spawn_child(cmd).context("could not start the check's process")?;
    let out = exercise::wait_child(child, Duration::from_secs_f64(args.timeout), &AtomicBool::new(false));
    let Some(code) = out.code else {
        let grade = exercise::timed_out(exercise, args.timeout, start.elapsed().as_secs_f64());
        print_grade(&grade, args)?;
        return Ok(EXIT_FAILED);
    };
    eprint!("{}", out.stderr);
    // A child ended by a signal reports -1: a failure like any other.
    let code = if code < 0 { EXIT_FAILED } else { code };
    let stdout = out.stdout;
    match serde_json::from_str::<Grade>(&stdout) {
        Ok(mut grade) => {
            grade.seconds = start.elapsed().as_secs_f64();
            print_grade(&grade, args)?;
            if grade.passed {
                record_pass(&exercise.name);
            }
            Ok(if grade.passed { 0 } else { EXIT_FAILED })
        }
        // No verdict: the child's own message is on stderr (a GPU that did not open, a
        // compile error placed in the file).
        Err(_) => Ok(if code == 0 { EXIT_FAILED } else { code }),
    }
}
