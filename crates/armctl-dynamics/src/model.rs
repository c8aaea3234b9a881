//! The immutable kinematic-tree description ([`Model`]) and its public parts
//! (joints, frames, inertias, limits), plus the precomputed per-joint data the
//! kernels run on (axis kind, placement as rotation + translation, inertia
//! about the body origin).

use nalgebra::{Isometry3, Matrix3, Quaternion, Unit, UnitQuaternion, Vector3};

use crate::data::Data;
use crate::error::ModelError;
pub(crate) use crate::inertia::Inertia;
use crate::spatial::{mat3_mul, mat3_vec, BodyInertia, Force, Motion, Se3};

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

/// Axis alignment of a joint, so the kernels can skip multiplications by 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Axis {
    X,
    Y,
    Z,
    General(Vector3<f64>),
}

impl Axis {
    pub(crate) fn classify(a: &Vector3<f64>) -> Axis {
        if a.x == 1.0 && a.y == 0.0 && a.z == 0.0 {
            Axis::X
        } else if a.x == 0.0 && a.y == 1.0 && a.z == 0.0 {
            Axis::Y
        } else if a.x == 0.0 && a.y == 0.0 && a.z == 1.0 {
            Axis::Z
        } else {
            Axis::General(*a)
        }
    }

    #[inline(always)]
    pub(crate) fn vector(&self) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::x(),
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
            Axis::General(a) => *a,
        }
    }

    /// `r · axis`: for aligned axes just a column of `r`.
    #[inline(always)]
    pub(crate) fn rotated(&self, r: &Matrix3<f64>) -> Vector3<f64> {
        match self {
            Axis::X => r.column(0).into_owned(),
            Axis::Y => r.column(1).into_owned(),
            Axis::Z => r.column(2).into_owned(),
            Axis::General(a) => r * a,
        }
    }

    #[inline(always)]
    fn dot(&self, x: &Vector3<f64>) -> f64 {
        match self {
            Axis::X => x.x,
            Axis::Y => x.y,
            Axis::Z => x.z,
            Axis::General(a) => a.dot(x),
        }
    }

    #[inline(always)]
    fn scaled(&self, s: f64) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::new(s, 0.0, 0.0),
            Axis::Y => Vector3::new(0.0, s, 0.0),
            Axis::Z => Vector3::new(0.0, 0.0, s),
            Axis::General(a) => a * s,
        }
    }
}

/// The joint rotation about an axis by the angle with sine `s`, cosine `c`.
#[inline(always)]
pub(crate) fn joint_rotation(axis: Axis, s: f64, c: f64) -> Matrix3<f64> {
    match axis {
        Axis::Z => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        Axis::Y => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        Axis::X => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        Axis::General(a) => rodrigues(&a, s, c),
    }
}

/// Rodrigues: R(a, q) = c I + s â + (1 − c) a aᵀ.
#[inline(always)]
fn rodrigues(a: &Vector3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    let k = 1.0 - c;
    Matrix3::new(
        c + k * a.x * a.x,
        k * a.x * a.y - s * a.z,
        k * a.x * a.z + s * a.y,
        k * a.y * a.x + s * a.z,
        c + k * a.y * a.y,
        k * a.y * a.z - s * a.x,
        k * a.z * a.x - s * a.y,
        k * a.z * a.y + s * a.x,
        c + k * a.z * a.z,
    )
}

/// `r · R(axis, q)`: for aligned axes only two columns of `r` mix
/// (6 multiplications per column pair, on the column arrays directly).
#[inline(always)]
pub(crate) fn rotate_by_joint(r: &Matrix3<f64>, axis: Axis, s: f64, c: f64) -> Matrix3<f64> {
    #[inline(always)]
    fn mix(a: &[f64; 3], b: &[f64; 3], ca: f64, cb: f64) -> [f64; 3] {
        [
            a[0] * ca + b[0] * cb,
            a[1] * ca + b[1] * cb,
            a[2] * ca + b[2] * cb,
        ]
    }
    let [r0, r1, r2] = &r.data.0;
    let cols = match axis {
        Axis::Z => [mix(r0, r1, c, s), mix(r1, r0, c, -s), *r2],
        Axis::Y => [mix(r0, r2, c, -s), *r1, mix(r0, r2, s, c)],
        Axis::X => [*r0, mix(r1, r2, c, s), mix(r2, r1, c, -s)],
        Axis::General(a) => return crate::spatial::mat3_mul(r, &rodrigues(&a, s, c)),
    };
    Matrix3::from_array_storage(nalgebra::ArrayStorage(cols))
}

/// `p ⊗ (cos q/2, sin q/2 · axis)`, expanded for the aligned axes.
#[inline(always)]
pub(crate) fn quat_times_joint(p: &Quaternion<f64>, axis: Axis, s: f64, c: f64) -> Quaternion<f64> {
    let (w, x, y, z) = (p.w, p.i, p.j, p.k);
    match axis {
        Axis::Z => Quaternion::new(w * c - z * s, x * c + y * s, y * c - x * s, z * c + w * s),
        Axis::X => Quaternion::new(w * c - x * s, x * c + w * s, y * c + z * s, z * c - y * s),
        Axis::Y => Quaternion::new(w * c - y * s, x * c - z * s, y * c + w * s, z * c + x * s),
        Axis::General(a) => p * Quaternion::new(c, a.x * s, a.y * s, a.z * s),
    }
}

/// Hamilton product `a ⊗ b`, written out (16 multiplications).
#[inline(always)]
pub(crate) fn quat_mul(a: &Quaternion<f64>, b: &Quaternion<f64>) -> Quaternion<f64> {
    let (aw, ax, ay, az) = (a.w, a.i, a.j, a.k);
    let (bw, bx, by, bz) = (b.w, b.i, b.j, b.k);
    Quaternion::new(
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )
}

/// `q v q*` for a unit quaternion: `v + w t + u × t` with `t = 2 u × v`.
#[inline(always)]
pub(crate) fn quat_rotate(q: &Quaternion<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let tx = 2.0 * (y * v.z - z * v.y);
    let ty = 2.0 * (z * v.x - x * v.z);
    let tz = 2.0 * (x * v.y - y * v.x);
    Vector3::new(
        v.x + w * tx + (y * tz - z * ty),
        v.y + w * ty + (z * tx - x * tz),
        v.z + w * tz + (x * ty - y * tx),
    )
}

/// Kernel-side description of one movable joint and the body it carries.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointModel {
    /// Parent joint index or `NO_PARENT`.
    pub parent: usize,
    pub prismatic: bool,
    pub axis: Axis,
    pub placement: Se3,
    /// The placement's rotation as a unit quaternion (quaternion forward kinematics).
    pub place_q: UnitQuaternion<f64>,
    /// `place_q ⊗ (0, axis)`: with it the joint's local quaternion is a
    /// 2-term mix `c·place_q + s·place_qa` (quaternion forward kinematics).
    pub place_qa: Quaternion<f64>,
    /// True if the placement rotation is exactly the identity.
    pub place_identity: bool,
    /// Mass, centre of mass and inertia about it, body frame (world-frame CRBA).
    pub mass: f64,
    pub com: Vector3<f64>,
    pub i_com: Matrix3<f64>,
    /// Body inertia about the body origin, body axes.
    pub inertia: BodyInertia,
}

pub(crate) const NO_PARENT: usize = usize::MAX;

impl JointModel {
    /// `parentMchild(q) = placement · joint(q)`.
    #[inline(always)]
    pub(crate) fn local_transform(&self, q: f64) -> Se3 {
        let pl = &self.placement;
        if self.prismatic {
            return Se3 {
                r: pl.r,
                p: pl.p + pl.r * self.axis.scaled(q),
            };
        }
        let (s, c) = crate::trig::sin_cos(q);
        let r = if self.place_identity {
            joint_rotation(self.axis, s, c)
        } else {
            rotate_by_joint(&pl.r, self.axis, s, c)
        };
        Se3 { r, p: pl.p }
    }

    /// `worldMchild(q) = worldMparent · placement · joint(q)`, fused so an
    /// identity placement rotation (most UR-style URDF joints) costs nothing
    /// and the joint rotation only mixes two columns.
    #[inline(always)]
    pub(crate) fn world_transform(&self, parent: &Se3, q: f64) -> Se3 {
        let p0 = parent.p + mat3_vec(&parent.r, &self.placement.p);
        if self.prismatic {
            let base_r = if self.place_identity {
                parent.r
            } else {
                mat3_mul(&parent.r, &self.placement.r)
            };
            return Se3 {
                r: base_r,
                p: p0 + self.axis.rotated(&base_r) * q,
            };
        }
        let (s, c) = crate::trig::sin_cos(q);
        let r = if self.place_identity {
            rotate_by_joint(&parent.r, self.axis, s, c)
        } else {
            // placement · R(q) does not depend on the parent, so it is off the
            // parent → child dependency chain; one product stays on it.
            mat3_mul(&parent.r, &rotate_by_joint(&self.placement.r, self.axis, s, c))
        };
        Se3 { r, p: p0 }
    }

    /// `worldMchild(q)` as (unit quaternion, translation) from the parent's —
    /// the public forward kinematics path, which hands out quaternions.
    #[inline(always)]
    pub(crate) fn world_quaternion(
        &self,
        parent: &UnitQuaternion<f64>,
        parent_p: &Vector3<f64>,
        q: f64,
    ) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let pq = parent.quaternion();
        let p0 = parent_p + quat_rotate(pq, &self.placement.p);
        if self.prismatic {
            let base = if self.place_identity {
                *pq
            } else {
                quat_mul(pq, self.place_q.quaternion())
            };
            let p = p0 + quat_rotate(&base, &self.axis.scaled(q));
            return (UnitQuaternion::new_unchecked(base), p);
        }
        let (s, c) = crate::trig::sin_cos(0.5 * q);
        let r = if self.place_identity {
            quat_times_joint(pq, self.axis, s, c)
        } else {
            // placement ⊗ (cos q/2, sin q/2 · axis) = c·P + s·(P ⊗ axis): 8
            // multiplications off the chain, then one product on it.
            let local = self.place_q.quaternion().coords * c + self.place_qa.coords * s;
            quat_mul(pq, &Quaternion::from(local))
        };
        (UnitQuaternion::new_unchecked(r), p0)
    }

    /// `S · x`: the joint's motion subspace times a scalar rate.
    #[inline(always)]
    pub(crate) fn s_times(&self, x: f64) -> Motion {
        if self.prismatic {
            Motion {
                w: Vector3::zeros(),
                v: self.axis.scaled(x),
            }
        } else {
            Motion {
                w: self.axis.scaled(x),
                v: Vector3::zeros(),
            }
        }
    }

    /// The joint's motion subspace in world coordinates (at the world
    /// origin), given the body's world pose.
    #[inline(always)]
    pub(crate) fn s_world(&self, o: &Se3) -> Motion {
        let z = self.axis.rotated(&o.r);
        if self.prismatic {
            Motion {
                w: Vector3::zeros(),
                v: z,
            }
        } else {
            Motion {
                w: z,
                v: o.p.cross(&z),
            }
        }
    }

    /// `Sᵀ f`: the generalised force of a spatial force.
    #[inline(always)]
    pub(crate) fn s_dot(&self, f: &Force) -> f64 {
        if self.prismatic {
            self.axis.dot(&f.f)
        } else {
            self.axis.dot(&f.n)
        }
    }

    /// `v × (S x)`, specialised for the aligned axes.
    #[inline(always)]
    pub(crate) fn cross_s(&self, v: &Motion, x: f64) -> Motion {
        let a = self.axis.scaled(x);
        if self.prismatic {
            Motion {
                w: Vector3::zeros(),
                v: v.w.cross(&a),
            }
        } else {
            Motion {
                w: v.w.cross(&a),
                v: v.v.cross(&a),
            }
        }
    }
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
    /// Per frame: (body or NO_PARENT, placement in body).
    pub(crate) frame_se3: Vec<(usize, Se3)>,
    pub(crate) tip: FrameId,
    pub(crate) warnings: Vec<String>,
    pub(crate) base_inertia: Inertia,
    /// Joint pairs (i > j) on different branches: zero entries of M(q).
    pub(crate) branch_pairs: Vec<(usize, usize)>,
    /// True if joint i's parent is i − 1 for all i (a serial chain).
    pub(crate) is_chain: bool,
    /// Reflected rotor inertia per velocity coordinate (kg m² or kg).
    pub(crate) armature: Vec<f64>,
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
