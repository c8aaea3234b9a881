//! The scenario file schema: typed serde structs and enums, every table
//! `deny_unknown_fields`, so a typo is an error with line and column.
//! Choices are enums (`integrator = "rk4"`, `epsilon = { constant = 0.1 }`),
//! most of them the owning crate's own types behind its `serde` feature;
//! `kind`-tagged tables ([`ControllerSpec`], [`ReferenceSpec`],
//! [`DriveSpec`]) hold the chosen kind's typed settings.
//! `docs/scenarios.md` is the reference for every key.

mod controller;
mod plant;
mod reference;

pub use controller::*;
pub use plant::*;
pub use reference::*;

use crate::error::Problem;
use serde::Deserialize;

/// A number or one number per joint.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PerJoint {
    /// The same value for every joint.
    All(f64),
    /// One value per joint, joint order.
    Each(Vec<f64>),
}

impl PerJoint {
    /// Expands to `n` values.
    pub fn expand(&self, n: usize) -> Result<Vec<f64>, Problem> {
        match self {
            PerJoint::All(v) => Ok(vec![*v; n]),
            PerJoint::Each(v) if v.len() == n => Ok(v.clone()),
            PerJoint::Each(v) => Err(Problem::WrongLength {
                expected: n,
                got: v.len(),
            }),
        }
    }
}

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name (default: the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text for reports.
    #[serde(default)]
    pub description: Option<String>,
    /// Seed of every random draw (sensor noise). Default 0.
    #[serde(default)]
    pub seed: u64,
    /// The arm.
    pub robot: RobotSpec,
    /// The simulated plant (true arm, drives, sensors, integrator).
    #[serde(default)]
    pub plant: PlantSpec,
    /// Start state.
    #[serde(default)]
    pub initial: InitialSpec,
    /// The controller.
    pub controller: ControllerSpec,
    /// What the arm should follow.
    pub reference: ReferenceSpec,
    /// Run length and safety limits.
    #[serde(default)]
    pub sim: SimSpec,
    /// Extra metrics windows.
    #[serde(default)]
    pub metrics: MetricsSpec,
}

/// `[robot]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Built-in name (`armctl_dynamics::robots::BUILT_IN`, plus `ur5`,
    /// `panda`) or a URDF path (relative to the scenario file).
    pub model: String,
    /// Tip frame name (default: the model's tip).
    #[serde(default)]
    pub tip: Option<String>,
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Start positions. Default: the joint reference at t = 0 (IK of the
    /// hand path's start), else zeros.
    #[serde(default)]
    pub q: Option<Vec<f64>>,
    /// Start velocities. Default: zero (at rest).
    #[serde(default)]
    pub qd: Option<Vec<f64>>,
    /// Added to the start positions (an initial error).
    #[serde(default)]
    pub q_offset: Option<Vec<f64>>,
}

/// What the runner does when `controller.period_s` is not a whole multiple of `plant.dt_s`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FractionalPeriod {
    /// Whole steps of dt plus one shorter step per interval (default).
    #[default]
    ShortLastStep,
    /// An error before the run.
    Reject,
}

/// `[sim]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSpec {
    /// Run length (s). Default: the reference's duration (moves, repeats and holds).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Runaway threshold on |q̇| (rad/s or m/s). Default 1000.
    #[serde(default)]
    pub max_speed: Option<f64>,
    /// Runaway threshold on |q| (rad or m). Default 1e4.
    #[serde(default)]
    pub max_position: Option<f64>,
    /// A period that is not a whole multiple of the plant step.
    #[serde(default)]
    pub fractional_period: FractionalPeriod,
}

/// `[metrics]`: extra windows in `summary.json` (whole run, halves and
/// per-part windows are always there).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// Metrics over `t ≥ settling_time_s` as `after_settling`.
    #[serde(default)]
    pub settling_time_s: Option<f64>,
    /// Extra windows `[t0, t1]` (s).
    #[serde(default)]
    pub windows_s: Option<Vec<[f64; 2]>>,
    /// Report the first time after which the hand error stays below this
    /// (m), as `time_to_within_s`.
    #[serde(default)]
    pub within_m: Option<f64>,
}
