//! Reference sources: what the runner asks for the reference at each
//! controller sample (joint and/or Cartesian), filled in place.

use armctl_control::Reference;
use armctl_trajectory::{CartesianTrajectory, JointSample, JointTrajectory};

/// Supplies the reference at controller sample times; allocation-free.
pub trait ReferenceSource {
    /// Joint count of the joint part (None if there is no joint part).
    fn joint_dof(&self) -> Option<usize>;
    /// True if it supplies a Cartesian part.
    fn has_cartesian(&self) -> bool;
    /// Duration of the reference (s); it holds its end afterwards.
    fn duration(&self) -> f64;
    /// Writes the reference at `t` into `out` (whose parts were sized by [`ReferenceSource::empty`]).
    fn fill(&self, t: f64, out: &mut Reference);
    /// A reference with the parts this source fills, preallocated.
    fn empty(&self) -> Reference {
        Reference {
            joint: self.joint_dof().map(JointSample::zeros),
            cartesian: if self.has_cartesian() {
                Some(armctl_trajectory::CartesianSample::at_rest(
                    nalgebra::Vector3::zeros(),
                ))
            } else {
                None
            },
        }
    }
}

/// A joint trajectory, a Cartesian trajectory, or both (e.g. a hand path
/// and its IK conversion), behind trait objects so scenarios can build any.
pub struct TrajectoryReference {
    /// Joint-space part.
    pub joint: Option<Box<dyn JointTrajectory + Send + Sync>>,
    /// Cartesian part.
    pub cartesian: Option<Box<dyn CartesianTrajectory + Send + Sync>>,
}

impl TrajectoryReference {
    /// Joint part only.
    pub fn joint(t: impl JointTrajectory + Send + Sync + 'static) -> Self {
        TrajectoryReference {
            joint: Some(Box::new(t)),
            cartesian: None,
        }
    }
    /// Cartesian part only.
    pub fn cartesian(t: impl CartesianTrajectory + Send + Sync + 'static) -> Self {
        TrajectoryReference {
            joint: None,
            cartesian: Some(Box::new(t)),
        }
    }
}

impl std::fmt::Debug for TrajectoryReference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TrajectoryReference")
            .field("joint_dof", &self.joint_dof())
            .field("cartesian", &self.has_cartesian())
            .field("duration", &self.duration())
            .finish()
    }
}

impl ReferenceSource for TrajectoryReference {
    fn joint_dof(&self) -> Option<usize> {
        self.joint.as_ref().map(|j| j.dof())
    }
    fn has_cartesian(&self) -> bool {
        self.cartesian.is_some()
    }
    fn duration(&self) -> f64 {
        let a = self.joint.as_ref().map_or(0.0, |j| j.duration());
        let b = self.cartesian.as_ref().map_or(0.0, |c| c.duration());
        a.max(b)
    }
    fn fill(&self, t: f64, out: &mut Reference) {
        if let (Some(src), Some(dst)) = (&self.joint, &mut out.joint) {
            src.sample_into(t, dst);
        }
        if let (Some(src), Some(dst)) = (&self.cartesian, &mut out.cartesian) {
            *dst = src.sample(t);
        }
    }
}

/// A constant joint set-point (regulation), at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSetpoint {
    /// Target positions.
    pub q: Vec<f64>,
}

impl JointTrajectory for JointSetpoint {
    fn dof(&self) -> usize {
        self.q.len()
    }
    fn duration(&self) -> f64 {
        0.0
    }
    fn sample_into(&self, _t: f64, out: &mut JointSample) {
        for (i, &v) in self.q.iter().enumerate() {
            out.q[i] = v;
            out.qd[i] = 0.0;
            out.qdd[i] = 0.0;
        }
    }
}

/// A joint trajectory that reports a longer duration (it holds its end, as
/// every `JointTrajectory` does after its own duration).
pub struct HeldJoint<J> {
    inner: J,
    duration: f64,
}

impl<J: JointTrajectory> HeldJoint<J> {
    /// `inner`, reported as lasting `duration` s.
    pub fn new(inner: J, duration: f64) -> Self {
        HeldJoint { inner, duration }
    }
}

impl<J: JointTrajectory> JointTrajectory for HeldJoint<J> {
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        self.inner.sample_into(t, out)
    }
}

/// A shared joint trajectory (`Arc`) usable where a `JointTrajectory` is expected.
#[derive(Clone)]
pub struct SharedJoint(pub std::sync::Arc<dyn JointTrajectory + Send + Sync>);

impl JointTrajectory for SharedJoint {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn duration(&self) -> f64 {
        self.0.duration()
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        self.0.sample_into(t, out)
    }
}

/// A Cartesian path run `scale` times slower (`scale` < 1: faster):
/// `p_s(t) = p(t/scale)`, velocities ÷ scale, accelerations ÷ scale².
pub struct TimeScaled<P> {
    inner: P,
    scale: f64,
}

impl<P: CartesianTrajectory> TimeScaled<P> {
    /// `inner` stretched in time by `scale` > 0.
    pub fn new(inner: P, scale: f64) -> Result<Self, String> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(format!("time scale must be finite and > 0, got {scale}"));
        }
        Ok(TimeScaled { inner, scale })
    }
}

impl<P: CartesianTrajectory> CartesianTrajectory for TimeScaled<P> {
    fn duration(&self) -> f64 {
        self.inner.duration() * self.scale
    }
    fn sample(&self, t: f64) -> armctl_trajectory::CartesianSample {
        let mut s = self.inner.sample(t / self.scale);
        let k = 1.0 / self.scale;
        s.velocity *= k;
        s.acceleration *= k * k;
        s.angular_velocity *= k;
        s.angular_acceleration *= k * k;
        s
    }
}

/// Peak hand speed of a path, sampled at 2000 points over its duration (m/s).
pub fn peak_speed(p: &dyn CartesianTrajectory) -> f64 {
    let d = p.duration();
    (0..=2000)
        .map(|k| p.sample(d * k as f64 / 2000.0).velocity.norm())
        .fold(0.0, f64::max)
}
