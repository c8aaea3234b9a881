//! `[plant]`: the simulated ("true") arm, its drives and sensors.

use super::PerJoint;
use crate::tagged::{self, Kind, TaggedTable};
use armctl_control::MotorPreset;
use armctl_sim::Integrator;
use serde::{Deserialize, Deserializer};

/// `[plant]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Integration step (s). Default 0.0025 (the papers' 2.5 ms).
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// `"rk4"` (default), `"semi_implicit_euler"` or
    /// `{ rk45 = { rtol = 1e-8, atol = 1e-10 } }`.
    #[serde(default = "default_integrator")]
    pub integrator: Integrator,
    /// Payload at the tip (kg). At most one of `payload_kg`, `payload_lb`.
    #[serde(default)]
    pub payload_kg: Option<f64>,
    /// Payload at the tip (lb).
    #[serde(default)]
    pub payload_lb: Option<f64>,
    /// Payload offset in the tip frame (m). Default 0.
    #[serde(default)]
    pub payload_offset_m: [f64; 3],
    /// Scale of every link's mass and inertia in the TRUE arm (model mismatch). Default 1.
    #[serde(default = "one")]
    pub mass_scale: f64,
    /// Velocity scale of the smoothed Coulomb sign (rad/s or m/s). Default: the plant's.
    #[serde(default)]
    pub coulomb_smoothing: Option<f64>,
    /// Joint stops at the model's limits, `{ stiffness = …, damping = … }`
    /// (a stiff spring-damper beyond each limit). Default: none (off).
    #[serde(default)]
    pub joint_stops: Option<JointStopsSpec>,
    /// Drive train.
    #[serde(default)]
    pub drive: DriveSpec,
    /// Sensors.
    #[serde(default)]
    pub sensors: SensorSpec,
}

fn default_dt() -> f64 {
    0.0025
}
fn default_integrator() -> Integrator {
    Integrator::Rk4
}
fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn forty() -> f64 {
    40.0
}

impl Default for PlantSpec {
    fn default() -> Self {
        PlantSpec {
            dt_s: default_dt(),
            integrator: default_integrator(),
            payload_kg: None,
            payload_lb: None,
            payload_offset_m: [0.0; 3],
            mass_scale: 1.0,
            coulomb_smoothing: None,
            joint_stops: None,
            drive: DriveSpec::default(),
            sensors: SensorSpec::default(),
        }
    }
}

/// `[plant] joint_stops = { stiffness = …, damping = … }`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointStopsSpec {
    /// Stop stiffness (N m/rad on revolute joints, N/m on prismatic ones; > 0).
    pub stiffness: f64,
    /// Stop damping (N m s/rad or N s/m; ≥ 0). Default 0.
    #[serde(default)]
    pub damping: f64,
}

/// `[plant.drive]`, tagged by `kind`.
#[derive(Debug, Clone, PartialEq)]
pub enum DriveSpec {
    /// `kind = "torque"`: ideal torque (force) sources.
    Torque(TorqueDriveSpec),
    /// `kind = "dc_motor"`: voltage-driven DC motors.
    DcMotor(DcMotorDriveSpec),
}

impl Default for DriveSpec {
    fn default() -> Self {
        DriveSpec::Torque(TorqueDriveSpec::default())
    }
}

/// The built-in drive kinds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriveKind {
    /// Ideal torque sources.
    Torque(TorqueDriveSpec),
    /// DC motors.
    DcMotor(DcMotorDriveSpec),
}

/// Settings of `kind = "torque"`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueDriveSpec {
    /// Torque limit (N m / N). Default: the model's effort limits.
    #[serde(default)]
    pub torque_limit: Option<PerJoint>,
    /// Geared rotors behind the torque source: their reflected inertia
    /// G²Jm (and, with `friction`, their friction) join the arm.
    #[serde(default, deserialize_with = "optional_motors")]
    pub motors: Option<MotorsSpec>,
    /// Include the rotors' reflected viscous and Coulomb friction. Default false.
    #[serde(default)]
    pub friction: bool,
}

/// Settings of `kind = "dc_motor"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcMotorDriveSpec {
    /// The motors (a preset, every constant, or a preset with overrides).
    #[serde(deserialize_with = "motors")]
    pub motors: MotorsSpec,
    /// Include reflected viscous and Coulomb friction. Default true.
    #[serde(default = "yes")]
    pub friction: bool,
    /// Voltage limit (V). Default 40.
    #[serde(default = "forty")]
    pub voltage_limit_v: f64,
}

impl TaggedTable for DriveSpec {
    const TABLE: &'static str = "plant.drive";
    const SHARED_KEYS: &'static [&'static str] = &[];
    const OPEN: bool = false;
    const DEFAULT_KIND: Option<&'static str> = Some("torque");
    type Shared = NoShared;
    type Variant = DriveKind;
    fn assemble(_: NoShared, _: String, kind: Kind<DriveKind>) -> Self {
        match kind {
            Kind::Builtin(DriveKind::Torque(t)) => DriveSpec::Torque(t),
            Kind::Builtin(DriveKind::DcMotor(m)) => DriveSpec::DcMotor(m),
            Kind::Custom { .. } => unreachable!("closed table"),
        }
    }
}

impl<'de> Deserialize<'de> for DriveSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        tagged::deserialize(d)
    }
}

/// A tagged table without shared keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoShared {}

/// The motors of a drive: `motors = "stanford"` (a preset) or a table with
/// an optional `preset` and per-joint overrides of its constants (motor
/// side, SI).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorsSpec {
    /// The preset the constants start from (none: every constant is needed).
    #[serde(default)]
    pub preset: Option<MotorPreset>,
    /// Torque constant K_t (N m/A).
    #[serde(default)]
    pub torque_constant: Option<PerJoint>,
    /// Back-EMF constant K_e (V s/rad).
    #[serde(default)]
    pub back_emf: Option<PerJoint>,
    /// Armature resistance R (Ω).
    #[serde(default)]
    pub resistance_ohm: Option<PerJoint>,
    /// Gear ratio G (motor rad per joint rad or m).
    #[serde(default)]
    pub gear_ratio: Option<PerJoint>,
    /// Rotor inertia J_m (kg m²).
    #[serde(default)]
    pub rotor_inertia: Option<PerJoint>,
    /// Viscous friction B_m (N m s/rad).
    #[serde(default)]
    pub viscous: Option<PerJoint>,
    /// Coulomb friction for positive motion (N m, ≥ 0).
    #[serde(default)]
    pub coulomb_pos: Option<PerJoint>,
    /// Coulomb friction for negative motion (N m, ≤ 0).
    #[serde(default)]
    pub coulomb_neg: Option<PerJoint>,
}

/// `motors = "stanford"` or a [`MotorsSpec`] table.
fn motors<'de, D: Deserializer<'de>>(d: D) -> Result<MotorsSpec, D::Error> {
    struct V;
    impl<'de> serde::de::Visitor<'de> for V {
        type Value = MotorsSpec;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a motor preset name or a table of motor constants")
        }
        fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<MotorsSpec, E> {
            let preset = MotorPreset::deserialize(serde::de::value::StrDeserializer::<E>::new(s))?;
            Ok(MotorsSpec {
                preset: Some(preset),
                ..MotorsSpec::default()
            })
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<MotorsSpec, A::Error> {
            MotorsSpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
        }
    }
    d.deserialize_any(V)
}

fn optional_motors<'de, D: Deserializer<'de>>(d: D) -> Result<Option<MotorsSpec>, D::Error> {
    motors(d).map(Some)
}

/// The sensor preset of `[plant.sensors]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorPreset {
    /// Perfect sensors (default).
    #[default]
    None,
    /// Koivo–Guo Example 1: σ = 0.005 rad revolute, 0.05 in prismatic, on q and q̇.
    KoivoGuo,
}

/// `[plant.sensors]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// The preset the other keys override.
    #[serde(default)]
    pub preset: SensorPreset,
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
