//! The crate's error type: every failure names the setting, time step or
//! joint it is about, and never leaks a dependency's type.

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
    /// The dynamics failed at a plant step.
    Dynamics {
        /// Simulated time at the start of the failing step (s).
        t: f64,
        /// Plant step index.
        step: u64,
        /// Message from the dynamics or integrator.
        message: String,
    },
    /// The controller failed at a sample.
    Control {
        /// Sample time (s).
        t: f64,
        /// Controller sample index.
        sample: u64,
        /// Message from the controller.
        message: String,
    },
    /// The state became non-finite or ran away.
    Diverged {
        /// Simulated time (s).
        t: f64,
        /// Plant step index.
        step: u64,
        /// Joint index (0-based).
        joint: usize,
        /// Joint name.
        joint_name: String,
        /// What was detected (`non-finite position`, `velocity above limit`, ...).
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A scenario file could not be read or is invalid (message names file, line and column).
    Scenario(String),
    /// Writing an output failed.
    Io(String),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::InvalidSetting { what, reason } => write!(f, "invalid setting `{what}`: {reason}"),
            SimError::ActuationMismatch { controller, plant } => write!(
                f,
                "controller outputs {controller:?} but the plant takes {plant:?} (add an adapter: \
                 `adapter = \"torque_to_voltage\"` or `\"voltage_to_torque\"`)"
            ),
            SimError::DimensionMismatch { what, expected, got } => {
                write!(f, "{what}: expected {expected}, got {got}")
            }
            SimError::Dynamics { t, step, message } => {
                write!(f, "dynamics failed at t = {t} s (plant step {step}): {message}")
            }
            SimError::Control { t, sample, message } => {
                write!(f, "controller failed at t = {t} s (sample {sample}): {message}")
            }
            SimError::Diverged {
                t,
                step,
                joint,
                joint_name,
                what,
                value,
            } => write!(
                f,
                "simulation diverged at t = {t} s (plant step {step}): joint {joint} `{joint_name}`: {what} ({value})"
            ),
            SimError::Scenario(m) => f.write_str(m),
            SimError::Io(m) => write!(f, "i/o: {m}"),
        }
    }
}

impl std::error::Error for SimError {}

pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> SimError {
    SimError::InvalidSetting {
        what: what.into(),
        reason: reason.into(),
    }
}
