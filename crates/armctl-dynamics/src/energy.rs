//! Kinetic and potential energy of the moving bodies.

use crate::data::{check_arg, check_data, Data};
use crate::error::DynamicsError;
use crate::joint::{with_joint, JointOps};
use crate::kinematics::fk_pass;
use crate::model::{Model, NO_PARENT};
use crate::spatial::Motion;

/// Kinetic energy ½ q̇ᵀ M(q) q̇ = Σ ½ vᵢᵀ Iᵢ vᵢ + Σ ½ armatureᵢ q̇ᵢ² (J).
pub fn kinetic_energy(m: &Model, d: &mut Data, q: &[f64], qd: &[f64]) -> Result<f64, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    let mut e = 0.0;
    for (i, jm) in m.jm.iter().enumerate() {
        let x = jm.xform(q[i], &mut d.xg[i]);
        let vp = if jm.parent == NO_PARENT {
            Motion::ZERO
        } else {
            d.v[jm.parent]
        };
        let v = with_joint!(jm, &x, &d.xg[i], |j| j.inv_motion(&vp).add(&j.s_times(qd[i])));
        d.x[i] = x;
        d.v[i] = v;
        e += jm.inertia.kinetic_energy(&v) + 0.5 * m.armature[i] * qd[i] * qd[i];
    }
    if !e.is_finite() {
        return Err(DynamicsError::NonFiniteResult {
            kernel: "kinetic_energy",
        });
    }
    Ok(e)
}

/// Potential energy −Σ mᵢ gᵀ cᵢ(q) of the moving bodies (zero with every
/// centre of mass at the world origin) (J).
pub fn potential_energy(m: &Model, d: &mut Data, q: &[f64]) -> Result<f64, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    fk_pass(m, d, q);
    let mut mc = nalgebra::Vector3::zeros();
    for (jm, o) in m.jm.iter().zip(&d.o_m_i) {
        // m c_world = m p + R h
        mc += jm.inertia.m * o.p + o.r * jm.inertia.h;
    }
    let v = -m.gravity.dot(&mc);
    if !v.is_finite() {
        return Err(DynamicsError::NonFiniteResult {
            kernel: "potential_energy",
        });
    }
    Ok(v)
}
