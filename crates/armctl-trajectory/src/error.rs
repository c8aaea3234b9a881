//! Typed errors for path construction, sampling, IK and conversion.

use armctl_dynamics::DynamicsError;
use nalgebra::DVector;
use std::fmt;

/// Errors from building or sampling a trajectory.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// A parameter is NaN or infinite.
    NonFinite {
        /// Which parameter.
        what: &'static str,
    },
    /// A duration, period, speed or length that must be positive is not.
    NotPositive {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter is outside its admissible range.
    OutOfRange {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
    /// A segment with coincident end points (a zero-length line, a waypoint
    /// repeated, a zero swept angle).
    ZeroLength {
        /// Segment index (0 for single-segment paths).
        segment: usize,
    },
    /// The circle's start point does not lie on the circle.
    StartNotOnCircle {
        /// Distance of the start point from the circle's plane (m).
        distance_from_plane: f64,
        /// Distance of the start point from the centre (m).
        distance_from_centre: f64,
        /// The requested radius (m).
        radius: f64,
    },
    /// Too few points (waypoints, samples, via points).
    TooFewPoints {
        /// What was counted.
        what: &'static str,
        /// How many were given.
        got: usize,
        /// How many are needed.
        need: usize,
    },
    /// Vectors of different lengths where equal lengths are needed.
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// Consecutive parts of a sequence do not meet.
    Discontinuous {
        /// Index of the part whose start does not meet the previous end.
        part: usize,
        /// Position gap (m).
        gap: f64,
    },
    /// A frame or model evaluation failed.
    Dynamics {
        /// The sample index at which it failed (0 when not along a path).
        step: usize,
        /// The underlying error.
        source: DynamicsError,
    },
    /// The model does not have the structure an analytic solver requires.
    UnsupportedModel {
        /// Why, in words.
        reason: String,
    },
}

impl fmt::Display for TrajectoryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrajectoryError::NonFinite { what } => write!(f, "{what} is not finite"),
            TrajectoryError::NotPositive { what, value } => {
                write!(f, "{what} must be positive, got {value}")
            }
            TrajectoryError::OutOfRange {
                what,
                value,
                expected,
            } => write!(f, "{what} = {value} is out of range (expected {expected})"),
            TrajectoryError::ZeroLength { segment } => {
                write!(f, "segment {segment} has zero length")
            }
            TrajectoryError::StartNotOnCircle {
                distance_from_plane,
                distance_from_centre,
                radius,
            } => write!(
                f,
                "circle start point is {distance_from_plane:.3e} m off the plane and \
                 {distance_from_centre} m from the centre (radius {radius} m)"
            ),
            TrajectoryError::TooFewPoints { what, got, need } => {
                write!(f, "{what}: got {got}, need at least {need}")
            }
            TrajectoryError::DimensionMismatch { what, expected, got } => {
                write!(f, "{what}: expected length {expected}, got {got}")
            }
            TrajectoryError::Discontinuous { part, gap } => {
                write!(
                    f,
                    "part {part} starts {gap:.3e} m away from where part {} ends",
                    part - 1
                )
            }
            TrajectoryError::Dynamics { step, source } => {
                write!(f, "kinematics failed at step {step}: {source}")
            }
            TrajectoryError::UnsupportedModel { reason } => write!(f, "unsupported model: {reason}"),
        }
    }
}

impl std::error::Error for TrajectoryError {}

/// Why an inverse-kinematics solve failed. Always carries the closest
/// configuration found and its residual, so a caller can decide to use it.
#[derive(Debug, Clone, PartialEq)]
pub struct IkError {
    /// What went wrong.
    pub kind: IkErrorKind,
    /// The configuration with the smallest residual found (finite, inside the
    /// joint limits when limits are enforced).
    pub closest: DVector<f64>,
    /// Position residual ‖p* − p(q)‖ at `closest` (m).
    pub position_residual: f64,
    /// Orientation residual ‖log(R* R(q)ᵀ)‖ at `closest` (rad); 0 for
    /// position-only targets.
    pub orientation_residual: f64,
    /// Iterations spent (all attempts).
    pub iterations: usize,
}

/// The kind of an [`IkError`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum IkErrorKind {
    /// The iteration budget ran out before reaching the tolerance (the target
    /// may be out of reach, or only reachable outside the joint limits).
    NotConverged,
    /// The target or the seed is invalid (non-finite, wrong length).
    BadInput {
        /// What was wrong.
        what: &'static str,
    },
    /// Forward kinematics failed.
    Dynamics(DynamicsError),
    /// The analytic solver has no solution on this branch (out of reach).
    Unreachable,
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            IkErrorKind::NotConverged => write!(
                f,
                "IK did not converge after {} iterations: residual {:.3e} m, {:.3e} rad",
                self.iterations, self.position_residual, self.orientation_residual
            ),
            IkErrorKind::BadInput { what } => write!(f, "IK input invalid: {what}"),
            IkErrorKind::Dynamics(e) => write!(f, "IK kinematics failed: {e}"),
            IkErrorKind::Unreachable => write!(
                f,
                "target unreachable on this branch (closest residual {:.3e} m)",
                self.position_residual
            ),
        }
    }
}

impl std::error::Error for IkError {}

/// Checks that `x` is finite, naming it otherwise.
pub(crate) fn finite(what: &'static str, x: f64) -> Result<f64, TrajectoryError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(TrajectoryError::NonFinite { what })
    }
}

/// Checks that `x` is finite and strictly positive.
pub(crate) fn positive(what: &'static str, x: f64) -> Result<f64, TrajectoryError> {
    finite(what, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(TrajectoryError::NotPositive { what, value: x })
    }
}

/// Checks that every component of a 3-vector is finite.
pub(crate) fn finite3(
    what: &'static str,
    v: &nalgebra::Vector3<f64>,
) -> Result<nalgebra::Vector3<f64>, TrajectoryError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(*v)
    } else {
        Err(TrajectoryError::NonFinite { what })
    }
}
