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
    // Per-body arrays as slices of exactly n (one length check each, here).
    let (jms, q, armature) = (&m.jm[..n], &q[..n], &m.armature[..n]);
    let x = &mut d.x[..n];
    let xg = &mut d.xg[..n];
    let ics = &mut d.ic[..n];
    let fc = &mut d.fc[..n];
    for i in 0..n {
        x[i] = jms[i].xform(q[i], &mut xg[i]);
        ics[i] = jms[i].inertia;
    }
    let mm = d.mass_matrix.as_mut_slice();
    // Entries between joints on different branches are zero (precomputed
    // list: for the Panda only the two finger joints).
    for &(i, j) in &m.branch_pairs {
        mm[i + j * n] = 0.0;
        mm[j + i * n] = 0.0;
    }
    // Pinocchio's column form: `fc[k]` holds `I_c(k) S_k` for every joint k
    // already processed, moved up to the frame of the joint at hand. At
    // joint i, row i of M is `S_iᵀ fc[k]` over i's descendants k, then i's
    // transform moves those columns (and its own) to the parent. The
    // transforms are those of the ancestor-walk form, in the same order
    // (so M is bit-identical), but the joint kind is dispatched once per
    // joint instead of once per (joint, ancestor) pair, and the columns
    // are contiguous.
    for i in (0..n).rev() {
        let jm = &jms[i];
        // ic[i] is complete: every child (index > i) has been folded in.
        let ic = ics[i];
        let desc = &m.descendants[i];
        let to_parent = with_joint!(jm, &x[i], &xg[i], |j| {
            let f = j.inertia_times_s(&ic);
            mm[i + i * n] = j.s_dot(&f) + armature[i];
            for &k in desc {
                let mik = j.s_dot(&fc[k]);
                mm[i + k * n] = mik;
                mm[k + i * n] = mik;
            }
            if jm.parent == NO_PARENT {
                None
            } else {
                fc[i] = j.act_force(&f);
                for &k in desc {
                    fc[k] = j.act_force(&fc[k]);
                }
                Some(j.inertia_to_parent(&ic))
            }
        });
        if let Some(to_parent) = to_parent {
            ics[jm.parent].add_assign(&to_parent);
        }
    }
}
