//! Controllers for robot manipulators behind one [`Controller`] trait.
//!
//! INTERFACE SKELETON: [`interface`] holds the trait and the types the
//! simulation runner relies on; the control owner adds the Koivo–Guo
//! self-tuning controllers, the Li–Han Lyapunov Cartesian controller and
//! the baselines around it.

pub mod interface;

pub use interface::{Actuation, ControlError, Controller, Measurement, Reference, ReferenceKind};
