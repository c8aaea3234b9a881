//! Recursive Newton–Euler inverse dynamics (Featherstone 2008, Table 5.1),
//! in body coordinates, and the terms derived from it: g(q), C(q, q̇) q̇, and
//! RNEA with an external wrench.

use nalgebra::{DVector, Vector3, Vector6};

use crate::data::{check_arg, check_data, check_result, Data};
use crate::error::DynamicsError;
use crate::joint::{with_joint, JointOps};
use crate::kinematics::{check_frame, frame_world};
use crate::model::{FrameId, Model, NO_PARENT};
use crate::spatial::{BodyInertia, Force, Motion};

/// Which output field a pass writes.
#[derive(Clone, Copy)]
enum Out {
    Tau,
    Gravity,
    Coriolis,
}

/// One joint of the forward recursion: body velocity, acceleration and
/// the force `I a + v ×* I v` that produces them.
#[inline(always)]
fn forward<J: JointOps>(
    j: &J,
    inertia: &BodyInertia,
    vp: &Motion,
    ap: &Motion,
    qd: Option<f64>,
    qdd: Option<f64>,
) -> (Motion, Motion, Force) {
    let mut a = j.inv_motion(ap);
    let v = match qd {
        Some(qd) => {
            let v = j.inv_motion(vp).add(&j.s_times(qd));
            a = a.add(&j.cross_s(&v, qd));
            v
        }
        None => Motion::ZERO,
    };
    if let Some(qdd) = qdd {
        a = a.add(&j.s_times(qdd));
    }
    let mut f = inertia.mul_motion(&a);
    if qd.is_some() {
        f.add_assign(&v.cross_force(&inertia.mul_motion(&v)));
    }
    (v, a, f)
}

/// Forward then backward recursion; body forces end in `d.f`, joint forces
/// in the chosen output. `qd`/`qdd` = None means zero; `grav` false means
/// no gravity. `ext` is an external force on a body, in body coordinates.
/// Inlined into each caller so that its `Option`s and flags are constants
/// there (the gravity and C q̇ copies drop their dead branches).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rnea_pass(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    grav: bool,
    ext: Option<(usize, Force)>,
    out: Out,
) {
    let a0 = Motion {
        w: Vector3::zeros(),
        v: if grav { -m.gravity } else { Vector3::zeros() },
    };
    // Per-body arrays as slices of exactly n: one length check here instead
    // of one per access (and no reload of the Vecs' pointers after stores).
    let n = m.jm.len();
    let (jms, q, armature) = (&m.jm[..n], &q[..n], &m.armature[..n]);
    let qd = qd.map(|x| &x[..n]);
    let qdd = qdd.map(|x| &x[..n]);
    let x = &mut d.x[..n];
    let xg = &mut d.xg[..n];
    let v = &mut d.v[..n];
    let a = &mut d.a[..n];
    let f = &mut d.f[..n];
    for i in 0..n {
        let jm = &jms[i];
        let xi = jm.xform(q[i], &mut xg[i]);
        x[i] = xi;
        let (vp, ap) = if jm.parent == NO_PARENT {
            (Motion::ZERO, a0)
        } else {
            (v[jm.parent], a[jm.parent])
        };
        let qdi = qd.map(|qd| qd[i]);
        let qddi = qdd.map(|qdd| qdd[i]);
        let (vi, ai, fi) = with_joint!(jm, &xi, &xg[i], |j| forward(&j, &jm.inertia, &vp, &ap, qdi, qddi));
        v[i] = vi;
        a[i] = ai;
        f[i] = fi;
    }
    if let Some((body, fe)) = ext {
        f[body].sub_assign(&fe);
    }
    let target = match out {
        Out::Tau => &mut d.tau,
        Out::Gravity => &mut d.gravity,
        Out::Coriolis => &mut d.coriolis_times_qd,
    };
    let target = &mut target.as_mut_slice()[..n];
    for i in (0..n).rev() {
        let jm = &jms[i];
        let fi = f[i];
        // The rotors' inertial torque (armature ⊙ q̈) acts on the joint only.
        target[i] = match qdd {
            Some(qdd) => jm.s_dot(&fi) + armature[i] * qdd[i],
            None => jm.s_dot(&fi),
        };
        if jm.parent != NO_PARENT {
            let fp = with_joint!(jm, &x[i], &xg[i], |j| j.act_force(&fi));
            f[jm.parent].add_assign(&fp);
        }
    }
}

/// Inverse dynamics τ = M q̈ + C q̇ + g (RNEA), into `data.tau`.
pub fn rnea<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    check_arg(m, "qdd", qdd)?;
    rnea_pass(m, d, q, Some(qd), Some(qdd), true, None, Out::Tau);
    check_result("rnea", d.tau.as_slice())?;
    Ok(&d.tau)
}

/// RNEA with an external wrench `[f; n]` (world-aligned axes, at the frame
/// origin) acting on `frame`: τ = M q̈ + C q̇ + g − Jᵀ w, into `data.tau`.
pub fn rnea_with_wrench<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    frame: FrameId,
    wrench: &Vector6<f64>,
) -> Result<&'d DVector<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    check_arg(m, "qdd", qdd)?;
    check_frame(m, frame)?;
    if let Some(index) = wrench.iter().position(|x| !x.is_finite()) {
        return Err(DynamicsError::NonFiniteWrench { index });
    }
    let body = m.frame_se3[frame].0;
    if body == NO_PARENT {
        // A wrench on the base does not reach the joints.
        rnea_pass(m, d, q, Some(qd), Some(qdd), true, None, Out::Tau);
        check_result("rnea_with_wrench", d.tau.as_slice())?;
        return Ok(&d.tau);
    }
    // World poses are needed to express the wrench in body coordinates; a
    // kinematics pass first keeps the RNEA pass itself branch-free.
    crate::kinematics::fk_pass(m, d, q);
    let of = frame_world(m, d, frame);
    let ob = d.o_m_i[body];
    let fw = Vector3::new(wrench[0], wrench[1], wrench[2]);
    let nw = Vector3::new(wrench[3], wrench[4], wrench[5]);
    let n_about_body = nw + (of.p - ob.p).cross(&fw);
    let fe = Force {
        n: ob.r.tr_mul(&n_about_body),
        f: ob.r.tr_mul(&fw),
    };
    rnea_pass(m, d, q, Some(qd), Some(qdd), true, Some((body, fe)), Out::Tau);
    check_result("rnea", d.tau.as_slice())?;
    Ok(&d.tau)
}

/// Generalised gravity g(q), into `data.gravity`.
pub fn gravity<'d>(m: &Model, d: &'d mut Data, q: &[f64]) -> Result<&'d DVector<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    rnea_pass(m, d, q, None, None, true, None, Out::Gravity);
    check_result("gravity", d.gravity.as_slice())?;
    Ok(&d.gravity)
}

/// C(q, q̇) q̇ (Coriolis and centrifugal torques), into `data.coriolis_times_qd`.
pub fn coriolis_times_qd<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    rnea_pass(m, d, q, Some(qd), None, false, None, Out::Coriolis);
    check_result("coriolis_times_qd", d.coriolis_times_qd.as_slice())?;
    Ok(&d.coriolis_times_qd)
}
