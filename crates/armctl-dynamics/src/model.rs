//! The immutable kinematic-tree description ([`Model`]) and its public parts
//! (joints, frames, limits). The per-joint data the kernels run on is the
//! canonical [`JointModel`](crate::joint::JointModel) of `joint.rs`.

use nalgebra::{Isometry3, Unit, Vector3};

use crate::data::Data;
use crate::error::ModelError;
pub(crate) use crate::inertia::Inertia;
pub(crate) use crate::joint::{JointModel, NO_PARENT};
use crate::spatial::Se3;

/// Index of a movable joint / the body it carries (0-based, depth-first order).
pub type JointIndex = usize;
/// Index of a named frame (every URDF link, including ones merged by fixed joints).
pub type FrameId = usize;

/// Motion of a movable joint, expressed in the joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointType {
    /// Rotation about `axis` (a bounded revolute or an unbounded continuous joint).
    Revolute {
        /// Unit rotation axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// Translation along `axis`.
    Prismatic {
        /// Unit translation axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
}

impl JointType {
    /// Revolute about the joint frame's z axis (the DH case).
    pub fn revolute_z() -> JointType {
        JointType::Revolute {
            axis: Vector3::z_axis(),
        }
    }
    /// Prismatic along the joint frame's z axis (the DH case).
    pub fn prismatic_z() -> JointType {
        JointType::Prismatic {
            axis: Vector3::z_axis(),
        }
    }
    /// The unit axis.
    pub fn axis(&self) -> Unit<Vector3<f64>> {
        match self {
            JointType::Revolute { axis } | JointType::Prismatic { axis } => *axis,
        }
    }
    /// True for prismatic joints.
    pub fn is_prismatic(&self) -> bool {
        matches!(self, JointType::Prismatic { .. })
    }
}

/// Position, velocity and effort limits of a joint (SI; infinite = none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
    /// Effort limit (N m or N).
    pub effort: f64,
}

impl JointLimits {
    /// No limits at all (continuous joints, DH tables without limits).
    pub fn unlimited() -> JointLimits {
        JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits::unlimited()
    }
}

/// A movable joint of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name (URDF `name`).
    pub name: String,
    /// Revolute or prismatic, with its axis.
    pub joint_type: JointType,
    /// Parent joint (None = attached to the fixed base).
    pub parent: Option<JointIndex>,
    /// Pose of the joint frame in the parent body frame at q = 0.
    pub placement: Isometry3<f64>,
    /// Limits.
    pub limits: JointLimits,
    /// Inertia of the body this joint moves (fixed children merged in).
    pub inertia: Inertia,
}

/// A named frame rigidly attached to a body (or to the base).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Frame (link) name.
    pub name: String,
    /// Body it is attached to (None = base).
    pub parent: Option<JointIndex>,
    /// Pose in that body's frame.
    pub placement: Isometry3<f64>,
}

/// Immutable kinematic-tree description.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) body_names: Vec<String>,
    pub(crate) jm: Vec<JointModel>,
    /// Per frame: (body or NO_PARENT, placement in the body's internal frame).
    pub(crate) frame_se3: Vec<(usize, Se3)>,
    pub(crate) tip: FrameId,
    pub(crate) warnings: Vec<String>,
    pub(crate) base_inertia: Inertia,
    /// Joint pairs (i > j) on different branches: zero entries of M(q).
    pub(crate) branch_pairs: Vec<(usize, usize)>,
    /// Per joint, its proper descendants (the joints it moves), in index
    /// order: the columns CRBA carries through its transform.
    pub(crate) descendants: Vec<Vec<usize>>,
    /// True if joint i's parent is i − 1 for all i (a serial chain).
    pub(crate) is_chain: bool,
    /// Reflected rotor inertia per velocity coordinate (kg m² or kg).
    pub(crate) armature: Vec<f64>,
    /// The joints in their model (link) frames, as the regressor pass reads them.
    pub(crate) link_joints: Vec<crate::regressor_pass::LinkJoint>,
}

impl Model {
    /// The robot name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of configuration coordinates (== `nv`).
    pub fn nq(&self) -> usize {
        self.jm.len()
    }
    /// Number of velocity coordinates.
    pub fn nv(&self) -> usize {
        self.jm.len()
    }
    /// The movable joints in depth-first order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Every named frame (every URDF link, merged ones included).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }
    /// Gravity in the world frame (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }
    /// Names of the movable joints, in order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.joints.iter().map(|j| j.name.as_str())
    }
    /// Name of the body (link) moved by each joint.
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }
    /// Index of a movable joint by name.
    pub fn joint_index(&self, name: &str) -> Option<JointIndex> {
        self.joints.iter().position(|j| j.name == name)
    }
    /// Non-fatal findings of the loader (links without `<inertial>`, ...).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// Inertia rigidly attached to the fixed base (no effect on the dynamics).
    pub fn base_inertia(&self) -> &Inertia {
        &self.base_inertia
    }
    /// Total mass of the moving bodies (kg).
    pub fn moving_mass(&self) -> f64 {
        self.jm.iter().map(|j| j.inertia.m).sum()
    }
    /// Total mass including the base (kg).
    pub fn total_mass(&self) -> f64 {
        self.moving_mass() + self.base_inertia.mass
    }
    /// True if the tree is a serial chain (joint i's parent is joint i − 1).
    pub fn is_serial_chain(&self) -> bool {
        self.is_chain
    }
    /// Frame id by name.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, ModelError> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| ModelError::UnknownFrame {
                name: name.to_string(),
                model: self.name.clone(),
            })
    }
    /// The default tip: the last link of the deepest chain (or set by `with_tip`).
    pub fn tip(&self) -> FrameId {
        self.tip
    }
    /// Returns the model with `name` as its tip frame.
    pub fn with_tip(mut self, name: &str) -> Result<Model, ModelError> {
        self.tip = self.frame_id(name)?;
        Ok(self)
    }
    /// A workspace sized for this model.
    pub fn data(&self) -> Data {
        Data::new(self)
    }

    /// Depth of every joint (1 = attached to the base).
    pub(crate) fn depth(&self, j: usize) -> usize {
        let mut d = 0;
        let mut k = j;
        while k != NO_PARENT {
            d += 1;
            k = self.jm[k].parent;
        }
        d
    }
}
