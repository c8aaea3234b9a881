//! Vector-output samples on the single-output estimator: q measurement rows
//! sharing one parameter vector, y(k) = Y(k) θ + e(k) with Y(k) q × p — e.g.
//! the joint torques of an arm and its regressor, τ = Y(q, q̇, q̈) π, every
//! joint informing the same π. Not a second estimator: inherent methods of
//! [`Rls<D, F, Single>`] (either covariance form, either size).
//!
//! One sample is q Koivo–Guo (11)–(12) steps through the estimator's one
//! update path: the first row with the estimator's forgetting (and
//! guards), the others as plain measurement updates (μ = 1), so the
//! information is R(k) = μ R(k−1) + Y(k)ᵀ Y(k) — forgetting once per
//! sample, not once per row — exactly the vector RLS
//! K = P Yᵀ(μ I + Y P Yᵀ)⁻¹ without forming or inverting a q × q matrix.
//! Rows are passed **row-major** (row i at `rows[i·p .. (i+1)·p]`) so each
//! row is the contiguous φ the update path takes and nothing is copied;
//! every method is allocation-free.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use crate::common::check_len;
use crate::error::EstimationError;
use crate::estimator::{CovarianceForm, Rls, Single};
use crate::linalg::{dot, first_non_finite, Forget};
use crate::report::{SkipReason, UpdateStatus};

impl<D: Dim, F: CovarianceForm<D>> Rls<D, F, Single>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// One vector-output sample: `rows` is Y(k), q × p **row-major**,
    /// `targets` is y(k) (length q). A non-finite entry anywhere skips the
    /// whole sample with θ̂ and P untouched (the reported regressor index is
    /// the column). The status is `Applied` when every row was used,
    /// otherwise the first refused row's reason (the rows before it stay
    /// applied). With q = 1 it is [`RecursiveEstimator::update`](crate::RecursiveEstimator::update).
    ///
    /// Errors: `rows.len() ≠ q·p`.
    pub fn update_rows(&mut self, rows: &[f64], targets: &[f64]) -> Result<UpdateStatus, EstimationError> {
        let p = self.theta.nrows();
        check_len("regressor rows (q × p)", targets.len() * p, rows.len())?;
        if let Some(index) = first_non_finite(rows) {
            let reason = SkipReason::NonFiniteRegressor { index: index % p };
            self.core.skip(reason);
            return Ok(UpdateStatus::Skipped(reason));
        }
        if let Some(output) = first_non_finite(targets) {
            let reason = SkipReason::NonFiniteTarget { output };
            self.core.skip(reason);
            return Ok(UpdateStatus::Skipped(reason));
        }
        let mut status = UpdateStatus::Applied;
        for (i, (row, target)) in rows.chunks_exact(p).zip(targets).enumerate() {
            let forget = if i == 0 { self.core.forget } else { Forget::unit() };
            let s = self.step_with(row, core::slice::from_ref(target), forget)?;
            if status.is_applied() && !s.is_applied() {
                status = s;
            }
        }
        Ok(status)
    }

    /// The prediction Y θ̂ (`rows` row-major, q × p) into `out` (length q).
    ///
    /// Errors: `rows.len() ≠ q·p`.
    pub fn predict_rows_into(&self, rows: &[f64], out: &mut [f64]) -> Result<(), EstimationError> {
        let p = self.theta.nrows();
        check_len("regressor rows (q × p)", out.len() * p, rows.len())?;
        for (o, row) in out.iter_mut().zip(rows.chunks_exact(p)) {
            *o = dot(row, self.theta.as_slice());
        }
        Ok(())
    }

    /// θ̂ ← θ̂ + gain · P(k) d, projected onto the bounds: a gradient step
    /// scaled by the current covariance, the tracking-error term a
    /// composite adaptive law adds to the prediction-error update
    /// (Slotine & Li 1989). P is not changed. O(p²) covariance entries,
    /// visited twice (the step is checked for overflow before θ̂ is touched).
    ///
    /// Errors: `d.len() ≠ p`, a non-finite `d` or `gain`, a non-finite step.
    pub fn step_along_covariance(&mut self, d: &[f64], gain: f64) -> Result<(), EstimationError> {
        let p = self.theta.nrows();
        check_len("direction", p, d.len())?;
        if let Some(i) = first_non_finite(d) {
            return Err(EstimationError::InvalidSetting {
                what: "direction entry",
                value: d[i],
            });
        }
        if !gain.is_finite() {
            return Err(EstimationError::InvalidSetting {
                what: "step gain",
                value: gain,
            });
        }
        let step = |form: &F, i: usize| gain * (0..p).map(|j| form.entry(i, j) * d[j]).sum::<f64>();
        for i in 0..p {
            let s = step(&self.form, i);
            if !(self.theta[i] + s).is_finite() {
                return Err(EstimationError::InvalidSetting {
                    what: "covariance step (overflow)",
                    value: s,
                });
            }
        }
        for i in 0..p {
            self.theta[i] += step(&self.form, i);
        }
        self.project();
        Ok(())
    }
}
