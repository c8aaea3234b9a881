//! Multi-output RLS with one shared regressor and one shared covariance:
//! Koivo–Guo (11) with θ a p × m matrix ("all outputs that share one
//! regressor share one P").
//!
//! Column i of θ̂ is the parameter vector of output i; every column is
//! updated with the same gain P(k)φ(k−1), so one p × p covariance serves m
//! outputs at the cost of one.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OMatrix, OVector};

use crate::common::check_len;
use crate::error::EstimationError;
use crate::guards::{Guards, ParamBound};
use crate::linalg::{abs, check_mu, check_symmetric, dot, first_non_finite, plan, udu_factor};
use crate::report::{EstimatorStats, SkipReason, UpdateReport, UpdateStatus};

/// A recursive estimator of m outputs y(k) = Θᵀ φ(k−1) + e(k).
///
/// Implemented by the shared-covariance [`MultiRls`] and by the structured
/// block estimator (`StructuredRls`, with `std`). Parameters are exposed as
/// a column-major p × m array: entry (j, i) — regressor j, output i — is at
/// `j + i·p`; structural zeros are stored as exact zeros.
pub trait MultiOutputEstimator {
    /// Number of regressor entries p.
    fn n_regressors(&self) -> usize;

    /// Number of outputs m.
    fn n_outputs(&self) -> usize;

    /// One update with the shared regressor φ(k−1) (length p) and the
    /// measurements y(k) (length m). Non-finite input skips (see the
    /// implementor for which outputs); wrong lengths are errors. The
    /// report's residual fields hold the entry of largest magnitude.
    fn update(&mut self, regressor: &[f64], targets: &[f64]) -> Result<UpdateReport, EstimationError>;

    /// Θ̂ column-major, p × m.
    fn parameters(&self) -> &[f64];

    /// Θ̂[regressor, output] (`None` if out of range).
    fn parameter(&self, regressor: usize, output: usize) -> Option<f64> {
        let (p, m) = (self.n_regressors(), self.n_outputs());
        (regressor < p && output < m).then(|| self.parameters()[regressor + output * p])
    }

    /// The prediction Θ̂ᵀφ written into `out` (length m).
    fn predict_into(&self, regressor: &[f64], out: &mut [f64]) -> Result<(), EstimationError> {
        let (p, m) = (self.n_regressors(), self.n_outputs());
        check_len("regressor", p, regressor.len())?;
        check_len("prediction output", m, out.len())?;
        let th = self.parameters();
        for (i, o) in out.iter_mut().enumerate() {
            *o = th[i * p..(i + 1) * p]
                .iter()
                .zip(regressor)
                .map(|(a, b)| a * b)
                .sum();
        }
        Ok(())
    }

    /// A-priori residuals of the last applied update, length m.
    fn prior_residuals(&self) -> &[f64];

    /// A-posteriori residuals of the last applied update, length m.
    fn posterior_residuals(&self) -> &[f64];

    /// Projection bound of Θ[regressor, output]. Errors for an index out of
    /// range, an empty bound, or (structured) a structural zero.
    fn set_bound(
        &mut self,
        regressor: usize,
        output: usize,
        bound: ParamBound,
    ) -> Result<(), EstimationError>;

    /// Running counters (summed over outputs for the structured form).
    fn stats(&self) -> EstimatorStats;
}

/// Multi-output RLS, covariance form, shared P: Koivo–Guo (11)–(12) with θ
/// a p × m matrix. Same guards as [`Rls`](crate::Rls). A non-finite target
/// in any output skips the whole sample (the outputs share P).
#[derive(Debug, Clone)]
pub struct MultiRls<P: Dim, M: Dim>
where
    DefaultAllocator: Allocator<P> + Allocator<P, P> + Allocator<P, M> + Allocator<M>,
{
    mu: f64,
    guards: Guards,
    ceiling: f64,
    theta: OMatrix<f64, P, M>,
    lower: OMatrix<f64, P, M>,
    upper: OMatrix<f64, P, M>,
    p: OMatrix<f64, P, P>,
    p0: OMatrix<f64, P, P>,
    g: OVector<f64, P>,
    prior: OVector<f64, M>,
    post: OVector<f64, M>,
    stats: EstimatorStats,
}

/// Fixed-size shared-covariance multi-output RLS: `P` regressors, `M`
/// outputs.
pub type FixedMultiRls<const P: usize, const M: usize> = MultiRls<Const<P>, Const<M>>;

/// Run-time-size shared-covariance multi-output RLS.
#[cfg(feature = "std")]
pub type DynMultiRls = MultiRls<nalgebra::Dyn, nalgebra::Dyn>;

impl<P: Dim, M: Dim> MultiRls<P, M>
where
    DefaultAllocator: Allocator<P> + Allocator<P, P> + Allocator<P, M> + Allocator<M>,
{
    /// Build with initial Θ̂(0) (p × m) and a full SPD P(0) (p × p).
    pub fn with_covariance(
        mu: f64,
        theta0: OMatrix<f64, P, M>,
        mut p0: OMatrix<f64, P, P>,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        check_mu(mu)?;
        let (pd, md) = theta0.shape_generic();
        check_len("initial covariance rows", theta0.nrows(), p0.nrows())?;
        check_len("initial covariance columns", theta0.nrows(), p0.ncols())?;
        if theta0.nrows() == 0 || theta0.ncols() == 0 {
            return Err(EstimationError::DimensionMismatch {
                what: "initial estimate",
                expected: 1,
                got: 0,
            });
        }
        if let Some(i) = first_non_finite(theta0.as_slice()) {
            return Err(EstimationError::InvalidSetting {
                what: "initial estimate",
                value: theta0.as_slice()[i],
            });
        }
        check_symmetric(&mut p0)?;
        let mut u = p0.clone();
        let mut d = OVector::<f64, P>::zeros_generic(pd, nalgebra::U1);
        udu_factor(&p0, &mut u, &mut d)?;
        let ceiling = guards.resolve_ceiling(p0.trace())?;
        Ok(Self {
            mu,
            guards,
            ceiling,
            lower: OMatrix::from_element_generic(pd, md, f64::NEG_INFINITY),
            upper: OMatrix::from_element_generic(pd, md, f64::INFINITY),
            theta: theta0,
            p: p0.clone(),
            p0,
            g: d,
            prior: OVector::zeros_generic(md, nalgebra::U1),
            post: OVector::zeros_generic(md, nalgebra::U1),
            stats: EstimatorStats::default(),
        })
    }

    /// Build with P(0) = `p0_scale` · I.
    pub fn new(
        mu: f64,
        theta0: OMatrix<f64, P, M>,
        p0_scale: f64,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        if !(p0_scale.is_finite() && p0_scale > 0.0) {
            return Err(EstimationError::NotPositiveDefinite {
                index: 0,
                value: p0_scale,
            });
        }
        let (pd, _) = theta0.shape_generic();
        let p0 = OMatrix::<f64, P, P>::from_diagonal_element_generic(pd, pd, p0_scale);
        Self::with_covariance(mu, theta0, p0, guards)
    }

    /// Θ̂(k), p × m.
    pub fn theta(&self) -> &OMatrix<f64, P, M> {
        &self.theta
    }

    /// The shared covariance P(k).
    pub fn covariance(&self) -> &OMatrix<f64, P, P> {
        &self.p
    }

    /// Reset P to P(0), keeping Θ̂.
    pub fn reset_covariance(&mut self) {
        self.p.copy_from(&self.p0);
        self.stats.resets += 1;
    }

    fn breakdown(&mut self) -> UpdateReport {
        self.stats.breakdowns += 1;
        let mut rep = UpdateReport::skipped(SkipReason::NumericalBreakdown, self.mu);
        if self.guards.reset.on_breakdown {
            self.reset_covariance();
            rep.covariance_reset = true;
        }
        rep
    }
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| if abs(*v) > abs(m) { *v } else { m })
}

impl<P: Dim, M: Dim> MultiOutputEstimator for MultiRls<P, M>
where
    DefaultAllocator: Allocator<P> + Allocator<P, P> + Allocator<P, M> + Allocator<M>,
{
    fn n_regressors(&self) -> usize {
        self.theta.nrows()
    }

    fn n_outputs(&self) -> usize {
        self.theta.ncols()
    }

    fn update(&mut self, phi: &[f64], y: &[f64]) -> Result<UpdateReport, EstimationError> {
        let (n, m) = self.theta.shape();
        check_len("regressor", n, phi.len())?;
        check_len("targets", m, y.len())?;
        let mu = self.mu;
        if let Some(index) = first_non_finite(phi) {
            self.stats.skipped_non_finite += 1;
            return Ok(UpdateReport::skipped(
                SkipReason::NonFiniteRegressor { index },
                mu,
            ));
        }
        if let Some(output) = first_non_finite(y) {
            self.stats.skipped_non_finite += 1;
            return Ok(UpdateReport::skipped(SkipReason::NonFiniteTarget { output }, mu));
        }
        let mut emax: f64 = 0.0;
        for ((pr, col), &yi) in self
            .prior
            .as_mut_slice()
            .iter_mut()
            .zip(self.theta.as_slice().chunks_exact(n))
            .zip(y)
        {
            *pr = yi - dot(col, phi);
            emax = emax.max(abs(*pr));
        }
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
        let Some(pl) = plan(self.guards.forgetting, mu, self.ceiling, r, trace, gg) else {
            return Ok(self.breakdown());
        };
        let mut new_trace = 0.0;
        let mut ok = true;
        for (i, (&gi, col)) in g.iter().zip(pm.chunks_exact(n)).enumerate() {
            let dii = pl.scale * col[i] - pl.coef * (gi * gi);
            ok &= dii > 0.0 && dii.is_finite() && (pl.kscale * emax * gi).is_finite();
            new_trace += dii;
        }
        if !ok || !new_trace.is_finite() {
            return Ok(self.breakdown());
        }
        // (11) for every column with the one gain P(k)φ = kscale·g.
        let g = self.g.as_slice();
        for (col, &ei) in self
            .theta
            .as_mut_slice()
            .chunks_exact_mut(n)
            .zip(self.prior.as_slice())
        {
            let step = pl.kscale * ei;
            for (t, &gj) in col.iter_mut().zip(g) {
                *t += step * gj;
            }
        }
        // (12), bit-exactly symmetric (gᵢgⱼ = gⱼgᵢ in IEEE arithmetic).
        for (col, &gj) in self.p.as_mut_slice().chunks_exact_mut(n).zip(g) {
            for (pij, &gi) in col.iter_mut().zip(g) {
                *pij = pl.scale * *pij - pl.coef * (gi * gj);
            }
        }
        let mut projected = false;
        for (t, (lo, hi)) in self
            .theta
            .iter_mut()
            .zip(self.lower.iter().zip(self.upper.iter()))
        {
            let (v, moved) = ParamBound::interval(*lo, *hi).project(*t);
            *t = v;
            projected |= moved;
        }
        for ((po, col), &yi) in self
            .post
            .as_mut_slice()
            .iter_mut()
            .zip(self.theta.as_slice().chunks_exact(n))
            .zip(y)
        {
            *po = yi - dot(col, phi);
        }
        self.stats.applied += 1;
        self.stats.ceiling_hits += pl.ceiling_active as u64;
        self.stats.projections += projected as u64;
        let prior = max_abs(self.prior.as_slice());
        let rp = &self.guards.reset;
        let reset = rp.every.is_some_and(|k| self.stats.applied % k == 0)
            || rp.trace_below.is_some_and(|t| new_trace < t)
            || rp.prior_residual_above.is_some_and(|t| emax > t);
        if reset {
            self.reset_covariance();
        }
        Ok(UpdateReport {
            status: UpdateStatus::Applied,
            prior_residual: prior,
            posterior_residual: max_abs(self.post.as_slice()),
            excitation: r,
            effective_forgetting: pl.mu_eff,
            ceiling_active: pl.ceiling_active,
            projected,
            covariance_reset: reset,
        })
    }

    fn parameters(&self) -> &[f64] {
        self.theta.as_slice()
    }

    fn prior_residuals(&self) -> &[f64] {
        self.prior.as_slice()
    }

    fn posterior_residuals(&self) -> &[f64] {
        self.post.as_slice()
    }

    fn set_bound(
        &mut self,
        regressor: usize,
        output: usize,
        bound: ParamBound,
    ) -> Result<(), EstimationError> {
        let (n, m) = self.theta.shape();
        if regressor >= n {
            return Err(EstimationError::IndexOutOfRange {
                what: "regressor",
                index: regressor,
                len: n,
            });
        }
        if output >= m {
            return Err(EstimationError::IndexOutOfRange {
                what: "output",
                index: output,
                len: m,
            });
        }
        bound.validate(regressor)?;
        self.lower[(regressor, output)] = bound.lower;
        self.upper[(regressor, output)] = bound.upper;
        let t = &mut self.theta[(regressor, output)];
        *t = bound.project(*t).0;
        Ok(())
    }

    fn stats(&self) -> EstimatorStats {
        self.stats
    }
}
