//! Controllers for robot manipulators behind one [`Controller`] trait.
//!
//! - [`LiHanController`]: the Li–Han Lyapunov Cartesian law (14) with a
//!   constant or the nonlinear gain (18), position-only or full pose, and
//!   the Lyapunov function (15) as [`lyapunov`].
//! - [`SisoStc`] / [`BlockStc`]: the Koivo–Guo self-tuning controllers,
//!   decentralised (22)–(24) and block MIMO (25)–(30).
//! - Baselines: [`JointPd`] (PD, PD + gravity), [`ComputedTorque`],
//!   [`ResolvedRate`] (RMRC with damped least squares),
//!   [`OperationalSpace`] (Khatib).
//! - [`MotorParameters`] and [`VoltageAdapter`]: the DC-drive contract with
//!   the plant, and a torque controller driving a voltage plant.
//!
//! Every constructor validates its gains and dimensions (typed
//! [`ControlError`]); every `step` allocates nothing and either writes a
//! finite command or returns an error.

// Numeric kernels index several arrays in lock-step; iterator chains would obscure them.
#![allow(clippy::needless_range_loop)]

pub mod baselines;
pub mod cartesian;
pub mod interface;
pub mod li_han;
pub mod motor;
pub mod stc;
mod util;

pub use baselines::{
    ComputedTorque, JointPd, OperationalSpace, OperationalSpaceConfig, ResolvedRate, ResolvedRateConfig,
};
pub use cartesian::{orientation_error, TaskSpace};
pub use interface::{Actuation, ControlError, Controller, Measurement, Reference, ReferenceKind};
pub use li_han::{lyapunov, GravityCompensation, LiHanConfig, LiHanController, LiHanGain, Lyapunov};
pub use motor::{InverseMotorTerms, MotorParameters, VoltageAdapter};
pub use stc::{
    koivo_guo_law, BlockStc, BlockStcConfig, BlockWeight, DegeneratePolicy, EpsilonPolicy, GainFloor,
    SisoStc, SisoStcConfig, VelocityReference,
};
