//! Running a built scenario: the log, and a summary with the metrics the
//! reports need (whole run, halves, reference parts, repeats, settling,
//! extra windows), plus the status and error of a failed run. The summary
//! is accumulated sample by sample ([`Summariser`]), so it covers every
//! sample however little of the log is kept (`[log] every`, a streamed
//! log: `crate::stream`).

use crate::build::{Builder, Built, Part};
use crate::error::{error_chain, ScenarioError};
use crate::Loaded;
use armctl_control::Controller;
use armctl_dynamics::{Data, Model};
use armctl_sim::log::{Layout, Log};
use armctl_sim::metrics::MetricsAccumulator;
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
    /// Controller samples run (every one is in the metrics).
    pub samples: usize,
    /// `log.csv` keeps every `log_every`-th sample from t = 0, plus the
    /// last (`[log] every`; 1 = all).
    pub log_every: usize,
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

/// The geometry of one labelled window, accumulated per sample.
#[derive(Debug, Clone)]
struct WindowAccumulator {
    label: String,
    t0: f64,
    t1: f64,
    metrics: MetricsAccumulator,
    min_singular_value: f64,
    min_distance_to_origin_m: f64,
}

impl WindowAccumulator {
    /// Rows within 1e-9 s of the window get the geometry.
    fn contains(&self, t: f64) -> bool {
        t >= self.t0 - 1e-9 && t <= self.t1 + 1e-9
    }
    fn finish(&self) -> WindowMetrics {
        let finite = |x: f64| if x.is_finite() { x } else { f64::NAN };
        WindowMetrics {
            label: self.label.clone(),
            metrics: self.metrics.finish(),
            min_singular_value: finite(self.min_singular_value),
            min_distance_to_origin_m: finite(self.min_distance_to_origin_m),
        }
    }
}

/// A run's [`Summary`], accumulated sample by sample as an [`Observer`] of
/// the runner: every window's metrics, the geometry of the reference's
/// parts, the time to within `metrics.within_m` and the final parameters,
/// from every controller sample whether or not the log keeps it (`[log]
/// every`, a streamed log). Fed the rows of a complete log it gives the same
/// bits as computing from the log. Memory does not grow with the run.
pub struct Summariser {
    layout: Layout,
    period: f64,
    all: MetricsAccumulator,
    first_half: MetricsAccumulator,
    second_half: MetricsAccumulator,
    parts: Vec<WindowAccumulator>,
    repeats: Vec<WindowAccumulator>,
    after_settling: Option<MetricsAccumulator>,
    windows: Vec<MetricsAccumulator>,
    within_m: Option<f64>,
    last_bad: Option<f64>,
    first_time: Option<f64>,
    last_row: Vec<f64>,
    samples: usize,
    model: Model,
    data: Data,
}

impl std::fmt::Debug for Summariser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Summariser")
            .field("samples", &self.samples)
            .finish_non_exhaustive()
    }
}

impl Summariser {
    /// An empty summary of `built`'s run (its windows, metrics settings and
    /// true model for the geometry).
    pub fn new(built: &Built) -> Self {
        let runner = &built.runner;
        let n = runner.plant.dof();
        let layout = Layout {
            n,
            p: runner.controller.parameter_names().len(),
        };
        let prismatic: Vec<bool> = (0..n).map(|i| runner.plant.is_prismatic(i)).collect();
        let period = runner.controller.info().period();
        let acc = |t0: f64, t1: f64| MetricsAccumulator::new(layout, &prismatic, period, t0, t1);
        let half = 0.5 * runner.config().duration;
        let part = |p: &Part| WindowAccumulator {
            label: p.label.clone(),
            t0: p.t0,
            t1: p.t1,
            metrics: acc(p.t0, p.t1),
            min_singular_value: f64::INFINITY,
            min_distance_to_origin_m: f64::INFINITY,
        };
        let m = &built.metrics;
        Summariser {
            layout,
            period,
            all: acc(f64::NEG_INFINITY, f64::INFINITY),
            first_half: acc(0.0, half - 1e-9 * period),
            second_half: acc(half, runner.config().duration),
            parts: built.parts.iter().map(part).collect(),
            repeats: built.repeats.iter().map(part).collect(),
            after_settling: m.settling_time_s.map(|t| acc(t, f64::INFINITY)),
            windows: m.windows_s.iter().flatten().map(|w| acc(w[0], w[1])).collect(),
            within_m: m.within_m,
            last_bad: None,
            first_time: None,
            last_row: vec![f64::NAN; layout.width()],
            samples: 0,
            data: built.true_model.data(),
            model: built.true_model.clone(),
        }
    }

    /// Adds one log row.
    pub fn push(&mut self, r: &[f64]) {
        let l = self.layout;
        let t = r[Layout::T];
        self.all.push(r);
        self.first_half.push(r);
        self.second_half.push(r);
        if let Some(a) = &mut self.after_settling {
            a.push(r);
        }
        for w in &mut self.windows {
            w.push(r);
        }
        let mut geometry: Option<(f64, f64)> = None;
        for w in self.parts.iter_mut().chain(self.repeats.iter_mut()) {
            w.metrics.push(r);
            if !w.contains(t) {
                continue;
            }
            let (sv, dist) = *geometry.get_or_insert_with(|| {
                let q = &r[l.q()..l.q() + l.n];
                let sv = armctl_dynamics::frame_jacobian(
                    &self.model,
                    &mut self.data,
                    q,
                    self.model.tip(),
                    armctl_dynamics::ReferenceFrame::WorldAligned,
                )
                .map_or(f64::INFINITY, |j| {
                    let jp = nalgebra::DMatrix::from_fn(3, j.ncols(), |i, c| j[(i, c)]);
                    jp.singular_values().iter().cloned().fold(f64::INFINITY, f64::min)
                });
                let tip = &r[l.tip()..l.tip() + 3];
                (sv, (tip[0] * tip[0] + tip[1] * tip[1] + tip[2] * tip[2]).sqrt())
            });
            w.min_singular_value = w.min_singular_value.min(sv);
            w.min_distance_to_origin_m = w.min_distance_to_origin_m.min(dist);
        }
        if let Some(within) = self.within_m {
            let mut e2 = 0.0;
            for c in 0..3 {
                let d = r[l.tip() + c] - r[l.tipref() + c];
                e2 += d * d;
            }
            if e2.sqrt() >= within {
                self.last_bad = Some(t);
            }
            if self.first_time.is_none() {
                self.first_time = Some(t);
            }
        }
        self.last_row.copy_from_slice(r);
        self.samples += 1;
    }

    /// Samples added so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The summary of `built`'s run whose log (complete, decimated or
    /// empty: only its names are read) is `log`, failed with `error`.
    pub fn finish(&self, built: &Built, log: &Log, error: Option<&SimError>) -> Summary {
        let cfg = *built.runner.config();
        let t_end = if self.samples == 0 {
            0.0
        } else {
            self.last_row[Layout::T]
        };
        let time_to_within_s = match (self.within_m, self.last_bad) {
            (None, _) => None,
            (Some(_), None) => self.first_time,
            (Some(_), Some(t)) if t < t_end => Some(t + self.period),
            (Some(_), Some(_)) => None,
        };
        let status = match error {
            None => RunStatus::Ok,
            Some(SimError::Diverged { .. }) => RunStatus::Diverged,
            Some(SimError::Control { .. } | SimError::NonFiniteCommand { .. }) => RunStatus::ControllerFailed,
            Some(_) => RunStatus::Failed,
        };
        let final_parameters = if self.samples == 0 {
            Vec::new()
        } else {
            log.parameter_names()
                .iter()
                .enumerate()
                .map(|(i, n)| (n.to_string(), self.last_row[self.layout.params() + i]))
                .collect()
        };
        let excursions = built
            .runner
            .joint_limits()
            .map(|m| m.excursions())
            .unwrap_or_default();
        let mut warnings = built.warnings.clone();
        warnings.extend(excursions.iter().map(|e| format!("simulated state: {e}")));
        let mut per_joint = vec![0.0; self.layout.n];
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
            samples: self.samples,
            log_every: built.log_every.get(),
            joint_names: log.joint_names.clone(),
            all: self.all.finish(),
            first_half: self.first_half.finish(),
            second_half: self.second_half.finish(),
            parts: self.parts.iter().map(WindowAccumulator::finish).collect(),
            repeats: self.repeats.iter().map(WindowAccumulator::finish).collect(),
            after_settling: self.after_settling.as_ref().map(MetricsAccumulator::finish),
            settling_time_s: built.metrics.settling_time_s,
            windows: self.windows.iter().map(MetricsAccumulator::finish).collect(),
            time_to_within_s,
            final_parameters,
        }
    }
}

impl Observer for Summariser {
    fn on_sample(&mut self, _k: usize, _total: usize, row: &[f64]) {
        self.push(row);
    }
}

/// Feeds the summariser and the caller's observer.
struct Both<'a, O> {
    summary: &'a mut Summariser,
    other: &'a mut O,
}

impl<O: Observer> Observer for Both<'_, O> {
    fn on_sample(&mut self, k: usize, total: usize, row: &[f64]) {
        self.summary.push(row);
        self.other.on_sample(k, total, row);
    }
}

/// Runs an already built scenario. The summary is computed from every
/// sample as the run goes ([`Summariser`]); the log keeps what `[log]
/// every` says.
pub fn run_built<O: Observer>(built: &mut Built, observer: &mut O) -> Outcome {
    let mut summary = Summariser::new(built);
    let result = built.runner.run_observed(&mut Both {
        summary: &mut summary,
        other: observer,
    });
    let (log, error) = match result {
        Ok(log) => (log, None),
        Err(f) => (f.log, Some(f.error)),
    };
    let summary = summary.finish(built, &log, error.as_ref());
    Outcome { log, summary }
}
