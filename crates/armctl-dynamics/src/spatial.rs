//! Spatial algebra on fixed-size 3-vectors (Featherstone 2008, ch. 2).
//!
//! Motions are `[ω; v]`, forces `[n; f]`, both stored as two `Vector3` so
//! no 6×6 matrix is ever formed on the hot paths. Rigid transforms are a
//! rotation matrix plus a translation (`Se3`), and rigid-body inertias are
//! the 10-parameter form `(m, h = m c, I_O)` about the frame origin.

use nalgebra::{Isometry3, Matrix3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};

/// Skew-symmetric cross-product matrix: `skew(a) b = a × b`.
#[inline(always)]
pub(crate) fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// `a · b` for 3×3 matrices, written out on the column arrays: nalgebra's
/// generic product goes through iterator adaptors that the optimiser does
/// not fully flatten (≈ 2× the instructions of the 27 multiply-adds).
#[inline(always)]
pub(crate) fn mat3_mul(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let b = &b.data.0;
    Matrix3::from_array_storage(nalgebra::ArrayStorage([
        mat3_col(a, &b[0]),
        mat3_col(a, &b[1]),
        mat3_col(a, &b[2]),
    ]))
}

/// `a · v` for a 3×3 matrix and a 3-vector given as an array.
#[inline(always)]
pub(crate) fn mat3_col(a: &Matrix3<f64>, v: &[f64; 3]) -> [f64; 3] {
    let a = &a.data.0;
    [
        a[0][0] * v[0] + a[1][0] * v[1] + a[2][0] * v[2],
        a[0][1] * v[0] + a[1][1] * v[1] + a[2][1] * v[2],
        a[0][2] * v[0] + a[1][2] * v[1] + a[2][2] * v[2],
    ]
}

/// `a · v` for a 3×3 matrix and a `Vector3`.
#[inline(always)]
pub(crate) fn mat3_vec(a: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let [x, y, z] = mat3_col(a, &v.data.0[0]);
    Vector3::new(x, y, z)
}

/// A spatial motion vector (velocity or acceleration): angular `w`, linear `v`
/// (the linear part is the velocity of the point at the frame origin).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Motion {
    pub w: Vector3<f64>,
    pub v: Vector3<f64>,
}

/// A spatial force vector: moment `n` about the frame origin, force `f`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Force {
    pub n: Vector3<f64>,
    pub f: Vector3<f64>,
}

impl Motion {
    pub const ZERO: Motion = Motion {
        w: Vector3::new(0.0, 0.0, 0.0),
        v: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Motion cross product `self × m` (Featherstone's `crm`).
    #[inline(always)]
    #[allow(dead_code)] // used by tests and kept for symmetry
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v) + self.v.cross(&m.w),
        }
    }

    /// Force cross product `self ×* f` (Featherstone's `crf`).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
            f: self.w.cross(&f.f),
        }
    }

    /// Power-like pairing `mᵀ f`.
    #[inline(always)]
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }

    #[inline(always)]
    pub fn add(&self, o: &Motion) -> Motion {
        Motion {
            w: self.w + o.w,
            v: self.v + o.v,
        }
    }

    #[cfg(test)]
    pub fn to_vector6(self) -> Vector6<f64> {
        Vector6::new(self.w.x, self.w.y, self.w.z, self.v.x, self.v.y, self.v.z)
    }

    #[allow(dead_code)] // used by tests and kept for symmetry
    pub fn from_vector6(x: &Vector6<f64>) -> Motion {
        Motion {
            w: Vector3::new(x[0], x[1], x[2]),
            v: Vector3::new(x[3], x[4], x[5]),
        }
    }
}

impl Force {
    pub const ZERO: Force = Force {
        n: Vector3::new(0.0, 0.0, 0.0),
        f: Vector3::new(0.0, 0.0, 0.0),
    };

    #[inline(always)]
    pub fn add_assign(&mut self, o: &Force) {
        self.n += o.n;
        self.f += o.f;
    }

    #[inline(always)]
    pub fn sub_assign(&mut self, o: &Force) {
        self.n -= o.n;
        self.f -= o.f;
    }

    #[cfg(test)]
    pub fn to_vector6(self) -> Vector6<f64> {
        Vector6::new(self.n.x, self.n.y, self.n.z, self.f.x, self.f.y, self.f.z)
    }
}

/// Rigid transform `aMb`: pose of frame b in frame a (rotation `r` maps b's
/// axes to a's, `p` is b's origin in a).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Se3 {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Se3::IDENTITY
    }
}

impl Se3 {
    pub const IDENTITY: Se3 = Se3 {
        r: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        p: Vector3::new(0.0, 0.0, 0.0),
    };

    pub fn from_isometry(iso: &Isometry3<f64>) -> Se3 {
        Se3 {
            r: *iso.rotation.to_rotation_matrix().matrix(),
            p: iso.translation.vector,
        }
    }

    pub fn to_isometry(self) -> Isometry3<f64> {
        let rot = nalgebra::Rotation3::from_matrix_unchecked(self.r);
        Isometry3::from_parts(
            Translation3::from(self.p),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }

    /// `self * o` (pose of o's frame in self's parent).
    #[inline(always)]
    pub fn compose(&self, o: &Se3) -> Se3 {
        Se3 {
            r: mat3_mul(&self.r, &o.r),
            p: self.p + mat3_vec(&self.r, &o.p),
        }
    }

    /// Point of frame b expressed in frame a.
    #[inline(always)]
    pub fn transform_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.p + mat3_vec(&self.r, x)
    }

    /// Motion in frame a → same motion in frame b (Featherstone's `X` from a to b).
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.r.tr_mul(&m.w),
            v: self.r.tr_mul(&(m.v + m.w.cross(&self.p))),
        }
    }

    /// Motion in frame b → frame a.
    #[inline(always)]
    #[allow(dead_code)] // used by tests and kept for symmetry
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.r * m.w;
        Motion {
            w,
            v: self.r * m.v + self.p.cross(&w),
        }
    }

    /// Force in frame b → same force in frame a (`Xᵀ` of the motion map a → b).
    #[cfg(test)]
    pub fn act_force(&self, f: &Force) -> Force {
        let ff = self.r * f.f;
        Force {
            n: self.r * f.n + self.p.cross(&ff),
            f: ff,
        }
    }

    /// Force in frame a → frame b.
    #[inline(always)]
    #[allow(dead_code)] // used by tests and kept for symmetry
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force {
            n: self.r.tr_mul(&(f.n - self.p.cross(&f.f))),
            f: self.r.tr_mul(&f.f),
        }
    }

    /// 6×6 motion transform matrix from frame a to frame b (reference form
    /// for the tests of the 3×3-block algebra).
    #[cfg(test)]
    pub fn motion_matrix_inv(&self) -> Matrix6<f64> {
        // v_b = Rᵀ v_a  + Rᵀ (ω_a × p) = Rᵀ v_a − Rᵀ p̂ ω_a
        let rt = self.r.transpose();
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-rt * skew(&self.p)));
        x
    }
}

/// A symmetric 3×3 matrix stored as its six distinct entries
/// `[xx, yy, zz, xy, xz, yz]` (rotational inertias and the symmetric blocks
/// of articulated inertias).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sym3(pub [f64; 6]);

/// Position of entry (a, b) in [`Sym3`]'s array.
#[inline(always)]
pub(crate) const fn sym_ix(a: usize, b: usize) -> usize {
    if a == b {
        a
    } else {
        a + b + 2
    }
}

impl Sym3 {
    pub const ZERO: Sym3 = Sym3([0.0; 6]);

    /// Entry (a, b).
    #[inline(always)]
    pub fn at(&self, a: usize, b: usize) -> f64 {
        self.0[sym_ix(a, b)]
    }

    /// The upper triangle of `m` (which must be symmetric up to rounding).
    pub fn from_matrix(m: &Matrix3<f64>) -> Sym3 {
        Sym3([m[(0, 0)], m[(1, 1)], m[(2, 2)], m[(0, 1)], m[(0, 2)], m[(1, 2)]])
    }

    pub fn to_matrix(self) -> Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.0;
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    /// `A v`.
    #[inline(always)]
    pub fn mul_vec(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.0;
        Vector3::new(
            xx * v.x + xy * v.y + xz * v.z,
            xy * v.x + yy * v.y + yz * v.z,
            xz * v.x + yz * v.y + zz * v.z,
        )
    }

    #[inline(always)]
    pub fn add(&self, o: &Sym3) -> Sym3 {
        Sym3(std::array::from_fn(|k| self.0[k] + o.0[k]))
    }

    #[inline(always)]
    pub fn scaled(&self, f: f64) -> Sym3 {
        Sym3(self.0.map(|x| x * f))
    }

    pub fn trace(&self) -> f64 {
        self.0[0] + self.0[1] + self.0[2]
    }

    /// `R A Rᵀ` for a general rotation `r`.
    #[inline(always)]
    pub fn rotated(&self, r: &Matrix3<f64>) -> Sym3 {
        let a = mat3_mul(r, &self.to_matrix());
        let e = |i: usize, j: usize| a[(i, 0)] * r[(j, 0)] + a[(i, 1)] * r[(j, 1)] + a[(i, 2)] * r[(j, 2)];
        Sym3([e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2)])
    }
}

/// Rigid-body inertia about a frame origin: mass `m`, first moment
/// `h = m c`, rotational inertia `i` about the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BodyInertia {
    pub m: f64,
    pub h: Vector3<f64>,
    pub i: Sym3,
}

impl Default for BodyInertia {
    fn default() -> Self {
        BodyInertia::ZERO
    }
}

impl BodyInertia {
    pub const ZERO: BodyInertia = BodyInertia {
        m: 0.0,
        h: Vector3::new(0.0, 0.0, 0.0),
        i: Sym3::ZERO,
    };

    /// From mass, centre of mass and inertia about the centre of mass
    /// (parallel-axis theorem).
    pub fn from_com(m: f64, c: &Vector3<f64>, i_com: &Matrix3<f64>) -> BodyInertia {
        let i = i_com + m * (Matrix3::identity() * c.dot(c) - c * c.transpose());
        BodyInertia {
            m,
            h: m * c,
            i: Sym3::from_matrix(&i),
        }
    }

    /// `I v` (spatial inertia times motion).
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            n: self.i.mul_vec(&v.w) + self.h.cross(&v.v),
            f: self.m * v.v - self.h.cross(&v.w),
        }
    }

    #[inline(always)]
    pub fn add_assign(&mut self, o: &BodyInertia) {
        self.m += o.m;
        self.h += o.h;
        self.i = self.i.add(&o.i);
    }

    /// The same body with its origin moved: `self` is expressed in a frame
    /// whose origin sits at `p` in the target frame (same axes).
    #[inline(always)]
    pub fn translated(&self, p: &Vector3<f64>) -> BodyInertia {
        let h2 = self.h + self.m * p;
        let d = p.dot(&(self.h + h2));
        BodyInertia {
            m: self.m,
            h: h2,
            i: shift_sym(&self.i, d, p, &self.h, &h2),
        }
    }

    /// The same inertia expressed in frame a, given `x = aMb` and `self` in b.
    #[inline(always)]
    pub fn transform_to_parent(&self, x: &Se3) -> BodyInertia {
        BodyInertia {
            m: self.m,
            h: mat3_vec(&x.r, &self.h),
            i: self.i.rotated(&x.r),
        }
        .translated(&x.p)
    }

    /// Kinetic energy ½ vᵀ I v.
    #[inline(always)]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }

    /// Full 6×6 matrix `[[I, ĥ], [ĥᵀ, m 1]]`.
    pub fn to_matrix6(self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let hh = skew(&self.h);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.i.to_matrix());
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&hh);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&hh.transpose());
        x.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.m));
        x
    }
}

/// Parallel-axis shift of a rotational inertia about a body-frame origin to
/// the origin of a frame in which that origin sits at `p` (same axes), with
/// `h` the old and `h2 = h + m p` the new first moment and `d = p·(h + h2)`:
/// `I' = I + (2 p·h + m p·p) 1 − (h pᵀ + p hᵀ) − m p pᵀ = I + d 1 − (p h2ᵀ + h pᵀ)`
/// (the last bracket is symmetric: it equals `p hᵀ + h pᵀ + m p pᵀ`).
#[inline(always)]
pub(crate) fn shift_sym(i: &Sym3, d: f64, p: &Vector3<f64>, h: &Vector3<f64>, h2: &Vector3<f64>) -> Sym3 {
    let [xx, yy, zz, xy, xz, yz] = i.0;
    Sym3([
        xx + d - (p.x * h2.x + h.x * p.x),
        yy + d - (p.y * h2.y + h.y * p.y),
        zz + d - (p.z * h2.z + h.z * p.z),
        xy - (p.x * h2.y + h.x * p.y),
        xz - (p.x * h2.z + h.x * p.z),
        yz - (p.y * h2.z + h.y * p.z),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_transform_matches_6x6() {
        let x = Se3 {
            r: *nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).matrix(),
            p: Vector3::new(0.1, -0.4, 0.25),
        };
        let ib = BodyInertia::from_com(
            2.5,
            &Vector3::new(0.05, 0.02, -0.1),
            &Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.2, 0.03, 0.02, 0.03, 0.25),
        );
        let xm = x.motion_matrix_inv();
        let expected = xm.transpose() * ib.to_matrix6() * xm;
        let got = ib.transform_to_parent(&x).to_matrix6();
        assert!((expected - got).abs().max() < 1e-12);
        let v = Motion {
            w: Vector3::new(0.3, -0.2, 0.9),
            v: Vector3::new(1.0, 0.5, -0.3),
        };
        let a = x.act_inv_motion(&v).to_vector6();
        assert!((a - xm * v.to_vector6()).abs().max() < 1e-12);
        let f = Force {
            n: Vector3::new(0.1, 0.2, 0.3),
            f: Vector3::new(-1.0, 2.0, 0.5),
        };
        let fp = x.act_force(&f).to_vector6();
        assert!((fp - xm.transpose() * f.to_vector6()).abs().max() < 1e-12);
        let back = x.act_inv_force(&x.act_force(&f));
        assert!((back.to_vector6() - f.to_vector6()).abs().max() < 1e-12);
        let mb = x.act_motion(&x.act_inv_motion(&v));
        assert!((mb.to_vector6() - v.to_vector6()).abs().max() < 1e-12);
    }
}
