//! From a parsed [`Scenario`] to runnable parts: the true model and plant,
//! the controller (with its own nominal model and an adapter where the
//! command kind needs one), the reference (hand path and/or joint path,
//! repeats and holds, IK conversion) and the run settings. Every check
//! happens here, before anything runs.

use crate::invalid;
use crate::schema::*;
use crate::Loaded;
use armctl_control as ctl;
use armctl_control::{Actuation, Controller, ReferenceKind};
use armctl_dynamics::{robots, JointType, Model};
use armctl_sim::adapter::VoltageToTorque;
use armctl_sim::drive::{presets, DcMotor, JointDrive};
use armctl_sim::integrator::Integrator;
use armctl_sim::plant::{RigidBodyPlant, SensorModel};
use armctl_sim::reference::{JointSetpoint, SharedJoint, TimeScaled, TrajectoryReference};
use armctl_sim::runner::{RunConfig, Runner};
use armctl_sim::units::{inches, pounds};
use armctl_sim::SimError;
use armctl_trajectory::{self as traj, compose::SharedPath, CartesianTrajectory, JointTrajectory};
use nalgebra::{DVector, Vector3};
use std::sync::Arc;

/// Drives, the plant's input kind, and the motors (if any).
type DriveSetup = (Vec<JointDrive>, Actuation, Option<Vec<DcMotor>>);
/// A hand path, its part windows, and a default start (Some = the arm's home).
type HandMove = (SharedPath, Vec<Part>, Option<Vec<f64>>);

/// The controller type scenarios build.
pub type BoxedController = Box<dyn Controller + Send>;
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

fn finite(what: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(invalid(what, format!("must be finite, got {v}")))
    }
}
fn positive(what: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(what, format!("must be finite and > 0, got {v}")))
    }
}
fn non_negative(what: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(invalid(what, format!("must be finite and ≥ 0, got {v}")))
    }
}
fn per_joint(what: &str, v: &PerJoint, n: usize) -> Result<Vec<f64>, SimError> {
    let out = v.expand(n).map_err(|m| invalid(what, m))?;
    if let Some(i) = out.iter().position(|x| !x.is_finite()) {
        return Err(invalid(format!("{what}[{i}]"), "must be finite"));
    }
    Ok(out)
}
fn one_of<'a>(
    what: &str,
    v: Option<&'a str>,
    default: &'a str,
    allowed: &[&str],
) -> Result<&'a str, SimError> {
    let v = v.unwrap_or(default);
    if allowed.contains(&v) {
        Ok(v)
    } else {
        Err(invalid(
            what,
            format!("unknown value `{v}` (expected one of: {})", allowed.join(", ")),
        ))
    }
}
fn ctl_err(what: &str) -> impl Fn(ctl::ControlError) -> SimError + '_ {
    move |e| invalid(what, e.to_string())
}
fn traj_err(what: &str) -> impl Fn(traj::TrajectoryError) -> SimError + '_ {
    move |e| invalid(what, e.to_string())
}

/// The robot named in `[robot]` (URDF paths relative to the scenario file).
pub fn robot_model(loaded: &Loaded) -> Result<Model, SimError> {
    let spec = &loaded.scenario.robot;
    // Built-ins (ur5 and panda included) are embedded in armctl-dynamics:
    // an installed binary needs no source tree.
    let model = if robots::BUILT_IN.contains(&spec.model.as_str()) {
        robots::by_name(&spec.model)
    } else {
        let path = loaded.base_dir.join(&spec.model);
        if !path.is_file() && !spec.model.ends_with(".urdf") && !spec.model.contains('/') {
            return Err(invalid(
                "robot.model",
                format!(
                    "unknown robot `{}` (built-ins: {}; or a URDF path)",
                    spec.model,
                    robots::BUILT_IN.join(", ")
                ),
            ));
        }
        Model::from_urdf_file(&path)
    }
    .map_err(|e| invalid("robot.model", e.to_string()))?;
    match &spec.tip {
        Some(tip) => model
            .with_tip(tip)
            .map_err(|e| invalid("robot.tip", e.to_string())),
        None => Ok(model),
    }
}

fn is_prismatic(model: &Model) -> Vec<bool> {
    model
        .joints()
        .iter()
        .map(|j| matches!(j.joint_type, JointType::Prismatic { .. }))
        .collect()
}

fn true_model(nominal: &Model, p: &PlantSpec) -> Result<Model, SimError> {
    let payload = match (p.payload_kg, p.payload_lb) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                "plant.payload_kg",
                "give at most one of `payload_kg` and `payload_lb`",
            ))
        }
        (Some(kg), None) => non_negative("plant.payload_kg", kg)?,
        (None, Some(lb)) => pounds(non_negative("plant.payload_lb", lb)?),
        (None, None) => 0.0,
    };
    let scale = positive("plant.mass_scale", p.mass_scale.unwrap_or(1.0))?;
    let mut m = nominal.clone();
    if scale != 1.0 {
        m = m
            .scale_masses(scale)
            .map_err(|e| invalid("plant.mass_scale", e.to_string()))?;
    }
    if payload > 0.0 {
        let off = p.payload_offset_m.unwrap_or([0.0; 3]);
        for (i, v) in off.iter().enumerate() {
            finite(&format!("plant.payload_offset_m[{i}]"), *v)?;
        }
        m = m
            .with_payload(payload, Vector3::from(off))
            .map_err(|e| invalid("plant.payload", e.to_string()))?;
    }
    Ok(m)
}

/// The motors of `[plant.drive]` (preset plus overrides), one per joint.
pub fn motors(d: &DriveSpec, n: usize) -> Result<Option<Vec<DcMotor>>, SimError> {
    let mut base: Option<Vec<DcMotor>> = match d.motors.as_deref() {
        None => None,
        Some(name) => Some(presets::by_name(name, n).map_err(|m| invalid("plant.drive.motors", m))?),
    };
    let overrides: [(&str, &Option<PerJoint>); 8] = [
        ("torque_constant", &d.torque_constant),
        ("back_emf", &d.back_emf),
        ("resistance_ohm", &d.resistance_ohm),
        ("gear_ratio", &d.gear_ratio),
        ("rotor_inertia", &d.rotor_inertia),
        ("viscous", &d.viscous),
        ("coulomb_pos", &d.coulomb_pos),
        ("coulomb_neg", &d.coulomb_neg),
    ];
    for (key, v) in overrides {
        let Some(v) = v else { continue };
        let vals = per_joint(&format!("plant.drive.{key}"), v, n)?;
        let ms = base.get_or_insert_with(|| {
            vec![
                DcMotor {
                    torque_constant: f64::NAN,
                    back_emf: f64::NAN,
                    resistance: f64::NAN,
                    gear_ratio: f64::NAN,
                    rotor_inertia: 0.0,
                    viscous: 0.0,
                    coulomb: (0.0, 0.0),
                };
                n
            ]
        });
        for (m, x) in ms.iter_mut().zip(vals) {
            match key {
                "torque_constant" => m.torque_constant = x,
                "back_emf" => m.back_emf = x,
                "resistance_ohm" => m.resistance = x,
                "gear_ratio" => m.gear_ratio = x,
                "rotor_inertia" => m.rotor_inertia = x,
                "viscous" => m.viscous = x,
                "coulomb_pos" => m.coulomb.0 = x,
                _ => m.coulomb.1 = x,
            }
        }
    }
    if let Some(ms) = &base {
        for (j, m) in ms.iter().enumerate() {
            m.validate(j).map_err(|e| {
                invalid(
                    "plant.drive",
                    format!("{e} (give a `motors` preset or every constant)"),
                )
            })?;
        }
    }
    Ok(base)
}

fn drives(model: &Model, d: &DriveSpec) -> Result<DriveSetup, SimError> {
    let n = model.nv();
    let kind = one_of(
        "plant.drive.kind",
        d.kind.as_deref(),
        "torque",
        &["torque", "dc_motor"],
    )?;
    let motors = motors(d, n)?;
    match kind {
        "torque" => {
            if d.voltage_limit_v.is_some() {
                return Err(invalid(
                    "plant.drive.voltage_limit_v",
                    "only for `kind = \"dc_motor\"`",
                ));
            }
            let limits = match &d.torque_limit {
                Some(l) => per_joint("plant.drive.torque_limit", l, n)?,
                None => model.joints().iter().map(|j| j.limits.effort).collect(),
            };
            let friction = d.friction.unwrap_or(false);
            let mut out = Vec::with_capacity(n);
            for i in 0..n {
                let lim = limits[i];
                if lim.is_nan() || lim <= 0.0 {
                    return Err(invalid(
                        format!("plant.drive.torque_limit[{i}]"),
                        format!("must be > 0, got {lim}"),
                    ));
                }
                out.push(match &motors {
                    Some(ms) => JointDrive::torque_with_rotor(lim, &ms[i], friction),
                    None if friction => {
                        return Err(invalid(
                            "plant.drive.friction",
                            "needs a `motors` preset on a torque plant",
                        ))
                    }
                    None => JointDrive::torque(lim),
                });
            }
            Ok((out, Actuation::Torque, motors))
        }
        _ => {
            if d.torque_limit.is_some() {
                return Err(invalid(
                    "plant.drive.torque_limit",
                    "only for `kind = \"torque\"`",
                ));
            }
            let ms = motors.clone().ok_or_else(|| {
                invalid(
                    "plant.drive.motors",
                    "a `dc_motor` drive needs a preset (`puma560`, `stanford`) or every constant",
                )
            })?;
            let vlim = positive("plant.drive.voltage_limit_v", d.voltage_limit_v.unwrap_or(40.0))?;
            let friction = d.friction.unwrap_or(true);
            Ok((
                ms.iter()
                    .map(|m| JointDrive::dc_motor(*m, vlim, friction))
                    .collect(),
                Actuation::Voltage,
                motors,
            ))
        }
    }
}

fn sensors(model: &Model, s: &SensorSpec, seed: u64) -> Result<SensorModel, SimError> {
    let n = model.nv();
    let prismatic = is_prismatic(model);
    let preset = one_of(
        "plant.sensors.preset",
        s.preset.as_deref(),
        "none",
        &["none", "koivo_guo"],
    )?;
    let mut out = match preset {
        "koivo_guo" => SensorModel::koivo_guo(model, seed),
        _ => SensorModel {
            seed,
            ..SensorModel::perfect(n)
        },
    };
    let pick = |m: Option<f64>, inch: Option<f64>, key: &str| -> Result<Option<f64>, SimError> {
        match (m, inch) {
            (Some(_), Some(_)) => Err(invalid(key, "give it in m or in inches, not both")),
            (Some(v), None) => Ok(Some(non_negative(key, v)?)),
            (None, Some(v)) => Ok(Some(inches(non_negative(key, v)?))),
            (None, None) => Ok(None),
        }
    };
    let pr = s
        .position_sigma_revolute_rad
        .map(|v| non_negative("plant.sensors.position_sigma_revolute_rad", v))
        .transpose()?;
    let pp = pick(
        s.position_sigma_prismatic_m,
        s.position_sigma_prismatic_in,
        "plant.sensors.position_sigma_prismatic",
    )?;
    let vr = s
        .velocity_sigma_revolute_rad_s
        .map(|v| non_negative("plant.sensors.velocity_sigma_revolute_rad_s", v))
        .transpose()?;
    let vp = pick(
        s.velocity_sigma_prismatic_m_s,
        s.velocity_sigma_prismatic_in_s,
        "plant.sensors.velocity_sigma_prismatic",
    )?;
    let res = s
        .encoder_resolution_m
        .map(|v| non_negative("plant.sensors.encoder_resolution_m", v))
        .transpose()?;
    for i in 0..n {
        let (p, v) = if prismatic[i] { (pp, vp) } else { (pr, vr) };
        if let Some(p) = p {
            out.position_sigma[i] = p;
        }
        if let Some(v) = v {
            out.velocity_sigma[i] = v;
        }
        if prismatic[i] {
            if let Some(r) = res {
                out.position_quantum[i] = r;
            }
        } else if let Some(c) = s.encoder_counts_per_rev {
            out.position_quantum[i] = if c == 0 {
                0.0
            } else {
                std::f64::consts::TAU / c as f64
            };
        }
    }
    Ok(out)
}

fn integrator(p: &PlantSpec) -> Result<Integrator, SimError> {
    let name = one_of(
        "plant.integrator",
        p.integrator.as_deref(),
        "rk4",
        &["rk4", "semi_implicit_euler", "rk45"],
    )?;
    if name != "rk45" && (p.rtol.is_some() || p.atol.is_some()) {
        return Err(invalid(
            "plant.rtol",
            "tolerances are only for `integrator = \"rk45\"`",
        ));
    }
    Ok(match name {
        "rk4" => Integrator::Rk4,
        "semi_implicit_euler" => Integrator::SemiImplicitEuler,
        _ => Integrator::dormand_prince(
            positive("plant.rtol", p.rtol.unwrap_or(1e-8))?,
            positive("plant.atol", p.atol.unwrap_or(1e-10))?,
        ),
    })
}

/// What the controller reads and writes, known before building it.
fn controller_io(kind: &str) -> Result<(ReferenceKind, Actuation), SimError> {
    Ok(match kind {
        "koivo_guo_siso" | "koivo_guo_mimo" => (ReferenceKind::Joint, Actuation::Voltage),
        "joint_pd" | "pd_gravity" | "computed_torque" => (ReferenceKind::Joint, Actuation::Torque),
        "li_han" | "rmrc" | "osc" => (ReferenceKind::Cartesian, Actuation::Torque),
        other => {
            return Err(invalid(
                "controller.kind",
                format!(
                    "unknown controller `{other}` (expected one of: koivo_guo_siso, koivo_guo_mimo, li_han, \
                     joint_pd, pd_gravity, computed_torque, rmrc, osc)"
                ),
            ))
        }
    })
}

fn check_subtables(c: &ControllerSpec) -> Result<(), SimError> {
    let wanted = match c.kind.as_str() {
        "koivo_guo_siso" | "koivo_guo_mimo" => "stc",
        "li_han" => "li_han",
        "joint_pd" | "pd_gravity" | "computed_torque" => "pd",
        "rmrc" => "rmrc",
        _ => "osc",
    };
    let present = [
        ("stc", c.stc.is_some()),
        ("li_han", c.li_han.is_some()),
        ("pd", c.pd.is_some()),
        ("rmrc", c.rmrc.is_some()),
        ("osc", c.osc.is_some()),
    ];
    for (name, is) in present {
        if is && name != wanted {
            return Err(invalid(
                format!("controller.{name}"),
                format!(
                    "does not apply to `kind = \"{}\"` (its table is `[controller.{wanted}]`)",
                    c.kind
                ),
            ));
        }
    }
    Ok(())
}

fn stc_common(s: &StcSpec) -> Result<(), SimError> {
    if let Some(mu) = s.forgetting {
        if !(mu > 0.0 && mu <= 1.0) {
            return Err(invalid(
                "controller.stc.forgetting",
                format!("must be in (0, 1], got {mu}"),
            ));
        }
    }
    for (k, v) in [
        ("initial_covariance", s.initial_covariance),
        ("position_gain", s.position_gain),
        ("voltage_limit_v", s.voltage_limit_v),
    ] {
        if let Some(v) = v {
            positive(&format!("controller.stc.{k}"), v)?;
        }
    }
    if let Some(f) = s.b0_floor {
        non_negative("controller.stc.b0_floor", f)?;
    }
    Ok(())
}

/// `controller.stc.preset`: true for `guarded` (the default), false for `paper_literal`.
fn stc_preset_guarded(s: &StcSpec) -> Result<bool, SimError> {
    let preset = one_of(
        "controller.stc.preset",
        s.preset.as_deref(),
        "guarded",
        &["guarded", "paper_literal"],
    )?;
    Ok(preset == "guarded")
}

/// The `[controller.stc]` estimator options that `SisoStcConfig` and
/// `BlockStcConfig` share (same field names, different types, hence a macro),
/// checked in this order: P(0), guards, b⁰ signs, b⁰ floor.
macro_rules! stc_estimator_options {
    ($cfg:ident, $s:ident, $n:expr) => {
        if let Some(v) = $s.initial_covariance {
            $cfg.initial_covariance = v;
        }
        if let Some(g) = &$s.guards {
            $cfg.guards = guards(g)?;
        }
        if let Some(v) = &$s.b0_sign {
            $cfg.b0_sign = signs(v, $n)?;
        }
        if let Some(f) = $s.b0_floor {
            $cfg.b0_floor = (f > 0.0).then_some(ctl::GainFloor { floor: f });
        }
    };
}

/// The `[controller.stc]` control-law options both STC configs share, checked
/// in this order: position gain c, velocity reference, voltage limit (the
/// scenario's, else the plant's, else the preset's), regressor source,
/// degenerate-step policy.
macro_rules! stc_law_options {
    ($cfg:ident, $s:ident, $plant_voltage_limit:expr) => {
        if let Some(v) = $s.position_gain {
            $cfg.position_gain = v;
        }
        if let Some(v) = &$s.velocity_reference {
            $cfg.velocity_reference = vref(v)?;
        }
        $cfg.voltage_limit = $s
            .voltage_limit_v
            .or($plant_voltage_limit)
            .unwrap_or($cfg.voltage_limit);
        if let Some(v) = $s.regress_on_applied {
            $cfg.regress_on_applied = v;
        }
        if let Some(v) = &$s.on_degenerate {
            $cfg.on_degenerate = degenerate(v)?;
        }
    };
}

fn build_controller(
    c: &ControllerSpec,
    model: &Model,
    plant_voltage_limit: Option<f64>,
    n: usize,
) -> Result<BoxedController, SimError> {
    let t = positive("controller.period_s", c.period_s)?;
    let model = model.clone();
    Ok(match c.kind.as_str() {
        "koivo_guo_siso" => {
            let s = c.stc.clone().unwrap_or_default();
            stc_common(&s)?;
            let mut cfg = if stc_preset_guarded(&s)? {
                ctl::SisoStcConfig::guarded(t, n)
            } else {
                ctl::SisoStcConfig::paper_literal(t, n)
            };
            if let Some(v) = s.forgetting {
                cfg.forgetting = v;
            }
            if let Some(v) = s.initial_estimate {
                for (i, x) in v.iter().enumerate() {
                    finite(&format!("controller.stc.initial_estimate[{i}]"), *x)?;
                }
                cfg.initial_estimate = v;
            }
            if s.initial_a2.is_some() || s.initial_b0.is_some() || s.groups.is_some() || s.weight.is_some() {
                return Err(invalid(
                    "controller.stc",
                    "`initial_a2`, `initial_b0`, `groups`, `weight` are for koivo_guo_mimo",
                ));
            }
            stc_estimator_options!(cfg, s, n);
            if let Some(e) = &s.epsilon {
                cfg.epsilon = epsilon(e, s.epsilon_value)?;
            }
            stc_law_options!(cfg, s, plant_voltage_limit);
            Box::new(ctl::SisoStc::new(n, cfg).map_err(ctl_err("controller.stc"))?)
        }
        "koivo_guo_mimo" => {
            let s = c.stc.clone().unwrap_or_default();
            stc_common(&s)?;
            let mut cfg = if stc_preset_guarded(&s)? {
                ctl::BlockStcConfig::guarded(t)
            } else {
                ctl::BlockStcConfig::paper_literal(t)
            };
            if s.initial_estimate.is_some() {
                return Err(invalid(
                    "controller.stc.initial_estimate",
                    "is for koivo_guo_siso (use initial_a2, initial_b0)",
                ));
            }
            cfg.b0_sign = vec![1.0; n];
            if n != 6 && s.groups.is_none() {
                cfg.groups = vec![(0..n).collect()];
            }
            if let Some(g) = &s.groups {
                cfg.groups = g.clone();
            }
            if let Some(v) = s.forgetting {
                cfg.forgetting = v;
            }
            if let Some(v) = s.initial_a2 {
                cfg.initial_a2 = finite("controller.stc.initial_a2", v)?;
            }
            if let Some(v) = s.initial_b0 {
                cfg.initial_b0 = finite("controller.stc.initial_b0", v)?;
            }
            stc_estimator_options!(cfg, s, n);
            if s.epsilon.is_some() {
                return Err(invalid(
                    "controller.stc.epsilon",
                    "is for koivo_guo_siso (MIMO uses `weight`)",
                ));
            }
            if let Some(w) = &s.weight {
                cfg.weight = match w.as_str() {
                    "group_frobenius_squared" => ctl::BlockWeight::GroupFrobeniusSquared,
                    "per_joint_squared" => ctl::BlockWeight::PerJointSquared,
                    "constant" => ctl::BlockWeight::Constant(non_negative(
                        "controller.stc.weight_value",
                        s.weight_value.ok_or_else(|| {
                            invalid(
                                "controller.stc.weight_value",
                                "required with `weight = \"constant\"`",
                            )
                        })?,
                    )?),
                    other => {
                        return Err(invalid(
                            "controller.stc.weight",
                            format!("unknown value `{other}`"),
                        ))
                    }
                };
            }
            stc_law_options!(cfg, s, plant_voltage_limit);
            Box::new(ctl::BlockStc::new(cfg).map_err(ctl_err("controller.stc"))?)
        }
        "li_han" => {
            let s = c
                .li_han
                .clone()
                .ok_or_else(|| invalid("controller.li_han", "required (at least `joint_damping`)"))?;
            let gain_kind = one_of(
                "controller.li_han.gain",
                s.gain.as_deref(),
                "nonlinear",
                &["constant", "nonlinear"],
            )?;
            let gain = if gain_kind == "constant" {
                if s.k.is_some() || s.c.is_some() {
                    return Err(invalid(
                        "controller.li_han.k",
                        "`k`, `c` are for `gain = \"nonlinear\"`",
                    ));
                }
                let beta = s.beta.ok_or_else(|| {
                    invalid("controller.li_han.beta", "required with `gain = \"constant\"`")
                })?;
                ctl::LiHanGain::Constant(positive("controller.li_han.beta", beta)?)
            } else {
                if s.beta.is_some() {
                    return Err(invalid("controller.li_han.beta", "is for `gain = \"constant\"`"));
                }
                ctl::LiHanGain::Nonlinear {
                    k: positive("controller.li_han.k", s.k.unwrap_or(300.0))?,
                    c: positive("controller.li_han.c", s.c.unwrap_or(0.07))?,
                }
            };
            let kd = per_joint(
                "controller.li_han.joint_damping",
                s.joint_damping
                    .as_ref()
                    .ok_or_else(|| invalid("controller.li_han.joint_damping", "required"))?,
                n,
            )?;
            for (i, v) in kd.iter().enumerate() {
                non_negative(&format!("controller.li_han.joint_damping[{i}]"), *v)?;
            }
            let mut cfg = ctl::LiHanConfig::position(t, gain, kd);
            cfg.task_damping = non_negative("controller.li_han.task_damping", s.task_damping.unwrap_or(0.0))?;
            cfg.gravity = match one_of(
                "controller.li_han.gravity",
                s.gravity.as_deref(),
                "model",
                &["model", "none"],
            )? {
                "model" => ctl::GravityCompensation::KinematicModel,
                _ => ctl::GravityCompensation::None,
            };
            Box::new(ctl::LiHanController::new(model, cfg).map_err(ctl_err("controller.li_han"))?)
        }
        "joint_pd" | "pd_gravity" | "computed_torque" => {
            let s =
                c.pd.as_ref()
                    .ok_or_else(|| invalid("controller.pd", "required (`kp`, `kv`)"))?;
            let kp = per_joint("controller.pd.kp", &s.kp, n)?;
            let kv = per_joint("controller.pd.kv", &s.kv, n)?;
            match c.kind.as_str() {
                "joint_pd" => Box::new(ctl::JointPd::new(t, &kp, &kv).map_err(ctl_err("controller.pd"))?),
                "pd_gravity" => Box::new(
                    ctl::JointPd::with_gravity(t, &kp, &kv, model).map_err(ctl_err("controller.pd"))?,
                ),
                _ => {
                    Box::new(ctl::ComputedTorque::new(model, t, &kp, &kv).map_err(ctl_err("controller.pd"))?)
                }
            }
        }
        "rmrc" => {
            let s = c
                .rmrc
                .as_ref()
                .ok_or_else(|| invalid("controller.rmrc", "required (`task_gain`, `kp`, `kv`)"))?;
            let cfg = ctl::ResolvedRateConfig {
                period: t,
                space: ctl::TaskSpace::Position,
                task_gain: positive("controller.rmrc.task_gain", s.task_gain)?,
                damping: non_negative("controller.rmrc.damping", s.damping.unwrap_or(1e-3))?,
                kp: per_joint("controller.rmrc.kp", &s.kp, n)?,
                kv: per_joint("controller.rmrc.kv", &s.kv, n)?,
                gravity: s.gravity.unwrap_or(true),
                tip: None,
            };
            Box::new(ctl::ResolvedRate::new(model, cfg).map_err(ctl_err("controller.rmrc"))?)
        }
        _ => {
            let s = c
                .osc
                .as_ref()
                .ok_or_else(|| invalid("controller.osc", "required (`kp`, `kv`)"))?;
            let cfg = ctl::OperationalSpaceConfig {
                period: t,
                space: ctl::TaskSpace::Position,
                kp: positive("controller.osc.kp", s.kp)?,
                kv: positive("controller.osc.kv", s.kv)?,
                damping: non_negative("controller.osc.damping", s.damping.unwrap_or(1e-6))?,
                null_damping: non_negative("controller.osc.null_damping", s.null_damping.unwrap_or(0.0))?,
                tip: None,
            };
            Box::new(ctl::OperationalSpace::new(model, cfg).map_err(ctl_err("controller.osc"))?)
        }
    })
}

fn guards(g: &str) -> Result<armctl_estimation::Guards, SimError> {
    match g {
        "default" => Ok(armctl_estimation::Guards::default()),
        "none" => Ok(armctl_estimation::Guards::none()),
        other => Err(invalid(
            "controller.stc.guards",
            format!("unknown value `{other}` (default, none)"),
        )),
    }
}
fn signs(v: &PerJoint, n: usize) -> Result<Vec<f64>, SimError> {
    let s = per_joint("controller.stc.b0_sign", v, n)?;
    if let Some(i) = s.iter().position(|x| *x != 1.0 && *x != -1.0) {
        return Err(invalid(
            format!("controller.stc.b0_sign[{i}]"),
            "must be +1 or −1",
        ));
    }
    Ok(s)
}
fn epsilon(e: &str, value: Option<f64>) -> Result<ctl::EpsilonPolicy, SimError> {
    match e {
        "b0_squared" => Ok(ctl::EpsilonPolicy::PaperBSquared),
        "zero" => Ok(ctl::EpsilonPolicy::Zero),
        "constant" => Ok(ctl::EpsilonPolicy::Constant(non_negative(
            "controller.stc.epsilon_value",
            value.ok_or_else(|| {
                invalid(
                    "controller.stc.epsilon_value",
                    "required with `epsilon = \"constant\"`",
                )
            })?,
        )?)),
        other => Err(invalid(
            "controller.stc.epsilon",
            format!("unknown value `{other}` (b0_squared, zero, constant)"),
        )),
    }
}
fn vref(v: &str) -> Result<ctl::VelocityReference, SimError> {
    match v {
        "nominal" => Ok(ctl::VelocityReference::Nominal),
        "literal" => Ok(ctl::VelocityReference::Literal),
        other => Err(invalid(
            "controller.stc.velocity_reference",
            format!("unknown value `{other}` (nominal, literal)"),
        )),
    }
}
fn degenerate(v: &str) -> Result<ctl::DegeneratePolicy, SimError> {
    match v {
        "error" => Ok(ctl::DegeneratePolicy::Error),
        "zero_command" => Ok(ctl::DegeneratePolicy::ZeroCommand),
        other => Err(invalid(
            "controller.stc.on_degenerate",
            format!("unknown value `{other}` (error, zero_command)"),
        )),
    }
}

/// A reference under construction: hand path and/or joint path, and part windows.
struct RefParts {
    cartesian: Option<SharedPath>,
    joint: Option<Arc<dyn JointTrajectory + Send + Sync>>,
    parts: Vec<Part>,
    repeats: Vec<Part>,
    /// Default start configuration (when no joint reference gives one).
    default_q0: Option<Vec<f64>>,
}

fn vec3(what: &str, v: [f64; 3]) -> Result<Vector3<f64>, SimError> {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{what}[{i}]"), *x)?;
    }
    Ok(Vector3::from(v))
}

/// The base move of `[reference]` as a hand path, with its own part windows.
fn hand_move(r: &ReferenceSpec, robot: &str) -> Result<Option<HandMove>, SimError> {
    let e = traj_err("reference");
    let speed = r
        .speed_m_s
        .map(|v| positive("reference.speed_m_s", v))
        .transpose()?;
    let one = |p: SharedPath| {
        let d = p.duration();
        (
            p,
            vec![Part {
                label: "move".into(),
                t0: 0.0,
                t1: d,
            }],
            None,
        )
    };
    let forbid_speed = |name: &str| -> Result<(), SimError> {
        if r.speed_m_s.is_some() {
            Err(invalid(
                "reference.speed_m_s",
                format!("`{name}` has a fixed timing (use time_scale or peak_speed_m_s)"),
            ))
        } else {
            Ok(())
        }
    };
    Ok(Some(match r.path.as_str() {
        "koivo_guo_line" => {
            forbid_speed("koivo_guo_line")?;
            one(Arc::new(traj::paper::koivo_guo_line().map_err(&e)?))
        }
        "koivo_guo_circle" => {
            forbid_speed("koivo_guo_circle")?;
            one(Arc::new(traj::paper::koivo_guo_circle().map_err(&e)?))
        }
        "li_han_curve17" => {
            forbid_speed("li_han_curve17")?;
            let c = if robot == "puma560" && r.origin_m.is_none() {
                traj::paper::li_han_curve17_puma(None).map_err(&e)?
            } else {
                traj::paper::li_han_curve17().map_err(&e)?
            };
            one(Arc::new(c))
        }
        "li_han_smooth_curve" => one(Arc::new(
            traj::paper::li_han_smooth_curve(speed.unwrap_or(traj::paper::LI_HAN_FIG3_SPEED)).map_err(&e)?,
        )),
        "li_han_line" => {
            let i = r.index.unwrap_or(0);
            if i > 2 {
                return Err(invalid("reference.index", format!("li_han_line has lines 0, 1, 2; got {i}")));
            }
            let line = traj::paper::li_han_lines().map_err(&e)?[i];
            let line = match speed {
                Some(v) => traj::LinePath::at_speed(line.start(), line.end(), v, traj::paper::LI_HAN_BLEND_TIME).map_err(&e)?,
                None => line,
            };
            one(Arc::new(line))
        }
        "li_han_triangle" => {
            let tri = traj::paper::li_han_triangle().map_err(&e)?;
            let tri = match speed {
                Some(v) => {
                    let segs = tri.segments();
                    let mut pts: Vec<Vector3<f64>> = segs.iter().map(|s| s.start()).collect();
                    pts.push(segs[segs.len() - 1].end());
                    traj::Polyline::stop_at_corners(
                        &pts,
                        traj::SegmentTiming::Speed {
                            speed: v,
                            blend_time: traj::paper::LI_HAN_BLEND_TIME,
                        },
                    )
                    .map_err(&e)?
                }
                None => tri,
            };
            let parts = polyline_parts(&tri);
            (Arc::new(tri), parts, None)
        }
        "li_han_moving_target" => {
            forbid_speed("li_han_moving_target")?;
            let (p, parts, _) = one(Arc::new(traj::paper::li_han_moving_target().map_err(&e)?));
            // "from rest" at the arm's home (Li–Han Fig. 6): the target is away from the hand
            (p, parts, Some(Vec::new()))
        }
        "line" => {
            let from = vec3("reference.from_m", r.from_m.ok_or_else(|| invalid("reference.from_m", "required for `line`"))?)?;
            let to = vec3("reference.to_m", r.to_m.ok_or_else(|| invalid("reference.to_m", "required for `line`"))?)?;
            let line = match (r.duration_s, speed) {
                (Some(d), None) => {
                    let law = traj::TimeLaw::trapezoidal(positive("reference.duration_s", d)?, 0.25 * d).map_err(&e)?;
                    traj::LinePath::new(from, to, law).map_err(&e)?
                }
                (None, Some(v)) => traj::LinePath::at_speed(from, to, v, traj::paper::LI_HAN_BLEND_TIME).map_err(&e)?,
                _ => return Err(invalid("reference", "`line` needs exactly one of `duration_s`, `speed_m_s`")),
            };
            one(Arc::new(line))
        }
        "polyline" => {
            let pts = r
                .points_m
                .as_ref()
                .ok_or_else(|| invalid("reference.points_m", "required for `polyline`"))?
                .iter()
                .enumerate()
                .map(|(i, p)| vec3(&format!("reference.points_m[{i}]"), *p))
                .collect::<Result<Vec<_>, _>>()?;
            let v = speed.ok_or_else(|| invalid("reference.speed_m_s", "required for `polyline`"))?;
            let poly = traj::Polyline::stop_at_corners(
                &pts,
                traj::SegmentTiming::Speed {
                    speed: v,
                    blend_time: traj::paper::LI_HAN_BLEND_TIME,
                },
            )
            .map_err(&e)?;
            let parts = polyline_parts(&poly);
            (Arc::new(poly), parts, None)
        }
        "joint_setpoint" | "joint_quintic" => return Ok(None),
        other => {
            return Err(invalid(
                "reference.path",
                format!(
                    "unknown path `{other}` (koivo_guo_line, koivo_guo_circle, li_han_curve17, li_han_smooth_curve, \
                     li_han_line, li_han_triangle, li_han_moving_target, line, polyline, joint_setpoint, joint_quintic)"
                ),
            ))
        }
    }))
}

fn polyline_parts(p: &traj::Polyline) -> Vec<Part> {
    let starts = p.segment_starts();
    (0..p.segment_count())
        .map(|i| Part {
            label: format!("segment {}", i + 1),
            t0: starts[i],
            t1: if i + 1 < starts.len() {
                starts[i + 1]
            } else {
                p.duration()
            },
        })
        .collect()
}

fn shift_parts(parts: &[Part], dt: f64, suffix: &str) -> Vec<Part> {
    parts
        .iter()
        .map(|p| Part {
            label: format!("{}{suffix}", p.label),
            t0: p.t0 + dt,
            t1: p.t1 + dt,
        })
        .collect()
}

/// Applies time scaling, repeats / out-and-back and holds to a hand move.
fn compose_hand(
    r: &ReferenceSpec,
    base: SharedPath,
    parts: Vec<Part>,
) -> Result<(SharedPath, Vec<Part>, Vec<Part>), SimError> {
    let e = traj_err("reference");
    let (mut path, mut parts) = (base, parts);
    let scale = match (r.time_scale, r.peak_speed_m_s) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                "reference.time_scale",
                "give `time_scale` or `peak_speed_m_s`, not both",
            ))
        }
        (Some(s), None) => positive("reference.time_scale", s)?,
        (None, Some(v)) => {
            armctl_sim::reference::peak_speed(path.as_ref()) / positive("reference.peak_speed_m_s", v)?
        }
        (None, None) => 1.0,
    };
    if scale != 1.0 {
        let scaled: SharedPath =
            Arc::new(TimeScaled::new(path, scale).map_err(|m| invalid("reference.time_scale", m))?);
        path = scaled;
        parts = parts
            .iter()
            .map(|p| Part {
                label: p.label.clone(),
                t0: p.t0 * scale,
                t1: p.t1 * scale,
            })
            .collect();
    }
    let move_d = path.duration();
    let hold = match (r.hold_s, r.hold_as_long_as_move.unwrap_or(false)) {
        (Some(_), true) => {
            return Err(invalid(
                "reference.hold_s",
                "give `hold_s` or `hold_as_long_as_move`, not both",
            ))
        }
        (Some(h), false) => non_negative("reference.hold_s", h)?,
        (None, true) => move_d,
        (None, false) => 0.0,
    };
    let repeats = r.repeats.unwrap_or(1);
    if repeats == 0 {
        return Err(invalid("reference.repeats", "must be ≥ 1"));
    }
    let out_and_back = r.out_and_back.unwrap_or(false);
    let mut seq: Vec<SharedPath> = Vec::new();
    let mut all_parts = Vec::new();
    let mut cycles = Vec::new();
    let mut t = 0.0;
    let end_hold = |p: &SharedPath, at_end: bool, d: f64| -> Result<SharedPath, SimError> {
        let s = p.sample(if at_end { p.duration() } else { 0.0 });
        Ok(Arc::new(
            traj::Stationary::new(s, d).map_err(traj_err("reference.hold_s"))?,
        ))
    };
    for k in 0..repeats {
        let suffix = if repeats > 1 {
            format!(" {}", k + 1)
        } else {
            String::new()
        };
        let c0 = t;
        seq.push(path.clone());
        all_parts.extend(shift_parts(
            &parts,
            t,
            &if out_and_back {
                format!(" out{suffix}")
            } else {
                suffix.clone()
            },
        ));
        t += move_d;
        if hold > 0.0 {
            seq.push(end_hold(&path, true, hold)?);
            all_parts.push(Part {
                label: format!("hold{suffix}"),
                t0: t,
                t1: t + hold,
            });
            t += hold;
        }
        if out_and_back {
            let back: SharedPath = Arc::new(traj::Reversed::new(path.clone()));
            seq.push(back);
            all_parts.push(Part {
                label: format!("back{suffix}"),
                t0: t,
                t1: t + move_d,
            });
            t += move_d;
            if hold > 0.0 {
                seq.push(end_hold(&path, false, hold)?);
                all_parts.push(Part {
                    label: format!("hold back{suffix}"),
                    t0: t,
                    t1: t + hold,
                });
                t += hold;
            }
        } else if k + 1 < repeats {
            return Err(invalid(
                "reference.repeats",
                "repeats > 1 needs `out_and_back = true` (a path must end where it starts)",
            ));
        }
        cycles.push(Part {
            label: format!("repeat {}", k + 1),
            t0: c0,
            t1: t,
        });
    }
    let path: SharedPath = if seq.len() == 1 {
        seq.pop().expect("one part")
    } else {
        Arc::new(traj::Sequence::new(seq).map_err(&e)?)
    };
    Ok((path, all_parts, if repeats > 1 { cycles } else { Vec::new() }))
}

fn joint_path(r: &ReferenceSpec, n: usize, q_initial: Option<&[f64]>) -> Result<RefParts, SimError> {
    let target = r
        .q_target
        .as_ref()
        .ok_or_else(|| invalid("reference.q_target", format!("required for `{}`", r.path)))?;
    if target.len() != n {
        return Err(invalid(
            "reference.q_target",
            format!("has {} entries, the robot has {n} joints", target.len()),
        ));
    }
    for (i, v) in target.iter().enumerate() {
        finite(&format!("reference.q_target[{i}]"), *v)?;
    }
    for k in [
        "time_scale",
        "peak_speed_m_s",
        "speed_m_s",
        "repeats",
        "out_and_back",
    ] {
        let set = match k {
            "time_scale" => r.time_scale.is_some(),
            "peak_speed_m_s" => r.peak_speed_m_s.is_some(),
            "speed_m_s" => r.speed_m_s.is_some(),
            "repeats" => r.repeats.is_some(),
            _ => r.out_and_back.is_some(),
        };
        if set {
            return Err(invalid(
                format!("reference.{k}"),
                format!("does not apply to `{}`", r.path),
            ));
        }
    }
    let hold = non_negative("reference.hold_s", r.hold_s.unwrap_or(0.0))?;
    if r.path == "joint_setpoint" {
        return Ok(RefParts {
            cartesian: None,
            joint: Some(Arc::new(JointSetpoint { q: target.clone() })),
            parts: vec![Part {
                label: "hold".into(),
                t0: 0.0,
                t1: hold,
            }],
            repeats: Vec::new(),
            default_q0: Some(vec![0.0; n]),
        });
    }
    let start = match (&r.q_start, q_initial) {
        (Some(s), _) => s.clone(),
        (None, Some(q)) => q.to_vec(),
        (None, None) => vec![0.0; n],
    };
    if start.len() != n {
        return Err(invalid(
            "reference.q_start",
            format!("has {} entries, the robot has {n} joints", start.len()),
        ));
    }
    let d = positive(
        "reference.duration_s",
        r.duration_s
            .ok_or_else(|| invalid("reference.duration_s", "required for `joint_quintic`"))?,
    )?;
    let q = traj::joint::QuinticJoint::rest_to_rest(
        &DVector::from_vec(start.clone()),
        &DVector::from_vec(target.clone()),
        d,
    )
    .map_err(traj_err("reference"))?;
    let mut parts = vec![Part {
        label: "move".into(),
        t0: 0.0,
        t1: d,
    }];
    if hold > 0.0 {
        parts.push(Part {
            label: "hold".into(),
            t0: d,
            t1: d + hold,
        });
    }
    Ok(RefParts {
        cartesian: None,
        joint: Some(Arc::new(armctl_sim::reference::HeldJoint::new(q, d + hold))),
        parts,
        repeats: Vec::new(),
        default_q0: Some(start),
    })
}

/// Builds every part of a scenario, checking it all before the run.
pub fn build(loaded: &Loaded) -> Result<Built, SimError> {
    let sc = &loaded.scenario;
    let name = sc.name.clone().unwrap_or_else(|| "scenario".into());
    let nominal = robot_model(loaded)?;
    let n = nominal.nv();
    let p = &sc.plant;
    let dt = positive("plant.dt_s", p.dt_s.unwrap_or(0.0025))?;
    let period = positive("controller.period_s", sc.controller.period_s)?;
    let allow_fractional = one_of(
        "sim.fractional_period",
        sc.sim.fractional_period.as_deref(),
        "short_last_step",
        &["short_last_step", "reject"],
    )? == "short_last_step";
    armctl_sim::runner::StepPlan::new(period, dt, allow_fractional).map_err(|e| match e {
        SimError::InvalidSetting { reason, .. } => invalid("controller.period_s", reason),
        other => other,
    })?;
    let truth = true_model(&nominal, p)?;
    let (drive_list, plant_kind, motor_list) = drives(&truth, &p.drive)?;
    let sensor_model = sensors(&truth, &p.sensors, sc.seed)?;
    let integ = integrator(p)?;
    let mut plant = RigidBodyPlant::new(truth.clone(), drive_list, plant_kind, integ, sensor_model)?;
    if let Some(eps) = p.coulomb_smoothing {
        plant = plant.with_coulomb_smoothing(eps)?;
    }

    // controller: kinds and adapters checked before it is built
    let c = &sc.controller;
    let (reads, writes) = controller_io(&c.kind)?;
    check_subtables(c)?;
    let adapter = one_of(
        "controller.adapter",
        c.adapter.as_deref(),
        "none",
        &["none", "torque_to_voltage", "voltage_to_torque"],
    )?;
    let effective = match adapter {
        "none" => writes,
        "torque_to_voltage" if writes == Actuation::Torque => Actuation::Voltage,
        "voltage_to_torque" if writes == Actuation::Voltage => Actuation::Torque,
        other => {
            return Err(invalid(
                "controller.adapter",
                format!(
                    "`{other}` does not apply to `{}`, which outputs {writes:?}",
                    c.kind
                ),
            ))
        }
    };
    if effective != plant_kind {
        return Err(SimError::ActuationMismatch {
            controller: effective,
            plant: plant_kind,
        });
    }
    let model_choice = one_of(
        "controller.model",
        c.model.as_deref(),
        "nominal",
        &["nominal", "true"],
    )?;
    let ctl_model = if model_choice == "true" {
        truth.clone()
    } else {
        nominal.clone()
    };
    let vlim = p.drive.voltage_limit_v.or(if plant_kind == Actuation::Voltage {
        Some(40.0)
    } else {
        None
    });
    let inner = build_controller(c, &ctl_model, vlim, n)?;
    let controller: BoxedController = match adapter {
        "torque_to_voltage" => {
            let ms = motor_list
                .clone()
                .ok_or_else(|| invalid("controller.adapter", "needs the plant's motors"))?;
            Box::new(
                ctl::VoltageAdapter::new(inner, ms, ctl::InverseMotorTerms::default(), f64::INFINITY)
                    .map_err(ctl_err("controller.adapter"))?,
            )
        }
        "voltage_to_torque" => {
            let ms = match (&c.adapter_motors, &c.adapter_torque_per_volt) {
                (Some(_), Some(_)) => {
                    return Err(invalid(
                        "controller.adapter_torque_per_volt",
                        "give `adapter_motors` or `adapter_torque_per_volt`, not both",
                    ))
                }
                (Some(name), None) => {
                    presets::by_name(name, n).map_err(|m| invalid("controller.adapter_motors", m))?
                }
                (None, Some(k)) => per_joint("controller.adapter_torque_per_volt", k, n)?
                    .iter()
                    .enumerate()
                    .map(|(i, &k)| {
                        positive(&format!("controller.adapter_torque_per_volt[{i}]"), k)?;
                        // a unit motor with that transconductance: G K_t / R = k
                        Ok(DcMotor {
                            torque_constant: k,
                            back_emf: 0.0,
                            resistance: 1.0,
                            gear_ratio: 1.0,
                            rotor_inertia: 0.0,
                            viscous: 0.0,
                            coulomb: (0.0, 0.0),
                        })
                    })
                    .collect::<Result<Vec<_>, SimError>>()?,
                (None, None) => motor_list.clone().ok_or_else(|| {
                    invalid(
                        "controller.adapter",
                        "`voltage_to_torque` needs an amplifier model (`controller.adapter_motors`, \
                         `controller.adapter_torque_per_volt` or `plant.drive.motors`)",
                    )
                })?,
            };
            Box::new(VoltageToTorque::new(inner, ms).map_err(ctl_err("controller.adapter"))?)
        }
        _ => inner,
    };
    if (c.adapter_motors.is_some() || c.adapter_torque_per_volt.is_some()) && adapter != "voltage_to_torque" {
        return Err(invalid(
            "controller.adapter_motors",
            "only for `adapter = \"voltage_to_torque\"`",
        ));
    }
    let delay = c.delay_samples.unwrap_or(0);
    if delay > 1 {
        return Err(invalid(
            "controller.delay_samples",
            format!("must be 0 or 1, got {delay}"),
        ));
    }

    // reference
    let r = &sc.reference;
    let provide = one_of(
        "reference.provide",
        r.provide.as_deref(),
        "auto",
        &["auto", "joint", "cartesian", "both"],
    )?;
    let init = &sc.initial;
    let mut refs = match hand_move(r, &sc.robot.model)? {
        Some((base, parts, q0)) => {
            let (path, parts, repeats) = compose_hand(r, base, parts)?;
            RefParts {
                cartesian: Some(path),
                joint: None,
                parts,
                repeats,
                default_q0: q0.map(|_| vec![0.0; n]),
            }
        }
        None => joint_path(r, n, init.q.as_deref())?,
    };
    let mut warnings: Vec<String> = Vec::new();
    let needs_joint =
        matches!(provide, "joint" | "both") || (provide == "auto" && reads == ReferenceKind::Joint);
    let wants_cartesian =
        matches!(provide, "cartesian" | "both") || (provide == "auto" && reads == ReferenceKind::Cartesian);
    if refs.cartesian.is_none() && wants_cartesian {
        return Err(invalid(
            "reference.path",
            format!(
                "`{}` is a joint path; controller `{}` needs a hand path",
                r.path, c.kind
            ),
        ));
    }
    if needs_joint && refs.joint.is_none() {
        let hand = refs
            .cartesian
            .clone()
            .expect("a hand path when there is no joint path");
        let seed = match &r.ik_seed {
            Some(s) if s.len() == n => s.clone(),
            Some(s) => {
                return Err(invalid(
                    "reference.ik_seed",
                    format!("has {} entries, the robot has {n} joints", s.len()),
                ))
            }
            None => armctl_sim::ik::default_seed(&nominal),
        };
        let (jt, w) = armctl_sim::ik::joint_reference_with_warnings(&nominal, hand.clone(), period, &seed)
            .map_err(|m| invalid("reference", format!("IK conversion of `{}`: {m}", r.path)))?;
        warnings.extend(w);
        refs.joint = Some(Arc::new(jt));
    }
    // the hand path is always logged as the tip reference when there is one
    let reference = TrajectoryReference {
        joint: if needs_joint || refs.cartesian.is_none() {
            refs.joint
                .clone()
                .map(|j| Box::new(SharedJoint(j)) as Box<dyn JointTrajectory + Send + Sync>)
        } else {
            None
        },
        cartesian: refs
            .cartesian
            .clone()
            .map(|c| Box::new(c) as Box<dyn CartesianTrajectory + Send + Sync>),
    };
    let ref_duration = {
        use armctl_sim::reference::ReferenceSource;
        reference.duration()
    };

    // initial state
    let q0 = match &init.q {
        Some(q) => {
            if q.len() != n {
                return Err(invalid(
                    "initial.q",
                    format!("has {} entries, the robot has {n} joints", q.len()),
                ));
            }
            q.clone()
        }
        None => match (&refs.joint, &refs.default_q0, &refs.cartesian) {
            (Some(j), _, _) => j.sample_at(0.0).q.as_slice().to_vec(),
            (None, Some(q), _) => q.clone(),
            (None, None, Some(h)) => {
                let seed = r
                    .ik_seed
                    .clone()
                    .unwrap_or_else(|| armctl_sim::ik::default_seed(&nominal));
                armctl_sim::ik::position_ik(&nominal, h.sample(0.0).position, &seed)
                    .map_err(|m| invalid("initial.q", format!("IK of the start point: {m}")))?
            }
            (None, None, None) => vec![0.0; n],
        },
    };
    let mut q0 = q0;
    if let Some(off) = &init.q_offset {
        if off.len() != n {
            return Err(invalid(
                "initial.q_offset",
                format!("has {} entries, the robot has {n} joints", off.len()),
            ));
        }
        for i in 0..n {
            q0[i] += finite(&format!("initial.q_offset[{i}]"), off[i])?;
        }
    }
    let qd0 = match &init.qd {
        Some(v) if v.len() == n => v.clone(),
        Some(v) => {
            return Err(invalid(
                "initial.qd",
                format!("has {} entries, the robot has {n} joints", v.len()),
            ))
        }
        None => vec![0.0; n],
    };
    for (i, v) in q0.iter().chain(&qd0).enumerate() {
        finite(&format!("initial state entry {i}"), *v)?;
    }
    use armctl_sim::plant::Plant;
    plant.set_state(0.0, &q0, &qd0)?;

    let s = &sc.sim;
    let duration = match s.duration_s {
        Some(d) => non_negative("sim.duration_s", d)?,
        None if ref_duration > 0.0 => ref_duration,
        None => {
            return Err(invalid(
                "sim.duration_s",
                format!("required: the reference `{}` has no duration", r.path),
            ))
        }
    };
    let mut config = RunConfig::new(dt, duration);
    config.delay_samples = delay;
    config.allow_fractional_period = allow_fractional;
    if let Some(v) = s.max_speed {
        config.max_speed = positive("sim.max_speed", v)?;
    }
    if let Some(v) = s.max_position {
        config.max_position = positive("sim.max_position", v)?;
    }
    let m = &sc.metrics;
    if let Some(t) = m.settling_time_s {
        non_negative("metrics.settling_time_s", t)?;
    }
    if let Some(w) = m.within_m {
        positive("metrics.within_m", w)?;
    }
    for (i, w) in m.windows_s.iter().flatten().enumerate() {
        if !(w[0].is_finite() && w[1].is_finite() && w[0] <= w[1]) {
            return Err(invalid(format!("metrics.windows_s[{i}]"), "needs finite t0 ≤ t1"));
        }
    }
    let runner = Runner::new(plant, controller, reference, config)?;
    Ok(Built {
        name,
        runner,
        true_model: truth,
        parts: refs.parts,
        repeats: refs.repeats,
        metrics: m.clone(),
        reference_duration: ref_duration,
        warnings,
    })
}
