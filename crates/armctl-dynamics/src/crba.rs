//! Composite-rigid-body algorithm for the joint-space inertia matrix M(q)
//! (Featherstone 2008, Table 6.2), in body coordinates with 10-parameter
//! inertias.

use nalgebra::DMatrix;

use crate::data::{check_arg, check_data, Data};
use crate::error::DynamicsError;
use crate::model::{Model, NO_PARENT};
use crate::spatial::BodyInertia;

/// Mass matrix M(q) (CRBA), full symmetric, into `data.mass_matrix`.
pub fn crba<'d>(m: &Model, d: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    crba_pass(m, d, q);
    // No result check: with finite q and a validated model (bounded masses,
    // lengths, inertias) every entry of M is bounded, so it cannot overflow.
    Ok(&d.mass_matrix)
}

pub(crate) fn crba_pass(m: &Model, d: &mut Data, q: &[f64]) {
    // World-frame variant: composite inertias are then plain sums, and each
    // off-diagonal entry is a 6-term dot product S_jᵀ (Ic_i S_i) instead of
    // a force transform per ancestor (fewer flops on serial chains).
    crate::kinematics::fk_pass(m, d, q);
    for (i, jm) in m.jm.iter().enumerate() {
        let o = &d.o_m_i[i];
        d.ic[i] = BodyInertia::from_com_world(jm.mass, &jm.com, &jm.i_com, o);
        d.s_w[i] = jm.s_world(o);
    }
    let n = m.jm.len();
    // Entries between joints on different branches are zero (precomputed
    // list: for the Panda only the two finger joints).
    for &(i, j) in &m.branch_pairs {
        d.mass_matrix[(i, j)] = 0.0;
        d.mass_matrix[(j, i)] = 0.0;
    }
    for i in (0..n).rev() {
        let jm = &m.jm[i];
        // ic[i] is complete: every child (index > i) has been folded in.
        let ic = d.ic[i];
        let f = ic.mul_motion(&d.s_w[i]);
        d.mass_matrix[(i, i)] = d.s_w[i].dot(&f) + m.armature[i];
        let mut j = jm.parent;
        while j != NO_PARENT {
            let mij = d.s_w[j].dot(&f);
            d.mass_matrix[(i, j)] = mij;
            d.mass_matrix[(j, i)] = mij;
            j = m.jm[j].parent;
        }
        if jm.parent != NO_PARENT {
            d.ic[jm.parent].add_assign(&ic);
        }
    }
}
