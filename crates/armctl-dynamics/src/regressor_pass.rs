//! The regressor kernel behind [`crate::torque_regressor`] and
//! [`crate::slotine_li_regressor`]: its own forward pass (body velocities,
//! accelerations and the ten column forces of every body) and the
//! projection of each joint's motion subspace down its subtree onto them
//! (see `regressor.rs` for the algorithm). Written on plain arrays with the
//! joint axes specialised, like the other kernels, and allocation-free.

use nalgebra::{Matrix3, Vector3};

use crate::joint::rodrigues;
use crate::model::{Joint, Model, NO_PARENT};
use crate::regressor::PARAMETERS_PER_BODY;
use crate::spatial::{sym_ix, BodyInertia, Force, Motion, Se3};

/// Direction of a joint axis in its model (link) frame: `+e_k` exactly, or
/// anything else. The regressor's parameters are Pinocchio's, in the link
/// frames, so this pass works in those frames rather than in the kernels'
/// internal ones (`joint.rs`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Axis {
    X,
    Y,
    Z,
    General(Vector3<f64>),
}

/// One joint in its model frames: what the pass reads of it (built once
/// per model, [`Model::link_joints`](crate::Model), not per call: it
/// converts the placement's quaternion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkJoint {
    parent: usize,
    prismatic: bool,
    axis: Axis,
    /// parent-body ← joint frame at q = 0.
    placement: Se3,
    /// The placement has no rotation.
    place_identity: bool,
}

impl LinkJoint {
    pub(crate) fn new(j: &Joint, parent: usize) -> LinkJoint {
        let a = j.joint_type.axis().into_inner();
        let axis = if a == Vector3::x() {
            Axis::X
        } else if a == Vector3::y() {
            Axis::Y
        } else if a == Vector3::z() {
            Axis::Z
        } else {
            Axis::General(a)
        };
        let placement = Se3::from_isometry(&j.placement);
        LinkJoint {
            parent,
            prismatic: j.joint_type.is_prismatic(),
            axis,
            placement,
            place_identity: placement.r == Matrix3::identity(),
        }
    }

    fn axis_vector(&self) -> Vector3<f64> {
        match self.axis {
            Axis::X => Vector3::x(),
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
            Axis::General(a) => a,
        }
    }

    /// parent-body ← body transform at `q`: placement · joint(q).
    fn local_transform(&self, q: f64) -> Se3 {
        let pl = &self.placement;
        let a = self.axis_vector();
        if self.prismatic {
            return Se3 {
                r: pl.r,
                p: pl.p + pl.r * (a * q),
            };
        }
        let (s, c) = crate::trig::sin_cos(q);
        Se3 {
            r: pl.r * rodrigues(&a, s, c),
            p: pl.p,
        }
    }
}

/// A spatial motion as `[ω; v]` in a plain array (the pass is written out
/// on arrays: nalgebra's generic small-matrix code and products with the
/// structural zeros of aligned axes cost more than the arithmetic).
type M6 = [f64; 6];

#[inline(always)]
fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Rotation of parentMbody in its cheapest form: an aligned revolute axis
/// with an identity placement rotation (most UR-style joints) is a plane
/// rotation by (s, c).
#[derive(Debug, Clone, Copy)]
enum Rot {
    Identity,
    X(f64, f64),
    Y(f64, f64),
    Z(f64, f64),
    Full(Matrix3<f64>),
}

impl Rot {
    /// `Rᵀ v`.
    #[inline(always)]
    fn tr(&self, v: [f64; 3]) -> [f64; 3] {
        let [x, y, z] = v;
        match self {
            Rot::Identity => v,
            &Rot::Z(s, c) => [c * x + s * y, c * y - s * x, z],
            &Rot::Y(s, c) => [c * x - s * z, y, s * x + c * z],
            &Rot::X(s, c) => [x, c * y + s * z, c * z - s * y],
            Rot::Full(r) => {
                let r = &r.data.0;
                [
                    r[0][0] * x + r[0][1] * y + r[0][2] * z,
                    r[1][0] * x + r[1][1] * y + r[1][2] * z,
                    r[2][0] * x + r[2][1] * y + r[2][2] * z,
                ]
            }
        }
    }

    /// `Rᵀ e_j` (row j of R).
    #[inline(always)]
    fn tr_unit(&self, j: usize) -> [f64; 3] {
        match (self, j) {
            (Rot::Identity, _) => {
                let mut e = [0.0; 3];
                e[j] = 1.0;
                e
            }
            (&Rot::Z(s, c), 0) => [c, -s, 0.0],
            (&Rot::Z(s, c), 1) => [s, c, 0.0],
            (&Rot::Y(s, c), 0) => [c, 0.0, s],
            (&Rot::Y(s, c), 2) => [-s, 0.0, c],
            (&Rot::X(s, c), 1) => [0.0, c, -s],
            (&Rot::X(s, c), 2) => [0.0, s, c],
            (Rot::Z(..), _) => [0.0, 0.0, 1.0],
            (Rot::Y(..), _) => [0.0, 1.0, 0.0],
            (Rot::X(..), _) => [1.0, 0.0, 0.0],
            (Rot::Full(r), j) => {
                let r = &r.data.0;
                [r[0][j], r[1][j], r[2][j]]
            }
        }
    }
}

/// parentMbody(q) of one body.
#[derive(Debug, Clone, Copy)]
struct Link {
    rot: Rot,
    p: [f64; 3],
}

impl Link {
    fn new(jm: &LinkJoint, q: f64) -> Link {
        if !jm.prismatic && jm.place_identity {
            let p = jm.placement.p.into();
            let (s, c) = crate::trig::sin_cos(q);
            match jm.axis {
                Axis::X => return Link { rot: Rot::X(s, c), p },
                Axis::Y => return Link { rot: Rot::Y(s, c), p },
                Axis::Z => return Link { rot: Rot::Z(s, c), p },
                Axis::General(_) => {}
            }
        }
        let x = jm.local_transform(q);
        let rot = if jm.prismatic && jm.place_identity {
            Rot::Identity
        } else {
            Rot::Full(x.r)
        };
        Link { rot, p: x.p.into() }
    }

    /// The parent joint's subspace S (an aligned axis `j` of the parent
    /// frame) expressed in this body's frame.
    #[inline(always)]
    fn inv_axis(&self, j: usize, prismatic: bool) -> M6 {
        let [a, b, c] = self.rot.tr_unit(j);
        if prismatic {
            return [0.0, 0.0, 0.0, a, b, c];
        }
        // e_j × p
        let p = &self.p;
        let t = match j {
            0 => [0.0, -p[2], p[1]],
            1 => [p[2], 0.0, -p[0]],
            _ => [-p[1], p[0], 0.0],
        };
        let [d, e, f] = self.rot.tr(t);
        [a, b, c, d, e, f]
    }

    /// A motion in the parent frame expressed in the body frame: (Rᵀ ω, Rᵀ (v + ω × p)).
    #[inline(always)]
    fn inv_motion(&self, m: &M6) -> M6 {
        let w = [m[0], m[1], m[2]];
        let wp = cross3(w, self.p);
        let [a, b, c] = self.rot.tr(w);
        let [d, e, f] = self.rot.tr([m[3] + wp[0], m[4] + wp[1], m[5] + wp[2]]);
        [a, b, c, d, e, f]
    }
}

/// `S x` added to a motion.
#[inline(always)]
fn add_s(jm: &LinkJoint, m: &mut M6, x: f64) {
    let o = if jm.prismatic { 3 } else { 0 };
    match jm.axis {
        Axis::X => m[o] += x,
        Axis::Y => m[o + 1] += x,
        Axis::Z => m[o + 2] += x,
        Axis::General(a) => {
            m[o] += a.x * x;
            m[o + 1] += a.y * x;
            m[o + 2] += a.z * x;
        }
    }
}

/// `u × (axis · x)`.
#[inline(always)]
fn cross_axis(axis: Axis, u: [f64; 3], x: f64) -> [f64; 3] {
    match axis {
        Axis::Z => [u[1] * x, -u[0] * x, 0.0],
        Axis::Y => [-u[2] * x, 0.0, u[0] * x],
        Axis::X => [0.0, u[2] * x, -u[1] * x],
        Axis::General(a) => cross3(u, [a.x * x, a.y * x, a.z * x]),
    }
}

/// `m += v × (S x)` (the velocity-product acceleration of the joint).
#[inline(always)]
fn add_v_cross_s(jm: &LinkJoint, m: &mut M6, v: &M6, x: f64) {
    let w = [v[0], v[1], v[2]];
    if jm.prismatic {
        let t = cross_axis(jm.axis, w, x);
        m[3] += t[0];
        m[4] += t[1];
        m[5] += t[2];
    } else {
        let t = cross_axis(jm.axis, w, x);
        let u = cross_axis(jm.axis, [v[3], v[4], v[5]], x);
        m[0] += t[0];
        m[1] += t[1];
        m[2] += t[2];
        m[3] += u[0];
        m[4] += u[1];
        m[5] += u[2];
    }
}

/// The ten column forces of one body (in body coordinates), laid out for
/// the pairing y_c = s · φ_c: φ_c's moment components as rows over the ten
/// columns (the mass column has no moment), its force components over the
/// first four (the six rotational-inertia columns have no force). So a
/// pair is 3 × 10 + 3 × 4 multiply-adds along contiguous rows, which the
/// compiler turns into packed arithmetic.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BodyColumns {
    /// `w[r][c]`: moment component r of column c.
    w: [[f64; PARAMETERS_PER_BODY]; 3],
    /// `v[r][c]`: force component r of column c (c < 4).
    v: [[f64; 4]; 3],
}

impl BodyColumns {
    /// From the sparse parts: mass force, first-moment moments and forces
    /// (one 3-vector per column), rotational-inertia moments.
    #[inline(always)]
    fn from_parts(fm: [f64; 3], hn: [[f64; 3]; 3], hf: [[f64; 3]; 3], inn: [[f64; 3]; 6]) -> BodyColumns {
        let w = std::array::from_fn(|r| {
            [
                0.0, hn[0][r], hn[1][r], hn[2][r], inn[0][r], inn[1][r], inn[2][r], inn[3][r], inn[4][r],
                inn[5][r],
            ]
        });
        let v = std::array::from_fn(|r| [fm[r], hf[0][r], hf[1][r], hf[2][r]]);
        BodyColumns { w, v }
    }
}

/// Per-body scratch of the regressor passes (part of [`crate::Data`]).
#[derive(Debug, Clone)]
pub(crate) struct RegressorScratch {
    x: Vec<Link>,
    v: Vec<M6>,
    a: Vec<M6>,
    vr: Vec<M6>,
    cols: Vec<BodyColumns>,
    /// S_i expressed in each descendant's frame (for the current i).
    s: Vec<M6>,
    /// One past the last joint of each joint's subtree (depth-first order),
    /// recomputed per call (n steps) so a `Data` never carries topology.
    subtree_end: Vec<usize>,
}

impl RegressorScratch {
    pub(crate) fn new(model: &Model) -> RegressorScratch {
        let n = model.nv();
        RegressorScratch {
            x: vec![
                Link {
                    rot: Rot::Identity,
                    p: [0.0; 3]
                };
                n
            ],
            v: vec![[0.0; 6]; n],
            a: vec![[0.0; 6]; n],
            vr: vec![[0.0; 6]; n],
            cols: vec![BodyColumns::default(); n],
            s: vec![[0.0; 6]; n],
            subtree_end: vec![0; n],
        }
    }
}

/// Column forces of f = I a + v ×* (I v) (the torque regressor; Pinocchio's
/// `bodyRegressor`), written out from ω, v (linear), ω̇, a (linear):
/// mass f = a + ω × v; first moment e_j: n = e_j × f_m, f = ([ω̇]× + [ω]×²) e_j;
/// rotational inertia entry e: n = L_e ω̇ + ω × L_e ω.
#[inline(always)]
fn torque_columns(v: &M6, a: &M6, out: &mut BodyColumns) {
    let (wx, wy, wz) = (v[0], v[1], v[2]);
    let (dx, dy, dz) = (a[0], a[1], a[2]);
    let wv = cross3([wx, wy, wz], [v[3], v[4], v[5]]);
    let [fx, fy, fz] = [a[3] + wv[0], a[4] + wv[1], a[5] + wv[2]];
    let (xx, yy, zz) = (wx * wx, wy * wy, wz * wz);
    let (xy, xz, yz) = (wx * wy, wx * wz, wy * wz);
    // Columns m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz; moment
    // rows x, y, z. First moment e_j: n = e_j × f_m.
    out.w = [
        [0.0, 0.0, fz, -fy, dx, dy - xz, -yz, dz + xy, yy - zz, yz],
        [0.0, -fz, 0.0, fx, xz, dx + yz, dy, zz - xx, dz - xy, -xz],
        [0.0, fy, -fx, 0.0, -xy, xx - yy, xy, dx - yz, dy + xz, dz],
    ];
    // Force rows: mass f_m, then K = [ω̇]× + ω ωᵀ − |ω|² 1.
    out.v = [
        [fx, -(yy + zz), xy - dz, xz + dy],
        [fy, xy + dz, -(xx + zz), yz - dx],
        [fz, xz - dy, yz + dx, -(xx + yy)],
    ];
}

fn motion(m: &M6) -> Motion {
    Motion {
        w: Vector3::new(m[0], m[1], m[2]),
        v: Vector3::new(m[3], m[4], m[5]),
    }
}

/// f = I a_r + ½[v ×* (I v_r) − I (v × v_r) + v_r ×* (I v)] for one inertia.
#[inline(always)]
fn slotine_li_force(inertia: &BodyInertia, v: &Motion, vr: &Motion, ar: &Motion) -> Force {
    let mut f = inertia.mul_motion(ar);
    let mut b = v.cross_force(&inertia.mul_motion(vr));
    let vxvr = v.cross_motion(vr);
    let ivxvr = inertia.mul_motion(&vxvr);
    b.sub_assign(&ivxvr);
    b.add_assign(&vr.cross_force(&inertia.mul_motion(v)));
    f.n += 0.5 * b.n;
    f.f += 0.5 * b.f;
    f
}

/// Column forces of the Slotine–Li force f = I a_r + B(v) v_r, from the
/// general form (not a per-sample speed target beyond being allocation-free).
fn slotine_li_columns(v: &M6, vr: &M6, ar: &M6) -> BodyColumns {
    let (v, vr, ar) = (motion(v), motion(vr), motion(ar));
    // mass: n = 0, f = a_r + ω_r × v (worked out from the general form).
    let fm = (ar.v + vr.w.cross(&v.v)).into();
    let mut hn = [[0.0; 3]; 3];
    let mut hf = [[0.0; 3]; 3];
    for j in 0..3 {
        let mut unit = BodyInertia::ZERO;
        unit.h[j] = 1.0;
        let f = slotine_li_force(&unit, &v, &vr, &ar);
        hn[j] = f.n.into();
        hf[j] = f.f.into();
    }
    const ENTRIES: [(usize, usize); 6] = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)];
    let inn = std::array::from_fn(|e| {
        let (r, c) = ENTRIES[e];
        let mut unit = BodyInertia::ZERO;
        unit.i.0[sym_ix(r, c)] = 1.0;
        slotine_li_force(&unit, &v, &vr, &ar).n.into()
    });
    BodyColumns::from_parts(fm, hn, hf, inn)
}

/// Largest |entry| of a motion.
#[inline(always)]
fn amax(m: &M6) -> f64 {
    m.iter().fold(0.0f64, |acc, x| acc.max(x.abs()))
}

/// Which linear-in-π quantity a pass computes.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Pass<'a> {
    /// τ = M q̈ + C q̇ + g (body forces f = I a + v ×* I v).
    Torque,
    /// M q̈_r + C(q, q̇) q̇_r + g (f = I a_r + B(v) v_r).
    SlotineLi {
        /// q̇_r.
        qd_ref: &'a [f64],
    },
    /// The generalised momentum M(q) q̇ (body "forces" I v).
    Momentum,
    /// C(q, q̇)ᵀ q̇ = ∂T/∂q (momenta I v paired with ∂v/∂q).
    CoriolisTranspose,
}

/// Column forces of the momentum I v: mass (0, v), first moment e_j
/// (e_j × v, ω × e_j), rotational inertia entry e (L_e ω, 0).
#[inline(always)]
fn momentum_columns(v: &M6, out: &mut BodyColumns) {
    let (wx, wy, wz) = (v[0], v[1], v[2]);
    let (vx, vy, vz) = (v[3], v[4], v[5]);
    out.w = [
        [0.0, 0.0, vz, -vy, wx, wy, 0.0, wz, 0.0, 0.0],
        [0.0, -vz, 0.0, vx, 0.0, wx, wy, 0.0, wz, 0.0],
        [0.0, vy, -vx, 0.0, 0.0, 0.0, 0.0, wx, wy, wz],
    ];
    out.v = [[vx, 0.0, -wz, wy], [vy, wz, 0.0, -wx], [vz, -wy, wx, 0.0]];
}

/// The forward pass: velocities (and, for the force passes, accelerations,
/// and reference velocities for Slotine–Li) of every body, then the column
/// forces. `qdd` is q̈ (q̈_r for Slotine–Li), unused by the momentum passes.
/// Returns the largest |entry| of those motions (NaN-propagating), for the
/// overflow check.
pub(crate) fn forward_pass(
    m: &Model,
    ws: &mut RegressorScratch,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    pass: Pass<'_>,
) -> f64 {
    let g = m.gravity;
    let a0: M6 = [0.0, 0.0, 0.0, -g.x, -g.y, -g.z];
    let mut bound = 0.0f64;
    let forces = matches!(pass, Pass::Torque | Pass::SlotineLi { .. });
    for i in 0..m.jm.len() {
        let jm = &m.link_joints[i];
        let x = Link::new(jm, q[i]);
        ws.x[i] = x;
        let p = jm.parent;
        let mut v = if p == NO_PARENT {
            [0.0; 6]
        } else {
            x.inv_motion(&ws.v[p])
        };
        add_s(jm, &mut v, qd[i]);
        ws.v[i] = v;
        bound = bound.max(amax(&v));
        if !forces {
            momentum_columns(&v, &mut ws.cols[i]);
            continue;
        }
        let mut a = x.inv_motion(if p == NO_PARENT { &a0 } else { &ws.a[p] });
        let rate = match pass {
            Pass::SlotineLi { qd_ref } => qd_ref[i],
            _ => qd[i],
        };
        add_v_cross_s(jm, &mut a, &v, rate);
        add_s(jm, &mut a, qdd[i]);
        ws.a[i] = a;
        bound = bound.max(amax(&a));
        match pass {
            Pass::SlotineLi { qd_ref } => {
                let mut vr = if p == NO_PARENT {
                    [0.0; 6]
                } else {
                    x.inv_motion(&ws.vr[p])
                };
                add_s(jm, &mut vr, qd_ref[i]);
                ws.vr[i] = vr;
                bound = bound.max(amax(&vr));
                ws.cols[i] = slotine_li_columns(&v, &vr, &a);
            }
            _ => torque_columns(&v, &a, &mut ws.cols[i]),
        }
    }
    bound
}

/// The ten regressor entries s · φ_{k,c} of one (joint, body) pair, with
/// s = X_{k←i} S_i = (σ, ν).
#[inline(always)]
fn pair(s: &M6, c: &BodyColumns) -> [f64; PARAMETERS_PER_BODY] {
    let mut y: [f64; PARAMETERS_PER_BODY] =
        std::array::from_fn(|col| s[0] * c.w[0][col] + s[1] * c.w[1][col] + s[2] * c.w[2][col]);
    for (col, yc) in y.iter_mut().take(4).enumerate() {
        *yc += s[3] * c.v[0][col] + s[4] * c.v[1][col] + s[5] * c.v[2][col];
    }
    y
}

/// Index of an aligned axis.
#[inline(always)]
fn aligned(axis: Axis) -> Option<usize> {
    match axis {
        Axis::X => Some(0),
        Axis::Y => Some(1),
        Axis::Z => Some(2),
        Axis::General(_) => None,
    }
}

/// The diagonal pair (k = i), where s = S_i is an axis: one row of φ.
#[inline(always)]
fn pair_own(jm: &LinkJoint, c: &BodyColumns) -> [f64; PARAMETERS_PER_BODY] {
    let Some(ax) = aligned(jm.axis) else {
        let mut s = [0.0; 6];
        add_s(jm, &mut s, 1.0);
        return pair(&s, c);
    };
    if jm.prismatic {
        let mut y = [0.0; PARAMETERS_PER_BODY];
        y[..4].copy_from_slice(&c.v[ax]);
        y
    } else {
        c.w[ax]
    }
}

/// Writes the ten entries of row `i`, body `k` into column-major `y`
/// (`ld` rows).
#[inline(always)]
fn store(y: &mut [f64], ld: usize, i: usize, k: usize, vals: &[f64; PARAMETERS_PER_BODY]) {
    // One range check: the ten entries are `col · ld` apart from the first,
    // all inside a slice of length 9 ld + 1.
    let start = PARAMETERS_PER_BODY * k * ld + i;
    let entries = &mut y[start..start + (PARAMETERS_PER_BODY - 1) * ld + 1];
    for (c, v) in vals.iter().enumerate() {
        entries[c * ld] = *v;
    }
}

/// The backward part: every joint's subspace moved down its subtree and
/// paired with the column forces; zeros outside the subtree. `y` is
/// column-major with `ld` rows.
pub(crate) fn project(m: &Model, ws: &mut RegressorScratch, y: &mut [f64], ld: usize, pass: Pass<'_>) {
    let n = m.jm.len();
    for (k, end) in ws.subtree_end.iter_mut().enumerate() {
        *end = k + 1;
    }
    for k in (0..n).rev() {
        let p = m.jm[k].parent;
        if p != NO_PARENT {
            ws.subtree_end[p] = ws.subtree_end[p].max(ws.subtree_end[k]);
        }
    }
    // ∂T/∂q_i pairs the momenta with ∂v_b/∂q_i = X_{b←i} (v_i × S_i)
    // instead of X_{b←i} S_i: the same transport, another start vector.
    let velocity_cross = matches!(pass, Pass::CoriolisTranspose);
    // One contiguous fill (a memset) is cheaper than strided zero stores
    // outside each subtree.
    y.fill(0.0);
    for i in 0..m.jm.len() {
        let jm = &m.link_joints[i];
        let end = ws.subtree_end[i];
        let mut si = [0.0; 6];
        if velocity_cross {
            let v = ws.v[i];
            add_v_cross_s(jm, &mut si, &v, 1.0);
            store(y, ld, i, i, &pair(&si, &ws.cols[i]));
        } else {
            add_s(jm, &mut si, 1.0);
            store(y, ld, i, i, &pair_own(jm, &ws.cols[i]));
        }
        ws.s[i] = si;
        let ax = if velocity_cross { None } else { aligned(jm.axis) };
        for k in i + 1..end {
            let p = m.jm[k].parent;
            let s = match ax {
                // the first step from an aligned axis is a row of R and one product
                Some(j) if p == i => ws.x[k].inv_axis(j, jm.prismatic),
                _ => ws.x[k].inv_motion(&ws.s[p]),
            };
            ws.s[k] = s;
            store(y, ld, i, k, &pair(&s, &ws.cols[k]));
        }
    }
}

/// True if any entry is NaN or infinite (eight independent sums: cheap and
/// free of a branch per entry).
pub(crate) fn any_non_finite(x: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let mut chunks = x.chunks_exact(8);
    for c in &mut chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v * 0.0;
        }
    }
    let tail: f64 = chunks.remainder().iter().map(|v| v * 0.0).sum();
    acc.iter().sum::<f64>() + tail != 0.0
}

/// Below this bound on every body velocity and acceleration entry the
/// column forces (at most quadratic in them) and the regressor entries
/// (their products with subspaces bounded by the model's size limits)
/// cannot overflow, so the output needs no check.
pub(crate) const SAFE_MOTION: f64 = 1e100;

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form columns equal the general Slotine–Li forces at v_r = v.
    #[test]
    fn torque_columns_are_the_slotine_li_ones_at_equal_velocities() {
        let v = [0.3, -1.2, 0.7, -0.4, 0.9, 1.1];
        let a = [2.0, 0.5, -1.5, 0.2, -3.0, 9.0];
        let mut t = BodyColumns::default();
        torque_columns(&v, &a, &mut t);
        let s = slotine_li_columns(&v, &v, &a);
        let flat = |c: &BodyColumns| -> Vec<f64> {
            let mut x: Vec<f64> = c.w.iter().flatten().copied().collect();
            x.extend(c.v.iter().flatten());
            x
        };
        let diff = flat(&t)
            .iter()
            .zip(flat(&s))
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-14, "{diff}");
    }

    /// The sparsity the columns rely on: the mass column has no moment and
    /// the rotational-inertia columns no force, also for v_r ≠ v.
    #[test]
    fn slotine_li_columns_are_sparse_as_stored() {
        let (v6, vr6, ar6) = (
            [0.3, -1.2, 0.7, -0.4, 0.9, 1.1],
            [-0.8, 0.1, 0.4, 1.3, -0.2, 0.6],
            [2.0, 0.5, -1.5, 0.2, -3.0, 9.0],
        );
        let c = slotine_li_columns(&v6, &vr6, &ar6);
        let (v, vr, ar) = (motion(&v6), motion(&vr6), motion(&ar6));
        let mut unit = BodyInertia::ZERO;
        unit.m = 1.0;
        let f = slotine_li_force(&unit, &v, &vr, &ar);
        let fm = Vector3::new(c.v[0][0], c.v[1][0], c.v[2][0]);
        assert!(f.n.amax() < 1e-15 && (f.f - fm).amax() < 1e-14);
        let mut unit = BodyInertia::ZERO;
        unit.i.0[sym_ix(1, 2)] = 1.0;
        let f = slotine_li_force(&unit, &v, &vr, &ar);
        let n_yz = Vector3::new(c.w[0][8], c.w[1][8], c.w[2][8]);
        assert!(f.f.amax() < 1e-15 && (f.n - n_yz).amax() < 1e-14);
    }
}
