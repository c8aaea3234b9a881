//! Running a built scenario: the log, and a summary with the metrics the
//! reports need (whole run, halves, reference parts, repeats, settling,
//! extra windows), plus the status and error of a failed run.

use crate::build::{Builder, Built, Part};
use crate::error::{error_chain, ScenarioError};
use crate::Loaded;
use armctl_sim::log::{Layout, Log};
use armctl_sim::runner::Observer;
use armctl_sim::{Metrics, Plant, SimError};
use serde::Serialize;
use std::fmt;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// It ran to the end.
    Ok,
    /// The state became non-finite or ran away.
    Diverged,
    /// The controller returned an error.
    ControllerFailed,
    /// Anything else stopped it (the dynamics, the integrator).
    Failed,
}

impl fmt::Display for RunStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RunStatus::Ok => "ok",
            RunStatus::Diverged => "diverged",
            RunStatus::ControllerFailed => "controller_failed",
            RunStatus::Failed => "failed",
        })
    }
}

/// Metrics of one labelled window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowMetrics {
    /// Label of the window.
    pub label: String,
    /// The metrics.
    pub metrics: Metrics,
    /// Smallest singular value of the position Jacobian along the window
    /// (true configuration, per sample).
    pub min_singular_value: f64,
    /// Smallest distance of the hand from the base origin along the window (m).
    pub min_distance_to_origin_m: f64,
}

/// What `summary.json` holds for a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub name: String,
    /// How the run ended.
    pub status: RunStatus,
    /// The error of a failed run, down to its lowest cause (time step and joint named).
    pub error: Option<String>,
    /// Non-fatal findings: references outside joint limits, and every joint
    /// the *simulated* arm took outside its limits (the plant has no stops).
    pub warnings: Vec<String>,
    /// How far the simulated state went beyond a joint limit, the largest
    /// over joints and plant steps (rad or m; 0 when it stayed inside).
    pub max_joint_limit_violation: f64,
    /// The same per joint (rad or m; 0 for a joint that stayed inside).
    pub joint_limit_violation_per_joint: Vec<f64>,
    /// Robot model name.
    pub robot: String,
    /// Controller name.
    pub controller: String,
    /// Controller period T (s).
    pub period_s: f64,
    /// Plant step (s).
    pub dt_s: f64,
    /// Planned duration (s).
    pub duration_s: f64,
    /// Simulated time reached (s).
    pub simulated_s: f64,
    /// Samples logged.
    pub samples: usize,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// Whole run.
    pub all: Metrics,
    /// First half of the run (by time).
    pub first_half: Metrics,
    /// Second half of the run.
    pub second_half: Metrics,
    /// One window per reference part (moves, holds, segments).
    pub parts: Vec<WindowMetrics>,
    /// One window per out-and-back repeat.
    pub repeats: Vec<WindowMetrics>,
    /// After `metrics.settling_time_s`.
    pub after_settling: Option<Metrics>,
    /// The settling time used (s).
    pub settling_time_s: Option<f64>,
    /// Extra windows of `metrics.windows_s`.
    pub windows: Vec<Metrics>,
    /// First time after which the hand error stays below `metrics.within_m` (s; null if never).
    pub time_to_within_s: Option<f64>,
    /// Final estimated controller parameters (name → value).
    pub final_parameters: Vec<(String, f64)>,
}

/// A finished (or failed) scenario run.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The log (partial if the run failed).
    pub log: Log,
    /// The summary.
    pub summary: Summary,
}

impl Outcome {
    /// True if the run completed.
    pub fn is_ok(&self) -> bool {
        self.summary.error.is_none()
    }
}

/// Builds and runs `loaded` with the built-in controllers; a build error is
/// returned as `Err` (nothing ran); a run failure is an `Ok` outcome whose
/// status is not [`RunStatus::Ok`].
pub fn run(loaded: &Loaded) -> Result<Outcome, ScenarioError> {
    Builder::new().run(loaded)
}

/// [`run`] with an observer (e.g. a [`crate::RunProgress`]).
pub fn run_observed<O: Observer>(loaded: &Loaded, observer: &mut O) -> Result<Outcome, ScenarioError> {
    Builder::new().run_observed(loaded, observer)
}

impl Builder {
    /// Builds and runs `loaded` ([`run`], with this builder's controllers).
    pub fn run(&self, loaded: &Loaded) -> Result<Outcome, ScenarioError> {
        self.run_observed(loaded, &mut armctl_sim::runner::NoObserver)
    }
    /// [`Builder::run`] with an observer.
    pub fn run_observed<O: Observer>(
        &self,
        loaded: &Loaded,
        observer: &mut O,
    ) -> Result<Outcome, ScenarioError> {
        let mut built = self.build(loaded)?;
        Ok(run_built(&mut built, observer))
    }
}

/// Runs an already built scenario.
pub fn run_built<O: Observer>(built: &mut Built, observer: &mut O) -> Outcome {
    let result = built.runner.run_observed(observer);
    let (log, error) = match result {
        Ok(log) => (log, None),
        Err(f) => (f.log, Some(f.error)),
    };
    let summary = summarise(built, &log, error.as_ref());
    Outcome { log, summary }
}

fn window(log: &Log, built: &Built, label: &str, t0: f64, t1: f64) -> WindowMetrics {
    let metrics = log.metrics_window(t0, t1);
    let (sv, dist) = geometry(log, built, t0, t1);
    WindowMetrics {
        label: label.to_string(),
        metrics,
        min_singular_value: sv,
        min_distance_to_origin_m: dist,
    }
}

fn geometry(log: &Log, built: &Built, t0: f64, t1: f64) -> (f64, f64) {
    let l = log.layout;
    let model = &built.true_model;
    let mut data = model.data();
    let (mut sv_min, mut d_min) = (f64::INFINITY, f64::INFINITY);
    let tol = 1e-9;
    for r in log
        .rows()
        .filter(|r| r[Layout::T] >= t0 - tol && r[Layout::T] <= t1 + tol)
    {
        let q = &r[l.q()..l.q() + l.n];
        if let Ok(j) = armctl_dynamics::frame_jacobian(
            model,
            &mut data,
            q,
            model.tip(),
            armctl_dynamics::ReferenceFrame::WorldAligned,
        ) {
            let jp = nalgebra::DMatrix::from_fn(3, j.ncols(), |i, c| j[(i, c)]);
            let s = jp.singular_values();
            let smin = s.iter().cloned().fold(f64::INFINITY, f64::min);
            sv_min = sv_min.min(smin);
        }
        let tip = &r[l.tip()..l.tip() + 3];
        d_min = d_min.min((tip[0] * tip[0] + tip[1] * tip[1] + tip[2] * tip[2]).sqrt());
    }
    (
        if sv_min.is_finite() { sv_min } else { f64::NAN },
        if d_min.is_finite() { d_min } else { f64::NAN },
    )
}

fn summarise(built: &Built, log: &Log, error: Option<&SimError>) -> Summary {
    let cfg = *built.runner.config();
    let t_end = if log.is_empty() {
        0.0
    } else {
        log.row(log.len() - 1)[Layout::T]
    };
    let half = 0.5 * cfg.duration;
    let parts = built
        .parts
        .iter()
        .map(|p: &Part| window(log, built, &p.label, p.t0, p.t1))
        .collect();
    let repeats = built
        .repeats
        .iter()
        .map(|p| window(log, built, &p.label, p.t0, p.t1))
        .collect();
    let m = &built.metrics;
    let time_to_within_s = m.within_m.and_then(|w| {
        let l = log.layout;
        let mut last_bad: Option<f64> = None;
        let mut first_time: Option<f64> = None;
        for r in log.rows() {
            let mut e2 = 0.0;
            for c in 0..3 {
                let d = r[l.tip() + c] - r[l.tipref() + c];
                e2 += d * d;
            }
            if e2.sqrt() >= w {
                last_bad = Some(r[Layout::T]);
            }
            if first_time.is_none() {
                first_time = Some(r[Layout::T]);
            }
        }
        match last_bad {
            None => first_time,
            Some(t) if t < t_end => Some(t + log.period),
            Some(_) => None,
        }
    });
    let status = match error {
        None => RunStatus::Ok,
        Some(SimError::Diverged { .. }) => RunStatus::Diverged,
        Some(SimError::Control { .. } | SimError::NonFiniteCommand { .. }) => RunStatus::ControllerFailed,
        Some(_) => RunStatus::Failed,
    };
    let final_parameters = if log.is_empty() {
        Vec::new()
    } else {
        let last = log.row(log.len() - 1);
        log.parameter_names()
            .iter()
            .enumerate()
            .map(|(i, n)| (n.to_string(), last[log.layout.params() + i]))
            .collect()
    };
    let excursions = built
        .runner
        .joint_limits()
        .map(|m| m.excursions())
        .unwrap_or_default();
    let mut warnings = built.warnings.clone();
    warnings.extend(excursions.iter().map(|e| format!("simulated state: {e}")));
    let mut per_joint = vec![0.0; log.layout.n];
    for e in &excursions {
        per_joint[e.joint] = e.worst_violation;
    }
    Summary {
        name: built.name.clone(),
        status,
        error: error.map(|e| error_chain(e)),
        warnings,
        max_joint_limit_violation: per_joint.iter().copied().fold(0.0, f64::max),
        joint_limit_violation_per_joint: per_joint,
        robot: built.true_model.name().to_string(),
        controller: log.controller.clone(),
        period_s: log.period,
        dt_s: cfg.dt,
        duration_s: cfg.duration,
        simulated_s: built.runner.plant.time(),
        samples: log.len(),
        joint_names: log.joint_names.clone(),
        all: log.metrics(),
        first_half: log.metrics_window(0.0, half - 1e-9 * log.period),
        second_half: log.metrics_window(half, cfg.duration),
        parts,
        repeats,
        after_settling: m.settling_time_s.map(|t| log.metrics_window(t, f64::INFINITY)),
        settling_time_s: m.settling_time_s,
        windows: m
            .windows_s
            .iter()
            .flatten()
            .map(|w| log.metrics_window(w[0], w[1]))
            .collect(),
        time_to_within_s,
        final_parameters,
    }
}
