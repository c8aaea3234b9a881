//! Articulated-body algorithm for forward dynamics q̈ = M⁻¹(τ − C q̇ − g)
//! (Featherstone 2008, Table 7.1), O(n), in body coordinates.

use nalgebra::{DVector, Matrix6, Vector6};

use crate::data::{check_arg, check_data, check_result, Data};
use crate::error::DynamicsError;
use crate::model::{JointModel, Model, NO_PARENT};
use crate::spatial::{skew, Motion, Se3};

#[inline(always)]
fn s6(jm: &JointModel) -> Vector6<f64> {
    let a = jm.axis.vector();
    if jm.prismatic {
        Vector6::new(0.0, 0.0, 0.0, a.x, a.y, a.z)
    } else {
        Vector6::new(a.x, a.y, a.z, 0.0, 0.0, 0.0)
    }
}

/// `Xᵀ A X` for the motion transform X from parent to child (A symmetric,
/// in child coordinates; result in parent coordinates), by 3×3 blocks:
/// Xᵀ = T·diag(R, R) with T = [[1, p̂], [0, 1]], so with M = diag(R) A diag(R)ᵀ
/// the result is [[M11 + p̂M21 − M12p̂ − p̂M22p̂, M12 + p̂M22], [·ᵀ, M22]].
#[inline(always)]
fn congruence(x: &Se3, a: &Matrix6<f64>) -> Matrix6<f64> {
    let r = &x.r;
    let a11 = a.fixed_view::<3, 3>(0, 0);
    let a12 = a.fixed_view::<3, 3>(0, 3);
    let a22 = a.fixed_view::<3, 3>(3, 3);
    let m11 = r * a11 * r.transpose();
    let m12 = r * a12 * r.transpose();
    let m22 = r * a22 * r.transpose();
    let ph = skew(&x.p);
    let ph_m22 = ph * m22;
    let n12 = m12 + ph_m22;
    let n11 = m11 + ph * m12.transpose() - m12 * ph - ph_m22 * ph;
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&n11);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&n12);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&n12.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&m22);
    out
}

/// Forward dynamics q̈ = M⁻¹(τ − C q̇ − g) (ABA), into `data.qdd`.
///
/// Fails with [`DynamicsError::Singular`] if a joint's articulated inertia
/// about its axis is not positive (e.g. a subtree that is a point mass on the
/// joint axis).
pub fn aba<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    check_arg(m, "tau", tau)?;
    let n = m.jm.len();
    // Pass 1: velocities, bias accelerations, rigid-body inertias and bias forces.
    for (i, jm) in m.jm.iter().enumerate() {
        let x = jm.local_transform(q[i]);
        d.li_m_i[i] = x;
        let vp = if jm.parent == NO_PARENT {
            Motion::ZERO
        } else {
            d.v[jm.parent]
        };
        let v = x.act_inv_motion(&vp).add(&jm.s_times(qd[i]));
        d.v[i] = v;
        d.c[i] = jm.cross_s(&v, qd[i]);
        d.ia[i] = jm.inertia.to_matrix6();
        d.pa[i] = v.cross_force(&jm.inertia.mul_motion(&v)).to_vector6();
    }
    // Pass 2: articulated inertias, leaves to root.
    for i in (0..n).rev() {
        let jm = &m.jm[i];
        let s = s6(jm);
        let u = d.ia[i] * s;
        // D = SᵀIᴬS + armature (the rotor spins with the joint rate only).
        let dd = s.dot(&u) + m.armature[i];
        if dd.is_nan() || dd <= 0.0 || dd.is_infinite() {
            return Err(DynamicsError::Singular {
                joint: m.joints[i].name.clone(),
            });
        }
        let dinv = 1.0 / dd;
        let uu = tau[i] - s.dot(&d.pa[i]);
        d.u[i] = u;
        d.d_inv[i] = dinv;
        d.uu[i] = uu;
        if jm.parent != NO_PARENT {
            let ia = d.ia[i] - u * u.transpose() * dinv;
            let pa = d.pa[i] + ia * d.c[i].to_vector6() + u * (uu * dinv);
            let x = &d.li_m_i[i];
            let ia_p = congruence(x, &ia);
            let pa_p = x
                .act_force(&crate::spatial::Force::from_vector6(&pa))
                .to_vector6();
            let p = jm.parent;
            d.ia[p] += ia_p;
            d.pa[p] += pa_p;
        }
    }
    // Pass 3: accelerations, root to leaves.
    let a0 = Motion {
        w: nalgebra::Vector3::zeros(),
        v: -m.gravity,
    };
    for (i, jm) in m.jm.iter().enumerate() {
        let ap = if jm.parent == NO_PARENT {
            a0
        } else {
            d.a[jm.parent]
        };
        let a = d.li_m_i[i].act_inv_motion(&ap).add(&d.c[i]);
        let qddi = (d.uu[i] - d.u[i].dot(&a.to_vector6())) * d.d_inv[i];
        d.qdd[i] = qddi;
        d.a[i] = a.add(&jm.s_times(qddi));
    }
    check_result("aba", d.qdd.as_slice())?;
    Ok(&d.qdd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_congruence_equals_matrix_product() {
        let x = Se3 {
            r: *nalgebra::Rotation3::from_euler_angles(0.4, -0.3, 1.2).matrix(),
            p: nalgebra::Vector3::new(0.2, -0.5, 0.7),
        };
        let b = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1 - 0.4);
        let a = b * b.transpose() + Matrix6::identity();
        let xm = x.motion_matrix_inv();
        let want = xm.transpose() * a * xm;
        assert!((congruence(&x, &a) - want).abs().max() < 1e-12);
    }
}
