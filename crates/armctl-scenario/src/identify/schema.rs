//! The identification scenario file (`armctl identify SCENARIO`): its own
//! typed schema, every table `deny_unknown_fields`. It shares `[robot]` and
//! `[plant]` with run scenarios (the same simulated arm, drives and
//! integrator), takes the tracking controller as a `kind`-tagged
//! `[tracking]` table (any controller kind of `[controller]`), and adds the
//! excitation, the measurement noise, the filter, the estimator and the
//! validation. `docs/identification.md` documents every key.

use crate::schema::{ControllerSpec, PerJoint, PlantSpec, RobotSpec};
use serde::Deserialize;

/// A whole identification scenario.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentifySpec {
    /// Name (default: the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text for the report.
    #[serde(default)]
    pub description: Option<String>,
    /// Seed of the measurement noise (the validation run uses `seed + 1`). Default 0.
    #[serde(default)]
    pub seed: u64,
    /// The arm (the nominal model: what the user knows before identifying).
    pub robot: RobotSpec,
    /// The simulated ("true") arm: integrator, drives, mass scale, payload.
    /// Its `sensors` table must stay empty: noise is `[noise]`.
    #[serde(default)]
    pub plant: PlantSpec,
    /// The excitation trajectory.
    #[serde(default)]
    pub excitation: ExcitationSpec,
    /// Measurement noise.
    #[serde(default)]
    pub noise: NoiseSpec,
    /// The controller that tracks the excitation (`kind` and settings as in
    /// a run scenario's `[controller]`).
    pub tracking: ControllerSpec,
    /// From measured positions to q, q̇, q̈.
    #[serde(default)]
    pub filter: FilterSpec,
    /// The estimator.
    #[serde(default)]
    pub estimator: EstimatorSpec,
    /// The validation run on a fresh trajectory.
    #[serde(default)]
    pub validation: ValidationSpec,
}

/// `[excitation]`: a finite Fourier series per joint, optimised for the
/// condition number of the base regressor
/// (`armctl_trajectory::optimise_excitation`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationSpec {
    /// Period of the series (s). Default 10.
    #[serde(default = "ten")]
    pub period_s: f64,
    /// Harmonics per joint. Default 5.
    #[serde(default = "five")]
    pub harmonics: usize,
    /// Length of the identification run in periods. Default 2.
    #[serde(default = "two")]
    pub periods: f64,
    /// |q̇| limit where the model gives none or a larger one (rad/s or m/s). Default 1.
    #[serde(default = "one")]
    pub velocity_limit: f64,
    /// |q̈| limit (rad/s² or m/s²). Default 3.
    #[serde(default = "three")]
    pub acceleration_limit: f64,
    /// Fraction of each joint's position range (about its middle) the
    /// trajectory may use, in (0, 1]. Default 1.
    #[serde(default = "one")]
    pub limits_scale: f64,
    /// Each joint's range is also cut to [−this, this] (rad or m), e.g. to
    /// keep an elbow off its stretched-out singularity. Default: none.
    #[serde(default)]
    pub position_bound: Option<f64>,
    /// Objective evaluations of the search. Default 150.
    #[serde(default = "evaluations")]
    pub evaluations: usize,
    /// Regressor instants per period in the condition number. Default 50.
    #[serde(default = "fifty")]
    pub samples: usize,
    /// Seed of the search. Default: the scenario's `seed`.
    #[serde(default)]
    pub search_seed: Option<u64>,
}

impl Default for ExcitationSpec {
    fn default() -> Self {
        ExcitationSpec {
            period_s: ten(),
            harmonics: five(),
            periods: two(),
            velocity_limit: one(),
            acceleration_limit: three(),
            limits_scale: one(),
            position_bound: None,
            evaluations: evaluations(),
            samples: fifty(),
            search_seed: None,
        }
    }
}

/// `[noise]`: the measurements the estimator sees. Positions and velocities
/// through the plant's sensor model (seeded), joint torques through a
/// torque sensor model here: τ_meas = τ_drive + N(0, σ_τ²), τ_drive the
/// torque the drive puts on the joint before friction (a torque source's
/// command, or G K_t i of a DC motor).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// σ of measured positions (rad on revolute joints, m on prismatic ones). Default 0.
    #[serde(default)]
    pub position_sigma: f64,
    /// σ of measured velocities (the tracking controller's; rad/s or m/s). Default 0.
    #[serde(default)]
    pub velocity_sigma: f64,
    /// σ of measured joint torques (N m or N), one or one per joint. Default 0.
    #[serde(default = "zero_per_joint")]
    pub torque_sigma: PerJoint,
    /// Encoder counts per revolution (revolute joints). Default: none.
    #[serde(default)]
    pub encoder_counts_per_rev: Option<u64>,
}

impl Default for NoiseSpec {
    fn default() -> Self {
        NoiseSpec {
            position_sigma: 0.0,
            velocity_sigma: 0.0,
            torque_sigma: zero_per_joint(),
            encoder_counts_per_rev: None,
        }
    }
}

/// Where q̇ and q̈ come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Derivatives {
    /// From the measured positions: zero-phase Butterworth low-pass, then
    /// central differences (default; what a real arm allows).
    #[default]
    Filtered,
    /// The simulator's true q and q̇, and q̈ of the true model at the logged
    /// joint torque: a check of the pipeline (noise-free recovery), not an
    /// experiment. Not with joint stops.
    Simulator,
}

/// `[filter]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterSpec {
    /// Default `"filtered"`.
    #[serde(default)]
    pub derivatives: Derivatives,
    /// Butterworth order (each pass). Default 4.
    #[serde(default = "four")]
    pub order: usize,
    /// Cut-off (Hz). Default 10.
    #[serde(default = "ten")]
    pub cutoff_hz: f64,
    /// Keep every N-th sample for the estimate. Default 10.
    #[serde(default = "ten_usize")]
    pub decimate: usize,
    /// Samples dropped at each end (s), where the filter's start-up and the
    /// one-sided differences are. Default 1.
    #[serde(default = "one")]
    pub trim_s: f64,
}

impl Default for FilterSpec {
    fn default() -> Self {
        FilterSpec {
            derivatives: Derivatives::default(),
            order: four(),
            cutoff_hz: ten(),
            decimate: ten_usize(),
            trim_s: one(),
        }
    }
}

/// Row weighting of the least squares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightingChoice {
    /// Per joint by 1/σ̂_j, iterated (default).
    #[default]
    PerJoint,
    /// Ordinary least squares.
    None,
}

/// `[estimator]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorSpec {
    /// Identify an armature (reflected rotor inertia) per joint. Default false.
    #[serde(default)]
    pub armature: bool,
    /// Identify viscous friction per joint. Default false.
    #[serde(default)]
    pub viscous: bool,
    /// Identify Coulomb friction per joint (regressor column sign q̇; the
    /// plant smooths it, `plant.coulomb_smoothing`). Default false.
    #[serde(default)]
    pub coulomb: bool,
    /// Default `"per_joint"`.
    #[serde(default)]
    pub weighting: WeightingChoice,
    /// Largest accepted condition number of the weighted base regressor. Default 1e8.
    #[serde(default)]
    pub max_condition: Option<f64>,
    /// The physically consistent fit.
    #[serde(default)]
    pub physical: PhysicalSpec,
}

/// `[estimator.physical]`: every body's pseudo-inertia PSD (log-Cholesky +
/// Levenberg–Marquardt, `armctl_estimation::identification`), pulled
/// towards a prior in the directions the data do not determine.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicalSpec {
    /// Run it. Default true.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Prior: the nominal model with every mass and inertia × this (the
    /// drive terms: the plant's drives' values × this). Default 1.
    #[serde(default = "one")]
    pub prior_mass_scale: f64,
    /// Weight of the prior. Default: the estimator's.
    #[serde(default)]
    pub prior_weight: Option<f64>,
    /// Iteration limit. Default: the estimator's.
    #[serde(default)]
    pub max_iterations: Option<usize>,
}

impl Default for PhysicalSpec {
    fn default() -> Self {
        PhysicalSpec {
            enabled: true,
            prior_mass_scale: one(),
            prior_weight: None,
            max_iterations: None,
        }
    }
}

/// `[validation]`: a fresh excitation (another search seed), simulated,
/// measured and filtered like the identification run (noise seed `seed + 1`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationSpec {
    /// Search seed of the fresh trajectory. Default 4242.
    #[serde(default = "validation_seed")]
    pub search_seed: u64,
    /// Objective evaluations of its search. Default 20.
    #[serde(default = "twenty")]
    pub evaluations: usize,
    /// Length in periods. Default 1.
    #[serde(default = "one")]
    pub periods: f64,
}

impl Default for ValidationSpec {
    fn default() -> Self {
        ValidationSpec {
            search_seed: validation_seed(),
            evaluations: twenty(),
            periods: one(),
        }
    }
}

fn zero_per_joint() -> PerJoint {
    PerJoint::All(0.0)
}
fn yes() -> bool {
    true
}
fn one() -> f64 {
    1.0
}
fn two() -> f64 {
    2.0
}
fn three() -> f64 {
    3.0
}
fn ten() -> f64 {
    10.0
}
fn four() -> usize {
    4
}
fn five() -> usize {
    5
}
fn ten_usize() -> usize {
    10
}
fn twenty() -> usize {
    20
}
fn fifty() -> usize {
    50
}
fn evaluations() -> usize {
    150
}
fn validation_seed() -> u64 {
    4242
}
