//! From a parsed [`Scenario`](crate::Scenario) to runnable parts, by
//! concern: the robot and its true (perturbed) model ([`robot`]), the plant
//! with its drives and sensors ([`plant`]), the controller with its adapter
//! ([`controller`]; built-in kinds and the ones registered on the
//! [`Builder`]), and the reference with the start state ([`reference`]).
//! Every value the scenario layer owns is checked here; a value a
//! constructor checks (gains, periods, drives, sensors, timing) is left to
//! that constructor and its error kept as the source.

mod controller;
mod plant;
mod reference;
pub(crate) mod robot;
mod warnings;

pub use controller::{BoxedController, ControllerContext, ControllerFactory};

use crate::error::{at, Problem, ScenarioError};
use crate::schema::{FractionalPeriod, MetricsSpec};
use crate::Loaded;
use armctl_dynamics::Model;
use armctl_sim::{Plant, RigidBodyPlant, RunConfig, Runner, SimError, TrajectoryReference};
use std::collections::BTreeMap;
use std::sync::Arc;

/// The runner type scenarios build.
pub type ScenarioRunner = Runner<RigidBodyPlant, BoxedController, TrajectoryReference>;

/// A labelled time window of the reference (a move, a hold, a segment).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Part {
    /// Label (`out 1`, `hold`, `segment 2`, …).
    pub label: String,
    /// Start (s).
    pub t0: f64,
    /// End (s).
    pub t1: f64,
}

/// Everything a run needs, built and checked.
pub struct Built {
    /// Scenario name.
    pub name: String,
    /// The runner (plant at its start state).
    pub runner: ScenarioRunner,
    /// The true model (payload and perturbation included).
    pub true_model: Model,
    /// Windows of the reference parts.
    pub parts: Vec<Part>,
    /// Repeat windows (out-and-back cycles), when `repeats > 1`.
    pub repeats: Vec<Part>,
    /// Metrics settings.
    pub metrics: MetricsSpec,
    /// Duration of the reference (moves + holds) (s).
    pub reference_duration: f64,
    /// Findings that do not stop the run (e.g. a reference beyond joint limits).
    pub warnings: Vec<String>,
    /// The log keeps every `log_every`-th sample (`[log] every`; the
    /// runner is set so).
    pub log_every: std::num::NonZeroUsize,
}

impl std::fmt::Debug for Built {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Built")
            .field("name", &self.name)
            .field("parts", &self.parts)
            .field("reference_duration", &self.reference_duration)
            .finish_non_exhaustive()
    }
}

/// Builds scenarios: the built-in controllers, plus the controller kinds
/// registered with [`Builder::register_controller`] (a user's own
/// controller, defined outside this workspace, run from a scenario file).
#[derive(Clone, Default)]
pub struct Builder {
    controllers: BTreeMap<String, Arc<ControllerFactory>>,
}

impl std::fmt::Debug for Builder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Builder")
            .field("registered", &self.controllers.keys().collect::<Vec<_>>())
            .finish()
    }
}

impl Builder {
    /// A builder with the built-in controllers only.
    pub fn new() -> Self {
        Builder::default()
    }

    /// Registers `factory` for `[controller] kind = "<kind>"`. It is called
    /// with the rest of `[controller]` (everything but `kind` and the shared
    /// keys `period_s`, `delay_samples`, `adapter`, `model`) and the
    /// [`ControllerContext`] (the controller's model, period, the plant's
    /// input kind and voltage limit); the adapter and every check after it
    /// apply to its controller as to a built-in one.
    ///
    /// A built-in kind, a kind already registered, or one that is not
    /// snake_case is an error.
    pub fn register_controller<F>(&mut self, kind: &str, factory: F) -> Result<&mut Self, ScenarioError>
    where
        F: Fn(
                &crate::schema::CustomSettings,
                &ControllerContext<'_>,
            ) -> Result<BoxedController, Box<dyn std::error::Error + Send + Sync>>
            + Send
            + Sync
            + 'static,
    {
        use crate::error::RegistrationProblem as P;
        let fail = |reason| {
            Err(ScenarioError::Registration {
                kind: kind.to_string(),
                reason,
            })
        };
        let snake = !kind.is_empty()
            && kind
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !snake {
            return fail(P::BadName);
        }
        if crate::schema::BuiltinController::kinds().contains(&kind) {
            return fail(P::BuiltIn);
        }
        if self.controllers.contains_key(kind) {
            return fail(P::AlreadyRegistered);
        }
        self.controllers.insert(kind.to_string(), Arc::new(factory));
        Ok(self)
    }

    /// The registered kinds.
    pub fn registered(&self) -> Vec<String> {
        self.controllers.keys().cloned().collect()
    }

    /// Builds every part of a scenario, checking it all before the run.
    pub fn build(&self, loaded: &Loaded) -> Result<Built, ScenarioError> {
        let sc = &loaded.scenario;
        let name = sc.name.clone().unwrap_or_else(|| "scenario".into());
        let nominal = robot::model(loaded)?;
        let truth = robot::true_model(&nominal, &sc.plant)?;
        let mut plant = plant::build(&truth, &sc.plant, sc.seed)?;
        let c = &sc.controller;
        let ctl_model = match c.model {
            crate::schema::ModelChoice::Nominal => &nominal,
            crate::schema::ModelChoice::True => &truth,
        };
        let controller = controller::build(self, c, ctl_model, &plant)?;
        let refs = reference::build(&sc.reference, &sc.initial, &nominal, &controller, c.period_s)?;
        let controller = controller::reset_at_repeats(controller, c.reset_at_repeats, &refs.repeats)?;
        plant
            .plant
            .set_state(0.0, &refs.q0, &refs.qd0)
            .map_err(at("initial"))?;
        let config = run_config(sc, sc.plant.dt_s, refs.duration)?;
        check_metrics(&sc.metrics)?;
        let stops = plant.plant.joint_stops().is_some();
        let warnings = warnings::run_warnings(
            &nominal,
            &refs.reference,
            refs.conversion.as_ref(),
            (config.duration, c.period_s),
            stops,
        );
        // the simulated state is checked against the joint limits on every
        // plant step (with or without stops; excursions are reported)
        let limits = armctl_sim::JointLimitMonitor::for_model(&truth).with_stops(stops);
        let mut runner = Runner::new(plant.plant, controller, refs.reference, config)
            .and_then(|r| r.with_joint_limits(limits))
            .map_err(runner_error)?;
        runner.set_log_every(sc.log.every);
        Ok(Built {
            name,
            runner,
            true_model: truth,
            parts: refs.parts,
            repeats: refs.repeats,
            metrics: sc.metrics.clone(),
            reference_duration: refs.duration,
            warnings,
            log_every: sc.log.every,
        })
    }
}

/// The robot a scenario names in `[robot]` (built-in or URDF, its tip
/// applied), without building the rest: e.g. to learn its joint count.
pub fn robot_model(loaded: &Loaded) -> Result<Model, ScenarioError> {
    robot::model(loaded)
}

/// Builds a scenario with the built-in controllers ([`Builder::build`]).
pub fn build(loaded: &Loaded) -> Result<Built, ScenarioError> {
    Builder::new().build(loaded)
}

fn run_config(sc: &crate::Scenario, dt: f64, reference_duration: f64) -> Result<RunConfig, ScenarioError> {
    let s = &sc.sim;
    let duration = match s.duration_s {
        Some(d) => d,
        None if reference_duration > 0.0 => reference_duration,
        None => return Err(ScenarioError::invalid("sim.duration_s", Problem::NoDuration)),
    };
    let mut config = RunConfig::new(dt, duration);
    config.delay_samples = sc.controller.delay_samples;
    config.allow_fractional_period = s.fractional_period == FractionalPeriod::ShortLastStep;
    if let Some(v) = s.max_speed {
        config.max_speed = v;
    }
    if let Some(v) = s.max_position {
        config.max_position = v;
    }
    Ok(config)
}

/// The runner's own checks, named by the scenario key they come from.
fn runner_error(e: SimError) -> ScenarioError {
    let key = match &e {
        SimError::InvalidSetting { what, .. } => match what.as_str() {
            "dt" => "plant.dt_s",
            "period" => "controller.period_s",
            "delay_samples" => "controller.delay_samples",
            "duration" => "sim.duration_s",
            "divergence thresholds" => "sim.max_speed",
            _ => "scenario",
        },
        SimError::ActuationMismatch { .. } => "controller.adapter",
        _ => "scenario",
    };
    ScenarioError::rejected(key, e)
}

fn check_metrics(m: &MetricsSpec) -> Result<(), ScenarioError> {
    if let Some(t) = m.settling_time_s {
        if !(t.is_finite() && t >= 0.0) {
            return Err(ScenarioError::invalid(
                "metrics.settling_time_s",
                Problem::Negative(t),
            ));
        }
    }
    if let Some(w) = m.within_m {
        if !(w.is_finite() && w > 0.0) {
            return Err(ScenarioError::invalid(
                "metrics.within_m",
                Problem::NotPositive(w),
            ));
        }
    }
    for (i, w) in m.windows_s.iter().flatten().enumerate() {
        if !(w[0].is_finite() && w[1].is_finite() && w[0] <= w[1]) {
            return Err(ScenarioError::invalid(
                format!("metrics.windows_s[{i}]"),
                Problem::BadWindow,
            ));
        }
    }
    Ok(())
}

/// A per-joint setting expanded to `n` values.
pub(crate) fn per_joint(key: &str, v: &crate::schema::PerJoint, n: usize) -> Result<Vec<f64>, ScenarioError> {
    v.expand(n).map_err(|p| ScenarioError::invalid(key, p))
}

/// A list that must have one entry per joint.
pub(crate) fn joint_list(key: &str, v: &[f64], n: usize) -> Result<Vec<f64>, ScenarioError> {
    if v.len() != n {
        return Err(ScenarioError::invalid(
            key,
            Problem::WrongLength {
                expected: n,
                got: v.len(),
            },
        ));
    }
    Ok(v.to_vec())
}
