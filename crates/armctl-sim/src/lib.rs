//! Simulation of robot manipulators under digital control: plants (rigid
//! body behind torque sources or voltage-driven DC motors), integrators,
//! a multi-rate runner with logs and metrics. TOML scenarios live in
//! `armctl-scenario`.
//!
//! Layering: a [`plant::Plant`] is continuous and stepped at `dt`; an
//! `armctl_control::Controller` samples every `T = k·dt` and its command is
//! held (ZOH) between samples; a [`runner::ReferenceSource`] supplies joint
//! and/or Cartesian references; the [`runner::Runner`] ties them together,
//! allocation-free per step, and records a [`log::Log`] per controller sample.

// Index loops over joints read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod drive;
pub mod error;
pub mod integrator;
pub mod limits;
pub mod log;
pub mod metrics;
pub mod plant;
pub mod reference;
pub mod runner;
pub mod stops;

pub use drive::JointDrive;
pub use error::{PlantError, SimError};
pub use integrator::Integrator;
pub use limits::{JointLimitMonitor, LimitExcursion, LimitStatus};
pub use log::Log;
pub use metrics::{Metrics, MetricsAccumulator};
pub use plant::{Plant, PlantIntrospection, RigidBodyPlant, SensorModel};
pub use reference::{ReferenceSource, TrajectoryReference};
pub use runner::{logged_rows, Observer, RunConfig, RunFailure, Runner};
pub use stops::JointStops;

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
