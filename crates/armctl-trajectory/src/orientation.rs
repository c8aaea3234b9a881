//! Hand orientation: slerp between two orientations (or a rotation about a
//! fixed world axis by any angle) under a time law, with the consistent
//! angular velocity and acceleration; and [`Oriented`], which attaches such
//! an orientation path to any position path (the Koivo–Guo 84° hand turn);
//! and [`orientation_error`], the one orientation error of the project (IK,
//! conversions, the Cartesian controllers).

use crate::error::{finite, finite3, TrajectoryError};
use crate::profile::TimeLaw;
use crate::sample::{CartesianSample, CartesianTrajectory};
use nalgebra::{Unit, UnitQuaternion, Vector3};

/// Orientation error φ = log(R R_dᵀ) of `current` R against `desired` R_d,
/// as a rotation vector in world axes (axis · angle, angle ∈ [0, π]): the
/// orientation part of ΔX = X − X_d. `d/dt ½‖φ‖² = φᵀ ω`, so −β J_ωᵀ φ is
/// the gradient of the potential ½β‖φ‖² (the Li–Han (15) argument carries
/// over to orientation), and an IK step that reduces the error follows −φ.
///
/// Computed as −log(R_d Rᵀ) (the same rotation vector, negated exactly).
pub fn orientation_error(current: &UnitQuaternion<f64>, desired: &UnitQuaternion<f64>) -> Vector3<f64> {
    -(desired * current.inverse()).scaled_axis()
}

/// R(t) = Rot(axis, θ s(t)) · R₀ with a fixed world axis: the slerp from R₀
/// to R₁ when θ, axis come from R₁ R₀ᵀ. Then ω = axis θ ṡ and
/// α = axis θ s̈ (world axes), exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientationPath {
    start: UnitQuaternion<f64>,
    axis: Unit<Vector3<f64>>,
    angle: f64,
    law: TimeLaw,
}

impl OrientationPath {
    /// Shortest-arc slerp from `start` to `end`.
    pub fn slerp(
        start: UnitQuaternion<f64>,
        end: UnitQuaternion<f64>,
        law: TimeLaw,
    ) -> Result<Self, TrajectoryError> {
        check_quaternion("orientation start", &start)?;
        check_quaternion("orientation end", &end)?;
        let delta = end * start.inverse();
        let (axis, angle) = delta.axis_angle().unwrap_or((Vector3::z_axis(), 0.0));
        Ok(OrientationPath {
            start,
            axis,
            angle,
            law,
        })
    }

    /// Rotation of `angle` rad (any size, sign = right-handed about `axis`)
    /// about the world axis `axis`, starting from `start`.
    pub fn about_axis(
        start: UnitQuaternion<f64>,
        axis: Vector3<f64>,
        angle: f64,
        law: TimeLaw,
    ) -> Result<Self, TrajectoryError> {
        check_quaternion("orientation start", &start)?;
        finite3("rotation axis", &axis)?;
        finite("rotation angle", angle)?;
        let norm = axis.norm();
        if norm == 0.0 {
            return Err(TrajectoryError::NotPositive {
                what: "rotation axis length",
                value: 0.0,
            });
        }
        Ok(OrientationPath {
            start,
            axis: Unit::new_unchecked(axis / norm),
            angle,
            law,
        })
    }

    /// A constant orientation (for `duration` s).
    pub fn constant(orientation: UnitQuaternion<f64>, duration: f64) -> Result<Self, TrajectoryError> {
        Self::about_axis(orientation, Vector3::z(), 0.0, TimeLaw::linear(duration)?)
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.law.duration()
    }
    /// Start orientation.
    pub fn start(&self) -> UnitQuaternion<f64> {
        self.start
    }
    /// End orientation.
    pub fn end(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&self.axis, self.angle) * self.start
    }
    /// Total rotation angle (rad).
    pub fn angle(&self) -> f64 {
        self.angle
    }
    /// World rotation axis.
    pub fn axis(&self) -> Unit<Vector3<f64>> {
        self.axis
    }

    /// Orientation, angular velocity and angular acceleration at `t`.
    pub fn eval(&self, t: f64) -> (UnitQuaternion<f64>, Vector3<f64>, Vector3<f64>) {
        let p = self.law.eval(t);
        let q = UnitQuaternion::from_axis_angle(&self.axis, self.angle * p.s) * self.start;
        let a = self.axis.into_inner() * self.angle;
        (q, a * p.sd, a * p.sdd)
    }
}

fn check_quaternion(what: &'static str, q: &UnitQuaternion<f64>) -> Result<(), TrajectoryError> {
    if q.coords.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(TrajectoryError::NonFinite { what })
    }
}

/// A position path with an orientation path attached. Duration is the
/// longer of the two (each holds its end after it finishes).
#[derive(Debug, Clone, PartialEq)]
pub struct Oriented<P> {
    position: P,
    orientation: OrientationPath,
}

impl<P: CartesianTrajectory> Oriented<P> {
    /// Attaches `orientation` to `position`.
    pub fn new(position: P, orientation: OrientationPath) -> Self {
        Oriented {
            position,
            orientation,
        }
    }
    /// The position path.
    pub fn position_path(&self) -> &P {
        &self.position
    }
    /// The orientation path.
    pub fn orientation_path(&self) -> &OrientationPath {
        &self.orientation
    }
}

impl<P: CartesianTrajectory> CartesianTrajectory for Oriented<P> {
    fn duration(&self) -> f64 {
        self.position.duration().max(self.orientation.duration())
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let mut s = self.position.sample(t);
        let (q, w, a) = self.orientation.eval(t);
        s.orientation = Some(q);
        s.angular_velocity = w;
        s.angular_acceleration = a;
        s
    }
}
