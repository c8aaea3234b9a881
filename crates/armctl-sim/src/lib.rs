//! Simulation of robot manipulators under digital control: plants (rigid
//! body behind torque sources or voltage-driven DC motors), integrators,
//! a multi-rate runner with logs and metrics. TOML scenarios live in
//! `armctl-scenario`.
//!
//! Layering: a [`Plant`] is continuous and stepped at `dt`; an
//! `armctl_control::Controller` samples every `T = k·dt` and its command is
//! held (ZOH) between samples; a [`ReferenceSource`] supplies joint
//! and/or Cartesian references; the [`Runner`] ties them together,
//! allocation-free per step, and records a [`Log`] per controller sample. Every item has one path, at the
//! crate root (the modules are private).

// Index loops over joints read like the equations they implement.
#![allow(clippy::needless_range_loop)]

mod drive;
mod error;
mod integrator;
mod limits;
mod log;
mod metrics;
mod plant;
mod reference;
mod runner;
mod stops;

pub use drive::{JointDrive, DEFAULT_COULOMB_SMOOTHING};
pub use error::{PlantError, SimError};
pub use integrator::{integrate, Integrator, IntegratorWorkspace, SecondOrderSystem, StepFailure};
pub use limits::{JointLimitMonitor, LimitExcursion, LimitStatus};
pub use log::{Layout, Log};
pub use metrics::{Metrics, MetricsAccumulator};
pub use plant::{Plant, PlantIntrospection, RigidBodyPlant, SensorModel};
pub use reference::{ReferenceSource, TrajectoryReference};
pub use runner::{logged_rows, substeps, NoObserver, Observer, RunConfig, RunFailure, Runner, StepPlan};
pub use stops::JointStops;

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
