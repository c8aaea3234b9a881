//! The covariance form: P(k) itself, propagated by the rank-one form of
//! Koivo–Guo (12), P(k) = s·P(k−1) − c·g gᵀ with g = P(k−1)φ computed once.
//!
//! P is kept bit-exactly symmetric without mirroring: gᵢgⱼ = gⱼgᵢ in IEEE
//! arithmetic, so s·Pᵢⱼ − c·(gᵢgⱼ) is the same number in both triangles. No
//! Joseph form: it costs O(p³) and still does not guarantee definiteness;
//! for ill-conditioned problems use [`UdFactors`](crate::UdFactors).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

use crate::estimator::form::FormOps;
use crate::estimator::{CovarianceForm, OutputShape, Rls};
use crate::linalg::{dot, Plan};

/// P(k) stored as a full, exactly symmetric matrix. Cost per update:
/// p² multiply–adds for g = Pφ and p² for the rank-one update.
#[derive(Debug, Clone)]
pub struct Covariance<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    p: OMatrix<f64, D, D>,
    p0: OMatrix<f64, D, D>,
    /// Scratch: g = P(k−1) φ.
    g: OVector<f64, D>,
    /// tr P(k): the sum of the new diagonal the pre-check formed, which is
    /// bit-for-bit the trace of the committed P (same terms, same order).
    trace: f64,
    trace0: f64,
    pending_trace: f64,
}

impl<D: Dim> CovarianceForm<D> for Covariance<D> where DefaultAllocator: Allocator<D> + Allocator<D, D> {}

impl<D: Dim> FormOps<D> for Covariance<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn from_initial(p0: OMatrix<f64, D, D>, _u: OMatrix<f64, D, D>, d: OVector<f64, D>) -> Self {
        let trace0 = p0.trace();
        let (dim, _) = d.shape_generic();
        Self {
            p: p0.clone(),
            p0,
            g: OVector::zeros_generic(dim, U1),
            trace: trace0,
            trace0,
            pending_trace: trace0,
        }
    }

    #[inline]
    fn gain(&mut self, phi: &[f64]) -> (f64, f64, f64) {
        // P is symmetric and column-major, so row i is the contiguous column i.
        let n = phi.len();
        let (mut r, mut gg) = (0.0, 0.0);
        for ((gi, col), &fi) in self
            .g
            .as_mut_slice()
            .iter_mut()
            .zip(self.p.as_slice().chunks_exact(n))
            .zip(phi)
        {
            let s = dot(col, phi);
            *gi = s;
            r += fi * s;
            gg += s * s;
        }
        (r, gg, self.trace)
    }

    #[inline]
    fn g(&self) -> &[f64] {
        self.g.as_slice()
    }

    #[inline]
    fn precheck(&mut self, pl: &Plan, step_bound: f64) -> bool {
        let n = self.g.len();
        let mut new_trace = 0.0;
        let mut ok = true;
        for (i, (&gi, col)) in self.g.iter().zip(self.p.as_slice().chunks_exact(n)).enumerate() {
            let dii = pl.scale * col[i] - pl.coef * (gi * gi);
            ok &= dii > 0.0 && dii.is_finite() && (step_bound * gi).is_finite();
            new_trace += dii;
        }
        self.pending_trace = new_trace;
        ok && new_trace.is_finite()
    }

    #[inline]
    fn commit(&mut self, pl: &Plan) -> bool {
        let n = self.g.len();
        let g = self.g.as_slice();
        for (col, &gj) in self.p.as_mut_slice().chunks_exact_mut(n).zip(g) {
            for (pij, &gi) in col.iter_mut().zip(g) {
                *pij = pl.scale * *pij - pl.coef * (gi * gj);
            }
        }
        self.trace = self.pending_trace;
        false
    }

    #[inline]
    fn trace(&self) -> f64 {
        self.trace
    }

    fn entry(&self, i: usize, j: usize) -> f64 {
        self.p[(i, j)]
    }

    fn restore(&mut self) {
        self.p.copy_from(&self.p0);
        self.trace = self.trace0;
    }
}

impl<D: Dim, O: OutputShape> Rls<D, Covariance<D>, O>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, O::Dim> + Allocator<O::Dim>,
{
    /// The current covariance P(k) (exactly symmetric).
    pub fn covariance(&self) -> &OMatrix<f64, D, D> {
        &self.form.p
    }

    /// The initial covariance P(0), the target of covariance resets.
    pub fn initial_covariance(&self) -> &OMatrix<f64, D, D> {
        &self.form.p0
    }
}
