//! The kernel-side joint ([`JointModel`]) in its canonical form, its
//! per-call transform ([`Xform`], [`AxisRot`]), the [`JointOps`] interface
//! with its spatial actions and the `with_joint!` dispatch (the joint kinds
//! that implement it are in `joint_kinds.rs`).
//!
//! Canonical form (built once by `canonical.rs`): every body carries an
//! internal frame — its model frame rotated by a constant `Q` — chosen so
//! that the transform from the parent's internal frame is a translation
//! `trans` followed by a rotation about (revolute) or a translation along
//! (prismatic) `axis`, with no constant rotation in between. For the common
//! robots (URDF joints whose placements are quarter turns, or rotations about
//! the joint's own axis, and DH tables with α ∈ {0, ±π/2}) the axis is a
//! coordinate axis and the joint rotation mixes two coordinates only: a
//! revolute joint then costs 4 multiplications per rotated vector instead of
//! 9, and composing poses costs 12 instead of 27.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::spatial::{mat3_vec, BodyInertia, Force, Motion, Se3, Sym3};

pub(crate) use crate::joint_kinds::{Pris, PrisGeneral, Rev, RevGeneral};

pub(crate) const NO_PARENT: usize = usize::MAX;

/// Direction of a joint axis in the internal frame (unsigned for the
/// coordinate axes: the sign lives in [`JointModel::sign`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Axis {
    X,
    Y,
    Z,
    General(Vector3<f64>),
}

impl Axis {
    /// `r · axis`: for coordinate axes a column of `r`.
    #[inline(always)]
    pub(crate) fn rotated(&self, r: &Matrix3<f64>) -> Vector3<f64> {
        match self {
            Axis::X => r.column(0).into_owned(),
            Axis::Y => r.column(1).into_owned(),
            Axis::Z => r.column(2).into_owned(),
            Axis::General(a) => mat3_vec(r, a),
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

/// Rotation by angle (sine `s`, cosine `c`) about coordinate axis `K`:
/// `e_k1 → c e_k1 + s e_k2`, `e_k2 → −s e_k1 + c e_k2` with (k, k1, k2)
/// cyclic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisRot<const K: usize> {
    pub s: f64,
    pub c: f64,
}

impl<const K: usize> AxisRot<K> {
    const K1: usize = (K + 1) % 3;
    const K2: usize = (K + 2) % 3;

    /// `R v`.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let mut o = *v;
        o[Self::K1] = self.c * v[Self::K1] - self.s * v[Self::K2];
        o[Self::K2] = self.s * v[Self::K1] + self.c * v[Self::K2];
        o
    }

    /// `Rᵀ v`.
    #[inline(always)]
    pub(crate) fn apply_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let mut o = *v;
        o[Self::K1] = self.c * v[Self::K1] + self.s * v[Self::K2];
        o[Self::K2] = self.c * v[Self::K2] - self.s * v[Self::K1];
        o
    }

    /// `R A Rᵀ` for symmetric `A`, through the double angle (2θ).
    #[inline(always)]
    pub(crate) fn sym(&self, a: &Sym3) -> Sym3 {
        use crate::spatial::sym_ix;
        let (k, k1, k2) = (K, Self::K1, Self::K2);
        let (c, s) = (self.c, self.s);
        let c2 = c * c - s * s;
        let s2 = 2.0 * c * s;
        let a11 = a.at(k1, k1);
        let a22 = a.at(k2, k2);
        let a12 = a.at(k1, k2);
        let mean = 0.5 * (a11 + a22);
        let half = 0.5 * (a11 - a22);
        let rot11 = half * c2 - a12 * s2;
        let mut o = *a;
        o.0[sym_ix(k1, k1)] = mean + rot11;
        o.0[sym_ix(k2, k2)] = mean - rot11;
        o.0[sym_ix(k1, k2)] = half * s2 + a12 * c2;
        let a1k = a.at(k1, k);
        let a2k = a.at(k2, k);
        o.0[sym_ix(k1, k)] = c * a1k - s * a2k;
        o.0[sym_ix(k2, k)] = s * a1k + c * a2k;
        o
    }

    /// `R A Rᵀ` for a general 3×3 `A`.
    #[inline(always)]
    pub(crate) fn mat(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        let (k1, k2) = (Self::K1, Self::K2);
        let (c, s) = (self.c, self.s);
        let mut t = *a;
        for j in 0..3 {
            t[(k1, j)] = c * a[(k1, j)] - s * a[(k2, j)];
            t[(k2, j)] = s * a[(k1, j)] + c * a[(k2, j)];
        }
        let mut o = t;
        for i in 0..3 {
            o[(i, k1)] = c * t[(i, k1)] - s * t[(i, k2)];
            o[(i, k2)] = s * t[(i, k1)] + c * t[(i, k2)];
        }
        o
    }

    /// `r · R`: only two columns of `r` mix.
    #[inline(always)]
    pub(crate) fn right_of(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        let (k1, k2) = (Self::K1, Self::K2);
        let (c, s) = (self.c, self.s);
        let mut o = *r;
        for i in 0..3 {
            o[(i, k1)] = c * r[(i, k1)] + s * r[(i, k2)];
            o[(i, k2)] = c * r[(i, k2)] - s * r[(i, k1)];
        }
        o
    }
}

/// The per-call state of one joint: sine and cosine of its rotation angle
/// (revolute) and the child origin in the parent frame. A general-axis
/// revolute joint also needs its rotation matrix, kept beside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Xform {
    pub s: f64,
    pub c: f64,
    pub p: Vector3<f64>,
}

impl Default for Xform {
    fn default() -> Self {
        Xform {
            s: 0.0,
            c: 1.0,
            p: Vector3::zeros(),
        }
    }
}

/// One joint at one configuration, statically specialised by kind: the
/// parent ← child transform (rotation `R`, translation `p`) and the motion
/// subspace `S`. The provided methods are the spatial actions built on them.
pub(crate) trait JointOps {
    /// `Some((prismatic, k))` if `S = ±e_k` (angular or linear part), known
    /// at compile time so generic code can pick a column instead of
    /// multiplying by zeros.
    const COORDINATE: Option<(bool, usize)>;
    /// `R v`.
    fn rot(&self, v: &Vector3<f64>) -> Vector3<f64>;
    /// `Rᵀ v`.
    fn rot_t(&self, v: &Vector3<f64>) -> Vector3<f64>;
    /// `R A Rᵀ`, `A` symmetric.
    fn rot_sym(&self, a: &Sym3) -> Sym3;
    /// `R A Rᵀ`, `A` general.
    fn rot_mat(&self, a: &Matrix3<f64>) -> Matrix3<f64>;
    /// `r · R`.
    fn right_of(&self, r: &Matrix3<f64>) -> Matrix3<f64>;
    /// The child origin in the parent frame.
    fn p(&self) -> &Vector3<f64>;
    /// ±1 (the direction of `S` along the coordinate axis; 1 for general axes).
    fn sign(&self) -> f64;
    /// `S x`.
    fn s_times(&self, x: f64) -> Motion;
    /// `Sᵀ f`.
    fn s_dot(&self, f: &Force) -> f64;
    /// `v × (S x)`.
    fn cross_s(&self, v: &Motion, x: f64) -> Motion;
    /// `I S` for a rigid-body inertia.
    fn inertia_times_s(&self, b: &BodyInertia) -> Force;

    /// A parent-frame motion in child coordinates (Featherstone's `X`).
    #[inline(always)]
    fn inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.rot_t(&m.w),
            v: self.rot_t(&(m.v + m.w.cross(self.p()))),
        }
    }

    /// A child-frame force in parent coordinates (`Xᵀ`).
    #[inline(always)]
    fn act_force(&self, f: &Force) -> Force {
        let ff = self.rot(&f.f);
        Force {
            n: self.rot(&f.n) + self.p().cross(&ff),
            f: ff,
        }
    }

    /// A child-frame rigid-body inertia in parent coordinates (`Xᵀ I X`).
    #[inline(always)]
    fn inertia_to_parent(&self, b: &BodyInertia) -> BodyInertia {
        BodyInertia {
            m: b.m,
            h: self.rot(&b.h),
            i: self.rot_sym(&b.i),
        }
        .translated(self.p())
    }

    /// The child's world pose from the parent's.
    #[inline(always)]
    fn world(&self, parent: &Se3) -> Se3 {
        Se3 {
            r: self.right_of(&parent.r),
            p: parent.p + mat3_vec(&parent.r, self.p()),
        }
    }

    /// The transform as a pose.
    fn to_se3(&self) -> Se3 {
        Se3 {
            r: self.right_of(&Matrix3::identity()),
            p: *self.p(),
        }
    }
}

/// Runs `$body` with `$j` bound to the statically specialised joint
/// ([`JointOps`]) of `$jm` at state `$x` (`$rg`: the rotation matrix of a
/// general-axis revolute joint, evaluated only for those).
macro_rules! with_joint {
    ($jm:expr, $x:expr, $rg:expr, |$j:ident| $body:expr) => {{
        let jm: &$crate::joint::JointModel = $jm;
        let x: &$crate::joint::Xform = $x;
        use $crate::joint::{Axis, AxisRot, Pris, PrisGeneral, Rev, RevGeneral};
        match (jm.prismatic, &jm.axis) {
            (false, Axis::X) => {
                let $j = Rev::<0> {
                    r: AxisRot { s: x.s, c: x.c },
                    sign: jm.sign,
                    p: x.p,
                };
                $body
            }
            (false, Axis::Y) => {
                let $j = Rev::<1> {
                    r: AxisRot { s: x.s, c: x.c },
                    sign: jm.sign,
                    p: x.p,
                };
                $body
            }
            (false, Axis::Z) => {
                let $j = Rev::<2> {
                    r: AxisRot { s: x.s, c: x.c },
                    sign: jm.sign,
                    p: x.p,
                };
                $body
            }
            (false, Axis::General(a)) => {
                let $j = RevGeneral {
                    r: *$rg,
                    a: *a,
                    p: x.p,
                };
                $body
            }
            (true, Axis::X) => {
                let $j = Pris::<0> {
                    sign: jm.sign,
                    p: x.p,
                };
                $body
            }
            (true, Axis::Y) => {
                let $j = Pris::<1> {
                    sign: jm.sign,
                    p: x.p,
                };
                $body
            }
            (true, Axis::Z) => {
                let $j = Pris::<2> {
                    sign: jm.sign,
                    p: x.p,
                };
                $body
            }
            (true, Axis::General(a)) => {
                let $j = PrisGeneral { a: *a, p: x.p };
                $body
            }
        }
    }};
}
pub(crate) use with_joint;

/// Rodrigues: R(a, q) = c I + s â + (1 − c) a aᵀ.
#[inline(always)]
pub(crate) fn rodrigues(a: &Vector3<f64>, s: f64, c: f64) -> Matrix3<f64> {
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

/// `p ⊗ (c, s · axis)` (the joint's half-angle quaternion), expanded for the
/// coordinate axes.
#[inline(always)]
pub(crate) fn quat_times_joint(p: &Quaternion<f64>, axis: &Axis, s: f64, c: f64) -> Quaternion<f64> {
    let (w, x, y, z) = (p.w, p.i, p.j, p.k);
    match axis {
        Axis::Z => Quaternion::new(w * c - z * s, x * c + y * s, y * c - x * s, z * c + w * s),
        Axis::X => Quaternion::new(w * c - x * s, x * c + w * s, y * c + z * s, z * c - y * s),
        Axis::Y => Quaternion::new(w * c - y * s, x * c - z * s, y * c + w * s, z * c + x * s),
        Axis::General(a) => quat_mul(p, &Quaternion::new(c, a.x * s, a.y * s, a.z * s)),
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

/// Constant rotation between a body's internal frame and its model frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FrameRot {
    /// `Q`: internal axes in model-frame coordinates (`x_model = Q x_internal`).
    pub q: Matrix3<f64>,
    /// `Qᵀ` as a unit quaternion: `o_q_model = o_q_internal ⊗ qt`.
    pub qt: UnitQuaternion<f64>,
}

/// Kernel-side description of one movable joint and the body it carries,
/// in canonical form (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointModel {
    /// Parent joint index or `NO_PARENT`.
    pub parent: usize,
    pub prismatic: bool,
    /// Axis in the parent's (= the child's, at the joint) internal frame.
    pub axis: Axis,
    /// ±1: the joint turns/moves along `sign · axis` (coordinate axes only).
    pub sign: f64,
    /// Revolute: the rotation angle is `sign · q + offset`.
    pub offset: f64,
    /// Joint-frame origin in the parent's internal frame.
    pub trans: Vector3<f64>,
    /// Body inertia about the internal frame origin, internal axes.
    pub inertia: BodyInertia,
    /// The same inertia in the model (link) frame, as given: kept so the
    /// public parameters (`Model::dynamic_parameters`, `to_urdf`) are what
    /// was set, not a rotation there and back (which moves the last bit).
    pub body: BodyInertia,
    /// Internal vs model frame of the body (None: they coincide).
    pub frame_rot: Option<FrameRot>,
}

impl JointModel {
    /// The per-call state at joint position `q` (and, for a general-axis
    /// revolute joint, its rotation matrix through `general`).
    #[inline(always)]
    pub(crate) fn xform(&self, q: f64, general: &mut Matrix3<f64>) -> Xform {
        if self.prismatic {
            return Xform {
                s: 0.0,
                c: 1.0,
                p: self.trans + self.axis.scaled(self.sign * q),
            };
        }
        let (s, c) = crate::trig::sin_cos(self.sign * q + self.offset);
        if let Axis::General(a) = &self.axis {
            *general = rodrigues(a, s, c);
        }
        Xform { s, c, p: self.trans }
    }

    /// World (unit quaternion, translation) of the child's internal frame
    /// from the parent's (the public forward-kinematics path).
    #[inline(always)]
    pub(crate) fn world_quaternion(
        &self,
        pq: &Quaternion<f64>,
        pp: &Vector3<f64>,
        q: f64,
    ) -> (Quaternion<f64>, Vector3<f64>) {
        if self.prismatic {
            let t = self.trans + self.axis.scaled(self.sign * q);
            return (*pq, pp + quat_rotate(pq, &t));
        }
        let (s, c) = crate::trig::sin_cos(0.5 * (self.sign * q + self.offset));
        (
            quat_times_joint(pq, &self.axis, s, c),
            pp + quat_rotate(pq, &self.trans),
        )
    }

    /// `Sᵀ f` (unspecialised).
    #[inline(always)]
    pub(crate) fn s_dot(&self, f: &Force) -> f64 {
        self.sign
            * if self.prismatic {
                self.axis.dot(&f.f)
            } else {
                self.axis.dot(&f.n)
            }
    }

    /// The body inertia in the model frame (the builder's / URDF's axes).
    pub(crate) fn model_inertia(&self) -> BodyInertia {
        self.body
    }

    /// Re-derives the model-frame inertia from the internal one (after an
    /// edit made in internal coordinates).
    pub(crate) fn sync_model_inertia(&mut self) {
        self.body = match &self.frame_rot {
            None => self.inertia,
            Some(f) => BodyInertia {
                m: self.inertia.m,
                h: mat3_vec(&f.q, &self.inertia.h),
                i: self.inertia.i.rotated(&f.q),
            },
        };
    }

    /// Sets the body inertia from one given in the model frame.
    pub(crate) fn set_model_inertia(&mut self, b: &BodyInertia) {
        self.body = *b;
        self.inertia = match &self.frame_rot {
            None => *b,
            Some(f) => BodyInertia {
                m: b.m,
                h: f.q.tr_mul(&b.h),
                i: b.i.rotated(&f.q.transpose()),
            },
        };
    }
}
