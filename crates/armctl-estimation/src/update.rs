//! The one update path of every recursive estimator (each form, size and
//! output shape): Koivo–Guo (11)–(12) with the guards, in the order
//!
//! 1. lengths (typed error), non-finite φ or y (skip, state untouched);
//! 2. a-priori residuals e = y − Θ̂ᵀφ (the bracket of (11));
//! 3. g = P(k−1)φ, r = φᵀg (form kernel), the shared scalar plan of the
//!    forgetting step (`linalg::plan`: exponential, trace ceiling,
//!    directional);
//! 4. a pre-check of everything that could overflow, before state is
//!    touched (a refused sample leaves Θ̂ and P exactly as they were);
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
        let forget = self.core.forget;
        self.step_with(phi, y, &forget)
    }

    /// One update with the forgetting constants `forget`.
    pub(crate) fn step_with(
        &mut self,
        phi: &[f64],
        y: &[f64],
        forget: &Forget,
    ) -> Result<UpdateStatus, EstimationError> {
        let n = self.theta.nrows();
        check_len("regressor", n, phi.len())?;
        check_len("targets", self.theta.ncols(), y.len())?;
        if let Some(index) = first_non_finite(phi) {
            return Ok(self.skip(SkipReason::NonFiniteRegressor { index }));
        }
        if let Some(output) = first_non_finite(y) {
            return Ok(self.skip(SkipReason::NonFiniteTarget { output }));
        }

        // A-priori residuals; the largest magnitude bounds every θ̂ step
        // (NaN propagates, so an overflowing prediction is refused below).
        let emax = residuals(self.prior.as_mut_slice(), self.theta.as_slice(), phi, y);

        let (r, gg, trace) = self.form.gain(phi);
        let Some(pl) = plan(forget, r, trace, gg) else {
            return Ok(self.breakdown());
        };
        if !self.form.precheck(&pl, pl.kscale * emax) {
            return Ok(self.breakdown());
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
        stats.ceiling_hits += pl.ceiling_active as u64;
        stats.projections += projected as u64;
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

    fn skip(&mut self, reason: SkipReason) -> UpdateStatus {
        self.core.skip(reason);
        UpdateStatus::Skipped(reason)
    }

    /// A refused sample: counted, reported, and P reset to P(0) if the
    /// policy says so; Θ̂ is untouched.
    #[cold]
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
    let mut emax = 0.0;
    for ((e, column), &yi) in out.iter_mut().zip(theta.chunks_exact(phi.len())).zip(y) {
        *e = yi - dot(column, phi);
        let a = abs(*e);
        if a > emax || a.is_nan() {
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
