//! The Coriolis matrix C(q, q̇) consistent with the Christoffel symbols of
//! M(q), so Ṁ − 2C is skew-symmetric.
//!
//! Computed in world coordinates as C = Σ_b J_bᵀ (I_b J̇_b + B_b J_b) with
//! B(v) = ½[(v×*) I − I (v×) + (I v)×̄] (Echeandia & Wensing 2021, eq. 19),
//! where `f ×̄ v = v ×* f`. B + Bᵀ = İ gives Ṁ = C + Cᵀ, and the bilinear
//! form C(x) y is symmetric in (x, y), so C is the Christoffel one. Sums over
//! subtrees are accumulated like composite inertias in CRBA.

use nalgebra::{DMatrix, Matrix6, Vector6};

use crate::data::{check_arg, check_data, check_result, Data};
use crate::error::DynamicsError;
use crate::kinematics::fk_pass;
use crate::model::{Model, NO_PARENT};
use crate::spatial::{skew, Se3};

fn motion_cross_matrix(v: &Vector6<f64>) -> Matrix6<f64> {
    let w = skew(&v.fixed_rows::<3>(0).into_owned());
    let l = skew(&v.fixed_rows::<3>(3).into_owned());
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    x.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&l);
    x
}

/// `f ×̄`: the matrix with `(f ×̄) v = v ×* f`.
fn force_bar_matrix(f: &Vector6<f64>) -> Matrix6<f64> {
    let n = skew(&f.fixed_rows::<3>(0).into_owned());
    let ff = skew(&f.fixed_rows::<3>(3).into_owned());
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-n));
    x.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-ff));
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-ff));
    x
}

fn world_inertia(o: &Se3, b: &crate::spatial::BodyInertia) -> Matrix6<f64> {
    b.transform_to_parent(o).to_matrix6()
}

/// Coriolis matrix from Christoffel symbols (Ṁ − 2C skew-symmetric), into `data.coriolis`.
pub fn coriolis_matrix<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    fk_pass(m, d, q);
    let n = m.jm.len();
    // Forward: world motion subspaces, velocities, İ-related terms.
    for (i, jm) in m.jm.iter().enumerate() {
        let o = &d.o_m_i[i];
        let z = jm.axis.rotated(&o.r) * jm.sign;
        let s = if jm.prismatic {
            Vector6::new(0.0, 0.0, 0.0, z.x, z.y, z.z)
        } else {
            let l = o.p.cross(&z);
            Vector6::new(z.x, z.y, z.z, l.x, l.y, l.z)
        };
        let vp = if jm.parent == NO_PARENT {
            Vector6::zeros()
        } else {
            d.v_world[jm.parent]
        };
        let v = vp + s * qd[i];
        d.v_world[i] = v;
        let vx = motion_cross_matrix(&v);
        d.s_world[i] = s;
        d.sdot_world[i] = vx * s;
        let iw = world_inertia(o, &jm.inertia);
        let vxf = -vx.transpose();
        d.b_world[i] = 0.5 * (vxf * iw - iw * vx + force_bar_matrix(&(iw * v)));
        d.i_world[i] = iw;
    }
    // Backward: composite sums over subtrees (world frame: plain sums).
    for i in (0..n).rev() {
        let p = m.jm[i].parent;
        if p != NO_PARENT {
            let (iw, bw) = (d.i_world[i], d.b_world[i]);
            d.i_world[p] += iw;
            d.b_world[p] += bw;
        }
    }
    d.coriolis.fill(0.0);
    for s in 0..n {
        // Rows r ancestor-or-self of s: C[r, s] = S_rᵀ (Ic_s Ṡ_s + Bc_s S_s).
        let f = d.i_world[s] * d.sdot_world[s] + d.b_world[s] * d.s_world[s];
        let mut r = s;
        while r != NO_PARENT {
            d.coriolis[(r, s)] = d.s_world[r].dot(&f);
            r = m.jm[r].parent;
        }
        // Columns t strict ancestors of s: C[s, t] = (Ic_s S_s)ᵀ Ṡ_t + (Bc_sᵀ S_s)ᵀ S_t.
        let g1 = d.i_world[s] * d.s_world[s];
        let g2 = d.b_world[s].transpose() * d.s_world[s];
        let mut t = m.jm[s].parent;
        while t != NO_PARENT {
            d.coriolis[(s, t)] = g1.dot(&d.sdot_world[t]) + g2.dot(&d.s_world[t]);
            t = m.jm[t].parent;
        }
    }
    check_result("coriolis_matrix", d.coriolis.as_slice())?;
    Ok(&d.coriolis)
}
