//! Rigid-body kinematics and dynamics for robot manipulators.
//!
//! INTERFACE SKELETON — the public API the other crates code against. The
//! dynamics owner replaces every stub body with the real algorithm and may
//! split this file into modules, but keeps these paths and signatures (adding
//! is fine; renaming or removing needs every user updated in the same commit).
//!
//! Design (after Pinocchio): [`Model`] is the immutable description, [`Data`]
//! the preallocated scratch workspace; algorithms are free functions
//! `algo(&model, &mut data, q, qd, ...)` that allocate nothing and write their
//! result into `data`, returning a borrow of it.
//!
//! Conventions: SI units; joint order depth-first from the root, children in
//! file order; Jacobian rows `[v; ω]`; `nq == nv` (revolute, continuous,
//! prismatic joints only; fixed joints are merged into their parent body).
#![allow(clippy::unimplemented, missing_docs)]

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6xX, Unit, Vector3, Vector6};
use std::fmt;

/// Index of a movable joint / the body it carries (0-based, depth-first order).
pub type JointIndex = usize;
/// Index of a named frame (every URDF link, including ones merged by fixed joints).
pub type FrameId = usize;

/// Errors from building or loading a model. Opaque to dependency types.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ModelError {
    /// Placeholder until the loader lands.
    Invalid { what: String },
}
impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Invalid { what } => write!(f, "{what}"),
        }
    }
}
impl std::error::Error for ModelError {}

/// Errors from evaluating a kernel on a state.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A state vector has the wrong length.
    DimensionMismatch {
        argument: &'static str,
        expected: usize,
        got: usize,
    },
    /// A state entry is NaN or infinite.
    NonFinite {
        argument: &'static str,
        index: usize,
        joint: String,
    },
    /// Frame id out of range.
    UnknownFrame { id: FrameId },
}
impl fmt::Display for DynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self:?}")
    }
}
impl std::error::Error for DynamicsError {}

/// Motion of a movable joint, expressed in the joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointType {
    /// Rotation about `axis` (a bounded revolute or an unbounded continuous joint).
    Revolute { axis: Unit<Vector3<f64>> },
    /// Translation along `axis`.
    Prismatic { axis: Unit<Vector3<f64>> },
}

/// Position, velocity and effort limits of a joint (SI; infinite = none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    pub lower: f64,
    pub upper: f64,
    pub velocity: f64,
    pub effort: f64,
}

/// Mass, centre of mass (in the body frame) and rotational inertia about the
/// centre of mass (in the body frame's axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia_com: Matrix3<f64>,
}

impl Inertia {
    /// A point mass at `com`.
    pub fn point_mass(mass: f64, com: Vector3<f64>) -> Self {
        Inertia {
            mass,
            com,
            inertia_com: Matrix3::zeros(),
        }
    }
    /// No mass (a link without `<inertial>`).
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
        }
    }
}

/// A movable joint of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub joint_type: JointType,
    /// Parent joint (None = attached to the fixed base).
    pub parent: Option<JointIndex>,
    /// Pose of the joint frame in the parent body frame at q = 0.
    pub placement: Isometry3<f64>,
    pub limits: JointLimits,
    /// Inertia of the body this joint moves (fixed children merged in).
    pub inertia: Inertia,
}

/// A named frame rigidly attached to a body (or to the base).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub name: String,
    /// Body it is attached to (None = base).
    pub parent: Option<JointIndex>,
    /// Pose in that body's frame.
    pub placement: Isometry3<f64>,
}

/// Builds a [`Model`] joint by joint (used by the URDF and DH loaders and
/// by users constructing robots in code).
#[derive(Debug, Clone, Default)]
pub struct ModelBuilder {
    _private: (),
}

impl ModelBuilder {
    /// An empty model with gravity (0, 0, −9.81) m/s².
    pub fn new(_name: &str) -> Self {
        unimplemented!()
    }
    /// Sets gravity in the world frame.
    pub fn gravity(self, _g: Vector3<f64>) -> Self {
        unimplemented!()
    }
    /// Inertia attached to the fixed base (ignored by dynamics, counted by `inspect`).
    pub fn add_joint(
        &mut self,
        _name: &str,
        _parent: Option<JointIndex>,
        _joint_type: JointType,
        _placement: Isometry3<f64>,
        _limits: JointLimits,
        _body_name: &str,
        _inertia: Inertia,
    ) -> Result<JointIndex, ModelError> {
        unimplemented!()
    }
    /// A frame fixed to `parent` body; its `inertia` is merged into that body.
    pub fn add_fixed_frame(
        &mut self,
        _name: &str,
        _parent: Option<JointIndex>,
        _placement: Isometry3<f64>,
        _inertia: Inertia,
    ) -> Result<FrameId, ModelError> {
        unimplemented!()
    }
    /// Validates (masses, inertias, a massless movable subtree, ...) and freezes.
    pub fn build(self) -> Result<Model, ModelError> {
        unimplemented!()
    }
}

/// DH convention of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH, as in Corke's `DHRobot`/`RevoluteDH`.
    Standard,
    /// Modified (proximal, Craig) DH, as in Corke's `RevoluteMDH`.
    Modified,
}

/// One row of a DH table plus the link's rigid-body data.
#[derive(Debug, Clone, PartialEq)]
pub struct DhLink {
    pub name: String,
    /// Revolute (θ is the variable) or prismatic (d is the variable).
    pub prismatic: bool,
    pub a: f64,
    pub alpha: f64,
    pub d: f64,
    pub theta_offset: f64,
    pub limits: JointLimits,
    /// Inertia in the link frame (DH frame i), as in RTB.
    pub inertia: Inertia,
}

/// Immutable kinematic-tree description.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    _private: (),
}

impl Model {
    pub fn from_urdf_file(_path: impl AsRef<std::path::Path>) -> Result<Model, ModelError> {
        unimplemented!()
    }
    pub fn from_urdf_str(_urdf: &str) -> Result<Model, ModelError> {
        unimplemented!()
    }
    /// Builds from a DH table; the tip frame is the last link frame.
    pub fn from_dh(_name: &str, _links: &[DhLink], _convention: DhConvention) -> Result<Model, ModelError> {
        unimplemented!()
    }
    pub fn name(&self) -> &str {
        unimplemented!()
    }
    /// Number of configuration coordinates (== `nv`).
    pub fn nq(&self) -> usize {
        unimplemented!()
    }
    /// Number of velocity coordinates.
    pub fn nv(&self) -> usize {
        unimplemented!()
    }
    pub fn joints(&self) -> &[Joint] {
        unimplemented!()
    }
    pub fn frames(&self) -> &[Frame] {
        unimplemented!()
    }
    pub fn gravity(&self) -> Vector3<f64> {
        unimplemented!()
    }
    pub fn frame_id(&self, _name: &str) -> Result<FrameId, ModelError> {
        unimplemented!()
    }
    /// The default tip: the last link of the deepest chain (or set by `with_tip`).
    pub fn tip(&self) -> FrameId {
        unimplemented!()
    }
    pub fn with_tip(self, _name: &str) -> Result<Model, ModelError> {
        unimplemented!()
    }
    /// Returns a copy with a point payload of `mass` at `offset` in the tip frame.
    pub fn with_payload(&self, _mass: f64, _offset: Vector3<f64>) -> Result<Model, ModelError> {
        unimplemented!()
    }
    /// A workspace sized for this model.
    pub fn data(&self) -> Data {
        unimplemented!()
    }
}

/// Preallocated workspace; results of the last call live here.
#[derive(Debug, Clone)]
pub struct Data {
    /// World pose of every joint/body frame (after `forward_kinematics`).
    pub body_poses: Vec<Isometry3<f64>>,
    /// Output of `rnea`, `gravity`, `coriolis_times_qd` (each its own field).
    pub tau: DVector<f64>,
    pub gravity: DVector<f64>,
    pub coriolis_times_qd: DVector<f64>,
    /// Joint-space inertia M(q), full symmetric.
    pub mass_matrix: DMatrix<f64>,
    /// Coriolis matrix C(q, q̇) from Christoffel symbols.
    pub coriolis: DMatrix<f64>,
    /// Output of `aba`.
    pub qdd: DVector<f64>,
    /// 6×n frame Jacobian, rows [v; ω].
    pub jacobian: Matrix6xX<f64>,
    /// J̇ q̇ (6-vector, [v; ω]) of the last `jacobian_dot_times_qd` call.
    pub jdot_qd: Vector6<f64>,
}

/// Axes in which a frame Jacobian is expressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Origin at the frame, axes of the world (Pinocchio's LOCAL_WORLD_ALIGNED).
    WorldAligned,
    /// Origin and axes of the frame (Pinocchio's LOCAL).
    Local,
}

/// Body poses for `q`, into `data.body_poses`.
pub fn forward_kinematics(_m: &Model, _d: &mut Data, _q: &[f64]) -> Result<(), DynamicsError> {
    unimplemented!()
}
/// World pose of a frame; requires `forward_kinematics` on the same `data`.
pub fn frame_pose(_m: &Model, _d: &Data, _frame: FrameId) -> Result<Isometry3<f64>, DynamicsError> {
    unimplemented!()
}
/// 6×n geometric Jacobian of `frame` (runs forward kinematics itself).
pub fn frame_jacobian<'d>(
    _m: &Model,
    _d: &'d mut Data,
    _q: &[f64],
    _frame: FrameId,
    _rf: ReferenceFrame,
) -> Result<&'d Matrix6xX<f64>, DynamicsError> {
    unimplemented!()
}
/// J̇(q, q̇) q̇ of `frame` in world-aligned axes ([v; ω], classical acceleration bias).
pub fn jacobian_dot_times_qd<'d>(
    _m: &Model,
    _d: &'d mut Data,
    _q: &[f64],
    _qd: &[f64],
    _frame: FrameId,
) -> Result<&'d Vector6<f64>, DynamicsError> {
    unimplemented!()
}
/// Inverse dynamics τ = M q̈ + C q̇ + g (RNEA).
pub fn rnea<'d>(
    _m: &Model,
    _d: &'d mut Data,
    _q: &[f64],
    _qd: &[f64],
    _qdd: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    unimplemented!()
}
/// RNEA with an external wrench `[f; n]` (world-aligned axes, at the frame origin) acting on `frame`.
pub fn rnea_with_wrench<'d>(
    _m: &Model,
    _d: &'d mut Data,
    _q: &[f64],
    _qd: &[f64],
    _qdd: &[f64],
    _frame: FrameId,
    _wrench: &Vector6<f64>,
) -> Result<&'d DVector<f64>, DynamicsError> {
    unimplemented!()
}
/// Generalised gravity g(q), into `data.gravity`.
pub fn gravity<'d>(_m: &Model, _d: &'d mut Data, _q: &[f64]) -> Result<&'d DVector<f64>, DynamicsError> {
    unimplemented!()
}
/// C(q, q̇) q̇, into `data.coriolis_times_qd`.
pub fn coriolis_times_qd<'d>(
    _m: &Model,
    _d: &'d mut Data,
    _q: &[f64],
    _qd: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    unimplemented!()
}
/// Coriolis matrix from Christoffel symbols (Ṁ − 2C skew-symmetric), into `data.coriolis`.
pub fn coriolis_matrix<'d>(
    _m: &Model,
    _d: &'d mut Data,
    _q: &[f64],
    _qd: &[f64],
) -> Result<&'d DMatrix<f64>, DynamicsError> {
    unimplemented!()
}
/// Mass matrix M(q) (CRBA), full symmetric, into `data.mass_matrix`.
pub fn crba<'d>(_m: &Model, _d: &'d mut Data, _q: &[f64]) -> Result<&'d DMatrix<f64>, DynamicsError> {
    unimplemented!()
}
/// Forward dynamics q̈ = M⁻¹(τ − C q̇ − g) (ABA), into `data.qdd`.
pub fn aba<'d>(
    _m: &Model,
    _d: &'d mut Data,
    _q: &[f64],
    _qd: &[f64],
    _tau: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    unimplemented!()
}
/// ½ q̇ᵀ M(q) q̇.
pub fn kinetic_energy(_m: &Model, _d: &mut Data, _q: &[f64], _qd: &[f64]) -> Result<f64, DynamicsError> {
    unimplemented!()
}
/// −Σ mᵢ gᵀ cᵢ(q) (zero at the world origin).
pub fn potential_energy(_m: &Model, _d: &mut Data, _q: &[f64]) -> Result<f64, DynamicsError> {
    unimplemented!()
}

/// Built-in robots, each documented with its source.
pub mod robots;
