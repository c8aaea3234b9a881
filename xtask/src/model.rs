//! What an experiment is and what it produces: the registry entry
//! ([`Experiment`]), the outcome of a run ([`Outcome`], [`Metric`],
//! [`FigureOut`]) and the record written to `summary.json` ([`Record`]).

use serde::Serialize;
use std::fmt;
use std::path::PathBuf;

/// Which paper an experiment reproduces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Paper {
    /// Koivo & Guo 1983, self-tuning control.
    #[serde(rename = "koivo-guo")]
    KoivoGuo,
    /// Li & Han ~1990, Lyapunov Cartesian control.
    #[serde(rename = "li-han")]
    LiHan,
}

impl Paper {
    /// The id used in `summary.json`.
    pub fn id(self) -> &'static str {
        match self {
            Paper::KoivoGuo => "koivo-guo",
            Paper::LiHan => "li-han",
        }
    }
    /// Citation for the report.
    pub fn citation(self) -> &'static str {
        match self {
            Paper::KoivoGuo => "Koivo & Guo 1983, Adaptive linear controller for robotic manipulators",
            Paper::LiHan => "Li & Han ~1990, A Lyapunov-based Cartesian trajectory control",
        }
    }
}

/// What a summary entry is: a claim of a paper (judged, counted in the
/// headline), a baseline (another method on the same task, judged by the
/// task's criterion for comparison only) or an extra (an experiment of ours
/// that the papers do not run).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// A claim of the paper.
    Claim,
    /// A comparison method on a paper's task.
    Baseline,
    /// An experiment the papers do not run.
    Extra,
}

impl Kind {
    /// The name used in `summary.json` and the report.
    pub fn id(self) -> &'static str {
        match self {
            Kind::Claim => "claim",
            Kind::Baseline => "baseline",
            Kind::Extra => "extra",
        }
    }
}

/// A metric value: a number or a list (per joint, per speed, ...), SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Metric {
    /// One number.
    Number(f64),
    /// A list of numbers.
    List(Vec<f64>),
    /// A table: one row per case (payload, speed, …), one column per joint.
    Table(Vec<Vec<f64>>),
}

impl Metric {
    /// True if every number is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Metric::Number(x) => x.is_finite(),
            Metric::List(v) => v.iter().all(|x| x.is_finite()),
            Metric::Table(rows) => rows.iter().flatten().all(|x| x.is_finite()),
        }
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fn num(x: f64) -> String {
            if x == 0.0 {
                "0".into()
            } else if x.fract() == 0.0 && x.abs() < 1e6 {
                format!("{x:.0}")
            } else if x.abs() >= 1e4 || x.abs() < 1e-3 {
                format!("{x:.3e}")
            } else {
                format!("{x:.4}")
            }
        }
        match self {
            Metric::Number(x) => f.write_str(&num(*x)),
            Metric::List(v) => {
                let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
                write!(f, "[{}]", items.join(", "))
            }
            Metric::Table(rows) => {
                let rows: Vec<String> = rows
                    .iter()
                    .map(|r| format!("[{}]", r.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")))
                    .collect();
                write!(f, "[{}]", rows.join(", "))
            }
        }
    }
}

/// A figure an experiment asks the harness to write (PNG and SVG).
#[derive(Debug, Clone)]
pub struct FigureOut {
    /// File stem, unique within the experiment (`joints_3_4`).
    pub stem: String,
    /// What the figure shows (the report's caption).
    pub caption: String,
    /// The figure.
    pub figure: armctl_plot::Figure,
}

/// What a completed run measured. A run that diverged is still an outcome
/// (with `error` set and metrics over the part that ran).
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// How it was set up (robot, controller, gains, durations, scenario files).
    pub setup: String,
    /// Metrics in report order.
    pub metrics: Vec<(String, Metric)>,
    /// Whether the paper's claim, as the stated criterion reads it, holds.
    pub pass: bool,
    /// Why it did not pass (claim missed, divergence), if it did not.
    pub error: Option<String>,
    /// Further observations for the report.
    pub notes: Vec<String>,
    /// Figures to write.
    pub figures: Vec<FigureOut>,
    /// Log files written (relative to the output directory).
    pub logs: Vec<String>,
    /// The largest distance any run of the experiment took a joint of the
    /// *simulated* arm beyond its limits (rad or m); `None` before a run was
    /// observed. Reported as the metric `max_joint_limit_violation`.
    pub joint_limit_violation: Option<f64>,
}

impl Outcome {
    /// Adds a scalar metric.
    pub fn number(&mut self, name: &str, x: f64) {
        self.metrics.push((name.to_string(), Metric::Number(x)));
    }
    /// Adds a list metric.
    pub fn list(&mut self, name: &str, v: Vec<f64>) {
        self.metrics.push((name.to_string(), Metric::List(v)));
    }
    /// Adds a table metric (rows of equal length).
    pub fn table(&mut self, name: &str, rows: Vec<Vec<f64>>) {
        self.metrics.push((name.to_string(), Metric::Table(rows)));
    }
    /// Looks a metric up by name.
    pub fn metric(&self, name: &str) -> Option<&Metric> {
        self.metrics.iter().find(|(n, _)| n == name).map(|(_, m)| m)
    }
    /// Records a failed check: `pass` becomes false and the reason is
    /// appended to `error`.
    pub fn fail(&mut self, reason: impl Into<String>) {
        self.pass = false;
        let reason = reason.into();
        self.error = Some(match self.error.take() {
            Some(e) => format!("{e}; {reason}"),
            None => reason,
        });
    }
    /// Adds a note (once: a repeated note is dropped).
    pub fn note(&mut self, s: impl Into<String>) {
        let s = s.into();
        if !self.notes.contains(&s) {
            self.notes.push(s);
        }
    }
}

/// Why an experiment could not run at all (as opposed to running and
/// missing its claim).
#[derive(Debug, Clone, PartialEq)]
pub struct RunFailure(pub String);

impl fmt::Display for RunFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl<E: std::error::Error> From<E> for RunFailure {
    fn from(e: E) -> Self {
        RunFailure(e.to_string())
    }
}

/// Context an experiment runs in.
#[derive(Debug, Clone)]
pub struct Ctx {
    /// Shorter durations (for tests).
    pub quick: bool,
    /// Output directory (REPORT.md lives here).
    pub out_dir: PathBuf,
    /// Where the scenario files are.
    pub scenario_dir: PathBuf,
}

/// A registry entry.
#[derive(Clone, Copy)]
pub struct Experiment {
    /// Unique id (`koivo_guo_line`).
    pub id: &'static str,
    /// Which paper.
    pub paper: Paper,
    /// Claim, baseline or extra.
    pub kind: Kind,
    /// One-line title for the report.
    pub title: &'static str,
    /// The paper's claim, in the paper's terms.
    pub claim: &'static str,
    /// The pass criterion derived from the claim (fixed before any result).
    pub criterion: &'static str,
    /// Runs it.
    pub run: fn(&Ctx) -> Result<Outcome, RunFailure>,
}

impl fmt::Debug for Experiment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Experiment").field("id", &self.id).finish()
    }
}

/// One experiment's entry in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Record {
    /// Experiment id.
    pub id: String,
    /// `koivo-guo` or `li-han`.
    pub paper: Paper,
    /// `claim`, `baseline` or `extra`.
    pub kind: Kind,
    /// The paper's claim (for a baseline or an extra: what it shows).
    pub claim: String,
    /// The criterion `pass` is judged by.
    pub criterion: String,
    /// Metrics (SI units).
    pub metrics: std::collections::BTreeMap<String, Metric>,
    /// Claim met: a boolean for claims, `null` for baselines and extras.
    pub pass: Option<bool>,
    /// Whether the run meets its criterion (for every kind; for a claim it
    /// equals `pass`). False when it could not run.
    pub criterion_met: bool,
    /// Why not, when not; or why it could not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// True if the experiment could not run at all (setup or internal failure).
    pub run_failed: bool,
    /// Figure files written (relative to the output directory).
    pub figures: Vec<String>,
    /// Log files written (relative to the output directory).
    pub logs: Vec<String>,
    /// Wall time of this experiment (s).
    pub wall_time_s: f64,
}
