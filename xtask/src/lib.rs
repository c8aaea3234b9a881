//! `cargo xtask reproduce`: runs every experiment of both papers through the
//! public crates and the scenario files in `xtask/scenarios/`, and writes
//! `REPORT.md`, `summary.json`, figures (PNG and SVG) and logs.
//!
//! The library form exists so the smoke test (`tests/tests/reproduce_smoke.rs`)
//! can run a reduced reproduce without spawning cargo. The binary
//! (`src/main.rs`) only parses arguments and sets the exit status.
//!
//! Outcomes: an experiment that runs (to the end, or until the simulator
//! detects divergence) has an [`Outcome`] and `pass` says whether the
//! paper's claim held under the stated criterion. An experiment that cannot
//! run (missing or broken scenario, invalid settings, a panic) is a *run
//! failure*; the others still run, and the binary exits non-zero.

pub mod drives;
pub mod experiments;
pub mod figures;
pub mod gains;
pub mod model;
pub mod report;
pub mod scenarios;

pub use model::{Ctx, Experiment, FigureOut, Kind, Metric, Outcome, Paper, Record, RunFailure};
pub use report::Summary;

use rayon::prelude::*;
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of `cargo xtask reproduce`.
#[derive(Debug, Clone)]
pub struct Options {
    /// Shorter durations (smoke test).
    pub quick: bool,
    /// Output directory (default `target/reproduce`).
    pub out_dir: PathBuf,
    /// Run only these experiment ids (empty = all).
    pub only: Vec<String>,
    /// Draw the progress bar on stderr.
    pub progress: bool,
    /// Worker threads (None = available parallelism).
    pub threads: Option<usize>,
    /// Where the scenario files are (default: `xtask/scenarios` of this checkout).
    pub scenario_dir: PathBuf,
}

impl Options {
    /// Defaults: full run, `target/reproduce` under the workspace root, all
    /// experiments, progress bar on.
    pub fn new() -> Self {
        let root = workspace_root();
        Options {
            quick: false,
            out_dir: root.join("target").join("reproduce"),
            only: Vec::new(),
            progress: true,
            threads: None,
            scenario_dir: default_scenario_dir(),
        }
    }
}

impl Default for Options {
    fn default() -> Self {
        Self::new()
    }
}

/// The workspace root (the parent of this crate's manifest directory).
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// `xtask/scenarios` of this checkout.
pub fn default_scenario_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// Errors that stop `reproduce` before any experiment runs.
#[derive(Debug, Clone, PartialEq)]
pub enum XtaskError {
    /// `--only` named an experiment that does not exist.
    UnknownExperiment {
        /// The id given.
        id: String,
    },
    /// The output could not be written.
    Io {
        /// The path.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The thread pool could not be built.
    Threads(String),
}

impl fmt::Display for XtaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            XtaskError::UnknownExperiment { id } => {
                write!(f, "unknown experiment `{id}` (`cargo xtask list` prints the ids)")
            }
            XtaskError::Io { path, message } => write!(f, "{}: {message}", path.display()),
            XtaskError::Threads(m) => write!(f, "thread pool: {m}"),
        }
    }
}

impl std::error::Error for XtaskError {}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> XtaskError + '_ {
    move |e| XtaskError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Every experiment id, in report order.
pub fn experiment_ids() -> Vec<&'static str> {
    experiments::registry().iter().map(|e| e.id).collect()
}

struct Ran {
    outcome: Result<Outcome, String>,
    figures: Vec<(String, String)>,
    wall_time_s: f64,
}

/// Runs the selected experiments and writes the report; returns the summary.
/// Experiments that fail to run are recorded, not returned as errors.
pub fn reproduce(opts: &Options) -> Result<Summary, XtaskError> {
    let start = Instant::now();
    let all = experiments::registry();
    for id in &opts.only {
        if !all.iter().any(|e| e.id == id) {
            return Err(XtaskError::UnknownExperiment { id: id.clone() });
        }
    }
    let selected: Vec<Experiment> = all
        .into_iter()
        .filter(|e| opts.only.is_empty() || opts.only.iter().any(|o| o == e.id))
        .collect();
    let out = &opts.out_dir;
    for sub in ["figures", "logs"] {
        let d = out.join(sub);
        std::fs::create_dir_all(&d).map_err(io_err(&d))?;
    }
    let threads = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(2, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| XtaskError::Threads(e.to_string()))?;
    let ctx = Ctx {
        quick: opts.quick,
        out_dir: out.clone(),
        scenario_dir: opts.scenario_dir.clone(),
    };
    let progress = armctl_scenario::ProgressBar::new("reproduce", selected.len(), opts.progress);
    // Longest first would balance better, but registry order keeps the
    // output order stable; rayon's work stealing evens out the rest.
    let ran: Vec<Ran> = pool.install(|| {
        selected
            .par_iter()
            .map(|e| {
                progress.start(e.id);
                let r = run_one(e, &ctx);
                progress.finish(e.id, matches!(&r.outcome, Ok(o) if o.pass));
                r
            })
            .collect()
    });
    progress.close();

    let mut records = Vec::with_capacity(selected.len());
    for (e, r) in selected.iter().zip(&ran) {
        records.push(record(e, r));
    }
    let summary = Summary {
        experiments: records,
        quick: opts.quick,
        wall_time_s: start.elapsed().as_secs_f64(),
        threads,
    };
    let sections: Vec<report::Section<'_>> = selected
        .iter()
        .zip(&ran)
        .zip(&summary.experiments)
        .map(|((e, r), rec)| report::Section {
            experiment: e,
            outcome: r.outcome.as_ref().map_err(|s| s.as_str()),
            record: rec,
            figures: r.figures.clone(),
        })
        .collect();
    let md = report::report_markdown(&summary, &sections);
    let report_path = out.join("REPORT.md");
    std::fs::write(&report_path, md).map_err(io_err(&report_path))?;
    let json_path = out.join("summary.json");
    std::fs::write(&json_path, summary.to_json()).map_err(io_err(&json_path))?;
    Ok(summary)
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

fn run_one(e: &Experiment, ctx: &Ctx) -> Ran {
    let t0 = Instant::now();
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| (e.run)(ctx)));
    let mut outcome = match result {
        Ok(Ok(o)) => Ok(o),
        Ok(Err(f)) => Err(f.0),
        Err(p) => Err(format!("panicked: {}", panic_message(p.as_ref()))),
    };
    let mut figures = Vec::new();
    if let Ok(o) = &mut outcome {
        if let Some(v) = o.joint_limit_violation {
            o.number("max_joint_limit_violation", v);
        }
        let mut problems = Vec::new();
        for (name, m) in &o.metrics {
            if !m.is_finite() {
                problems.push(format!("metric `{name}` is not finite ({m})"));
            }
        }
        for f in &o.figures {
            let rel = format!("figures/{}_{}", e.id, f.stem);
            let png = ctx.out_dir.join(format!("{rel}.png"));
            let svg = ctx.out_dir.join(format!("{rel}.svg"));
            match f.figure.save_png(&png).and_then(|_| f.figure.save_svg(&svg)) {
                Ok(()) => figures.push((format!("{rel}.png"), f.caption.clone())),
                Err(err) => problems.push(format!("figure `{}`: {err}", f.stem)),
            }
        }
        if !problems.is_empty() {
            outcome = Err(problems.join("; "));
        }
    }
    Ran {
        outcome,
        figures,
        wall_time_s: t0.elapsed().as_secs_f64(),
    }
}

fn record(e: &Experiment, r: &Ran) -> Record {
    let (metrics, met, error, run_failed, logs) = match &r.outcome {
        Ok(o) => (
            o.metrics.iter().cloned().collect(),
            o.pass,
            if o.pass {
                None
            } else {
                o.error.clone().or(Some("claim not met".into()))
            },
            false,
            o.logs.clone(),
        ),
        Err(msg) => (Default::default(), false, Some(msg.clone()), true, Vec::new()),
    };
    Record {
        id: e.id.to_string(),
        paper: e.paper,
        kind: e.kind,
        claim: e.claim.to_string(),
        criterion: e.criterion.to_string(),
        metrics,
        pass: (e.kind == Kind::Claim).then_some(met),
        criterion_met: met,
        error,
        run_failed,
        figures: r.figures.iter().map(|(p, _)| p.clone()).collect(),
        logs,
        wall_time_s: r.wall_time_s,
    }
}
