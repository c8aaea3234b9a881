//! Cartesian and joint trajectories, the papers' reference paths, and
//! inverse kinematics.
//!
//! * [`sample`]: the shared sample types and the two trajectory traits
//!   ([`CartesianTrajectory`], [`JointTrajectory`]); [`sampling`]: the
//!   discrete sequence a controller with period T consumes.
//! * Cartesian paths, all "geometry × [`TimeLaw`]": [`LinePath`],
//!   [`CircleArc`], [`ParametricCurve`], [`Polyline`], orientation
//!   ([`OrientationPath`], [`Oriented`]) and composition ([`Hold`],
//!   [`Reversed`], [`Sequence`]).
//! * Joint profiles: [`QuinticJoint`], [`TrapezoidalJoint`], [`QuinticSpline`].
//! * Inverse kinematics: [`IkSolver`] (damped least squares, any model and
//!   frame) and [`PumaIk`] (closed form, eight branches); [`cartesian_to_joint`]
//!   turns a Cartesian path into a joint path with a [`ConversionReport`];
//!   [`singularity`] gives Jacobian singular values along a path.
//! * [`excitation`]: finite Fourier series excitation trajectories for
//!   identification, optimised for the condition number of the base
//!   regressor within position, velocity and acceleration limits.
//! * [`paper`]: the Koivo–Guo and Li–Han reference paths by name, with IK
//!   seeds; frames and choices in `docs/trajectory.md`.
//!
//! Every constructor validates its input and returns a typed
//! [`TrajectoryError`]; sampling never allocates.

mod circle;
mod compose;
mod convert;
mod curve;
mod error;
mod excitation;
mod ik;
mod joint;
mod line;
mod orientation;
pub mod paper;
mod polyline;
mod profile;
mod puma;
mod sample;
mod sampling;
mod singularity;

pub use circle::CircleArc;
pub use compose::{
    peak_speed, Hold, HoldJoint, JointSetpoint, Reversed, Sequence, SharedPath, Stationary, TimeScaled,
    CONTINUITY_TOLERANCE,
};
pub use convert::{
    cartesian_to_joint, ConversionOptions, ConversionReport, IkFailure, JointPath, LimitPolicy,
    LimitViolation, OrientationMode,
};
pub use curve::ParametricCurve;
pub use error::{IkError, IkErrorKind, TrajectoryError};
pub use excitation::{
    excitation_condition, optimise_excitation, ExcitationDesign, ExcitationError, ExcitationLimits,
    ExcitationOptions, FourierExcitation,
};
pub use ik::{mid_range, IkOptions, IkSolver, IkStats, IkTarget};
pub use joint::{QuinticJoint, QuinticSpline, TrapezoidalJoint};
pub use line::LinePath;
pub use orientation::{orientation_error, OrientationPath, Oriented};
pub use polyline::{Polyline, SegmentTiming};
pub use profile::{Progress, TimeLaw};
pub use puma::{Elbow, PumaBranch, PumaIk, Shoulder, Wrist};
pub use sample::{CartesianSample, CartesianTrajectory, JointSample, JointTrajectory};
pub use sampling::{CartesianSamples, JointTable, SampleClock};
pub use singularity::{singular_values, singular_values_along, SingularProfile, TaskRows};

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
