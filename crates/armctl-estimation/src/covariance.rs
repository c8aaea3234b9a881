//! The covariance form: P(k) itself, propagated by the rank-one form of
//! Koivo–Guo (12), P(k) = s·P(k−1) − c·g gᵀ with g = P(k−1)φ computed once.
//!
//! P is kept bit-exactly symmetric without mirroring: gᵢgⱼ = gⱼgᵢ in IEEE
//! arithmetic, so s·Pᵢⱼ − c·(gᵢgⱼ) is the same number in both triangles. No
//! Joseph form: it costs O(p³) and still does not guarantee definiteness;
//! for ill-conditioned problems use [`UdFactors`](crate::UdFactors).
//!
//! Two buffers: the pre-check writes the candidate P(k) into the spare one
//! and checks its diagonal there, and the commit only swaps, so each entry is
//! computed once and a refused sample leaves P(k−1) as it was.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

use crate::estimator::form::FormOps;
use crate::estimator::{CovarianceForm, OutputShape, Rls};
use crate::linalg::{nan_unless_finite, Plan};

/// P(k) stored as a full, exactly symmetric matrix. Cost per update:
/// p² multiply–adds for g = Pφ and p² for the rank-one update.
#[derive(Debug, Clone)]
pub struct Covariance<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// P(k) is `bufs[cur]`; the other buffer receives the candidate P(k+1).
    bufs: [OMatrix<f64, D, D>; 2],
    cur: usize,
    p0: OMatrix<f64, D, D>,
    /// Scratch: g = P(k−1) φ.
    g: OVector<f64, D>,
    /// tr P(k), the sum of its diagonal in index order, formed when the
    /// candidate was checked (so never recomputed).
    trace: f64,
    trace0: f64,
    pending_trace: f64,
}

impl<D: Dim> Covariance<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    #[inline]
    fn p(&self) -> &OMatrix<f64, D, D> {
        &self.bufs[self.cur & 1]
    }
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
            bufs: [p0.clone(), p0.clone()],
            cur: 0,
            p0,
            g: OVector::zeros_generic(dim, U1),
            trace: trace0,
            trace0,
            pending_trace: trace0,
        }
    }

    #[inline]
    fn gain(&mut self, phi: &[f64]) -> (f64, f64) {
        let p = self.bufs[self.cur & 1].as_slice();
        let r = sym_matvec(self.g.as_mut_slice(), p, phi);
        (r, self.trace)
    }

    #[inline]
    fn gg(&self) -> f64 {
        self.g.as_slice().iter().fold(0.0, |s, &gi| s + gi * gi)
    }

    #[inline]
    fn g(&self) -> &[f64] {
        self.g.as_slice()
    }

    #[inline]
    fn precheck(&mut self, pl: &Plan, step_bound: f64) -> bool {
        let [a, b] = &mut self.bufs;
        let (old, new) = if self.cur & 1 == 0 { (&*a, b) } else { (&*b, a) };
        let g = self.g.as_slice();
        rank_one(new.as_mut_slice(), old.as_slice(), g, pl.scale, pl.coef);
        // Every new diagonal entry positive (false for NaN) and their sum
        // finite ⇔ every entry positive and finite and the trace finite;
        // one comparison covers every θ̂ increment bound·gᵢ (summed in two
        // independent lanes, so it vectorises).
        let n = g.len();
        let new = new.as_slice();
        let mut new_trace = 0.0;
        let mut positive = true;
        for i in 0..n {
            let dii = new[i * (n + 1)];
            positive &= dii > 0.0;
            new_trace += dii;
        }
        let mut steps = [0.0; 2];
        let pairs = g.chunks_exact(2);
        let odd = pairs.remainder();
        for pair in pairs {
            steps[0] += nan_unless_finite(step_bound * pair[0]);
            steps[1] += nan_unless_finite(step_bound * pair[1]);
        }
        for &gi in odd {
            steps[0] += nan_unless_finite(step_bound * gi);
        }
        self.pending_trace = new_trace;
        positive & (nan_unless_finite(new_trace) + steps[0] + steps[1] == 0.0)
    }

    #[inline]
    fn commit(&mut self, _pl: &Plan) -> bool {
        self.cur ^= 1;
        self.trace = self.pending_trace;
        false
    }

    #[inline]
    fn trace(&self) -> f64 {
        self.trace
    }

    fn entry(&self, i: usize, j: usize) -> f64 {
        self.p()[(i, j)]
    }

    fn restore(&mut self) {
        let cur = self.cur & 1;
        self.bufs[cur].copy_from(&self.p0);
        self.trace = self.trace0;
    }
}

/// g = P φ for a symmetric column-major P (n × n, n = `g.len()` ≥ 1);
/// returns r = φᵀg. Column by column, g = Σⱼ P[:, j] φⱼ: lane i accumulates
/// Pᵢ₀φ₀ + Pᵢ₁φ₁ + … in the same order as the dot product of row i (P is
/// bit-exactly symmetric), and the lanes are independent, so it vectorises
/// without reassociating anything. Slices in, so the compiler knows `g`
/// does not alias `p`. Sums start from their first term, not from +0 (see
/// [`dot`](crate::linalg::dot)): two additions fewer on the chain
/// P(k−1) → g → r → 1/(μ + r) → P(k) that bounds the update's latency.
#[inline]
fn sym_matvec(g: &mut [f64], p: &[f64], phi: &[f64]) -> f64 {
    let n = g.len();
    let (first, rest) = p.split_at(n);
    let f0 = phi[0];
    for (gi, &pi0) in g.iter_mut().zip(first) {
        *gi = pi0 * f0;
    }
    for (col, &fj) in rest.chunks_exact(n).zip(&phi[1..]) {
        for (gi, &pij) in g.iter_mut().zip(col) {
            *gi += pij * fj;
        }
    }
    let r0 = phi[0] * g[0];
    g[1..].iter().zip(&phi[1..]).fold(r0, |r, (&gi, &fi)| r + fi * gi)
}

/// dst = scale · src − coef · g gᵀ (Koivo–Guo (12) in rank-one form), column
/// by column.
#[inline]
fn rank_one(dst: &mut [f64], src: &[f64], g: &[f64], scale: f64, coef: f64) {
    let n = g.len();
    for ((d, s), &gj) in dst.chunks_exact_mut(n).zip(src.chunks_exact(n)).zip(g) {
        for ((dij, &sij), &gi) in d.iter_mut().zip(s).zip(g) {
            *dij = scale * sij - coef * (gi * gj);
        }
    }
}

impl<D: Dim, O: OutputShape> Rls<D, Covariance<D>, O>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, O::Dim> + Allocator<O::Dim>,
{
    /// The current covariance P(k) (exactly symmetric).
    pub fn covariance(&self) -> &OMatrix<f64, D, D> {
        self.form.p()
    }

    /// The initial covariance P(0), the target of covariance resets.
    pub fn initial_covariance(&self) -> &OMatrix<f64, D, D> {
        &self.form.p0
    }
}
