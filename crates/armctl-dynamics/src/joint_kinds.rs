//! The statically specialised joint kinds behind [`JointOps`]: revolute
//! and prismatic, about/along a coordinate axis (`Rev<K>`, `Pris<K>`: the
//! rotation mixes two coordinates, `S` is a column) or a general unit axis
//! (`RevGeneral`, `PrisGeneral`). `with_joint!` (in `joint.rs`) picks one per
//! joint; the kernels are generic over them.

use nalgebra::{Matrix3, Vector3};

use crate::joint::{AxisRot, JointOps};
use crate::spatial::{mat3_mul, mat3_vec, BodyInertia, Force, Motion, Sym3};

/// Revolute joint about coordinate axis `K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rev<const K: usize> {
    pub r: AxisRot<K>,
    pub sign: f64,
    pub p: Vector3<f64>,
}

impl<const K: usize> JointOps for Rev<K> {
    const COORDINATE: Option<(bool, usize)> = Some((false, K));
    #[inline(always)]
    fn rot(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.r.apply(v)
    }
    #[inline(always)]
    fn rot_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.r.apply_t(v)
    }
    #[inline(always)]
    fn rot_sym(&self, a: &Sym3) -> Sym3 {
        self.r.sym(a)
    }
    #[inline(always)]
    fn rot_mat(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        self.r.mat(a)
    }
    #[inline(always)]
    fn right_of(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        self.r.right_of(r)
    }
    #[inline(always)]
    fn p(&self) -> &Vector3<f64> {
        &self.p
    }
    #[inline(always)]
    fn sign(&self) -> f64 {
        self.sign
    }
    #[inline(always)]
    fn s_times(&self, x: f64) -> Motion {
        let mut w = Vector3::zeros();
        w[K] = self.sign * x;
        Motion {
            w,
            v: Vector3::zeros(),
        }
    }
    #[inline(always)]
    fn s_dot(&self, f: &Force) -> f64 {
        self.sign * f.n[K]
    }
    #[inline(always)]
    fn cross_s(&self, v: &Motion, x: f64) -> Motion {
        let y = self.sign * x;
        Motion {
            w: cross_axis::<K>(&v.w, y),
            v: cross_axis::<K>(&v.v, y),
        }
    }
    #[inline(always)]
    fn inertia_times_s(&self, b: &BodyInertia) -> Force {
        // w = sign·e_k: n = I_O w (a column), f = −h × w = w × h.
        let sg = self.sign;
        Force {
            n: Vector3::new(b.i.at(0, K), b.i.at(1, K), b.i.at(2, K)) * sg,
            f: axis_cross::<K>(&b.h, sg),
        }
    }
}

/// Revolute joint about a general unit axis `a` (signed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RevGeneral {
    pub r: Matrix3<f64>,
    pub a: Vector3<f64>,
    pub p: Vector3<f64>,
}

impl JointOps for RevGeneral {
    const COORDINATE: Option<(bool, usize)> = None;
    #[inline(always)]
    fn rot(&self, v: &Vector3<f64>) -> Vector3<f64> {
        mat3_vec(&self.r, v)
    }
    #[inline(always)]
    fn rot_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.r.tr_mul(v)
    }
    #[inline(always)]
    fn rot_sym(&self, a: &Sym3) -> Sym3 {
        a.rotated(&self.r)
    }
    #[inline(always)]
    fn rot_mat(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        mat3_mul(&mat3_mul(&self.r, a), &self.r.transpose())
    }
    #[inline(always)]
    fn right_of(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        mat3_mul(r, &self.r)
    }
    #[inline(always)]
    fn p(&self) -> &Vector3<f64> {
        &self.p
    }
    #[inline(always)]
    fn sign(&self) -> f64 {
        1.0
    }
    #[inline(always)]
    fn s_times(&self, x: f64) -> Motion {
        Motion {
            w: self.a * x,
            v: Vector3::zeros(),
        }
    }
    #[inline(always)]
    fn s_dot(&self, f: &Force) -> f64 {
        self.a.dot(&f.n)
    }
    #[inline(always)]
    fn cross_s(&self, v: &Motion, x: f64) -> Motion {
        let a = self.a * x;
        Motion {
            w: v.w.cross(&a),
            v: v.v.cross(&a),
        }
    }
    #[inline(always)]
    fn inertia_times_s(&self, b: &BodyInertia) -> Force {
        b.mul_motion(&self.s_times(1.0))
    }
}

/// Prismatic joint along coordinate axis `K` (no rotation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pris<const K: usize> {
    pub sign: f64,
    pub p: Vector3<f64>,
}

impl<const K: usize> JointOps for Pris<K> {
    const COORDINATE: Option<(bool, usize)> = Some((true, K));
    #[inline(always)]
    fn rot(&self, v: &Vector3<f64>) -> Vector3<f64> {
        *v
    }
    #[inline(always)]
    fn rot_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        *v
    }
    #[inline(always)]
    fn rot_sym(&self, a: &Sym3) -> Sym3 {
        *a
    }
    #[inline(always)]
    fn rot_mat(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        *a
    }
    #[inline(always)]
    fn right_of(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        *r
    }
    #[inline(always)]
    fn p(&self) -> &Vector3<f64> {
        &self.p
    }
    #[inline(always)]
    fn sign(&self) -> f64 {
        self.sign
    }
    #[inline(always)]
    fn s_times(&self, x: f64) -> Motion {
        let mut v = Vector3::zeros();
        v[K] = self.sign * x;
        Motion {
            w: Vector3::zeros(),
            v,
        }
    }
    #[inline(always)]
    fn s_dot(&self, f: &Force) -> f64 {
        self.sign * f.f[K]
    }
    #[inline(always)]
    fn cross_s(&self, v: &Motion, x: f64) -> Motion {
        Motion {
            w: Vector3::zeros(),
            v: cross_axis::<K>(&v.w, self.sign * x),
        }
    }
    #[inline(always)]
    fn inertia_times_s(&self, b: &BodyInertia) -> Force {
        // v = sign·e_k: n = h × v = −(v × h), f = m v.
        let mut f = Vector3::zeros();
        f[K] = b.m * self.sign;
        Force {
            n: -axis_cross::<K>(&b.h, self.sign),
            f,
        }
    }
}

/// Prismatic joint along a general unit axis `a` (signed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PrisGeneral {
    pub a: Vector3<f64>,
    pub p: Vector3<f64>,
}

impl JointOps for PrisGeneral {
    const COORDINATE: Option<(bool, usize)> = None;
    #[inline(always)]
    fn rot(&self, v: &Vector3<f64>) -> Vector3<f64> {
        *v
    }
    #[inline(always)]
    fn rot_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        *v
    }
    #[inline(always)]
    fn rot_sym(&self, a: &Sym3) -> Sym3 {
        *a
    }
    #[inline(always)]
    fn rot_mat(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        *a
    }
    #[inline(always)]
    fn right_of(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        *r
    }
    #[inline(always)]
    fn p(&self) -> &Vector3<f64> {
        &self.p
    }
    #[inline(always)]
    fn sign(&self) -> f64 {
        1.0
    }
    #[inline(always)]
    fn s_times(&self, x: f64) -> Motion {
        Motion {
            w: Vector3::zeros(),
            v: self.a * x,
        }
    }
    #[inline(always)]
    fn s_dot(&self, f: &Force) -> f64 {
        self.a.dot(&f.f)
    }
    #[inline(always)]
    fn cross_s(&self, v: &Motion, x: f64) -> Motion {
        Motion {
            w: Vector3::zeros(),
            v: v.w.cross(&(self.a * x)),
        }
    }
    #[inline(always)]
    fn inertia_times_s(&self, b: &BodyInertia) -> Force {
        b.mul_motion(&self.s_times(1.0))
    }
}

/// `v × (y e_K)`.
#[inline(always)]
fn cross_axis<const K: usize>(v: &Vector3<f64>, y: f64) -> Vector3<f64> {
    let (k1, k2) = ((K + 1) % 3, (K + 2) % 3);
    let mut o = Vector3::zeros();
    // e_k1 × e_k = −e_k2, e_k2 × e_k = e_k1.
    o[k1] = v[k2] * y;
    o[k2] = -v[k1] * y;
    o
}

/// `(y e_K) × h`.
#[inline(always)]
fn axis_cross<const K: usize>(h: &Vector3<f64>, y: f64) -> Vector3<f64> {
    let (k1, k2) = ((K + 1) % 3, (K + 2) % 3);
    let mut o = Vector3::zeros();
    // e_k × e_k1 = e_k2, e_k × e_k2 = −e_k1.
    o[k2] = h[k1] * y;
    o[k1] = -h[k2] * y;
    o
}
