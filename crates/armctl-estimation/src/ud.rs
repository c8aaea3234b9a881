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
//! Agee–Turner positive rank-one update, so no step subtracts.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OMatrix, OVector};

use crate::common::{check_len, Core};
use crate::error::EstimationError;
use crate::guards::{Guards, ParamBound};
use crate::linalg::{check_symmetric, first_non_finite, plan, udu_factor};
use crate::report::{EstimatorStats, SkipReason, UpdateReport, UpdateStatus};
use crate::RecursiveEstimator;

/// Single-output RLS with forgetting in Bierman UD form.
///
/// Same model, update and guards as [`Rls`](crate::Rls). Cost per update:
/// about 1.5 p² multiply–adds for the Bierman sweep plus p² for g = Pφ and
/// the trace the guards need (the trace is skipped when no guard needs it),
/// no allocation.
#[derive(Debug, Clone)]
pub struct UdRls<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    core: Core<D>,
    theta: OVector<f64, D>,
    u: OMatrix<f64, D, D>,
    d: OVector<f64, D>,
    u0: OMatrix<f64, D, D>,
    d0: OVector<f64, D>,
    // Scratch, preallocated.
    f: OVector<f64, D>,
    v: OVector<f64, D>,
    g: OVector<f64, D>,
    b: OVector<f64, D>,
}

/// Fixed-size UD-form RLS with `N` parameters (no heap, `no_std`).
pub type FixedUdRls<const N: usize> = UdRls<Const<N>>;

/// Run-time-size UD-form RLS.
#[cfg(feature = "std")]
pub type DynUdRls = UdRls<nalgebra::Dyn>;

impl<D: Dim> UdRls<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Build with P(0) = `p0_scale` · I.
    pub fn new(
        mu: f64,
        theta0: OVector<f64, D>,
        p0_scale: f64,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        if !(p0_scale.is_finite() && p0_scale > 0.0) {
            return Err(EstimationError::NotPositiveDefinite {
                index: 0,
                value: p0_scale,
            });
        }
        let (dim, _) = theta0.shape_generic();
        let p0 = OMatrix::<f64, D, D>::from_diagonal_element_generic(dim, dim, p0_scale);
        Self::with_covariance(mu, theta0, p0, guards)
    }

    /// Build with a full symmetric positive definite P(0), factored once as
    /// U D Uᵀ.
    pub fn with_covariance(
        mu: f64,
        theta0: OVector<f64, D>,
        mut p0: OMatrix<f64, D, D>,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        let (dim, _) = theta0.shape_generic();
        check_len("initial covariance rows", theta0.len(), p0.nrows())?;
        check_len("initial covariance columns", theta0.len(), p0.ncols())?;
        if let Some(i) = first_non_finite(theta0.as_slice()) {
            return Err(EstimationError::InvalidSetting {
                what: "initial estimate",
                value: theta0[i],
            });
        }
        check_symmetric(&mut p0)?;
        let mut u = p0.clone();
        let mut d = theta0.clone();
        udu_factor(&p0, &mut u, &mut d)?;
        let core = Core::new(dim, mu, guards, p0.trace())?;
        let z = OVector::<f64, D>::zeros_generic(dim, nalgebra::U1);
        Ok(Self {
            core,
            theta: theta0,
            u0: u.clone(),
            d0: d.clone(),
            u,
            d,
            f: z.clone(),
            v: z.clone(),
            g: z.clone(),
            b: z,
        })
    }

    /// The current estimate θ̂(k) as a vector.
    pub fn theta(&self) -> &OVector<f64, D> {
        &self.theta
    }

    /// The unit upper triangular factor U of P(k) = U D Uᵀ.
    pub fn factor_u(&self) -> &OMatrix<f64, D, D> {
        &self.u
    }

    /// The diagonal factor D of P(k) = U D Uᵀ.
    pub fn factor_d(&self) -> &OVector<f64, D> {
        &self.d
    }

    /// P(k) = U D Uᵀ assembled into a new matrix (allocates for dynamic
    /// sizes; for inspection, not for the per-sample path).
    pub fn covariance(&self) -> OMatrix<f64, D, D> {
        let mut p = self.u.clone();
        let n = self.theta.len();
        for i in 0..n {
            for j in 0..n {
                p[(i, j)] = self.entry(i, j);
            }
        }
        p
    }

    /// The absolute trace ceiling in force (∞ if none).
    pub fn trace_ceiling(&self) -> f64 {
        self.core.ceiling
    }

    #[inline]
    fn entry(&self, i: usize, j: usize) -> f64 {
        let n = self.theta.len();
        let mut s = 0.0;
        for k in i.max(j)..n {
            s += self.u[(i, k)] * self.d[k] * self.u[(j, k)];
        }
        s
    }

    #[inline]
    fn trace(&self) -> f64 {
        let n = self.theta.len();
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

    fn restore_initial(&mut self) {
        self.u.copy_from(&self.u0);
        self.d.copy_from(&self.d0);
        self.core.stats.resets += 1;
    }

    fn breakdown(&mut self) -> UpdateReport {
        self.core.stats.breakdowns += 1;
        let mut rep = UpdateReport::skipped(SkipReason::NumericalBreakdown, self.core.mu);
        if self.core.guards.reset.on_breakdown {
            self.restore_initial();
            rep.covariance_reset = true;
        }
        rep
    }

    /// Bierman's measurement update with "noise variance" `alpha0`:
    /// U D Uᵀ ← P − g gᵀ/(alpha0 + r), using f = Uᵀφ, v = D f.
    #[inline]
    fn bierman(&mut self, alpha0: f64) {
        let n = self.theta.len();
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
        let n = self.theta.len();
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

impl<const N: usize> UdRls<Const<N>> {
    /// Convenience constructor from an array: P(0) = `p0_scale` · I.
    pub fn from_array(
        mu: f64,
        theta0: [f64; N],
        p0_scale: f64,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        Self::new(mu, OVector::<f64, Const<N>>::from(theta0), p0_scale, guards)
    }
}

#[cfg(feature = "std")]
impl UdRls<nalgebra::Dyn> {
    /// Convenience constructor from a slice: P(0) = `p0_scale` · I.
    pub fn from_slice(
        mu: f64,
        theta0: &[f64],
        p0_scale: f64,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        if theta0.is_empty() {
            return Err(EstimationError::DimensionMismatch {
                what: "initial estimate",
                expected: 1,
                got: 0,
            });
        }
        Self::new(mu, nalgebra::DVector::from_column_slice(theta0), p0_scale, guards)
    }
}

impl<D: Dim> RecursiveEstimator for UdRls<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn n_params(&self) -> usize {
        self.theta.len()
    }

    fn parameters(&self) -> &[f64] {
        self.theta.as_slice()
    }

    fn update(&mut self, phi: &[f64], y: f64) -> Result<UpdateReport, EstimationError> {
        let n = self.theta.len();
        check_len("regressor", n, phi.len())?;
        let mu = self.core.mu;
        if let Some(index) = first_non_finite(phi) {
            self.core.stats.skipped_non_finite += 1;
            return Ok(UpdateReport::skipped(
                SkipReason::NonFiniteRegressor { index },
                mu,
            ));
        }
        if !y.is_finite() {
            self.core.stats.skipped_non_finite += 1;
            return Ok(UpdateReport::skipped(
                SkipReason::NonFiniteTarget { output: 0 },
                mu,
            ));
        }

        let mut yhat = 0.0;
        for i in 0..n {
            yhat += self.theta[i] * phi[i];
        }
        let e = y - yhat;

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
        let trace = self.trace();
        let Some(pl) = plan(self.core.guards.forgetting, mu, self.core.ceiling, r, trace, gg) else {
            return Ok(self.breakdown());
        };

        // Pre-check overflow before touching state (D only shrinks in the
        // Bierman sweep, then is scaled; Agee–Turner adds at most extra·gᵢ²).
        let step = pl.kscale * e;
        for i in 0..n {
            let grow = self.d[i] * pl.scale + pl.extra * self.g[i] * self.g[i];
            if !grow.is_finite() || !(self.d[i] > 0.0) || !(step * self.g[i]).is_finite() {
                return Ok(self.breakdown());
            }
        }

        if pl.coef != 0.0 || pl.scale != 1.0 {
            self.bierman(pl.alpha0);
            if pl.scale != 1.0 {
                for j in 0..n {
                    self.d[j] *= pl.scale;
                }
            }
            if pl.extra > 0.0 {
                self.agee_turner(pl.extra);
            }
        }
        for i in 0..n {
            self.theta[i] += step * self.g[i];
        }
        // Post-check (should never trigger after the pre-check): a factor
        // that left the positive finite range is replaced by P(0).
        let mut broken = false;
        for j in 0..n {
            broken |= !(self.d[j] > 0.0) || !self.d[j].is_finite();
        }
        if broken {
            self.core.stats.breakdowns += 1;
            self.restore_initial();
        }

        let projected = self.core.project(&mut self.theta);
        let mut post = y;
        for i in 0..n {
            post -= self.theta[i] * phi[i];
        }

        let stats = &mut self.core.stats;
        stats.applied += 1;
        stats.ceiling_hits += pl.ceiling_active as u64;
        stats.projections += projected as u64;
        let new_trace = if self.core.guards.reset.trace_below.is_some() {
            self.trace()
        } else {
            f64::INFINITY
        };
        let reset = self.core.wants_reset(e, new_trace);
        if reset {
            self.restore_initial();
        }
        Ok(UpdateReport {
            status: UpdateStatus::Applied,
            prior_residual: e,
            posterior_residual: post,
            excitation: r,
            effective_forgetting: pl.mu_eff,
            ceiling_active: pl.ceiling_active,
            projected,
            covariance_reset: reset || broken,
        })
    }

    fn predict(&self, phi: &[f64]) -> Result<f64, EstimationError> {
        check_len("regressor", self.theta.len(), phi.len())?;
        Ok(self.theta.iter().zip(phi).map(|(a, b)| a * b).sum())
    }

    fn set_parameters(&mut self, theta: &[f64]) -> Result<(), EstimationError> {
        check_len("parameters", self.theta.len(), theta.len())?;
        if let Some(i) = first_non_finite(theta) {
            return Err(EstimationError::InvalidSetting {
                what: "parameter value",
                value: theta[i],
            });
        }
        self.theta.as_mut_slice().copy_from_slice(theta);
        self.core.project(&mut self.theta);
        Ok(())
    }

    fn set_bound(&mut self, index: usize, bound: ParamBound) -> Result<(), EstimationError> {
        self.core.set_bound(index, bound, &mut self.theta)
    }

    fn bound(&self, index: usize) -> Option<ParamBound> {
        self.core.bound(index)
    }

    fn forgetting_factor(&self) -> f64 {
        self.core.mu
    }

    fn guards(&self) -> &Guards {
        &self.core.guards
    }

    fn covariance_trace(&self) -> f64 {
        self.trace()
    }

    fn covariance_entry(&self, row: usize, col: usize) -> Option<f64> {
        let n = self.theta.len();
        (row < n && col < n).then(|| self.entry(row, col))
    }

    fn reset_covariance(&mut self) {
        self.restore_initial();
    }

    fn stats(&self) -> &EstimatorStats {
        &self.core.stats
    }
}
