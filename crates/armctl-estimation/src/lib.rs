//! # armctl-estimation
//!
//! Recursive least squares (RLS) with forgetting that survives a real control
//! loop: the estimator behind the Koivo–Guo self-tuning controller.
//!
//! * [`Rls`] — covariance form of Koivo–Guo (11)–(12), fixed size
//!   ([`FixedRls<N>`], `no_std`) or run-time size ([`DynRls`]).
//! * [`Guards`] — bounded covariance, directional forgetting, covariance
//!   resetting; [`ParamBound`] — per-parameter projection (keep b̂⁰ above a
//!   floor with its known sign). [`Guards::default`] never blows up;
//!   [`Guards::none`] is the paper-literal update.
//! * [`UdRls`] — the same update in Bierman's UD-factorised form
//!   ([`FixedUdRls<N>`], [`DynUdRls`]), numerically robust.
//! * [`RecursiveEstimator`] — the one trait a controller is generic over.
//! * [`MultiRls`] — m outputs sharing one regressor and one P (θ is p × m);
//!   [`StructuredRls`] — per-output regressor subsets with exact structural
//!   zeros, e.g. the block-MIMO model of Koivo–Guo (25)–(28)
//!   ([`StructuredRls::koivo_guo_block`]); both behind
//!   [`MultiOutputEstimator`].
//! * [`BatchLeastSquares`] — offline least squares on faer (QR or normal
//!   equations, with a conditioning check) to validate RLS and get θ̂(0).
//!
//! Without the default `std` feature only the fixed-size estimators remain,
//! and they need no float library (`no_std`, no `libm`). Design decisions:
//! `docs/estimation.md` in the repository.
//!
//! Bad data never panics and never produces NaN: a non-finite regressor or
//! target skips the update and says so in the [`UpdateReport`]; bad
//! construction returns a typed [`EstimationError`].
//!
//! ```
//! use armctl_estimation::{FixedRls, Guards, ParamBound, RecursiveEstimator};
//!
//! // Koivo–Guo (22): θ = [a², b⁰, b¹, h], φ(k−1) = [v(k−2), u(k−1), u(k−2), 1].
//! let mut est = FixedRls::<4>::from_array(0.95, [1.0, 0.0, 0.0, 0.0], 1e4, Guards::default())?;
//! est.set_bound(1, ParamBound::at_least(1e-3))?; // b̂⁰ > 0, kept off zero
//! let report = est.update(&[0.1, 2.0, 1.5, 1.0], 0.3)?;
//! assert!(report.is_applied());
//! let theta = est.parameters(); // [â², b̂⁰, b̂¹, ĥ]
//! assert!(theta[1] >= 1e-3);
//! # Ok::<(), armctl_estimation::EstimationError>(())
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
// Index loops mirror the equations; `!(x > 0.0)` is deliberate: it is also
// true for NaN, which is exactly what the breakdown checks must catch.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "batch")]
mod batch;
mod common;
mod error;
mod guards;
mod linalg;
mod multi;
mod report;
mod rls;
#[cfg(feature = "std")]
mod structured;
mod ud;

#[cfg(feature = "batch")]
pub use batch::{BatchLeastSquares, BatchMethod, BatchOptions, BatchSolution};
pub use error::EstimationError;
pub use guards::{Forgetting, Guards, ParamBound, ResetPolicy, TraceCeiling};
#[cfg(feature = "std")]
pub use multi::DynMultiRls;
pub use multi::{FixedMultiRls, MultiOutputEstimator, MultiRls};
pub use report::{EstimatorStats, SkipReason, UpdateReport, UpdateStatus};
#[cfg(feature = "std")]
pub use rls::DynRls;
pub use rls::{FixedRls, Rls};
#[cfg(feature = "std")]
pub use structured::{
    koivo_guo_block_selection, StructuredRls, KOIVO_GUO_BLOCK_OUTPUTS, KOIVO_GUO_BLOCK_PARAMS_PER_OUTPUT,
    KOIVO_GUO_BLOCK_REGRESSORS,
};
#[cfg(feature = "std")]
pub use ud::DynUdRls;
pub use ud::{FixedUdRls, UdRls};

/// A single-output recursive estimator of y(k) = θᵀ φ(k−1) + e(k).
///
/// Implemented by every form (covariance [`Rls`], UD factorised) and every
/// size (fixed, dynamic), so a controller can be generic over them. All
/// methods are allocation-free.
pub trait RecursiveEstimator {
    /// Number of parameters p.
    fn n_params(&self) -> usize;

    /// The current estimate θ̂(k), length p.
    fn parameters(&self) -> &[f64];

    /// One update with regressor φ(k−1) (length p) and measurement y(k).
    ///
    /// Non-finite φ or y: the sample is skipped, θ̂ and P are untouched, and
    /// the report says why (`Ok` with [`UpdateStatus::Skipped`]). A regressor
    /// of the wrong length is a programming error and returns
    /// [`EstimationError::DimensionMismatch`].
    fn update(&mut self, regressor: &[f64], target: f64) -> Result<UpdateReport, EstimationError>;

    /// The one-step prediction θ̂ᵀ φ.
    fn predict(&self, regressor: &[f64]) -> Result<f64, EstimationError>;

    /// Overwrite θ̂ (then project onto the bounds). The covariance is kept.
    fn set_parameters(&mut self, theta: &[f64]) -> Result<(), EstimationError>;

    /// Set the projection bound of parameter `index` and project θ̂ onto it
    /// at once.
    fn set_bound(&mut self, index: usize, bound: ParamBound) -> Result<(), EstimationError>;

    /// The projection bound of parameter `index` (`None` if out of range).
    fn bound(&self, index: usize) -> Option<ParamBound>;

    /// The nominal forgetting factor μ.
    fn forgetting_factor(&self) -> f64;

    /// The guard configuration.
    fn guards(&self) -> &Guards;

    /// tr P(k).
    fn covariance_trace(&self) -> f64;

    /// P(k)[row, col] (`None` if out of range). The UD form computes it from
    /// its factors in O(p).
    fn covariance_entry(&self, row: usize, col: usize) -> Option<f64>;

    /// Reset P to P(0), keeping θ̂.
    fn reset_covariance(&mut self);

    /// Running counters.
    fn stats(&self) -> &EstimatorStats;
}

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
