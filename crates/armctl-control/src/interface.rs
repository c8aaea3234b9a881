//! The controller trait and what flows through it each sample.

use armctl_trajectory::{CartesianSample, JointSample};
use nalgebra::DVector;
use std::fmt;

/// What a command means physically.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Actuation {
    /// Joint torques / forces (N m, N).
    Torque,
    /// Motor armature voltages (V).
    Voltage,
}

/// Which part of a [`Reference`] a controller reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceKind {
    /// Joint-space reference only.
    Joint,
    /// Cartesian tip reference only.
    Cartesian,
}

/// What the controller is told about the plant at a sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Sample time (s).
    pub t: f64,
    /// Measured joint positions (encoders).
    pub q: DVector<f64>,
    /// Measured joint velocities (tachometers).
    pub qd: DVector<f64>,
}

impl Measurement {
    /// Zeros for `n` joints.
    pub fn zeros(n: usize) -> Self {
        Measurement {
            t: 0.0,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
        }
    }
}

/// The reference at a sample. The runner fills what it has; a controller
/// reads the part its [`ControllerInfo::reference`] names.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Joint-space reference (e.g. a Cartesian path converted by IK).
    pub joint: Option<JointSample>,
    /// Cartesian tip reference.
    pub cartesian: Option<CartesianSample>,
}

/// Why a controller could not be built or could not step.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ControlError {
    /// A gain or setting is out of its valid range.
    InvalidParameter {
        /// Parameter name.
        name: String,
        /// Why it is invalid.
        reason: String,
    },
    /// Vector or model dimensions disagree.
    DimensionMismatch {
        /// What was being sized.
        what: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// The reference lacks the part this controller needs.
    MissingReference {
        /// The part that is missing.
        needed: ReferenceKind,
    },
    /// The step would have produced a non-finite command.
    NonFiniteCommand {
        /// Sample time.
        t: f64,
        /// Joint index.
        joint: usize,
    },
    /// The controller's model rejected a state (wrong length, non-finite
    /// entry, unknown frame); the dynamics error is kept as the
    /// [`source`](std::error::Error::source).
    Model {
        /// Sample time (NaN at construction).
        t: f64,
        /// What the dynamics kernel reported.
        source: armctl_dynamics::DynamicsError,
    },
    /// A Cartesian controller was given a model without any frame to use as
    /// its tip, or a tip frame id out of range.
    MissingTipFrame {
        /// Frame id asked for (None = the model has no frames at all).
        frame: Option<usize>,
    },
    /// A full-pose controller received a Cartesian reference without an
    /// orientation.
    MissingOrientation {
        /// Sample time.
        t: f64,
    },
    /// A control law hit a division by (numerically) zero, e.g. Koivo–Guo
    /// (24) with b̂⁰ = ε = 0 on the paper's literal start.
    DegenerateLaw {
        /// Sample time.
        t: f64,
        /// Joint index.
        joint: usize,
        /// Which quantity vanished.
        what: &'static str,
    },
    /// A measurement entry is NaN or infinite.
    NonFiniteMeasurement {
        /// Sample time.
        t: f64,
        /// Joint index.
        joint: usize,
    },
    /// The online estimator rejected an update; its error is kept as the
    /// [`source`](std::error::Error::source).
    Estimation {
        /// Sample time.
        t: f64,
        /// Joint (SISO) or group (MIMO) index.
        index: usize,
        /// What the estimator reported.
        source: armctl_estimation::EstimationError,
    },
    /// An adaptive law's parameter update rate came out NaN or infinite
    /// (e.g. Slotine–Li θ̂̇ = −Γ Yᵀ s on a diverging state); the estimate is
    /// left unchanged.
    NonFiniteAdaptation {
        /// Sample time.
        t: f64,
        /// Index of the parameter whose rate is not finite.
        parameter: usize,
    },
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::InvalidParameter { name, reason } => {
                write!(f, "invalid parameter `{name}`: {reason}")
            }
            ControlError::DimensionMismatch { what, expected, got } => {
                write!(f, "{what}: expected length {expected}, got {got}")
            }
            ControlError::MissingReference { needed } => write!(f, "reference lacks its {needed:?} part"),
            ControlError::NonFiniteCommand { t, joint } => {
                write!(f, "non-finite command for joint {joint} at t = {t} s")
            }
            ControlError::Model { t, .. } => {
                write!(f, "the controller's model rejected the state at t = {t} s")
            }
            ControlError::MissingTipFrame { frame: Some(id) } => {
                write!(f, "tip frame {id} does not exist in the controller's model")
            }
            ControlError::MissingTipFrame { frame: None } => {
                f.write_str("a Cartesian controller needs a tip frame, but the model has none")
            }
            ControlError::MissingOrientation { t } => {
                write!(
                    f,
                    "full-pose controller got a Cartesian reference without orientation at t = {t} s"
                )
            }
            ControlError::DegenerateLaw { t, joint, what } => {
                write!(f, "control law degenerate for joint {joint} at t = {t} s: {what}")
            }
            ControlError::NonFiniteMeasurement { t, joint } => {
                write!(f, "non-finite measurement for joint {joint} at t = {t} s")
            }
            ControlError::Estimation { t, index, .. } => write!(f, "estimator {index} failed at t = {t} s"),
            ControlError::NonFiniteAdaptation { t, parameter } => {
                write!(
                    f,
                    "non-finite adaptation rate for parameter {parameter} at t = {t} s"
                )
            }
        }
    }
}

impl std::error::Error for ControlError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ControlError::Model { source, .. } => Some(source),
            ControlError::Estimation { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// What a controller is, fixed when it is built: its name, how many joints
/// it commands, its sample period, the reference part it reads and what its
/// command means. [`Controller::info`] returns it; the runner checks it
/// against the plant and the reference once, before a run.
///
/// Built only through [`ControllerInfo::new`], so the period is always
/// finite and positive.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerInfo {
    name: String,
    dof: usize,
    period: f64,
    reference: ReferenceKind,
    output: Actuation,
}

impl ControllerInfo {
    /// Errors: a period that is not finite and positive
    /// ([`ControlError::InvalidParameter`] naming `period`).
    pub fn new(
        name: impl Into<String>,
        dof: usize,
        period: f64,
        reference: ReferenceKind,
        output: Actuation,
    ) -> Result<Self, ControlError> {
        crate::util::period(period)?;
        Ok(ControllerInfo {
            name: name.into(),
            dof,
            period,
            reference,
            output,
        })
    }

    /// Short name for logs and reports.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of joints it commands: the length of the command, `q` and `q̇`.
    pub fn dof(&self) -> usize {
        self.dof
    }
    /// Sample period T (s), finite and > 0.
    pub fn period(&self) -> f64 {
        self.period
    }
    /// The reference part it consumes.
    pub fn reference(&self) -> ReferenceKind {
        self.reference
    }
    /// What its command means.
    pub fn output(&self) -> Actuation {
        self.output
    }

    /// The same controller under another name and command kind: what an
    /// adapter wrapping it (torque → voltage, voltage → torque) reports.
    pub fn adapted(&self, name: impl Into<String>, output: Actuation) -> Self {
        ControllerInfo {
            name: name.into(),
            output,
            ..self.clone()
        }
    }
}

/// A digital controller sampled every [`ControllerInfo::period`] seconds.
///
/// The runner checks [`Controller::info`] against the plant and the
/// reference once, before the run; then it calls [`Controller::step`] once
/// per sample, applies the command through the plant's actuators (which may
/// saturate it), and reports the input actually applied through
/// [`Controller::applied`]. Both must allocate nothing. A controller used
/// on its own (outside a runner) still refuses wrong lengths in `step` with
/// a [`ControlError::DimensionMismatch`].
pub trait Controller {
    /// Name, joints, period, reference and output kinds; fixed for the
    /// controller's life (a runner reads it once).
    fn info(&self) -> &ControllerInfo;
    /// Back to the initial internal state (estimates, memories).
    fn reset(&mut self);
    /// Computes the command for this sample into `command` (length
    /// `info().dof()`).
    ///
    /// On `Err` the built-in controllers leave `command` all zeros (no
    /// torque, no voltage), never a partial or non-finite command; an
    /// implementation of its own should do the same.
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError>;
    /// The input the actuators really applied after saturation (adaptive
    /// controllers regress on it). Default: ignored.
    fn applied(&mut self, _applied: &[f64]) {}
    /// Names of the internal parameters exposed to the log (not per sample).
    fn parameter_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Current internal parameters (e.g. estimates) into `out`, same order as
    /// `parameter_names()`. Default: nothing.
    fn parameters(&self, _out: &mut [f64]) {}
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn info(&self) -> &ControllerInfo {
        (**self).info()
    }
    fn reset(&mut self) {
        (**self).reset()
    }
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        (**self).step(measurement, reference, command)
    }
    fn applied(&mut self, applied: &[f64]) {
        (**self).applied(applied)
    }
    fn parameter_names(&self) -> Vec<String> {
        (**self).parameter_names()
    }
    fn parameters(&self, out: &mut [f64]) {
        (**self).parameters(out)
    }
}
