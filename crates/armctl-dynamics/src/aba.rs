//! Articulated-body algorithm for forward dynamics q̈ = M⁻¹(τ − C q̇ − g)
//! (Featherstone 2008, Table 7.1), O(n), in body (internal-frame)
//! coordinates, with the articulated inertias kept as three 3×3 blocks and
//! moved to the parent through the canonical joints' cheap rotations.

use nalgebra::{DVector, Matrix3, Vector3};

use crate::data::{check_arg, check_data, check_result, Data};
use crate::error::DynamicsError;
use crate::joint::{with_joint, JointOps};
use crate::model::{Model, NO_PARENT};
use crate::spatial::{skew, sym_ix, BodyInertia, Force, Motion, Sym3};

/// A symmetric 6×6 spatial (articulated) inertia `[[a, b], [bᵀ, c]]`:
/// `a` angular–angular, `b` angular–linear, `c` linear–linear, acting on
/// motions `[ω; v]` to give forces `[n; f]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ArtInertia {
    a: Sym3,
    b: Matrix3<f64>,
    c: Sym3,
}

impl ArtInertia {
    #[inline(always)]
    fn from_body(bi: &BodyInertia) -> ArtInertia {
        ArtInertia {
            a: bi.i,
            b: skew(&bi.h),
            c: Sym3([bi.m, bi.m, bi.m, 0.0, 0.0, 0.0]),
        }
    }

    #[inline(always)]
    fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            n: self.a.mul_vec(&m.w) + self.b * m.v,
            f: self.b.tr_mul(&m.w) + self.c.mul_vec(&m.v),
        }
    }

    /// `self −= u wᵀ` for `w` a multiple of `u` (so the result stays symmetric).
    #[inline(always)]
    fn sub_outer(&mut self, u: &Force, w: &Force) {
        let sym = |s: &mut Sym3, x: &Vector3<f64>, y: &Vector3<f64>| {
            for a in 0..3 {
                for b in a..3 {
                    s.0[sym_ix(a, b)] -= x[a] * y[b];
                }
            }
        };
        sym(&mut self.a, &u.n, &w.n);
        sym(&mut self.c, &u.f, &w.f);
        self.b -= u.n * w.f.transpose();
    }

    #[inline(always)]
    fn add_assign(&mut self, o: &ArtInertia) {
        self.a = self.a.add(&o.a);
        self.b += o.b;
        self.c = self.c.add(&o.c);
    }

    /// `U = Iᴬ S`: for coordinate axes a column, picked at compile time.
    #[inline(always)]
    fn times_s<J: JointOps>(&self, j: &J) -> Force {
        let sg = j.sign();
        let col_sym = |s: &Sym3, k: usize| Vector3::new(s.at(0, k), s.at(1, k), s.at(2, k)) * sg;
        match J::COORDINATE {
            // S = ±e_k angular: column k of [[a], [bᵀ]].
            Some((false, k)) => Force {
                n: col_sym(&self.a, k),
                f: self.b.row(k).transpose() * sg,
            },
            // S = ±e_k linear: column k of [[b], [c]].
            Some((true, k)) => Force {
                n: self.b.column(k).into_owned() * sg,
                f: col_sym(&self.c, k),
            },
            None => self.mul_motion(&j.s_times(1.0)),
        }
    }

    /// `Xᵀ A X`: the child-frame inertia in parent coordinates. Rotation
    /// first (cheap for coordinate-axis joints), then the shift by `p`:
    /// with `T = p̂ c` and `W = p̂ bᵀ`, `b' = b + T`, `a' = a + W + Wᵀ − T p̂`.
    #[inline(always)]
    fn moved_to_parent<J: JointOps>(&self, x: &J) -> ArtInertia {
        let a = x.rot_sym(&self.a);
        let b = x.rot_mat(&self.b);
        let c = x.rot_sym(&self.c);
        let p = x.p();
        let cm = c.to_matrix();
        let t = Matrix3::from_columns(&[
            p.cross(&cm.column(0).into_owned()),
            p.cross(&cm.column(1).into_owned()),
            p.cross(&cm.column(2).into_owned()),
        ]);
        let w = Matrix3::from_columns(&[
            p.cross(&b.row(0).transpose()),
            p.cross(&b.row(1).transpose()),
            p.cross(&b.row(2).transpose()),
        ]);
        // (T p̂)_ij for i ≤ j, with p̂ e_0 = (0, pz, −py), p̂ e_1 = (−pz, 0, px), p̂ e_2 = (py, −px, 0).
        let tp = |i: usize, j: usize| match j {
            0 => t[(i, 1)] * p.z - t[(i, 2)] * p.y,
            1 => t[(i, 2)] * p.x - t[(i, 0)] * p.z,
            _ => t[(i, 0)] * p.y - t[(i, 1)] * p.x,
        };
        let e = |i: usize, j: usize| a.at(i, j) + w[(i, j)] + w[(j, i)] - tp(i, j);
        ArtInertia {
            a: Sym3([e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2)]),
            b: b + t,
            c,
        }
    }
}

/// Forward dynamics q̈ = M⁻¹(τ − C q̇ − g) (ABA), into `data.qdd`.
///
/// With armature `a` (see [`Model::armature`]) the joint-space articulated
/// inertia is `Dᵢ = SᵢᵀIᴬᵢSᵢ + aᵢ`, i.e. q̈ = (M + diag a)⁻¹(τ − C q̇ − g).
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
    // Every per-body array as a slice of exactly n: one length check here
    // instead of one per access in the loops (and no reload of the Vecs'
    // pointers through `d` after each store).
    let (jms, q, qd, tau, armature) = (&m.jm[..n], &q[..n], &qd[..n], &tau[..n], &m.armature[..n]);
    let x = &mut d.x[..n];
    let xg = &mut d.xg[..n];
    let v = &mut d.v[..n];
    let c = &mut d.c[..n];
    let ia = &mut d.ia[..n];
    let pa = &mut d.pa[..n];
    let u = &mut d.u[..n];
    let d_inv = &mut d.d_inv[..n];
    let uu = &mut d.uu[..n];
    let a = &mut d.a[..n];
    let qdd = &mut d.qdd.as_mut_slice()[..n];
    // Pass 1: velocities, bias accelerations, rigid-body inertias and bias forces.
    for i in 0..n {
        let jm = &jms[i];
        let xi = jm.xform(q[i], &mut xg[i]);
        x[i] = xi;
        let vp = if jm.parent == NO_PARENT {
            Motion::ZERO
        } else {
            v[jm.parent]
        };
        let (vi, ci) = with_joint!(jm, &xi, &xg[i], |j| {
            let vi = j.inv_motion(&vp).add(&j.s_times(qd[i]));
            (vi, j.cross_s(&vi, qd[i]))
        });
        v[i] = vi;
        c[i] = ci;
        ia[i] = ArtInertia::from_body(&jm.inertia);
        pa[i] = vi.cross_force(&jm.inertia.mul_motion(&vi));
    }
    // Pass 2: articulated inertias, leaves to root.
    for i in (0..n).rev() {
        let jm = &jms[i];
        let iai = ia[i];
        let pai = pa[i];
        let ci = c[i];
        let armature = armature[i];
        let taui = tau[i];
        let step = with_joint!(jm, &x[i], &xg[i], |j| {
            let u = iai.times_s(&j);
            // D = SᵀIᴬS + armature (the rotor spins with the joint rate only).
            let dd = j.s_dot(&u) + armature;
            if dd.is_nan() || dd <= 0.0 || dd.is_infinite() {
                None
            } else {
                let dinv = 1.0 / dd;
                let uu = taui - j.s_dot(&pai);
                let to_parent = (jm.parent != NO_PARENT).then(|| {
                    let ud = Force {
                        n: u.n * dinv,
                        f: u.f * dinv,
                    };
                    let mut ia = iai;
                    ia.sub_outer(&u, &ud);
                    let mut pa = pai;
                    pa.add_assign(&ia.mul_motion(&ci));
                    pa.add_assign(&Force {
                        n: ud.n * uu,
                        f: ud.f * uu,
                    });
                    (ia.moved_to_parent(&j), j.act_force(&pa))
                });
                Some((u, dinv, uu, to_parent))
            }
        });
        let Some((ui, dinv, uui, to_parent)) = step else {
            return Err(DynamicsError::Singular {
                joint: m.joints[i].name.clone(),
            });
        };
        u[i] = ui;
        d_inv[i] = dinv;
        uu[i] = uui;
        if let Some((ia_p, pa_p)) = to_parent {
            let p = jm.parent;
            ia[p].add_assign(&ia_p);
            pa[p].add_assign(&pa_p);
        }
    }
    // Pass 3: accelerations, root to leaves.
    let a0 = Motion {
        w: Vector3::zeros(),
        v: -m.gravity,
    };
    for i in 0..n {
        let jm = &jms[i];
        let ap = if jm.parent == NO_PARENT { a0 } else { a[jm.parent] };
        let (ci, ui, uui, dinv) = (c[i], u[i], uu[i], d_inv[i]);
        let (qddi, ai) = with_joint!(jm, &x[i], &xg[i], |j| {
            let ai = j.inv_motion(&ap).add(&ci);
            let qddi = (uui - ai.dot(&ui)) * dinv;
            (qddi, ai.add(&j.s_times(qddi)))
        });
        qdd[i] = qddi;
        a[i] = ai;
    }
    check_result("aba", d.qdd.as_slice())?;
    Ok(&d.qdd)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix6;

    fn to6(a: &ArtInertia) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a.a.to_matrix());
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&a.b);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&a.b.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&a.c.to_matrix());
        m
    }

    #[test]
    fn block_congruence_equals_matrix_product() {
        use crate::joint::{AxisRot, Pris, PrisGeneral, Rev, RevGeneral};
        let b = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1 - 0.4);
        let full = b * b.transpose() + Matrix6::identity();
        let ai = ArtInertia {
            a: Sym3::from_matrix(&full.fixed_view::<3, 3>(0, 0).into_owned()),
            b: full.fixed_view::<3, 3>(0, 3).into_owned(),
            c: Sym3::from_matrix(&full.fixed_view::<3, 3>(3, 3).into_owned()),
        };
        let (s, c) = 0.7f64.sin_cos();
        let p = Vector3::new(0.2, -0.5, 0.7);
        fn check<J: JointOps>(j: &J, ai: &ArtInertia, full: &Matrix6<f64>) {
            let xm = j.to_se3().motion_matrix_inv();
            let want = xm.transpose() * full * xm;
            assert!((to6(&ai.moved_to_parent(j)) - want).abs().max() < 1e-12);
            // U = Iᴬ S against the matrix product.
            let s6 = j.s_times(1.0);
            let u = ai.times_s(j);
            let u6 = full * nalgebra::Vector6::new(s6.w.x, s6.w.y, s6.w.z, s6.v.x, s6.v.y, s6.v.z);
            let got = nalgebra::Vector6::new(u.n.x, u.n.y, u.n.z, u.f.x, u.f.y, u.f.z);
            assert!((got - u6).amax() < 1e-12);
        }
        let r = AxisRot { s, c };
        check(
            &Rev::<0> {
                r: AxisRot { s, c },
                sign: -1.0,
                p,
            },
            &ai,
            &full,
        );
        check(
            &Rev::<1> {
                r: AxisRot { s, c },
                sign: 1.0,
                p,
            },
            &ai,
            &full,
        );
        check(&Rev::<2> { r, sign: 1.0, p }, &ai, &full);
        let g = *nalgebra::Rotation3::from_euler_angles(0.4, -0.3, 1.2).matrix();
        let a = Vector3::new(0.3, -0.5, 0.8).normalize();
        check(&RevGeneral { r: g, a, p }, &ai, &full);
        check(&Pris::<1> { sign: -1.0, p }, &ai, &full);
        check(&PrisGeneral { a, p }, &ai, &full);
    }
}
