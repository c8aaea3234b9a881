//! Composite-rigid-body algorithm for the joint-space inertia matrix M(q)
//! (Featherstone 2008, Table 6.2), in body coordinates with 10-parameter
//! inertias.

use nalgebra::DMatrix;

use crate::data::{check_arg, check_data, Data};
use crate::error::DynamicsError;
use crate::model::{Model, NO_PARENT};

/// Mass matrix M(q) (CRBA), full symmetric, into `data.mass_matrix`.
pub fn crba<'d>(m: &Model, d: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    crba_pass(m, d, q);
    Ok(&d.mass_matrix)
}

pub(crate) fn crba_pass(m: &Model, d: &mut Data, q: &[f64]) {
    for (i, jm) in m.jm.iter().enumerate() {
        d.li_m_i[i] = jm.local_transform(q[i]);
        d.ic[i] = jm.inertia;
    }
    let n = m.jm.len();
    for i in (0..n).rev() {
        let jm = &m.jm[i];
        // ic[i] is complete: every child (index > i) has been folded in.
        let ic = d.ic[i];
        let mut f = ic.mul_motion(&jm.s_times(1.0));
        d.mass_matrix[(i, i)] = jm.s_dot(&f);
        let mut j = i;
        while m.jm[j].parent != NO_PARENT {
            f = d.li_m_i[j].act_force(&f);
            j = m.jm[j].parent;
            let mij = m.jm[j].s_dot(&f);
            d.mass_matrix[(i, j)] = mij;
            d.mass_matrix[(j, i)] = mij;
        }
        if jm.parent != NO_PARENT {
            let up = ic.transform_to_parent(&d.li_m_i[i]);
            d.ic[jm.parent].add_assign(&up);
        }
    }
    // Entries between joints on different branches are zero; set them once
    // per call so a tree's M stays exact however `data` was used before.
    if !m.is_chain {
        for i in 0..n {
            for j in 0..i {
                if !is_ancestor(m, j, i) {
                    d.mass_matrix[(i, j)] = 0.0;
                    d.mass_matrix[(j, i)] = 0.0;
                }
            }
        }
    }
}

/// True if joint `a` is an ancestor of joint `b` (or equal).
pub(crate) fn is_ancestor(m: &Model, a: usize, b: usize) -> bool {
    let mut k = b;
    while k != NO_PARENT {
        if k == a {
            return true;
        }
        k = m.jm[k].parent;
    }
    false
}
