//! The traits that join the estimators to their users.
//!
//! Two per family: what a controller needs to run the estimator
//! ([`RecursiveEstimator`], [`MultiOutputEstimator`]), and what a logger,
//! supervisor or test reads to see how it is doing
//! ([`EstimatorDiagnostics`], [`MultiOutputDiagnostics`]). Every estimator of
//! the crate implements both of its family; a user's own estimator only needs
//! the first to plug into a controller. All four are object-safe.

use crate::common::check_len;
use crate::error::EstimationError;
use crate::guards::{Guards, ParamBound};
use crate::linalg::dot;
use crate::report::{EstimatorStats, UpdateReport, UpdateStatus};

/// A single-output recursive estimator of y(k) = θᵀ φ(k−1) + e(k): what a
/// controller needs (Koivo–Guo (11)–(12) behind it, or any other rule).
///
/// Implemented by every form (covariance [`Rls`](crate::Rls), UD factorised
/// [`UdRls`](crate::UdRls)) and size (fixed, dynamic), so a controller can be
/// generic over them. All methods are allocation-free.
pub trait RecursiveEstimator {
    /// Number of parameters p.
    fn n_params(&self) -> usize;

    /// The current estimate θ̂(k), length p.
    fn parameters(&self) -> &[f64];

    /// One update with regressor φ(k−1) (length p) and measurement y(k).
    ///
    /// Non-finite φ or y: the sample is skipped, θ̂ and P are untouched, and
    /// the status says why (`Ok(UpdateStatus::Skipped(..))`); so is a sample
    /// that would make P or θ̂ non-finite. A regressor of the wrong length is
    /// a programming error and returns
    /// [`EstimationError::DimensionMismatch`]. The full report (residuals,
    /// effective forgetting, guard activity) is
    /// [`EstimatorDiagnostics::last_report`].
    fn update(&mut self, regressor: &[f64], target: f64) -> Result<UpdateStatus, EstimationError>;

    /// Set the projection bound of parameter `index` and project θ̂ onto it
    /// at once (e.g. keep the STC's b̂⁰ above a floor with its known sign).
    fn set_bound(&mut self, index: usize, bound: ParamBound) -> Result<(), EstimationError>;

    /// Back to the state right after construction: θ̂(0) (projected onto the
    /// bounds in force), P(0), counters and last report cleared.
    fn reset(&mut self);

    /// The one-step prediction θ̂ᵀ φ.
    fn predict(&self, regressor: &[f64]) -> Result<f64, EstimationError> {
        let theta = self.parameters();
        check_len("regressor", theta.len(), regressor.len())?;
        Ok(dot(theta, regressor))
    }
}

/// What a single-output estimator can tell about itself: the last report,
/// counters, settings and the covariance.
pub trait EstimatorDiagnostics {
    /// Report of the last [`update`](RecursiveEstimator::update) (`None`
    /// before the first one and after [`reset`](RecursiveEstimator::reset)).
    fn last_report(&self) -> Option<UpdateReport>;

    /// Running counters.
    fn stats(&self) -> EstimatorStats;

    /// The nominal forgetting factor μ.
    fn forgetting_factor(&self) -> f64;

    /// The guard configuration.
    fn guards(&self) -> &Guards;

    /// The absolute trace ceiling in force (∞ if none).
    fn trace_ceiling(&self) -> f64;

    /// The projection bound of parameter `index` (`None` if out of range).
    fn bound(&self, index: usize) -> Option<ParamBound>;

    /// tr P(k).
    fn covariance_trace(&self) -> f64;

    /// P(k)[row, col] (`None` if out of range). The UD form computes it from
    /// its factors in O(p).
    fn covariance_entry(&self, row: usize, col: usize) -> Option<f64>;
}

/// A recursive estimator of m outputs y(k) = Θᵀ φ(k−1) + e(k): what a
/// controller needs.
///
/// Implemented by the shared-covariance [`MultiRls`](crate::MultiRls) and by
/// the structured block estimator (`StructuredRls`, with `std`). Parameters
/// are exposed as a column-major p × m array: entry (j, i) — regressor j,
/// output i — is at `j + i·p`; structural zeros are stored as exact zeros.
pub trait MultiOutputEstimator {
    /// Number of regressor entries p.
    fn n_regressors(&self) -> usize;

    /// Number of outputs m.
    fn n_outputs(&self) -> usize;

    /// One update with the shared regressor φ(k−1) (length p) and the
    /// measurements y(k) (length m). Non-finite input skips (see the
    /// implementor for which outputs); wrong lengths are errors. The status
    /// is `Applied` when every output was updated, otherwise the first
    /// output's reason for skipping.
    fn update(&mut self, regressor: &[f64], targets: &[f64]) -> Result<UpdateStatus, EstimationError>;

    /// Θ̂ column-major, p × m.
    fn parameters(&self) -> &[f64];

    /// Projection bound of Θ[regressor, output]. Errors for an index out of
    /// range, an empty bound, or (structured) a structural zero.
    fn set_bound(
        &mut self,
        regressor: usize,
        output: usize,
        bound: ParamBound,
    ) -> Result<(), EstimationError>;

    /// Back to the state right after construction (Θ̂(0) projected onto the
    /// bounds in force, P(0), counters cleared).
    fn reset(&mut self);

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
        for (o, column) in out.iter_mut().zip(self.parameters().chunks_exact(p)) {
            *o = dot(column, regressor);
        }
        Ok(())
    }
}

/// What a multi-output estimator can tell about itself.
pub trait MultiOutputDiagnostics {
    /// Report of the last update (`None` before the first one and after a
    /// reset). Its residual fields hold the entry of largest magnitude, its
    /// excitation the largest φᵀPφ and its forgetting the smallest μ_eff over
    /// the outputs that were updated.
    fn last_report(&self) -> Option<UpdateReport>;

    /// Running counters (summed over outputs for the structured form).
    fn stats(&self) -> EstimatorStats;

    /// A-priori residual y − θ̂ᵀ(k−1)φ of `output` in the last update
    /// (`None` if that update did not apply to it or `output` is out of
    /// range).
    fn prior_residual(&self, output: usize) -> Option<f64>;

    /// A-posteriori residual y − θ̂ᵀ(k)φ of `output` in the last update
    /// (`None` if that update did not apply to it or `output` is out of
    /// range).
    fn posterior_residual(&self, output: usize) -> Option<f64>;
}
