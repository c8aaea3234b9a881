//! Forward kinematics, frame poses, frame Jacobians (world-aligned and
//! local, 6×n and 3×n position-only) and the acceleration bias J̇q̇.

use nalgebra::{Isometry3, Matrix3xX, Matrix6xX, Quaternion, UnitQuaternion, Vector3, Vector6};

use crate::data::{check_arg, check_data, check_result, Data, ReferenceFrame};
use crate::error::DynamicsError;
use crate::joint::{quat_mul, with_joint, JointOps};
use crate::model::{FrameId, Model, NO_PARENT};
use crate::spatial::{Motion, Se3};

/// Fills `o_m_i` (internal-frame world poses) for `q` (inputs already checked).
#[inline]
pub(crate) fn fk_pass(m: &Model, d: &mut Data, q: &[f64]) {
    // Per-body arrays as slices of exactly n (one length check each, here).
    let n = m.jm.len();
    let (jms, q) = (&m.jm[..n], &q[..n]);
    let xg = &mut d.xg[..n];
    let o_m_i = &mut d.o_m_i[..n];
    for i in 0..n {
        let jm = &jms[i];
        let x = jm.xform(q[i], &mut xg[i]);
        o_m_i[i] = if jm.parent == NO_PARENT {
            with_joint!(jm, &x, &xg[i], |j| j.to_se3())
        } else {
            let op = o_m_i[jm.parent];
            with_joint!(jm, &x, &xg[i], |j| j.world(&op))
        };
    }
    d.poses_in_quaternions = false;
}

/// World pose of a frame from the last kinematics pass (internal form).
#[inline]
pub(crate) fn frame_world(m: &Model, d: &Data, frame: FrameId) -> Se3 {
    let (body, place) = &m.frame_se3[frame];
    if *body == NO_PARENT {
        *place
    } else if d.poses_in_quaternions {
        // Model-frame body pose with the model-frame placement.
        let b = &d.body_poses[*body];
        Se3 {
            r: *b.rotation.to_rotation_matrix().matrix(),
            p: b.translation.vector,
        }
        .compose(&Se3::from_isometry(&m.frames[frame].placement))
    } else {
        d.o_m_i[*body].compose(place)
    }
}

pub(crate) fn check_frame(m: &Model, frame: FrameId) -> Result<(), DynamicsError> {
    if frame < m.frame_se3.len() {
        Ok(())
    } else {
        Err(DynamicsError::UnknownFrame { id: frame })
    }
}

/// Body poses for `q`, into `data.body_poses`.
pub fn forward_kinematics(m: &Model, d: &mut Data, q: &[f64]) -> Result<(), DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    // Quaternion recursion: the public poses are quaternion isometries, and
    // composing quaternions (8 multiplications for an aligned joint) is
    // cheaper than composing matrices and converting afterwards. The matrix
    // poses are left stale and flagged; `frame_pose` reads whichever is current.
    let n = m.jm.len();
    let (jms, q) = (&m.jm[..n], &q[..n]);
    let o_q = &mut d.o_q[..n];
    let body_poses = &mut d.body_poses[..n];
    for i in 0..n {
        let jm = &jms[i];
        let (rw, pw) = if jm.parent == NO_PARENT {
            jm.world_quaternion(&Quaternion::identity(), &Vector3::zeros(), q[i])
        } else {
            let pp = body_poses[jm.parent].translation.vector;
            jm.world_quaternion(&o_q[jm.parent], &pp, q[i])
        };
        o_q[i] = rw;
        // The public pose is the model frame's (internal frame · Qᵀ); the
        // origins coincide.
        let model_q = match &jm.frame_rot {
            None => rw,
            Some(f) => quat_mul(&rw, f.qt.quaternion()),
        };
        body_poses[i] = Isometry3::from_parts(pw.into(), UnitQuaternion::new_unchecked(model_q));
    }
    d.poses_in_quaternions = true;
    Ok(())
}

/// World pose of a frame; requires `forward_kinematics` (or any kernel that
/// runs kinematics, e.g. `frame_jacobian`) on the same `data`.
pub fn frame_pose(m: &Model, d: &Data, frame: FrameId) -> Result<Isometry3<f64>, DynamicsError> {
    check_data(m, d)?;
    check_frame(m, frame)?;
    Ok(frame_world(m, d, frame).to_isometry())
}

/// World position of a frame's origin; requires a kinematics pass on `data`.
pub fn frame_position(m: &Model, d: &Data, frame: FrameId) -> Result<Vector3<f64>, DynamicsError> {
    check_data(m, d)?;
    check_frame(m, frame)?;
    Ok(frame_world(m, d, frame).p)
}

/// World position of a frame's origin after `fk_pass` (matrix poses): the
/// frame's rotation is not formed when only its origin is needed.
#[inline]
fn frame_world_position(m: &Model, d: &Data, frame: FrameId) -> Vector3<f64> {
    let (body, place) = &m.frame_se3[frame];
    if *body == NO_PARENT {
        place.p
    } else {
        d.o_m_i[*body].transform_point(&place.p)
    }
}

/// Writes the world-aligned Jacobian of `frame` whose origin is at `of_p`
/// (after `fk_pass`).
fn fill_jacobian_world(m: &Model, d: &mut Data, frame: FrameId, of_p: &Vector3<f64>) {
    // Column-major 6×n storage written in place: nalgebra's column views and
    // `copy_from` cost more than the arithmetic here.
    let jac = d.jacobian.as_mut_slice();
    jac.fill(0.0);
    let mut j = m.frame_se3[frame].0;
    while j != NO_PARENT {
        let jm = &m.jm[j];
        let o = &d.o_m_i[j];
        let z = jm.axis.rotated(&o.r) * jm.sign;
        let Some(col) = jac.get_mut(6 * j..6 * j + 6) else {
            break; // unreachable: joint indices are < nv
        };
        if jm.prismatic {
            col[..3].copy_from_slice(z.as_slice());
        } else {
            let r = of_p - o.p;
            col[0] = z.y * r.z - z.z * r.y;
            col[1] = z.z * r.x - z.x * r.z;
            col[2] = z.x * r.y - z.y * r.x;
            col[3] = z.x;
            col[4] = z.y;
            col[5] = z.z;
        }
        j = jm.parent;
    }
}

/// 6×n geometric Jacobian of `frame` (runs forward kinematics itself).
///
/// Rows `[v; ω]`: `v` is the velocity of the frame origin, `ω` the angular
/// velocity, both in world axes (`WorldAligned`) or frame axes (`Local`).
pub fn frame_jacobian<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    frame: FrameId,
    rf: ReferenceFrame,
) -> Result<&'d Matrix6xX<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_frame(m, frame)?;
    fk_pass(m, d, q);
    let of_p = frame_world_position(m, d, frame);
    fill_jacobian_world(m, d, frame, &of_p);
    if rf == ReferenceFrame::Local {
        let of = frame_world(m, d, frame);
        for mut col in d.jacobian.column_iter_mut() {
            let v = of.r.tr_mul(&col.fixed_rows::<3>(0).into_owned());
            let w = of.r.tr_mul(&col.fixed_rows::<3>(3).into_owned());
            col.fixed_rows_mut::<3>(0).copy_from(&v);
            col.fixed_rows_mut::<3>(3).copy_from(&w);
        }
    }
    Ok(&d.jacobian)
}

/// World position of `frame` and its 3×n position Jacobian (world axes),
/// into `data.position_jacobian` — what a Cartesian position controller needs.
pub fn frame_position_jacobian<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    frame: FrameId,
) -> Result<(Vector3<f64>, &'d Matrix3xX<f64>), DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_frame(m, frame)?;
    fk_pass(m, d, q);
    let of = frame_world(m, d, frame);
    d.position_jacobian.fill(0.0);
    let mut j = m.frame_se3[frame].0;
    while j != NO_PARENT {
        let jm = &m.jm[j];
        let o = &d.o_m_i[j];
        let z = jm.axis.rotated(&o.r) * jm.sign;
        let col = if jm.prismatic { z } else { z.cross(&(of.p - o.p)) };
        d.position_jacobian.column_mut(j).copy_from(&col);
        j = jm.parent;
    }
    Ok((of.p, &d.position_jacobian))
}

/// World pose of `frame` and its 6×n world-aligned Jacobian in one pass.
pub fn frame_pose_jacobian<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    frame: FrameId,
) -> Result<(Isometry3<f64>, &'d Matrix6xX<f64>), DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_frame(m, frame)?;
    fk_pass(m, d, q);
    let of = frame_world(m, d, frame);
    fill_jacobian_world(m, d, frame, &of.p);
    Ok((of.to_isometry(), &d.jacobian))
}

/// J̇(q, q̇) q̇ of `frame` in world-aligned axes ([v; ω], classical acceleration bias):
/// the frame origin's linear and angular acceleration when q̈ = 0.
pub fn jacobian_dot_times_qd<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    frame: FrameId,
) -> Result<&'d Vector6<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    check_frame(m, frame)?;
    fk_pass(m, d, q);
    for (i, jm) in m.jm.iter().enumerate() {
        let x = jm.xform(q[i], &mut d.xg[i]);
        d.x[i] = x;
        let (vp, ap) = if jm.parent == NO_PARENT {
            (Motion::ZERO, Motion::ZERO)
        } else {
            (d.v[jm.parent], d.a[jm.parent])
        };
        let (v, a) = with_joint!(jm, &x, &d.xg[i], |j| {
            let v = j.inv_motion(&vp).add(&j.s_times(qd[i]));
            (v, j.inv_motion(&ap).add(&j.cross_s(&v, qd[i])))
        });
        d.v[i] = v;
        d.a[i] = a;
    }
    let (body, place) = m.frame_se3[frame];
    if body == NO_PARENT {
        d.jdot_qd = Vector6::zeros();
        return Ok(&d.jdot_qd);
    }
    let vf = place.act_inv_motion(&d.v[body]);
    let af = place.act_inv_motion(&d.a[body]);
    let lin = af.v + vf.w.cross(&vf.v);
    let r = d.o_m_i[body].r * place.r;
    let lw = r * lin;
    let aw = r * af.w;
    d.jdot_qd = Vector6::new(lw.x, lw.y, lw.z, aw.x, aw.y, aw.z);
    check_result("jacobian_dot_times_qd", d.jdot_qd.as_slice())?;
    Ok(&d.jdot_qd)
}
