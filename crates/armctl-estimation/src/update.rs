//! The one update path of every recursive estimator (each form, size and
//! output shape): Koivo–Guo (11)–(12) with the guards, in the order
//!
//! 1. lengths (typed error);
//! 2. a-priori residuals e = y − Θ̂ᵀφ (the bracket of (11));
//! 3. g = P(k−1)φ, r = φᵀg (form kernel), the shared scalar plan of the
//!    forgetting step (`linalg::plan`: exponential, trace ceiling,
//!    directional);
//! 4. a pre-check of everything that could overflow, before state is
//!    touched (a refused sample leaves Θ̂ and P exactly as they were); a
//!    refused sample with non-finite φ or y is a skip, any other a numerical
//!    breakdown;
//! 5. commit: P(k) (form kernel), Θ̂ += P(k)φ eᵀ with P(k)φ = kscale · g;
//! 6. projection, a-posteriori residuals, counters, covariance resetting,
//!    the report.
//!
//! A sample of several rows y = Y θ sharing θ (a vector-output regressor)
//! is q such steps on one estimator, the first with the estimator's
//! forgetting and the others with `Forget::unit()` (μ = 1, no ceiling), so
//! R(k) = μ R(k−1) + Yᵀ Y exactly: `step_with` takes the forgetting
//! constants for that reason.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use crate::common::check_len;
use crate::error::EstimationError;
use crate::estimator::{CovarianceForm, OutputShape, Rls};
use crate::linalg::{abs, dot, first_non_finite, plan, Forget};
use crate::report::{SkipReason, UpdateReport, UpdateStatus};

impl<D: Dim, F: CovarianceForm<D>, O: OutputShape> Rls<D, F, O>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, O::Dim> + Allocator<O::Dim>,
{
    /// One update with the estimator's own forgetting.
    #[inline]
    pub(crate) fn step(&mut self, phi: &[f64], y: &[f64]) -> Result<UpdateStatus, EstimationError> {
        self.step_with(phi, y, self.core.forget)
    }

    /// One update with the forgetting constants `forget`.
    pub(crate) fn step_with(
        &mut self,
        phi: &[f64],
        y: &[f64],
        forget: Forget,
    ) -> Result<UpdateStatus, EstimationError> {
        let n = self.theta.nrows();
        check_len("regressor", n, phi.len())?;
        check_len("targets", self.theta.ncols(), y.len())?;

        // Non-finite input is not tested up front: it cannot get past the
        // checks every sample needs anyway. A non-finite φⱼ makes gⱼ and
        // r = φᵀPφ non-finite (Pⱼⱼ > 0), which `plan` refuses; a non-finite
        // yᵢ makes eᵢ non-finite, which the pre-check of the θ̂ steps refuses.
        // Only a refused sample is classified (`refuse`), before any state
        // is touched, so skips are reported exactly as an up-front test would.
        //
        // A-priori residuals; the largest magnitude bounds every θ̂ step
        // (NaN propagates).
        let emax = residuals(self.prior.as_mut_slice(), self.theta.as_slice(), phi, y);

        let (r, trace) = self.form.gain(phi);
        let form = &self.form;
        let Some(pl) = plan(&forget, r, trace, || form.gg()) else {
            return Ok(self.refuse(phi, y));
        };
        if !self.form.precheck(&pl, pl.kscale * emax) {
            return Ok(self.refuse(phi, y));
        }
        let broken = self.form.commit(&pl);
        let g = self.form.g();
        for (column, &e) in self
            .theta
            .as_mut_slice()
            .chunks_exact_mut(n)
            .zip(self.prior.as_slice())
        {
            let step = pl.kscale * e;
            for (t, &gi) in column.iter_mut().zip(g) {
                *t += step * gi;
            }
        }
        if broken {
            // The form replaced a factor that left the positive finite range
            // by P(0) (should never happen after the pre-check).
            self.core.stats.breakdowns += 1;
            self.core.stats.resets += 1;
        }

        let projected = self.project();
        residuals(self.post.as_mut_slice(), self.theta.as_slice(), phi, y);

        let stats = &mut self.core.stats;
        stats.applied += 1;
        if pl.ceiling_active {
            stats.ceiling_hits += 1;
        }
        if projected {
            stats.projections += 1;
        }
        let form = &self.form;
        let reset = self.core.wants_reset(emax, || form.trace());
        if reset {
            self.form.restore();
            self.core.stats.resets += 1;
        }
        self.core.last = Some(UpdateReport {
            status: UpdateStatus::Applied,
            prior_residual: largest(self.prior.as_slice()),
            posterior_residual: largest(self.post.as_slice()),
            excitation: r,
            effective_forgetting: pl.mu_eff,
            ceiling_active: pl.ceiling_active,
            projected,
            covariance_reset: reset || broken,
        });
        Ok(UpdateStatus::Applied)
    }

    /// A sample the checks refused, before any state was touched: skipped
    /// for non-finite input (the first non-finite φⱼ, else the first
    /// non-finite yᵢ), otherwise a numerical breakdown.
    #[cold]
    #[inline(never)]
    fn refuse(&mut self, phi: &[f64], y: &[f64]) -> UpdateStatus {
        let reason = if let Some(index) = first_non_finite(phi) {
            SkipReason::NonFiniteRegressor { index }
        } else if let Some(output) = first_non_finite(y) {
            SkipReason::NonFiniteTarget { output }
        } else {
            return self.breakdown();
        };
        self.core.skip(reason);
        UpdateStatus::Skipped(reason)
    }

    /// A numerical breakdown: counted, reported, and P reset to P(0) if the
    /// policy says so; Θ̂ is untouched.
    fn breakdown(&mut self) -> UpdateStatus {
        self.core.stats.breakdowns += 1;
        let mut rep = UpdateReport::skipped(SkipReason::NumericalBreakdown, self.core.mu);
        if self.core.guards.reset.on_breakdown {
            self.form.restore();
            self.core.stats.resets += 1;
            rep.covariance_reset = true;
        }
        self.core.last = Some(rep);
        rep.status
    }
}

/// eᵢ = yᵢ − θᵢᵀφ for every column θᵢ of `theta` (column-major); returns
/// the largest |eᵢ|, NaN if any eᵢ is NaN.
#[inline]
fn residuals(out: &mut [f64], theta: &[f64], phi: &[f64], y: &[f64]) -> f64 {
    let mut emax = f64::NEG_INFINITY;
    for ((e, column), &yi) in out.iter_mut().zip(theta.chunks_exact(phi.len())).zip(y) {
        *e = yi - dot(column, phi);
        let a = abs(*e);
        // The first |e| always replaces −∞; NaN replaces and then stays.
        if a > emax || a.is_nan() || emax == f64::NEG_INFINITY {
            emax = a;
        }
    }
    emax
}

/// The entry of largest magnitude (the first of equals), signed.
#[inline]
fn largest(x: &[f64]) -> f64 {
    let mut m = x[0];
    for &v in &x[1..] {
        if abs(v) > abs(m) {
            m = v;
        }
    }
    m
}
