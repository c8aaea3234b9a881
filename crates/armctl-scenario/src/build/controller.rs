//! `[controller]`: the built-in kinds (one arm each), the kinds registered
//! on the [`Builder`](super::Builder), and the adapter between the
//! controller's command and the plant's input. The controllers' and
//! adapters' constructors check every gain; their errors are kept.

use super::per_joint;
use super::plant::PlantParts;
use crate::error::{at, Problem, ScenarioError};
use crate::schema::{
    AdapterSpec, Amplifier, BuiltinController, ControllerLaw, ControllerSpec, CustomSettings, GravityChoice,
    GuardsChoice, StcPreset, StcSpec,
};
use armctl_control as ctl;
use armctl_control::{Actuation, Controller, MotorParameters};
use armctl_dynamics::Model;
use armctl_estimation::Guards;

/// The controller type scenarios build.
pub type BoxedController = Box<dyn Controller + Send>;

/// What a registered controller factory is given besides its settings.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct ControllerContext<'a> {
    /// The model the controller may use (`controller.model`: nominal or true).
    pub model: &'a Model,
    /// `controller.period_s`.
    pub period: f64,
    /// What the plant takes (the adapter, if any, converts to it).
    pub plant_input: Actuation,
    /// The plant's voltage limit when it is voltage-driven (V).
    pub voltage_limit: Option<f64>,
}

/// A registered controller factory: settings and context in, controller out.
pub type ControllerFactory = dyn Fn(
        &CustomSettings,
        &ControllerContext<'_>,
    ) -> Result<BoxedController, Box<dyn std::error::Error + Send + Sync>>
    + Send
    + Sync;

/// The controller of `[controller]`, wrapped in its adapter.
pub(crate) fn build(
    builder: &super::Builder,
    c: &ControllerSpec,
    model: &Model,
    plant: &PlantParts,
) -> Result<BoxedController, ScenarioError> {
    let ctx = ControllerContext {
        model,
        period: c.period_s,
        plant_input: plant.input,
        voltage_limit: plant.voltage_limit,
    };
    let inner =
        match &c.law {
            ControllerLaw::Builtin(b) => builtin(b, &ctx)?,
            ControllerLaw::Custom(settings) => {
                let factory = builder.controllers.get(&settings.kind).ok_or_else(|| {
                    ScenarioError::UnknownController {
                        kind: settings.kind.clone(),
                        builtin: BuiltinController::kinds().to_vec(),
                        registered: builder.registered(),
                    }
                })?;
                factory(settings, &ctx).map_err(|source| ScenarioError::Custom {
                    kind: settings.kind.clone(),
                    source,
                })?
            }
        };
    adapt(inner, &c.adapter, plant, model.nv())
}

/// Wraps the controller in a [`ctl::ResetSchedule`] at the starts of the
/// repeats after the first, when `controller.reset_at_repeats` asks for it.
pub(crate) fn reset_at_repeats(
    controller: BoxedController,
    on: bool,
    repeats: &[super::Part],
) -> Result<BoxedController, ScenarioError> {
    if !on {
        return Ok(controller);
    }
    if repeats.len() < 2 {
        return Err(ScenarioError::invalid(
            "controller.reset_at_repeats",
            Problem::NotApplicable {
                to: "a reference without repeats (`reference.repeats` ≤ 1)".into(),
            },
        ));
    }
    let times = repeats.iter().skip(1).map(|p| p.t0).collect();
    Ok(Box::new(
        ctl::ResetSchedule::new(controller, times).map_err(at("controller.reset_at_repeats"))?,
    ))
}

fn adapt(
    inner: BoxedController,
    adapter: &AdapterSpec,
    plant: &PlantParts,
    n: usize,
) -> Result<BoxedController, ScenarioError> {
    let key = "controller.adapter";
    let plant_motors = |by: &str| {
        plant.motors.clone().ok_or_else(|| {
            ScenarioError::invalid(
                "plant.drive.motors",
                Problem::Required {
                    by: format!("the `{by}` adapter"),
                },
            )
        })
    };
    Ok(match adapter {
        AdapterSpec::None => inner,
        AdapterSpec::TorqueToVoltage => Box::new(
            ctl::TorqueToVoltage::new(
                inner,
                plant_motors("torque_to_voltage")?,
                ctl::InverseMotorTerms::default(),
                f64::INFINITY,
            )
            .map_err(at(key))?,
        ),
        AdapterSpec::VoltageToTorque(amp) => {
            let motors = match amp {
                Amplifier::PlantMotors => plant_motors("voltage_to_torque")?,
                Amplifier::Motors(p) => p.motors_for(n).map_err(at(key))?,
                Amplifier::TorquePerVolt(k) => {
                    per_joint("controller.adapter.voltage_to_torque.torque_per_volt", k, n)?
                        .into_iter()
                        // a unit motor with that transconductance: G K_t / R = k
                        .map(|k| MotorParameters {
                            torque_constant: k,
                            back_emf: 0.0,
                            resistance: 1.0,
                            gear_ratio: 1.0,
                            rotor_inertia: 0.0,
                            viscous: 0.0,
                            coulomb: (0.0, 0.0),
                        })
                        .collect()
                }
            };
            Box::new(ctl::VoltageToTorque::new(inner, motors).map_err(at(key))?)
        }
    })
}

/// One arm per built-in controller.
fn builtin(b: &BuiltinController, ctx: &ControllerContext<'_>) -> Result<BoxedController, ScenarioError> {
    let (t, n, model) = (ctx.period, ctx.model.nv(), ctx.model.clone());
    let key = "controller";
    Ok(match b {
        BuiltinController::KoivoGuoSiso(s) => {
            let mut cfg = match s.stc.preset {
                StcPreset::Guarded => ctl::SisoStcConfig::guarded(t, n),
                StcPreset::PaperLiteral => ctl::SisoStcConfig::paper_literal(t, n),
            };
            if let Some(v) = s.initial_estimate {
                cfg.initial_estimate = v;
            }
            if let Some(e) = s.epsilon {
                cfg.epsilon = e;
            }
            stc_shared(
                &s.stc,
                StcFields {
                    forgetting: &mut cfg.forgetting,
                    initial_covariance: &mut cfg.initial_covariance,
                    guards: &mut cfg.guards,
                    b0_sign: &mut cfg.b0_sign,
                    b0_floor: &mut cfg.b0_floor,
                    position_gain: &mut cfg.position_gain,
                    velocity_reference: &mut cfg.velocity_reference,
                    voltage_limit: &mut cfg.voltage_limit,
                    regress_on_applied: &mut cfg.regress_on_applied,
                    on_degenerate: &mut cfg.on_degenerate,
                },
                n,
                ctx.voltage_limit,
            )?;
            Box::new(ctl::SisoStc::new(n, cfg).map_err(at(key))?)
        }
        BuiltinController::KoivoGuoMimo(s) => {
            let mut cfg = match s.stc.preset {
                StcPreset::Guarded => ctl::BlockStcConfig::guarded(t),
                StcPreset::PaperLiteral => ctl::BlockStcConfig::paper_literal(t),
            };
            cfg.b0_sign = vec![1.0; n];
            cfg.groups = match &s.groups {
                Some(g) => g.clone(),
                // the paper's two groups are for a six-joint arm
                None if n != 6 => vec![(0..n).collect()],
                None => cfg.groups,
            };
            if let Some(v) = s.initial_a2 {
                cfg.initial_a2 = v;
            }
            if let Some(v) = s.initial_b0 {
                cfg.initial_b0 = v;
            }
            if let Some(w) = s.weight {
                cfg.weight = w;
            }
            stc_shared(
                &s.stc,
                StcFields {
                    forgetting: &mut cfg.forgetting,
                    initial_covariance: &mut cfg.initial_covariance,
                    guards: &mut cfg.guards,
                    b0_sign: &mut cfg.b0_sign,
                    b0_floor: &mut cfg.b0_floor,
                    position_gain: &mut cfg.position_gain,
                    velocity_reference: &mut cfg.velocity_reference,
                    voltage_limit: &mut cfg.voltage_limit,
                    regress_on_applied: &mut cfg.regress_on_applied,
                    on_degenerate: &mut cfg.on_degenerate,
                },
                n,
                ctx.voltage_limit,
            )?;
            Box::new(ctl::BlockStc::new(cfg).map_err(at(key))?)
        }
        BuiltinController::LiHan(s) => {
            let kd = per_joint("controller.joint_damping", &s.joint_damping, n)?;
            let mut cfg = ctl::LiHanConfig::position(t, s.gain, kd);
            cfg.task_damping = s.task_damping;
            cfg.gravity = match s.gravity {
                GravityChoice::Model => ctl::GravityCompensation::KinematicModel,
                GravityChoice::None => ctl::GravityCompensation::None,
            };
            Box::new(ctl::LiHanController::new(model, cfg).map_err(at(key))?)
        }
        BuiltinController::JointPd(s) => {
            let (kp, kv) = pd(s, n)?;
            Box::new(ctl::JointPd::new(t, &kp, &kv).map_err(at(key))?)
        }
        BuiltinController::PdGravity(s) => {
            let (kp, kv) = pd(s, n)?;
            Box::new(ctl::JointPd::with_gravity(t, &kp, &kv, model).map_err(at(key))?)
        }
        BuiltinController::ComputedTorque(s) => {
            let (kp, kv) = pd(s, n)?;
            Box::new(ctl::ComputedTorque::new(model, t, &kp, &kv).map_err(at(key))?)
        }
        BuiltinController::Rmrc(s) => {
            let cfg = ctl::ResolvedRateConfig {
                period: t,
                space: ctl::TaskSpace::Position,
                task_gain: s.task_gain,
                damping: s.damping,
                kp: per_joint("controller.kp", &s.kp, n)?,
                kv: per_joint("controller.kv", &s.kv, n)?,
                gravity: s.gravity,
                tip: None,
            };
            Box::new(ctl::ResolvedRate::new(model, cfg).map_err(at(key))?)
        }
        BuiltinController::Osc(s) => {
            let cfg = ctl::OperationalSpaceConfig {
                period: t,
                space: ctl::TaskSpace::Position,
                kp: s.kp,
                kv: s.kv,
                damping: s.damping,
                null_damping: s.null_damping,
                tip: None,
            };
            Box::new(ctl::OperationalSpace::new(model, cfg).map_err(at(key))?)
        }
        BuiltinController::SlotineLi(s) => Box::new(slotine_li(s, model, t)?),
    })
}

/// A dynamics error of the controller's model, as the controller reports it.
fn model_error(e: armctl_dynamics::DynamicsError) -> ScenarioError {
    ScenarioError::rejected(
        "controller",
        ctl::ControlError::Model {
            t: f64::NAN,
            source: e,
        },
    )
}

/// `kind = "slotine_li"`: θ̂(0) from the (optionally mass-scaled) model, Γ
/// by `relative_gamma`, K_D given or from a bandwidth.
fn slotine_li(
    s: &crate::schema::SlotineLiSpec,
    model: Model,
    t: f64,
) -> Result<ctl::SlotineLi, ScenarioError> {
    let (key, n) = ("controller", model.nv());
    let kd = match (&s.kd, s.kd_bandwidth) {
        (Some(kd), None) => per_joint("controller.kd", kd, n)?,
        (None, Some(b)) => {
            if !(b.is_finite() && b >= 0.0) {
                return Err(ScenarioError::invalid(
                    "controller.kd_bandwidth",
                    Problem::Negative(b),
                ));
            }
            let mut data = model.data();
            let m0 = armctl_dynamics::crba(&model, &mut data, &vec![0.0; n]).map_err(model_error)?;
            (0..n).map(|j| b * m0[(j, j)]).collect()
        }
        (Some(_), Some(_)) => {
            return Err(ScenarioError::invalid(
                "controller.kd",
                Problem::Conflicts {
                    with: "controller.kd_bandwidth",
                },
            ))
        }
        (None, None) => {
            return Err(ScenarioError::invalid(
                "controller.kd",
                Problem::Required {
                    by: "`slotine_li` (or give `kd_bandwidth`)".into(),
                },
            ))
        }
    };
    let terms = armctl_dynamics::JointTerms {
        armature: s.armature,
        viscous: s.viscous,
        coulomb: s.coulomb,
    };
    let initial_model = match s.initial_mass_scale {
        Some(f) => model
            .scale_masses(f)
            .map_err(at("controller.initial_mass_scale"))?,
        None => model.clone(),
    };
    let zeros = vec![0.0; n];
    let theta0 = terms
        .parameters(&initial_model, &zeros, &zeros)
        .map_err(model_error)?;
    if !(s.adaptation_rate.is_finite() && s.adaptation_rate >= 0.0) {
        return Err(ScenarioError::invalid(
            "controller.adaptation_rate",
            Problem::Negative(s.adaptation_rate),
        ));
    }
    let cfg = ctl::SlotineLiConfig {
        period: t,
        lambda: per_joint("controller.lambda", &s.lambda, n)?,
        kd,
        gamma: ctl::relative_gamma(theta0.as_slice(), n, s.adaptation_rate),
        terms,
        initial: Some(theta0.as_slice().to_vec()),
        composite: s.composite.map(|c| ctl::CompositeConfig {
            filter_bandwidth: c.filter_bandwidth,
            kappa: c.kappa,
        }),
    };
    ctl::SlotineLi::new(model, cfg).map_err(at(key))
}

fn pd(s: &crate::schema::PdSpec, n: usize) -> Result<(Vec<f64>, Vec<f64>), ScenarioError> {
    Ok((
        per_joint("controller.kp", &s.kp, n)?,
        per_joint("controller.kv", &s.kv, n)?,
    ))
}

/// The settings `SisoStcConfig` and `BlockStcConfig` share, by reference.
struct StcFields<'a> {
    forgetting: &'a mut f64,
    initial_covariance: &'a mut f64,
    guards: &'a mut Guards,
    b0_sign: &'a mut Vec<f64>,
    b0_floor: &'a mut Option<ctl::GainFloor>,
    position_gain: &'a mut f64,
    velocity_reference: &'a mut ctl::VelocityReference,
    voltage_limit: &'a mut f64,
    regress_on_applied: &'a mut bool,
    on_degenerate: &'a mut ctl::DegeneratePolicy,
}

/// Applies `[controller.stc]` over a preset: unset keys keep the preset's
/// value; the voltage limit is the scenario's, else the plant's, else the
/// preset's.
fn stc_shared(
    s: &StcSpec,
    f: StcFields<'_>,
    n: usize,
    plant_limit: Option<f64>,
) -> Result<(), ScenarioError> {
    if let Some(v) = s.forgetting {
        *f.forgetting = v;
    }
    if let Some(v) = s.initial_covariance {
        *f.initial_covariance = v;
    }
    if let Some(g) = s.guards {
        *f.guards = match g {
            GuardsChoice::Default => Guards::default(),
            GuardsChoice::None => Guards::none(),
        };
    }
    if let Some(v) = &s.b0_sign {
        *f.b0_sign = per_joint("controller.stc.b0_sign", v, n)?;
    }
    if let Some(v) = s.b0_floor {
        // 0 switches the projection off
        *f.b0_floor = (v != 0.0).then_some(ctl::GainFloor { floor: v });
    }
    if let Some(v) = s.position_gain {
        *f.position_gain = v;
    }
    if let Some(v) = s.velocity_reference {
        *f.velocity_reference = v;
    }
    *f.voltage_limit = s.voltage_limit_v.or(plant_limit).unwrap_or(*f.voltage_limit);
    if let Some(v) = s.regress_on_applied {
        *f.regress_on_applied = v;
    }
    if let Some(v) = s.on_degenerate {
        *f.on_degenerate = v;
    }
    Ok(())
}
