//! Rigid-body kinematics and dynamics for robot manipulators.
//!
//! Design (after Pinocchio): [`Model`] is the immutable description, [`Data`]
//! the preallocated scratch workspace; algorithms are free functions
//! `algo(&model, &mut data, q, qd, ...)` that allocate nothing and write their
//! result into `data`, returning a borrow of it.
//!
//! Conventions: SI units; joint order depth-first from the root, children in
//! file order; Jacobian rows `[v; ω]`; `nq == nv` (revolute, continuous,
//! prismatic joints only; fixed joints are merged into their parent body).
//!
//! ```
//! use armctl_dynamics::{crba, frame_jacobian, gravity, Model, ReferenceFrame};
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ur5.urdf");
//! let model = Model::from_urdf_file(urdf)?.with_tip("tool0")?;
//! let mut data = model.data();
//! let q = [0.1, -0.5, 0.8, 0.0, 0.3, 0.0];
//! let m = crba(&model, &mut data, &q)?.clone();
//! let g = gravity(&model, &mut data, &q)?;
//! assert!(m[(0, 0)] > 0.0 && g[1].abs() > 1.0);
//! let j = frame_jacobian(&model, &mut data, &q, model.tip(), ReferenceFrame::WorldAligned)?;
//! assert_eq!(j.ncols(), 6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod aba;
mod builder;
mod canonical;
mod coriolis;
mod crba;
mod data;
mod dh;
mod edit;
mod energy;
mod error;
mod inertia;
mod joint;
mod joint_kinds;
mod kinematics;
mod model;
mod parameters;
mod regressor;
mod regressor_pass;
mod rnea;
mod spatial;
mod trig;
mod urdf;
mod urdf_write;

pub use aba::aba;
pub use builder::ModelBuilder;
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use data::{Data, ReferenceFrame};
pub use dh::{DhConvention, DhLink};
pub use energy::{kinetic_energy, potential_energy};
pub use error::{DynamicsError, Location, ModelError};
pub use inertia::{Inertia, InertiaError, MAX_INERTIA, MAX_LENGTH, MAX_MASS};
pub use kinematics::{
    forward_kinematics, frame_jacobian, frame_pose, frame_pose_jacobian, frame_position,
    frame_position_jacobian, jacobian_dot_times_qd,
};
pub use model::{Frame, FrameId, Joint, JointIndex, JointLimits, JointType, Model};
pub use parameters::BODY_PARAMETER_NAMES;
pub use regressor::{
    coriolis_transpose_regressor, coriolis_transpose_regressor_into, momentum_regressor,
    momentum_regressor_into, slotine_li_regressor, slotine_li_regressor_into, torque_regressor,
    torque_regressor_into, JointTerms, PARAMETERS_PER_BODY,
};
pub use rnea::{coriolis_times_qd, gravity, rnea, rnea_with_wrench};
pub use urdf_write::URDF_UNLIMITED;

/// Built-in robots, each documented with its source.
pub mod robots;
pub mod units;
