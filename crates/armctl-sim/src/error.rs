//! The crate's error type: every failure names the setting, time step or
//! joint it is about, and never leaks a dependency's type.

use crate::integrator::StepFailure;
use std::fmt;

/// What went wrong while building or running a simulation.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// A setting is out of range or inconsistent (checked before the run).
    InvalidSetting {
        /// The setting, e.g. `plant.dt_s` or `drive[2].resistance_ohm`.
        what: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A joint's DC-motor parameters are not physical; the motor model's
    /// error is the [`source`](std::error::Error::source).
    Motor {
        /// Joint index (0-based).
        joint: usize,
        /// Joint name.
        joint_name: String,
        /// What the motor model reported.
        source: armctl_control::ControlError,
    },
    /// The model could not take the drives' reflected rotor inertia as its
    /// armature; the model's error is the [`source`](std::error::Error::source).
    Model(Box<armctl_dynamics::ModelError>),
    /// The controller's command kind does not match the plant's input kind.
    ActuationMismatch {
        /// What the controller outputs.
        controller: armctl_control::Actuation,
        /// What the plant takes.
        plant: armctl_control::Actuation,
    },
    /// Dimensions of plant, controller or reference disagree.
    DimensionMismatch {
        /// What was being sized.
        what: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A plant step failed (the integrator, the dynamics under it, or a
    /// refused input); the plant's error is the
    /// [`source`](std::error::Error::source).
    Dynamics {
        /// Simulated time at the start of the failing step (s).
        t: f64,
        /// Plant step index.
        step: u64,
        /// Why the step failed.
        source: PlantError,
    },
    /// The plant refused a call other than a step (a measurement, a tip
    /// pose or the joint torques; e.g. a reference of the wrong length).
    Plant {
        /// Simulated time (s).
        t: f64,
        /// What the plant reported.
        source: PlantError,
    },
    /// The controller failed at a sample; its error is the
    /// [`source`](std::error::Error::source).
    Control {
        /// Sample time (s).
        t: f64,
        /// Controller sample index.
        sample: u64,
        /// What the controller reported.
        source: armctl_control::ControlError,
    },
    /// The controller returned `Ok` with a non-finite command (a
    /// controller of the user's that does not check its output).
    NonFiniteCommand {
        /// Sample time (s).
        t: f64,
        /// Controller sample index.
        sample: u64,
        /// Joint index (0-based).
        joint: usize,
        /// Joint name (empty when the plant names none).
        joint_name: String,
        /// The command.
        value: f64,
    },
    /// The state became non-finite or ran away.
    Diverged {
        /// Simulated time (s).
        t: f64,
        /// Plant step index.
        step: u64,
        /// Joint index (0-based).
        joint: usize,
        /// Joint name (empty when the plant names none).
        joint_name: String,
        /// What was detected (`non-finite position`, `velocity above limit`, ...).
        what: String,
        /// The offending value.
        value: f64,
    },
}

/// Why a [`Plant`](crate::Plant) call was refused or failed. A refused call
/// (wrong length, bad step length) changes nothing: state, time and the
/// caller's output buffer are left as they were.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlantError {
    /// A slice has the wrong length.
    Length {
        /// Which argument (`input`, `q`, `measurement.q`, `out`, ...).
        what: &'static str,
        /// The plant's number of joints.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The step length is not finite and positive (a negative `dt` would
    /// run time backwards, a NaN one would poison the state).
    InvalidStep {
        /// The step length given (s).
        dt: f64,
    },
    /// The integration step failed; the integrator's error is the
    /// [`source`](std::error::Error::source).
    Integration(StepFailure),
    /// The dynamics rejected a configuration (tip pose of a non-finite q).
    Dynamics(armctl_dynamics::DynamicsError),
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::Length { what, expected, got } => {
                write!(f, "`{what}` has length {got}, the plant has {expected} joints")
            }
            PlantError::InvalidStep { dt } => write!(f, "step length dt = {dt} s is not finite and > 0"),
            PlantError::Integration(_) => f.write_str("integration step failed"),
            PlantError::Dynamics(_) => f.write_str("dynamics failed"),
        }
    }
}

impl std::error::Error for PlantError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PlantError::Integration(e) => Some(e),
            PlantError::Dynamics(e) => Some(e),
            _ => None,
        }
    }
}

/// "joint 3 `elbow`", or "joint 3" for a plant that names no joints
/// (joints from 0, as in the log: docs/decisions.md).
struct JointLabel<'a>(usize, &'a str);

impl fmt::Display for JointLabel<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.1 {
            "" => write!(f, "joint {}", self.0),
            name => write!(f, "joint {} `{name}`", self.0),
        }
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::InvalidSetting { what, reason } => write!(f, "invalid setting `{what}`: {reason}"),
            SimError::Motor {
                joint, joint_name, ..
            } => {
                write!(f, "invalid motor of joint {joint} `{joint_name}`")
            }
            SimError::Model(_) => f.write_str("the plant's model rejected the drives' rotor inertia"),
            SimError::ActuationMismatch { controller, plant } => write!(
                f,
                "controller outputs {controller:?} but the plant takes {plant:?} (add an adapter: \
                 `adapter = \"torque_to_voltage\"` or `\"voltage_to_torque\"`)"
            ),
            SimError::DimensionMismatch { what, expected, got } => {
                write!(f, "{what}: expected {expected}, got {got}")
            }
            SimError::Dynamics { t, step, .. } => {
                write!(f, "plant step failed at t = {t} s (plant step {step})")
            }
            SimError::Plant { t, .. } => write!(f, "plant refused a call at t = {t} s"),
            SimError::Control { t, sample, .. } => {
                write!(f, "controller failed at t = {t} s (sample {sample})")
            }
            SimError::NonFiniteCommand {
                t,
                sample,
                joint,
                joint_name,
                value,
            } => write!(
                f,
                "controller returned a non-finite command {value} for {} at t = {t} s (sample {sample})",
                JointLabel(*joint, joint_name)
            ),
            SimError::Diverged {
                t,
                step,
                joint,
                joint_name,
                what,
                value,
            } => write!(
                f,
                "simulation diverged at t = {t} s (plant step {step}): {}: {what} ({value})",
                JointLabel(*joint, joint_name)
            ),
        }
    }
}

impl std::error::Error for SimError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SimError::Dynamics { source, .. } | SimError::Plant { source, .. } => Some(source),
            SimError::Model(source) => Some(source.as_ref()),
            SimError::Control { source, .. } | SimError::Motor { source, .. } => Some(source),
            _ => None,
        }
    }
}

pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> SimError {
    SimError::InvalidSetting {
        what: what.into(),
        reason: reason.into(),
    }
}
