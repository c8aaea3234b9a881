//! The multi-rate runner: a continuous plant stepped at `dt`, a digital
//! controller sampled every `T ≥ dt` with zero-order hold (and an optional
//! one-sample computation delay), a reference source, observers, a log.
//!
//! Per controller sample `k` (t_k = k T): measure → reference at t_k →
//! `Controller::step` → saturate to the plant's limits →
//! `Controller::applied` → log row → integrate to t_{k+1} holding the
//! applied input, in whole steps of `dt` plus, when `T` is not a whole
//! multiple of `dt` (16 ms over 2.5 ms), one shorter final step
//! ([`StepPlan`]; `RunConfig::allow_fractional_period = false` rejects that
//! instead). With `delay_samples = 1` the input applied over
//! [t_k, t_{k+1}) is the one computed at t_{k−1} (zero before the first).
//! After every plant step the state is checked for divergence and, when a
//! [`JointLimitMonitor`] is attached ([`Runner::with_joint_limits`]),
//! against the joint limits (the start state too). The log keeps every
//! sample, or every N-th from t = 0 plus the last one
//! ([`Runner::set_log_every`]); observers see every sample.
//! Nothing on this path allocates (proven by `tests/alloc.rs`).

use crate::error::{invalid, PlantError, SimError};
use crate::limits::JointLimitMonitor;
pub use crate::log::{Layout, Log};
use crate::plant::Plant;
pub use crate::reference::ReferenceSource;
use armctl_control::{Controller, Measurement, Reference};
use std::num::NonZeroUsize;

/// Timing and safety settings of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// Plant integration step (s).
    pub dt: f64,
    /// Simulated duration (s); samples at t = 0, T, …, ≤ duration.
    pub duration: f64,
    /// Computation delay in samples (0 or 1).
    pub delay_samples: u32,
    /// Runaway threshold on |q̇| (rad/s or m/s): beyond it the run stops as diverged.
    pub max_speed: f64,
    /// Runaway threshold on |q| (rad or m).
    pub max_position: f64,
    /// When `T` is not a whole multiple of `dt`: cover each controller
    /// interval with whole steps of `dt` plus one shorter final step (true,
    /// the default), or reject the setting (false).
    pub allow_fractional_period: bool,
}

impl RunConfig {
    /// `dt`, `duration`, no delay, runaway at 1000 rad/s or 1e4 rad.
    pub fn new(dt: f64, duration: f64) -> Self {
        RunConfig {
            dt,
            duration,
            delay_samples: 0,
            max_speed: 1e3,
            max_position: 1e4,
            allow_fractional_period: true,
        }
    }
}

/// How each controller interval is integrated: `full` steps of `dt`, then
/// one step of `remainder` s if it is non-zero (when `T/dt` is not whole).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    /// Whole plant steps of `dt` per interval.
    pub full: usize,
    /// Length of the final shorter step (0 = none).
    pub remainder: f64,
}

impl StepPlan {
    /// The plan for period `period` and plant step `dt` (`dt ≤ T`); with
    /// `allow_fractional` false a non-whole `T/dt` is an error.
    pub fn new(period: f64, dt: f64, allow_fractional: bool) -> Result<StepPlan, SimError> {
        match substeps(period, dt) {
            Ok(k) => Ok(StepPlan {
                full: k,
                remainder: 0.0,
            }),
            Err(SimError::InvalidSetting { what, .. }) if what == "period" && allow_fractional => {
                let full = (period / dt).floor() as usize;
                Ok(StepPlan {
                    full,
                    remainder: period - full as f64 * dt,
                })
            }
            Err(e) => Err(e),
        }
    }
    /// Plant steps per interval (including the short one).
    pub fn steps(&self) -> usize {
        self.full + usize::from(self.remainder > 0.0)
    }
}

/// Number of plant steps per controller period: `T / dt`, which must be a
/// whole number (to 1e-9 relative) and at least 1.
pub fn substeps(period: f64, dt: f64) -> Result<usize, SimError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(invalid(
            "dt",
            format!("plant step must be finite and > 0, got {dt}"),
        ));
    }
    if !(period.is_finite() && period > 0.0) {
        return Err(invalid(
            "period",
            format!("controller period must be finite and > 0, got {period}"),
        ));
    }
    if dt > period * (1.0 + 1e-9) {
        return Err(invalid(
            "dt",
            format!("plant step {dt} s is longer than the controller period {period} s"),
        ));
    }
    let k = (period / dt).round();
    if ((k * dt - period) / period).abs() > 1e-9 {
        return Err(invalid(
            "period",
            format!(
                "controller period {period} s is not a whole multiple of the plant step {dt} s \
                 (nearest: {} × dt = {} s)",
                k,
                k * dt
            ),
        ));
    }
    Ok(k as usize)
}

/// Rows a log keeps of `samples` controller samples when it keeps every
/// `every`-th from the first, plus the last ([`Runner::set_log_every`]).
pub fn logged_rows(samples: usize, every: usize) -> usize {
    let every = every.max(1);
    match samples {
        0 => 0,
        s => (s - 1) / every + 1 + usize::from((s - 1) % every != 0),
    }
}

/// Called by the runner as the run proceeds (argmin-style observers). Default: nothing.
pub trait Observer {
    /// After sample `k` of `total` was recorded (`row` is its log row, also
    /// when the log does not keep it: [`Runner::set_log_every`]).
    fn on_sample(&mut self, _k: usize, _total: usize, _row: &[f64]) {}
}

/// The do-nothing observer.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;
impl Observer for NoObserver {}

/// A failed run: the error and the log up to the failure.
#[derive(Debug, Clone)]
pub struct RunFailure {
    /// What went wrong (time step and joint named).
    pub error: SimError,
    /// Rows recorded before the failure.
    pub log: Log,
}

impl std::fmt::Display for RunFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({} samples logged)", self.error, self.log.len())
    }
}
impl std::error::Error for RunFailure {}

/// Plant + controller + reference, with preallocated buffers.
pub struct Runner<P, C, R> {
    /// The plant.
    pub plant: P,
    /// The controller.
    pub controller: C,
    /// The reference source.
    pub reference: R,
    config: RunConfig,
    plan: StepPlan,
    samples: usize,
    meas: Measurement,
    refs: Reference,
    command: Vec<f64>,
    applied: Vec<f64>,
    held: Vec<f64>,
    tau: Vec<f64>,
    row: Vec<f64>,
    q0: Vec<f64>,
    param_names: Vec<String>,
    log_every: usize,
    limits: Option<JointLimitMonitor>,
}

impl<P: Plant, C: Controller, R: ReferenceSource> Runner<P, C, R> {
    /// Checks dimensions, input kinds and timing; the plant's current state is the start.
    pub fn new(plant: P, controller: C, reference: R, config: RunConfig) -> Result<Self, SimError> {
        let n = plant.dof();
        // The controller's info is fixed for its life: checked here once,
        // never per step.
        let info = controller.info();
        if info.dof() != n {
            return Err(SimError::DimensionMismatch {
                what: format!("controller `{}` joints", info.name()),
                expected: n,
                got: info.dof(),
            });
        }
        if info.output() != plant.input_kind() {
            return Err(SimError::ActuationMismatch {
                controller: info.output(),
                plant: plant.input_kind(),
            });
        }
        if let Some(m) = reference.joint_dof() {
            if m != n {
                return Err(SimError::DimensionMismatch {
                    what: "joint reference".into(),
                    expected: n,
                    got: m,
                });
            }
        }
        match info.reference() {
            armctl_control::ReferenceKind::Joint if reference.joint_dof().is_none() => {
                return Err(invalid(
                    "reference",
                    format!("controller `{}` needs a joint reference", info.name()),
                ))
            }
            armctl_control::ReferenceKind::Cartesian if !reference.has_cartesian() => {
                return Err(invalid(
                    "reference",
                    format!("controller `{}` needs a Cartesian reference", info.name()),
                ))
            }
            _ => {}
        }
        let plan = StepPlan::new(info.period(), config.dt, config.allow_fractional_period)?;
        if !(config.duration.is_finite() && config.duration >= 0.0) {
            return Err(invalid(
                "duration",
                format!("must be finite and ≥ 0, got {}", config.duration),
            ));
        }
        if config.delay_samples > 1 {
            return Err(invalid("delay_samples", "must be 0 or 1"));
        }
        if !(config.max_speed > 0.0 && config.max_position > 0.0) {
            return Err(invalid("divergence thresholds", "must be > 0"));
        }
        let samples = (config.duration / info.period() + 1e-9).floor() as usize + 1;
        let param_names = controller.parameter_names();
        let layout = Layout {
            n,
            p: param_names.len(),
        };
        Ok(Runner {
            meas: Measurement::zeros(n),
            refs: reference.empty(),
            command: vec![0.0; n],
            applied: vec![0.0; n],
            held: vec![0.0; n],
            tau: vec![0.0; n],
            row: vec![0.0; layout.width()],
            q0: plant.q().to_vec(),
            param_names,
            log_every: 1,
            limits: None,
            plant,
            controller,
            reference,
            config,
            plan,
            samples,
        })
    }

    /// Checks the simulated joint positions against `monitor`'s limits at
    /// the start and after every plant step (the run is not stopped: the
    /// plant has no joint stops; read the findings from
    /// [`Runner::joint_limits`]). Errors if the monitor watches a different
    /// number of joints than the plant has.
    pub fn with_joint_limits(mut self, monitor: JointLimitMonitor) -> Result<Self, SimError> {
        let n = self.plant.dof();
        if monitor.dof() != n {
            return Err(SimError::DimensionMismatch {
                what: "joint-limit monitor".into(),
                expected: n,
                got: monitor.dof(),
            });
        }
        self.limits = Some(monitor);
        Ok(self)
    }

    /// The joint-limit monitor, with what it saw so far (None if none attached).
    pub fn joint_limits(&self) -> Option<&JointLimitMonitor> {
        self.limits.as_ref()
    }

    /// Number of controller samples the run will take.
    pub fn samples(&self) -> usize {
        self.samples
    }
    /// Keep every `every`-th sample in the log (t = 0, `every`·T, …) plus
    /// the last one, so a long run's log fits in memory; 1 (the default)
    /// keeps all. Observers still see every sample.
    pub fn set_log_every(&mut self, every: NonZeroUsize) {
        self.log_every = every.get();
    }
    /// Every how many samples the log keeps one.
    pub fn log_every(&self) -> usize {
        self.log_every
    }
    /// Rows the log of a complete run holds ([`logged_rows`]).
    pub fn logged_samples(&self) -> usize {
        logged_rows(self.samples, self.log_every)
    }
    /// The log's column names (as [`Runner::new_log`] would name them).
    pub fn log_columns(&self) -> Vec<String> {
        self.log_with_capacity(0).columns
    }
    /// How each controller interval is integrated.
    pub fn step_plan(&self) -> StepPlan {
        self.plan
    }
    /// The run settings.
    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// An empty log sized for this run (allocates; call before [`Runner::run_into`]).
    pub fn new_log(&self) -> Log {
        // one more: a failed run keeps the last sample it recorded
        self.log_with_capacity(self.logged_samples() + 1)
    }

    fn log_with_capacity(&self, rows: usize) -> Log {
        let n = self.plant.dof();
        let mut log = Log::new(
            (0..n).map(|i| self.plant.joint_name(i).to_string()).collect(),
            (0..n).map(|i| self.plant.is_prismatic(i)).collect(),
            &self.param_names,
            self.controller.info().name().to_string(),
            self.controller.info().period(),
            rows,
        );
        log.cartesian_reference = self.reference.has_cartesian();
        log.joint_reference = self.reference.joint_dof().is_some();
        log
    }

    /// Runs from the plant's current state; the log or the failure with the partial log.
    pub fn run(&mut self) -> Result<Log, Box<RunFailure>> {
        self.run_observed(&mut NoObserver)
    }

    /// [`Runner::run`] with an observer.
    pub fn run_observed<O: Observer>(&mut self, observer: &mut O) -> Result<Log, Box<RunFailure>> {
        let mut log = self.new_log();
        match self.run_into(&mut log, observer) {
            Ok(()) => Ok(log),
            Err(error) => Err(Box::new(RunFailure { error, log })),
        }
    }

    /// The allocation-free core: appends rows to `log` (from [`Runner::new_log`]).
    /// A run that fails keeps the last sample it recorded, kept or not by
    /// [`Runner::set_log_every`].
    pub fn run_into<O: Observer>(&mut self, log: &mut Log, observer: &mut O) -> Result<(), SimError> {
        let mut pending = false;
        let result = self.run_samples(log, observer, &mut pending);
        if pending {
            log.push_row(&self.row);
        }
        result
    }

    /// The sample loop; `pending` is set while `self.row` holds a recorded
    /// sample the log did not keep.
    fn run_samples<O: Observer>(
        &mut self,
        log: &mut Log,
        observer: &mut O,
        pending: &mut bool,
    ) -> Result<(), SimError> {
        let n = self.plant.dof();
        let l = log.layout;
        let period = self.controller.info().period();
        let dt = self.config.dt;
        let t_start = self.plant.time();
        self.held.fill(0.0);
        if let Some(m) = self.limits.as_mut() {
            m.observe(t_start, self.plant.q());
        }
        let mut step_index: u64 = 0;
        for k in 0..self.samples {
            let t = t_start + k as f64 * period;
            self.plant
                .measure(&mut self.meas)
                .map_err(|source| SimError::Plant { t, source })?;
            self.meas.t = t;
            self.reference.fill(t - t_start, &mut self.refs);
            let result = self.controller.step(&self.meas, &self.refs, &mut self.command);
            if let Err(source) = result {
                return Err(SimError::Control {
                    t,
                    sample: k as u64,
                    source,
                });
            }
            for i in 0..n {
                let lim = self.plant.input_limit(i);
                let u = self.command[i];
                if !u.is_finite() {
                    return Err(SimError::NonFiniteCommand {
                        t,
                        sample: k as u64,
                        joint: i,
                        joint_name: self.plant.joint_name(i).to_string(),
                        value: u,
                    });
                }
                self.applied[i] = u.clamp(-lim, lim);
            }
            self.controller.applied(&self.applied);
            // The input over [t_k, t_k+1).
            if self.config.delay_samples == 0 {
                self.held.copy_from_slice(&self.applied);
            }
            if let Err(source) = self.record(t, &l) {
                // the row is half overwritten: not a sample to keep
                *pending = false;
                return Err(SimError::Plant { t, source });
            }
            *pending = k % self.log_every != 0 && k + 1 != self.samples;
            if !*pending {
                log.push_row(&self.row);
            }
            observer.on_sample(k, self.samples, &self.row);
            if k + 1 == self.samples {
                break;
            }
            for j in 0..self.plan.steps() {
                let t_step = self.plant.time();
                let h = if j < self.plan.full {
                    dt
                } else {
                    self.plan.remainder
                };
                if let Err(source) = self.plant.step(&self.held, h) {
                    return Err(SimError::Dynamics {
                        t: t_step,
                        step: step_index,
                        source,
                    });
                }
                step_index += 1;
                self.check_state(step_index)?;
                if let Some(m) = self.limits.as_mut() {
                    m.observe(self.plant.time(), self.plant.q());
                }
            }
            self.plant.sync_time(t_start + (k + 1) as f64 * period);
            if self.config.delay_samples == 1 {
                self.held.copy_from_slice(&self.applied);
            }
        }
        Ok(())
    }

    fn check_state(&self, step: u64) -> Result<(), SimError> {
        let q = self.plant.q();
        let qd = self.plant.qd();
        for i in 0..q.len() {
            let (what, value) = if !q[i].is_finite() {
                ("non-finite position", q[i])
            } else if !qd[i].is_finite() {
                ("non-finite velocity", qd[i])
            } else if qd[i].abs() > self.config.max_speed {
                ("speed above the runaway threshold", qd[i])
            } else if q[i].abs() > self.config.max_position {
                ("position above the runaway threshold", q[i])
            } else {
                continue;
            };
            return Err(SimError::Diverged {
                t: self.plant.time(),
                step,
                joint: i,
                joint_name: self.plant.joint_name(i).to_string(),
                what: what.to_string(),
                value,
            });
        }
        Ok(())
    }

    fn record(&mut self, t: f64, l: &Layout) -> Result<(), PlantError> {
        let n = l.n;
        let row = &mut self.row;
        row[Layout::T] = t;
        row[l.q()..l.q() + n].copy_from_slice(self.plant.q());
        row[l.qd()..l.qd() + n].copy_from_slice(self.plant.qd());
        row[l.qm()..l.qm() + n].copy_from_slice(self.meas.q.as_slice());
        row[l.qdm()..l.qdm() + n].copy_from_slice(self.meas.qd.as_slice());
        match &self.refs.joint {
            Some(j) => {
                row[l.qref()..l.qref() + n].copy_from_slice(j.q.as_slice());
                row[l.qdref()..l.qdref() + n].copy_from_slice(j.qd.as_slice());
            }
            None => {
                // no joint reference: errors are measured from the start pose
                row[l.qref()..l.qref() + n].copy_from_slice(&self.q0);
                row[l.qdref()..l.qdref() + n].fill(0.0);
            }
        }
        let tip = self.plant.tip_pose();
        let p = tip.translation.vector;
        let r = tip.rotation;
        let tp = l.tip();
        row[tp..tp + 7].copy_from_slice(&[p.x, p.y, p.z, r.w, r.i, r.j, r.k]);
        let (pref, rref) = match (&self.refs.cartesian, &self.refs.joint) {
            (Some(c), _) => (c.position, c.orientation),
            (None, Some(j)) => {
                let pose = self.plant.tip_pose_at(j.q.as_slice())?;
                (pose.translation.vector, Some(pose.rotation))
            }
            (None, None) => {
                let pose = self.plant.tip_pose_at(&self.q0)?;
                (pose.translation.vector, Some(pose.rotation))
            }
        };
        let tr = l.tipref();
        let rot = rref.map_or([f64::NAN; 4], |r| [r.w, r.i, r.j, r.k]);
        let row = &mut self.row;
        row[tr..tr + 3].copy_from_slice(&[pref.x, pref.y, pref.z]);
        row[l.tipref_rot()..l.tipref_rot() + 4].copy_from_slice(&rot);
        row[l.u()..l.u() + n].copy_from_slice(&self.command);
        row[l.ua()..l.ua() + n].copy_from_slice(&self.applied);
        self.plant.joint_torques(&self.held, &mut self.tau)?;
        let row = &mut self.row;
        row[l.tau()..l.tau() + n].copy_from_slice(&self.tau);
        row[l.energy()] = self.plant.energy();
        self.controller.parameters(&mut self.row[l.params()..]);
        Ok(())
    }
}
