//! Composite-rigid-body algorithm for the joint-space inertia matrix M(q)
//! (Featherstone 2008, Table 6.2), in body (internal-frame) coordinates
//! with 10-parameter inertias.
//!
//! Why body coordinates: with canonical joints (`joint.rs`) moving a
//! composite inertia or a force to the parent is a two-coordinate rotation
//! and a shift, no pose chain is needed at all, and `Sᵀ F` is one entry of
//! `F` — cheaper than the world-frame variant (one full rotation of every
//! body inertia per call) on 6–9-joint arms.

use nalgebra::DMatrix;

use crate::data::{check_arg, check_data, Data};
use crate::error::DynamicsError;
use crate::joint::{with_joint, JointOps};
use crate::model::{Model, NO_PARENT};

/// Mass matrix M(q) (CRBA), full symmetric, into `data.mass_matrix`.
///
/// Includes the armature on the diagonal (see [`Model::armature`]).
pub fn crba<'d>(m: &Model, d: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    crba_pass(m, d, q);
    // No result check: with finite q and a validated model (bounded masses,
    // lengths, inertias) every entry of M is bounded, so it cannot overflow.
    Ok(&d.mass_matrix)
}

pub(crate) fn crba_pass(m: &Model, d: &mut Data, q: &[f64]) {
    let n = m.jm.len();
    for (i, jm) in m.jm.iter().enumerate() {
        d.x[i] = jm.xform(q[i], &mut d.xg[i]);
        d.ic[i] = jm.inertia;
    }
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
        let (mut f, mii, to_parent) = with_joint!(jm, &d.x[i], &d.xg[i], |j| {
            let f = j.inertia_times_s(&ic);
            (
                f,
                j.s_dot(&f),
                (jm.parent != NO_PARENT).then(|| j.inertia_to_parent(&ic)),
            )
        });
        d.mass_matrix[(i, i)] = mii + m.armature[i];
        // M[i, j] for the ancestors j: F carried down the chain, one `Sⱼᵀ F`
        // per ancestor.
        let mut k = i;
        let mut j = jm.parent;
        while j != NO_PARENT {
            f = with_joint!(&m.jm[k], &d.x[k], &d.xg[k], |x| x.act_force(&f));
            let mij = m.jm[j].s_dot(&f);
            d.mass_matrix[(i, j)] = mij;
            d.mass_matrix[(j, i)] = mij;
            k = j;
            j = m.jm[j].parent;
        }
        if let Some(to_parent) = to_parent {
            d.ic[jm.parent].add_assign(&to_parent);
        }
    }
}
