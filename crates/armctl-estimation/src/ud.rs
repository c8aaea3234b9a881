//! Bierman's UD-factorised RLS: the numerically robust form.
//!
//! P = U D Uᵀ with U unit upper triangular and D diagonal positive is
//! propagated instead of P (Bierman 1977, *Factorization Methods for Discrete
//! Sequential Estimation*; Ljung & Söderström 1983 §6.3 for the forgetting
//! version). P is symmetric and positive semi-definite by construction, even
//! when P(k) is badly conditioned (long, rich excitation with μ → 1). The
//! update is algebraically the same as [`Rls`](crate::Rls), Koivo–Guo
//! (11)–(12) plus the same guards; the two agree to rounding on
//! well-conditioned data (tested to 1e-10).
//!
//! Directional forgetting is a Bierman measurement update followed by an
//! Agee–Turner positive rank-one update, so no step subtracts. Only the
//! covariance kernels live here: the update path, construction and guards
//! are the ones every form shares (`update.rs`, `estimator.rs`).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

use crate::estimator::form::FormOps;
use crate::estimator::{CovarianceForm, OutputShape, Rls};
use crate::linalg::{nan_unless_finite, Plan};

/// P(k) = U D Uᵀ (U unit upper triangular, D diagonal positive), propagated
/// by Bierman's measurement update. Cost per update: about 1.5 p²
/// multiply–adds for the Bierman sweep plus p² for g = Pφ and p² for the
/// trace the guards need.
#[derive(Debug, Clone)]
pub struct UdFactors<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    u: OMatrix<f64, D, D>,
    d: OVector<f64, D>,
    u0: OMatrix<f64, D, D>,
    d0: OVector<f64, D>,
    // Scratch, preallocated.
    f: OVector<f64, D>,
    v: OVector<f64, D>,
    g: OVector<f64, D>,
    b: OVector<f64, D>,
    /// gᵀg of the last gain.
    gg: f64,
}

impl<D: Dim> UdFactors<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    #[inline]
    fn entry_of(&self, i: usize, j: usize) -> f64 {
        let n = self.d.len();
        let mut s = 0.0;
        for k in i.max(j)..n {
            s += self.u[(i, k)] * self.d[k] * self.u[(j, k)];
        }
        s
    }

    #[inline]
    fn trace_of(&self) -> f64 {
        let n = self.d.len();
        let mut t = 0.0;
        for j in 0..n {
            let mut col = 0.0;
            for i in 0..j {
                col += self.u[(i, j)] * self.u[(i, j)];
            }
            t += self.d[j] * (1.0 + col);
        }
        t
    }

    /// Bierman's measurement update with "noise variance" `alpha0`:
    /// U D Uᵀ ← P − g gᵀ/(alpha0 + r), using f = Uᵀφ, v = D f.
    #[inline]
    fn bierman(&mut self, alpha0: f64) {
        let n = self.d.len();
        let mut alpha = alpha0;
        for j in 0..n {
            let fj = self.f[j];
            let vj = self.v[j];
            let alpha_prev = alpha;
            alpha += fj * vj;
            self.d[j] *= alpha_prev / alpha;
            self.b[j] = vj;
            let pj = -fj / alpha_prev;
            for i in 0..j {
                let uij = self.u[(i, j)];
                self.u[(i, j)] = uij + self.b[i] * pj;
                self.b[i] += uij * vj;
            }
        }
    }

    /// Agee–Turner positive rank-one update U D Uᵀ ← U D Uᵀ + c a aᵀ with
    /// a = g (copied into scratch `b`).
    #[inline]
    fn agee_turner(&mut self, c: f64) {
        let n = self.d.len();
        self.b.copy_from(&self.g);
        let mut c = c;
        for j in (0..n).rev() {
            let s = self.b[j];
            let dj = self.d[j];
            let dbar = dj + c * s * s;
            let beta = c * s / dbar;
            c *= dj / dbar;
            self.d[j] = dbar;
            for i in 0..j {
                self.b[i] -= s * self.u[(i, j)];
                self.u[(i, j)] += beta * self.b[i];
            }
        }
    }
}

impl<D: Dim> CovarianceForm<D> for UdFactors<D> where DefaultAllocator: Allocator<D> + Allocator<D, D> {}

impl<D: Dim> FormOps<D> for UdFactors<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn from_initial(_p0: OMatrix<f64, D, D>, u: OMatrix<f64, D, D>, d: OVector<f64, D>) -> Self {
        let (dim, _) = d.shape_generic();
        let z = OVector::<f64, D>::zeros_generic(dim, U1);
        Self {
            u0: u.clone(),
            d0: d.clone(),
            u,
            d,
            f: z.clone(),
            v: z.clone(),
            g: z.clone(),
            b: z,
            gg: 0.0,
        }
    }

    #[inline]
    fn gain(&mut self, phi: &[f64]) -> (f64, f64) {
        let n = self.d.len();
        // f = Uᵀφ, v = D f, r = fᵀv = φᵀPφ.
        let mut r = 0.0;
        for j in 0..n {
            let mut s = phi[j];
            for i in 0..j {
                s += self.u[(i, j)] * phi[i];
            }
            self.f[j] = s;
            self.v[j] = self.d[j] * s;
            r += s * self.v[j];
        }
        // g = U v = Pφ.
        let mut gg = 0.0;
        for i in 0..n {
            let mut s = self.v[i];
            for j in (i + 1)..n {
                s += self.u[(i, j)] * self.v[j];
            }
            self.g[i] = s;
            gg += s * s;
        }
        self.gg = gg;
        (r, self.trace_of())
    }

    #[inline]
    fn gg(&self) -> f64 {
        self.gg
    }

    #[inline]
    fn g(&self) -> &[f64] {
        self.g.as_slice()
    }

    #[inline]
    fn precheck(&mut self, pl: &Plan, step_bound: f64) -> bool {
        // D only shrinks in the Bierman sweep, then is scaled; Agee–Turner
        // adds at most extra·gᵢ². gᵀg is checked here because the plan only
        // looks at it when the ceiling could be active.
        let mut ok = nan_unless_finite(self.gg) == 0.0;
        for (&di, &gi) in self.d.as_slice().iter().zip(self.g.as_slice()) {
            let grow = di * pl.scale + pl.extra * gi * gi;
            ok &= grow.is_finite() && di > 0.0 && (step_bound * gi).is_finite();
        }
        ok
    }

    #[inline]
    fn commit(&mut self, pl: &Plan) -> bool {
        if pl.coef != 0.0 || pl.scale != 1.0 {
            self.bierman(pl.alpha0);
            if pl.scale != 1.0 {
                for dj in self.d.as_mut_slice() {
                    *dj *= pl.scale;
                }
            }
            if pl.extra > 0.0 {
                self.agee_turner(pl.extra);
            }
        }
        let broken = self.d.as_slice().iter().any(|&dj| !(dj > 0.0) || !dj.is_finite());
        if broken {
            self.restore();
        }
        broken
    }

    #[inline]
    fn trace(&self) -> f64 {
        self.trace_of()
    }

    fn entry(&self, i: usize, j: usize) -> f64 {
        self.entry_of(i, j)
    }

    fn restore(&mut self) {
        self.u.copy_from(&self.u0);
        self.d.copy_from(&self.d0);
    }
}

impl<D: Dim, O: OutputShape> Rls<D, UdFactors<D>, O>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, O::Dim> + Allocator<O::Dim>,
{
    /// The unit upper triangular factor U of P(k) = U D Uᵀ.
    pub fn factor_u(&self) -> &OMatrix<f64, D, D> {
        &self.form.u
    }

    /// The diagonal factor D of P(k) = U D Uᵀ.
    pub fn factor_d(&self) -> &OVector<f64, D> {
        &self.form.d
    }

    /// P(k) = U D Uᵀ assembled into a new matrix (allocates for dynamic
    /// sizes; for inspection, not for the per-sample path).
    pub fn covariance(&self) -> OMatrix<f64, D, D> {
        let mut p = self.form.u.clone();
        let n = self.form.d.len();
        for i in 0..n {
            for j in 0..n {
                p[(i, j)] = self.form.entry_of(i, j);
            }
        }
        p
    }
}
