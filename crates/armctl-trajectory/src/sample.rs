//! What a trajectory yields at one instant, and the two trajectory traits.

use nalgebra::{DVector, UnitQuaternion, Vector3};

/// Joint-space reference at one instant: position, velocity, acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSample {
    /// Joint positions (rad or m).
    pub q: DVector<f64>,
    /// Joint velocities.
    pub qd: DVector<f64>,
    /// Joint accelerations.
    pub qdd: DVector<f64>,
}

impl JointSample {
    /// All zeros for `n` joints (allocate once, then sample into it).
    pub fn zeros(n: usize) -> Self {
        JointSample {
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
        }
    }
}

/// Cartesian reference at one instant, in the world frame (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianSample {
    /// Position of the tip point.
    pub position: Vector3<f64>,
    /// Linear velocity.
    pub velocity: Vector3<f64>,
    /// Linear acceleration.
    pub acceleration: Vector3<f64>,
    /// Orientation, when the path prescribes one (position-only otherwise).
    pub orientation: Option<UnitQuaternion<f64>>,
    /// Angular velocity (world axes); zero when `orientation` is `None`.
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration (world axes); zero when `orientation` is `None`.
    pub angular_acceleration: Vector3<f64>,
}

impl CartesianSample {
    /// A point at rest with no orientation.
    pub fn at_rest(position: Vector3<f64>) -> Self {
        CartesianSample {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            orientation: None,
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        }
    }
}

/// A joint-space trajectory. Before 0 it holds its start, after
/// `duration()` its end (at rest where the profile ends at rest).
pub trait JointTrajectory {
    /// Number of joints.
    fn dof(&self) -> usize;
    /// Duration in seconds.
    fn duration(&self) -> f64;
    /// Writes the sample at time `t` into `out` (sized `dof()`); allocation-free.
    fn sample_into(&self, t: f64, out: &mut JointSample);

    /// The sample at `t` in a fresh [`JointSample`] (allocates; for setup
    /// and reports, not per-sample loops).
    fn sample_at(&self, t: f64) -> JointSample {
        let mut s = JointSample::zeros(self.dof());
        self.sample_into(t, &mut s);
        s
    }

    /// Tabulates the trajectory at period `period` (see [`crate::SampleClock`]).
    fn tabulate(&self, period: f64) -> Result<crate::JointTable, crate::TrajectoryError>
    where
        Self: Sized,
    {
        crate::JointTable::new(self, period)
    }
}

/// A Cartesian trajectory of the tip. Before 0 it holds its start, after
/// `duration()` its end.
pub trait CartesianTrajectory {
    /// Duration in seconds.
    fn duration(&self) -> f64;
    /// The sample at time `t`; allocation-free.
    fn sample(&self, t: f64) -> CartesianSample;

    /// The samples a controller with period `period` consumes, t_k = k T for
    /// k = 0..=⌈duration/T⌉ (see [`crate::SampleClock`]).
    fn samples(&self, period: f64) -> Result<crate::CartesianSamples<'_, Self>, crate::TrajectoryError>
    where
        Self: Sized,
    {
        crate::CartesianSamples::new(self, period)
    }
}
