//! The scenario file schema: plain serde structs, every table
//! `deny_unknown_fields`, so a typo is an error with line and column.
//! `docs/scenarios.md` is the reference for every key.

use serde::{Deserialize, Serialize};

/// A number or one number per joint.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum PerJoint {
    /// The same value for every joint.
    All(f64),
    /// One value per joint, joint order.
    Each(Vec<f64>),
}

impl PerJoint {
    /// Expands to `n` values (error text if the list has the wrong length).
    pub fn expand(&self, n: usize) -> Result<Vec<f64>, String> {
        match self {
            PerJoint::All(v) => Ok(vec![*v; n]),
            PerJoint::Each(v) if v.len() == n => Ok(v.clone()),
            PerJoint::Each(v) => Err(format!("has {} entries, the robot has {n} joints", v.len())),
        }
    }
}

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Built-in name (`puma560`, `stanford`, `li_han_3dof`, `planar_2r`, `ur5`, `panda`) or a URDF path
    /// (relative to the scenario file).
    pub model: String,
    /// Tip frame name (default: the model's tip).
    #[serde(default)]
    pub tip: Option<String>,
}

/// `[plant]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Integration step (s). Default 0.0025.
    #[serde(default)]
    pub dt_s: Option<f64>,
    /// `rk4` (default), `semi_implicit_euler` or `rk45`.
    #[serde(default)]
    pub integrator: Option<String>,
    /// `rk45` relative tolerance (default 1e-8).
    #[serde(default)]
    pub rtol: Option<f64>,
    /// `rk45` absolute tolerance (default 1e-10).
    #[serde(default)]
    pub atol: Option<f64>,
    /// Payload at the tip (kg). At most one of `payload_kg`, `payload_lb`.
    #[serde(default)]
    pub payload_kg: Option<f64>,
    /// Payload at the tip (lb).
    #[serde(default)]
    pub payload_lb: Option<f64>,
    /// Payload offset in the tip frame (m). Default 0.
    #[serde(default)]
    pub payload_offset_m: Option<[f64; 3]>,
    /// Scale of every link's mass and inertia in the TRUE arm (model mismatch). Default 1.
    #[serde(default)]
    pub mass_scale: Option<f64>,
    /// Velocity scale of the smoothed Coulomb sign (rad/s or m/s). Default 0.05.
    #[serde(default)]
    pub coulomb_smoothing: Option<f64>,
    /// Drive train.
    #[serde(default)]
    pub drive: DriveSpec,
    /// Sensors.
    #[serde(default)]
    pub sensors: SensorSpec,
}

/// `[plant.drive]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// `torque` (ideal torque source, default) or `dc_motor` (voltage input).
    #[serde(default)]
    pub kind: Option<String>,
    /// Motor preset: `puma560` or `stanford` (required for `dc_motor` unless every constant is given;
    /// for `torque`, adds the preset's reflected rotor inertia and, with `friction`, its friction).
    #[serde(default)]
    pub motors: Option<String>,
    /// Include reflected viscous and Coulomb friction. Default: true for `dc_motor`, false for `torque`.
    #[serde(default)]
    pub friction: Option<bool>,
    /// Torque limit (N m / N) for `torque` drives. Default: the model's effort limits.
    #[serde(default)]
    pub torque_limit: Option<PerJoint>,
    /// Voltage limit (V) for `dc_motor`. Default 40.
    #[serde(default)]
    pub voltage_limit_v: Option<f64>,
    /// Overrides of the motor constants, per joint (SI, motor side).
    #[serde(default)]
    pub torque_constant: Option<PerJoint>,
    /// Back-EMF constant (V s/rad).
    #[serde(default)]
    pub back_emf: Option<PerJoint>,
    /// Armature resistance (Ω).
    #[serde(default)]
    pub resistance_ohm: Option<PerJoint>,
    /// Gear ratio (motor rad per joint rad or m).
    #[serde(default)]
    pub gear_ratio: Option<PerJoint>,
    /// Rotor inertia (kg m²).
    #[serde(default)]
    pub rotor_inertia: Option<PerJoint>,
    /// Viscous friction (N m s/rad).
    #[serde(default)]
    pub viscous: Option<PerJoint>,
    /// Coulomb friction for positive motion (N m, ≥ 0).
    #[serde(default)]
    pub coulomb_pos: Option<PerJoint>,
    /// Coulomb friction for negative motion (N m, ≤ 0).
    #[serde(default)]
    pub coulomb_neg: Option<PerJoint>,
}

/// `[plant.sensors]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// `none` (default, perfect) or `koivo_guo` (σ = 0.005 rad revolute, 0.05 in prismatic, on q and q̇).
    #[serde(default)]
    pub preset: Option<String>,
    /// Position noise σ on revolute joints (rad).
    #[serde(default)]
    pub position_sigma_revolute_rad: Option<f64>,
    /// Position noise σ on prismatic joints (m).
    #[serde(default)]
    pub position_sigma_prismatic_m: Option<f64>,
    /// Position noise σ on prismatic joints (in).
    #[serde(default)]
    pub position_sigma_prismatic_in: Option<f64>,
    /// Velocity noise σ on revolute joints (rad/s).
    #[serde(default)]
    pub velocity_sigma_revolute_rad_s: Option<f64>,
    /// Velocity noise σ on prismatic joints (m/s).
    #[serde(default)]
    pub velocity_sigma_prismatic_m_s: Option<f64>,
    /// Velocity noise σ on prismatic joints (in/s).
    #[serde(default)]
    pub velocity_sigma_prismatic_in_s: Option<f64>,
    /// Encoder counts per revolution (revolute joints; quantises measured q). 0 = none.
    #[serde(default)]
    pub encoder_counts_per_rev: Option<u64>,
    /// Encoder resolution of prismatic joints (m). 0 = none.
    #[serde(default)]
    pub encoder_resolution_m: Option<f64>,
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Start positions. Default: the joint reference at t = 0 (IK of the hand path's start), else zeros.
    #[serde(default)]
    pub q: Option<Vec<f64>>,
    /// Start velocities. Default: zero (at rest).
    #[serde(default)]
    pub qd: Option<Vec<f64>>,
    /// Added to the start positions (an initial error).
    #[serde(default)]
    pub q_offset: Option<Vec<f64>>,
}

/// `[controller]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// `koivo_guo_siso`, `koivo_guo_mimo`, `li_han`, `joint_pd`, `pd_gravity`,
    /// `computed_torque`, `rmrc`, `osc`.
    pub kind: String,
    /// Sample period T (s); a whole multiple of `plant.dt_s`.
    pub period_s: f64,
    /// Computation delay (0 or 1 sample). Default 0.
    #[serde(default)]
    pub delay_samples: Option<u32>,
    /// `none` (default), `torque_to_voltage` (a torque law through the inverse motor model)
    /// or `voltage_to_torque` (a voltage law driving a torque plant through a current-mode amplifier model, τ = G K_t u / R).
    #[serde(default)]
    pub adapter: Option<String>,
    /// Motor preset the `voltage_to_torque` adapter emulates (default: `plant.drive.motors`).
    #[serde(default)]
    pub adapter_motors: Option<String>,
    /// Or the `voltage_to_torque` amplifier gain directly, per joint (N m/V or N/V).
    #[serde(default)]
    pub adapter_torque_per_volt: Option<PerJoint>,
    /// The model a model-based controller uses: `nominal` (default: no payload, no mass scale)
    /// or `true` (the plant's own).
    #[serde(default)]
    pub model: Option<String>,
    /// Koivo–Guo settings (`koivo_guo_siso`, `koivo_guo_mimo`).
    #[serde(default)]
    pub stc: Option<StcSpec>,
    /// Li–Han settings.
    #[serde(default)]
    pub li_han: Option<LiHanSpec>,
    /// Joint gains (`joint_pd`, `pd_gravity`, `computed_torque`).
    #[serde(default)]
    pub pd: Option<PdSpec>,
    /// Resolved-rate settings.
    #[serde(default)]
    pub rmrc: Option<RmrcSpec>,
    /// Operational-space settings.
    #[serde(default)]
    pub osc: Option<OscSpec>,
}

/// `[controller.stc]`: Koivo–Guo self-tuning control; unset keys come from `preset`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StcSpec {
    /// `guarded` (default: the project's safe settings) or `paper_literal`.
    #[serde(default)]
    pub preset: Option<String>,
    /// Forgetting factor μ ∈ (0, 1].
    #[serde(default)]
    pub forgetting: Option<f64>,
    /// SISO θ̂(0) = [â², b̂⁰, b̂¹, ĥ].
    #[serde(default)]
    pub initial_estimate: Option<[f64; 4]>,
    /// MIMO initial diagonal of Â₂.
    #[serde(default)]
    pub initial_a2: Option<f64>,
    /// MIMO initial b̂⁰.
    #[serde(default)]
    pub initial_b0: Option<f64>,
    /// P(0) = this · I.
    #[serde(default)]
    pub initial_covariance: Option<f64>,
    /// `default` (bounded covariance, reset on breakdown) or `none` (paper).
    #[serde(default)]
    pub guards: Option<String>,
    /// Known sign of b⁰ per joint (+1 / −1).
    #[serde(default)]
    pub b0_sign: Option<PerJoint>,
    /// Floor on |b̂⁰| (0 = no projection).
    #[serde(default)]
    pub b0_floor: Option<f64>,
    /// `b0_squared` (paper), `zero`, or `constant` (with `epsilon_value`).
    #[serde(default)]
    pub epsilon: Option<String>,
    /// ε for `epsilon = "constant"`.
    #[serde(default)]
    pub epsilon_value: Option<f64>,
    /// Position-correction gain c (0.5 in the paper).
    #[serde(default)]
    pub position_gain: Option<f64>,
    /// `nominal` (papers.md *use*) or `literal`.
    #[serde(default)]
    pub velocity_reference: Option<String>,
    /// |u| ≤ this (V). Default: the plant's voltage limit.
    #[serde(default)]
    pub voltage_limit_v: Option<f64>,
    /// Regress on the applied (saturated) u.
    #[serde(default)]
    pub regress_on_applied: Option<bool>,
    /// `error` or `zero_command` at 0/0.
    #[serde(default)]
    pub on_degenerate: Option<String>,
    /// MIMO joint groups (0-based); default `[[0,1,2],[3,4,5]]`.
    #[serde(default)]
    pub groups: Option<Vec<Vec<usize>>>,
    /// MIMO input weight R: `group_frobenius_squared` (default), `per_joint_squared`, `constant`.
    #[serde(default)]
    pub weight: Option<String>,
    /// R for `weight = "constant"`.
    #[serde(default)]
    pub weight_value: Option<f64>,
}

/// `[controller.li_han]`: Li–Han (14) with a constant or the nonlinear gain (18).
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LiHanSpec {
    /// `constant` (with `beta`) or `nonlinear` (β = k (1 + 1/(c + ‖ΔX‖)), default k = 300, c = 0.07: (18)).
    #[serde(default)]
    pub gain: Option<String>,
    /// Constant β (N/m).
    #[serde(default)]
    pub beta: Option<f64>,
    /// Nonlinear k (N/m).
    #[serde(default)]
    pub k: Option<f64>,
    /// Nonlinear c (m).
    #[serde(default)]
    pub c: Option<f64>,
    /// K_d per joint (N m s/rad). Required.
    #[serde(default)]
    pub joint_damping: Option<PerJoint>,
    /// Extra task-space damping (NOT in the paper). Default 0.
    #[serde(default)]
    pub task_damping: Option<f64>,
    /// `model` (default: G(q) from the controller's model) or `none`.
    #[serde(default)]
    pub gravity: Option<String>,
}

/// `[controller.pd]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PdSpec {
    /// Position gains (N m/rad for PD; 1/s² for computed torque).
    pub kp: PerJoint,
    /// Velocity gains (N m s/rad for PD; 1/s for computed torque).
    pub kv: PerJoint,
}

/// `[controller.rmrc]`: resolved-rate motion control.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RmrcSpec {
    /// Task-space position gain (1/s).
    pub task_gain: f64,
    /// Damped-least-squares λ.
    #[serde(default)]
    pub damping: Option<f64>,
    /// Joint velocity-servo gains.
    pub kp: PerJoint,
    /// Joint velocity-servo damping.
    pub kv: PerJoint,
    /// Add G(q). Default true.
    #[serde(default)]
    pub gravity: Option<bool>,
}

/// `[controller.osc]`: operational-space control.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OscSpec {
    /// Task stiffness (1/s²).
    pub kp: f64,
    /// Task damping (1/s).
    pub kv: f64,
    /// λ² added before inverting Λ⁻¹. Default 1e-6.
    #[serde(default)]
    pub damping: Option<f64>,
    /// Null-space damping. Default 0.
    #[serde(default)]
    pub null_damping: Option<f64>,
}

/// `[reference]`: a hand path (converted by IK where the controller needs joints) or a joint path.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Path name: `koivo_guo_line`, `koivo_guo_circle`, `li_han_curve17`, `li_han_smooth_curve`,
    /// `li_han_line`, `li_han_triangle`, `li_han_moving_target`, `line`, `polyline`,
    /// `joint_setpoint`, `joint_quintic`.
    pub path: String,
    /// What the controller gets: `auto` (default: what it reads; a hand path is always also logged),
    /// `joint` (IK-converted), `cartesian`, `both`.
    #[serde(default)]
    pub provide: Option<String>,
    /// Hold at the end for this long (s). Default 0.
    #[serde(default)]
    pub hold_s: Option<f64>,
    /// Hold as long as the move took (Koivo–Guo runs). Default false.
    #[serde(default)]
    pub hold_as_long_as_move: Option<bool>,
    /// Repeat the move this many times. Default 1.
    #[serde(default)]
    pub repeats: Option<usize>,
    /// Each repeat goes out and comes back. Default false.
    #[serde(default)]
    pub out_and_back: Option<bool>,
    /// Slow down (> 1) or speed up (< 1) the path's time law.
    #[serde(default)]
    pub time_scale: Option<f64>,
    /// Time-scale so the peak hand speed is this (m/s).
    #[serde(default)]
    pub peak_speed_m_s: Option<f64>,
    /// Hand speed (m/s) for paths defined by speed (`li_han_smooth_curve`, `li_han_line`, `li_han_triangle`, `polyline`).
    #[serde(default)]
    pub speed_m_s: Option<f64>,
    /// Which of a family (`li_han_line`: 0, 1, 2 — the last through the singular origin).
    #[serde(default)]
    pub index: Option<usize>,
    /// Origin of the path's frame in the robot's base frame (m). Default: the path's own (papers.md).
    #[serde(default)]
    pub origin_m: Option<[f64; 3]>,
    /// `line`: start (m).
    #[serde(default)]
    pub from_m: Option<[f64; 3]>,
    /// `line`: end (m).
    #[serde(default)]
    pub to_m: Option<[f64; 3]>,
    /// `polyline`: corner points (m).
    #[serde(default)]
    pub points_m: Option<Vec<[f64; 3]>>,
    /// Move duration (s) for `line`, `joint_quintic`.
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// `joint_setpoint` / `joint_quintic` target.
    #[serde(default)]
    pub q_target: Option<Vec<f64>>,
    /// `joint_quintic` start (default: `initial.q` or zeros).
    #[serde(default)]
    pub q_start: Option<Vec<f64>>,
    /// IK: the joint configuration to start the hand path's IK from (seed). Default: the robot's home.
    #[serde(default)]
    pub ik_seed: Option<Vec<f64>>,
}

/// `[sim]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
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
    /// When `controller.period_s` is not a whole multiple of `plant.dt_s`:
    /// `short_last_step` (default: whole steps of dt plus one shorter step per
    /// interval) or `reject` (an error).
    #[serde(default)]
    pub fractional_period: Option<String>,
}

/// `[metrics]`: extra windows in `summary.json` (whole run, halves and per-part windows are always there).
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// Metrics over `t ≥ settling_time_s` as `after_settling`.
    #[serde(default)]
    pub settling_time_s: Option<f64>,
    /// Extra windows `[t0, t1]` (s).
    #[serde(default)]
    pub windows_s: Option<Vec<[f64; 2]>>,
    /// Report the first time after which the hand error stays below this (m), as `time_to_within_s`.
    #[serde(default)]
    pub within_m: Option<f64>,
}
