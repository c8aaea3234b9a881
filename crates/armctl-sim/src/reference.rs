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
