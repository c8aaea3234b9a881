//! `[plant]`: drives, sensors, integrator, into a `RigidBodyPlant`. The
//! plant's constructor checks the drives, sensors and integrator; here the
//! settings are only put together.

use super::per_joint;
use crate::error::{at, Problem, ScenarioError};
use crate::schema::{DriveSpec, MotorsSpec, PlantSpec, SensorPreset, SensorSpec};
use armctl_control::{Actuation, MotorParameters};
use armctl_dynamics::units::inches;
use armctl_dynamics::{JointType, Model};
use armctl_sim::{JointDrive, JointStops, RigidBodyPlant, SensorModel};

/// The plant and what the controller side needs to know of it.
pub(crate) struct PlantParts {
    /// The plant (at rest at q = 0 until the start state is set).
    pub plant: RigidBodyPlant,
    /// What its input means.
    pub input: Actuation,
    /// Its motors, when the drives have any.
    pub motors: Option<Vec<MotorParameters>>,
    /// Its voltage limit, when voltage-driven (V).
    pub voltage_limit: Option<f64>,
}

/// Builds the plant over the true model.
pub(crate) fn build(truth: &Model, p: &PlantSpec, seed: u64) -> Result<PlantParts, ScenarioError> {
    let n = truth.nv();
    let (drives, input, motor_list, voltage_limit) = match &p.drive {
        DriveSpec::Torque(t) => {
            let limits = match &t.torque_limit {
                Some(l) => per_joint("plant.drive.torque_limit", l, n)?,
                None => truth.joints().iter().map(|j| j.limits.effort).collect(),
            };
            let motor_list = t.motors.as_ref().map(|m| motors(m, n)).transpose()?;
            let drives = match &motor_list {
                Some(ms) => (0..n)
                    .map(|i| JointDrive::torque_with_rotor(limits[i], &ms[i], t.friction))
                    .collect(),
                None if t.friction => {
                    return Err(ScenarioError::invalid(
                        "plant.drive.friction",
                        Problem::Required {
                            by: "friction on a torque drive (give `motors`)".into(),
                        },
                    ))
                }
                None => limits.iter().map(|&l| JointDrive::torque(l)).collect(),
            };
            (drives, Actuation::Torque, motor_list, None)
        }
        DriveSpec::DcMotor(d) => {
            let ms = motors(&d.motors, n)?;
            let drives = ms
                .iter()
                .map(|m| JointDrive::dc_motor(*m, d.voltage_limit_v, d.friction))
                .collect();
            (drives, Actuation::Voltage, Some(ms), Some(d.voltage_limit_v))
        }
    };
    let sensors = sensors(truth, &p.sensors, seed)?;
    let mut plant = RigidBodyPlant::new(truth.clone(), drives, input, p.integrator, sensors)
        .map_err(|e| ScenarioError::rejected(plant_key(&e), e))?;
    if let Some(eps) = p.coulomb_smoothing {
        plant = plant
            .with_coulomb_smoothing(eps)
            .map_err(at("plant.coulomb_smoothing"))?;
    }
    if let Some(s) = p.joint_stops {
        plant = plant
            .with_joint_stops(JointStops {
                stiffness: s.stiffness,
                damping: s.damping,
            })
            .map_err(at("plant.joint_stops"))?;
    }
    Ok(PlantParts {
        plant,
        input,
        motors: motor_list,
        voltage_limit,
    })
}

/// The `[plant]` table a plant constructor error is about.
fn plant_key(e: &armctl_sim::SimError) -> &'static str {
    match e {
        armctl_sim::SimError::InvalidSetting { what, .. } if what.starts_with("sensors") => "plant.sensors",
        armctl_sim::SimError::InvalidSetting { what, .. } if what.starts_with("integrator") => {
            "plant.integrator"
        }
        armctl_sim::SimError::InvalidSetting { what, .. }
            if what.starts_with("drive") || what.starts_with("motor") =>
        {
            "plant.drive"
        }
        armctl_sim::SimError::Motor { .. } => "plant.drive",
        _ => "plant",
    }
}

/// The motors of a drive: the preset (if any) with the overrides applied.
/// Without a preset the electrical constants and the gear are required;
/// rotor inertia and friction default to zero.
pub(crate) fn motors(spec: &MotorsSpec, n: usize) -> Result<Vec<MotorParameters>, ScenarioError> {
    let key = "plant.drive.motors";
    let mut ms = match spec.preset {
        Some(p) => p.motors_for(n).map_err(at(key))?,
        None => {
            for (name, v) in [
                ("torque_constant", &spec.torque_constant),
                ("back_emf", &spec.back_emf),
                ("resistance_ohm", &spec.resistance_ohm),
                ("gear_ratio", &spec.gear_ratio),
            ] {
                if v.is_none() {
                    return Err(ScenarioError::invalid(
                        format!("{key}.{name}"),
                        Problem::Required {
                            by: "motors without a `preset`".into(),
                        },
                    ));
                }
            }
            vec![
                MotorParameters {
                    torque_constant: 0.0,
                    back_emf: 0.0,
                    resistance: 0.0,
                    gear_ratio: 0.0,
                    rotor_inertia: 0.0,
                    viscous: 0.0,
                    coulomb: (0.0, 0.0),
                };
                n
            ]
        }
    };
    type Field = fn(&mut MotorParameters) -> &mut f64;
    let overrides: [(&str, &Option<crate::schema::PerJoint>, Field); 8] = [
        ("torque_constant", &spec.torque_constant, |m| {
            &mut m.torque_constant
        }),
        ("back_emf", &spec.back_emf, |m| &mut m.back_emf),
        ("resistance_ohm", &spec.resistance_ohm, |m| &mut m.resistance),
        ("gear_ratio", &spec.gear_ratio, |m| &mut m.gear_ratio),
        ("rotor_inertia", &spec.rotor_inertia, |m| &mut m.rotor_inertia),
        ("viscous", &spec.viscous, |m| &mut m.viscous),
        ("coulomb_pos", &spec.coulomb_pos, |m| &mut m.coulomb.0),
        ("coulomb_neg", &spec.coulomb_neg, |m| &mut m.coulomb.1),
    ];
    for (name, v, field) in overrides {
        if let Some(v) = v {
            let values = per_joint(&format!("{key}.{name}"), v, n)?;
            for (m, x) in ms.iter_mut().zip(values) {
                *field(m) = x;
            }
        }
    }
    for (j, m) in ms.iter().enumerate() {
        m.validate(j).map_err(at(key))?;
    }
    Ok(ms)
}

fn is_prismatic(model: &Model) -> Vec<bool> {
    model
        .joints()
        .iter()
        .map(|j| matches!(j.joint_type, JointType::Prismatic { .. }))
        .collect()
}

/// `[plant.sensors]`: the preset with its overrides (the plant checks the values).
fn sensors(model: &Model, s: &SensorSpec, seed: u64) -> Result<SensorModel, ScenarioError> {
    let n = model.nv();
    let mut out = match s.preset {
        SensorPreset::KoivoGuo => SensorModel::koivo_guo(model, seed),
        SensorPreset::None => SensorModel {
            seed,
            ..SensorModel::perfect(n)
        },
    };
    let metres_or_inches = |m: Option<f64>, inch: Option<f64>, key: &str, other: &'static str| match (m, inch)
    {
        (Some(_), Some(_)) => Err(ScenarioError::invalid(key, Problem::Conflicts { with: other })),
        (Some(v), None) => Ok(Some(v)),
        (None, Some(v)) => Ok(Some(inches(v))),
        (None, None) => Ok(None),
    };
    let pp = metres_or_inches(
        s.position_sigma_prismatic_m,
        s.position_sigma_prismatic_in,
        "plant.sensors.position_sigma_prismatic_m",
        "position_sigma_prismatic_in",
    )?;
    let vp = metres_or_inches(
        s.velocity_sigma_prismatic_m_s,
        s.velocity_sigma_prismatic_in_s,
        "plant.sensors.velocity_sigma_prismatic_m_s",
        "velocity_sigma_prismatic_in_s",
    )?;
    let (pr, vr) = (s.position_sigma_revolute_rad, s.velocity_sigma_revolute_rad_s);
    for (i, prismatic) in is_prismatic(model).into_iter().enumerate() {
        let (p, v) = if prismatic { (pp, vp) } else { (pr, vr) };
        if let Some(p) = p {
            out.position_sigma[i] = p;
        }
        if let Some(v) = v {
            out.velocity_sigma[i] = v;
        }
        if prismatic {
            if let Some(r) = s.encoder_resolution_m {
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
