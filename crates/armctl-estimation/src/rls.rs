//! Recursive least squares in covariance form, Koivo–Guo (11)–(12), with
//! guards. One type, [`Rls<D>`], serves fixed sizes ([`FixedRls<N>`], stack
//! storage, `no_std`) and run-time sizes ([`DynRls`], heap storage allocated
//! once at construction).
//!
//! P is kept exactly symmetric: only the rank-one form
//! P(k) = s·P(k−1) − c·g gᵀ (g = P(k−1)φ computed once) is used, and each
//! off-diagonal value is computed once and written to both triangles.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OMatrix, OVector};

use crate::common::{check_len, Core};
use crate::error::EstimationError;
use crate::guards::{Guards, ParamBound};
use crate::linalg::{check_symmetric, dot, first_non_finite, plan, udu_factor};
use crate::report::{EstimatorStats, SkipReason, UpdateReport, UpdateStatus};
use crate::RecursiveEstimator;

/// Single-output recursive least squares with forgetting, covariance form.
///
/// Model: y(k) = θᵀ φ(k−1) + e(k) (Koivo–Guo (9)). Each
/// [`update`](RecursiveEstimator::update) performs
///
/// ```text
/// θ̂(k) = θ̂(k−1) + P(k) φ(k−1) [y(k) − θ̂ᵀ(k−1) φ(k−1)]                 (11)
/// P(k)  = (1/μ) [P(k−1) − P(k−1) φ φᵀ P(k−1) / (μ + φᵀ P(k−1) φ)]      (12)
/// ```
///
/// (note (11) uses the *updated* P(k)), followed by the guards of
/// [`Guards`] and the projection bounds. Cost: p² + O(p) multiply–adds for
/// g = Pφ, and p(p+1)/2 for the symmetric rank-one update. No allocation.
#[derive(Debug, Clone)]
pub struct Rls<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    core: Core<D>,
    theta: OVector<f64, D>,
    p: OMatrix<f64, D, D>,
    p0: OMatrix<f64, D, D>,
    /// Scratch: g = P(k−1) φ.
    g: OVector<f64, D>,
}

/// Fixed-size covariance-form RLS with `N` parameters (no heap, `no_std`).
pub type FixedRls<const N: usize> = Rls<Const<N>>;

/// Run-time-size covariance-form RLS (heap storage allocated once).
#[cfg(feature = "std")]
pub type DynRls = Rls<nalgebra::Dyn>;

impl<D: Dim> Rls<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Build with P(0) = `p0_scale` · I (the paper uses 10⁴).
    ///
    /// Errors: μ ∉ (0, 1], `p0_scale` not finite and positive, a non-finite
    /// θ̂(0), invalid guard settings.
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

    /// Build with a full initial covariance P(0) (symmetric positive
    /// definite; checked by an LDLᵀ factorisation).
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
        Ok(Self {
            core,
            g: OVector::zeros_generic(dim, nalgebra::U1),
            theta: theta0,
            p: p0.clone(),
            p0,
        })
    }

    /// The current estimate θ̂(k) as a vector.
    pub fn theta(&self) -> &OVector<f64, D> {
        &self.theta
    }

    /// The current covariance P(k) (exactly symmetric).
    pub fn covariance(&self) -> &OMatrix<f64, D, D> {
        &self.p
    }

    /// The initial covariance P(0), the target of covariance resets.
    pub fn initial_covariance(&self) -> &OMatrix<f64, D, D> {
        &self.p0
    }

    /// The absolute trace ceiling in force (∞ if none).
    pub fn trace_ceiling(&self) -> f64 {
        self.core.ceiling
    }

    fn breakdown(&mut self) -> UpdateReport {
        self.core.stats.breakdowns += 1;
        let mut rep = UpdateReport::skipped(SkipReason::NumericalBreakdown, self.core.mu);
        if self.core.guards.reset.on_breakdown {
            self.p.copy_from(&self.p0);
            self.core.stats.resets += 1;
            rep.covariance_reset = true;
        }
        rep
    }
}

impl<const N: usize> Rls<Const<N>> {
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
impl Rls<nalgebra::Dyn> {
    /// Convenience constructor from a slice: P(0) = `p0_scale` · I, the
    /// number of parameters is `theta0.len()` (at least 1).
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

impl<D: Dim> RecursiveEstimator for Rls<D>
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

        // A-priori residual: the bracket of (11).
        let theta = self.theta.as_slice();
        let e = y - dot(theta, phi);

        // g = P(k−1) φ, r = φᵀ g. P is symmetric and column-major, so row i
        // is the contiguous column i.
        let pm = self.p.as_slice();
        let g = self.g.as_mut_slice();
        let (mut r, mut gg, mut trace) = (0.0, 0.0, 0.0);
        for (i, (gi, col)) in g.iter_mut().zip(pm.chunks_exact(n)).enumerate() {
            let s = dot(col, phi);
            *gi = s;
            r += phi[i] * s;
            gg += s * s;
            trace += col[i];
        }
        let Some(pl) = plan(self.core.guards.forgetting, mu, self.core.ceiling, r, trace, gg) else {
            return Ok(self.breakdown());
        };

        // Pre-check everything that could overflow before touching state,
        // so a refused sample leaves θ̂ and P exactly as they were.
        let step = pl.kscale * e;
        let mut new_trace = 0.0;
        let mut ok = true;
        for (i, (&gi, col)) in g.iter().zip(pm.chunks_exact(n)).enumerate() {
            let dii = pl.scale * col[i] - pl.coef * (gi * gi);
            ok &= dii > 0.0 && dii.is_finite() && (step * gi).is_finite();
            new_trace += dii;
        }
        if !ok || !new_trace.is_finite() {
            return Ok(self.breakdown());
        }

        // Commit: (11) with P(k)φ = kscale · g, then (12) in rank-one form.
        // The product gᵢgⱼ is commutative in IEEE arithmetic, so
        // s·Pᵢⱼ − c·(gᵢgⱼ) is bit-exactly symmetric without mirroring.
        let g = self.g.as_slice();
        for (t, &gi) in self.theta.as_mut_slice().iter_mut().zip(g) {
            *t += step * gi;
        }
        for (col, &gj) in self.p.as_mut_slice().chunks_exact_mut(n).zip(g) {
            for (pij, &gi) in col.iter_mut().zip(g) {
                *pij = pl.scale * *pij - pl.coef * (gi * gj);
            }
        }

        let projected = self.core.project(&mut self.theta);
        let post = y - dot(self.theta.as_slice(), phi);

        let stats = &mut self.core.stats;
        stats.applied += 1;
        stats.ceiling_hits += pl.ceiling_active as u64;
        stats.projections += projected as u64;
        let reset = self.core.wants_reset(e, new_trace);
        if reset {
            self.p.copy_from(&self.p0);
            self.core.stats.resets += 1;
        }
        Ok(UpdateReport {
            status: UpdateStatus::Applied,
            prior_residual: e,
            posterior_residual: post,
            excitation: r,
            effective_forgetting: pl.mu_eff,
            ceiling_active: pl.ceiling_active,
            projected,
            covariance_reset: reset,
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
        self.p.trace()
    }

    fn covariance_entry(&self, row: usize, col: usize) -> Option<f64> {
        let n = self.theta.len();
        (row < n && col < n).then(|| self.p[(row, col)])
    }

    fn reset_covariance(&mut self) {
        self.p.copy_from(&self.p0);
        self.core.stats.resets += 1;
    }

    fn stats(&self) -> &EstimatorStats {
        &self.core.stats
    }
}
