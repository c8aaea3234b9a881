//! Controllers for robot manipulators behind one [`Controller`] trait.
//!
//! - [`LiHanController`]: the Li–Han Lyapunov Cartesian law (14) with a
//!   constant or the nonlinear gain (18), position-only or full pose, and
//!   the Lyapunov function (15) as [`lyapunov`].
//! - [`SlotineLi`]: the Slotine–Li adaptive controller on the rigid-body
//!   regressor, τ = Y(q, q̇, q̇_r, q̈_r) θ̂ − K_D s, θ̂̇ = −Γ Yᵀ s, with its
//!   Lyapunov function.
//! - [`SisoStc`] / [`BlockStc`]: the Koivo–Guo self-tuning controllers,
//!   decentralised (22)–(24) and block MIMO (25)–(30).
//! - Baselines: [`JointPd`] (PD, PD + gravity), [`ComputedTorque`],
//!   [`ResolvedRate`] (RMRC with damped least squares),
//!   [`OperationalSpace`] (Khatib).
//! - [`ResetSchedule`]: resets a controller at given times (an adaptive
//!   controller's memory-free twin).
//! - [`MotorParameters`], [`MotorPreset`], [`TorqueToVoltage`] and
//!   [`VoltageToTorque`]: the DC-drive model shared with the plant, its
//!   presets, and the two adapters between torque and voltage commands.
//! - [`tuning`]: the stated rules for gains the papers do not give (Li–Han
//!   K_d, baseline PD and computed-torque gains), for any robot.
//!
//! Every constructor validates its gains and dimensions (typed
//! [`ControlError`]); every `step` allocates nothing and either writes a
//! finite command or returns an error.
//!
//! ```
//! use armctl_control::{Controller, LiHanConfig, LiHanController, LiHanGain, Measurement, Reference};
//! use armctl_dynamics::robots;
//! use armctl_trajectory::CartesianSample;
//! use nalgebra::Vector3;
//!
//! // Li–Han (14) with the nonlinear gain (18) on the Li–Han 3-DOF arm.
//! let model = robots::li_han_3dof();
//! let cfg = LiHanConfig::position(1e-3, LiHanGain::PAPER_NONLINEAR, vec![6.0, 6.0, 2.0]);
//! let mut c = LiHanController::new(model, cfg)?;
//! let target = CartesianSample::at_rest(Vector3::new(0.4, 0.2, 0.2));
//! let r = Reference { joint: None, cartesian: Some(target) };
//! let m = Measurement::zeros(3);
//! let mut tau = [0.0; 3];
//! c.step(&m, &r, &mut tau)?;
//! assert!(tau.iter().all(|t| t.is_finite()));
//! // The Lyapunov function (15) at rest is the spring potential alone.
//! let v = c.lyapunov(m.q.as_slice(), m.qd.as_slice(), &target)?;
//! assert_eq!(v.kinetic, 0.0);
//! assert!(v.potential > 0.0);
//! # Ok::<(), armctl_control::ControlError>(())
//! ```

// Numeric kernels index several arrays in lock-step; iterator chains would obscure them.
#![allow(clippy::needless_range_loop)]

mod baselines;
mod cartesian;
mod interface;
mod li_han;
mod motor;
mod reset;
mod slotine_li;
mod stc;
pub mod tuning;
mod util;

pub use baselines::{
    ComputedTorque, JointPd, OperationalSpace, OperationalSpaceConfig, ResolvedRate, ResolvedRateConfig,
};
pub use cartesian::TaskSpace;
pub use interface::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
pub use li_han::{lyapunov, GravityCompensation, LiHanConfig, LiHanController, LiHanGain, Lyapunov};
pub use motor::{
    InverseMotorTerms, MotorParameters, MotorPreset, TorqueToVoltage, VoltageToTorque, PUMA560_RESISTANCE,
    PUMA560_TORQUE_CONSTANT, STANFORD_TABLE,
};
pub use reset::ResetSchedule;
pub use slotine_li::{relative_gamma, CompositeConfig, SlotineLi, SlotineLiConfig};
pub use stc::{
    koivo_guo_law, BlockStc, BlockStcConfig, BlockWeight, DegeneratePolicy, EpsilonPolicy, GainFloor,
    SisoStc, SisoStcConfig, VelocityReference,
};
