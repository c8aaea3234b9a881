//! Cartesian and joint trajectories, the papers' reference paths, and
//! inverse kinematics.
//!
//! INTERFACE SKELETON: [`sample`] holds the types other crates rely on
//! (samples and the two trajectory traits); the trajectory owner adds the
//! paths, profiles and IK around them.

pub mod sample;

pub use sample::{CartesianSample, CartesianTrajectory, JointSample, JointTrajectory};
