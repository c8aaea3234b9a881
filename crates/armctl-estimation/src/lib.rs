//! # armctl-estimation
//!
//! Recursive least squares (RLS) with forgetting that survives a real control
//! loop: the estimator behind the Koivo–Guo self-tuning controller.
//!
//! * [`Rls<D, F, O>`](Rls) — the one estimator type, Koivo–Guo (11)–(12),
//!   over size, covariance form and outputs, with one update path; aliases
//!   for each use. Covariance form: [`FixedRls<N>`] (`no_std`), [`DynRls`].
//! * [`Guards`] — bounded covariance, directional forgetting, covariance
//!   resetting; [`ParamBound`] — per-parameter projection (keep b̂⁰ above a
//!   floor with its known sign). [`Guards::default`] never blows up;
//!   [`Guards::none`] is the paper-literal update.
//! * [`UdRls`] — the same update in Bierman's UD-factorised form
//!   ([`FixedUdRls<N>`], [`DynUdRls`]), numerically robust.
//! * [`RecursiveEstimator`] — what a controller is generic over (θ̂,
//!   update, bounds, reset); [`EstimatorDiagnostics`] — what a logger reads
//!   (last report, counters, covariance, settings).
//! * [`MultiRls`] — m outputs sharing one regressor and one P (θ is p × m);
//!   [`StructuredRls`] — per-output regressor subsets with exact structural
//!   zeros, e.g. the block-MIMO model of Koivo–Guo (25)–(28)
//!   ([`StructuredRls::koivo_guo_block`]); both behind
//!   [`MultiOutputEstimator`] and [`MultiOutputDiagnostics`].
//! * Vector-output samples on the single-output [`Rls`]: q rows y = Y θ
//!   sharing one θ (e.g. all joint torques of an arm and its regressor),
//!   forgetting once per sample ([`Rls::update_rows`]), and the
//!   covariance-scaled step a composite adaptive law adds
//!   ([`Rls::step_along_covariance`]).
//! * [`BatchLeastSquares`] — offline least squares on faer (QR or normal
//!   equations, with a conditioning check) to validate RLS and get θ̂(0).
//! * [`identification`] (feature `identification`, default) — rigid-body
//!   parameter identification from `armctl-dynamics`' torque regressor:
//!   base parameters, weighted LS with %σ, zero-phase filtering and
//!   differentiation, physically consistent estimates.
//!
//! Without the default `std` feature only the fixed-size estimators remain,
//! and they need no float library (`no_std`, no `libm`). Design decisions:
//! `docs/estimation.md` in the repository.
//!
//! Bad data never panics and never produces NaN: a non-finite regressor or
//! target skips the update and says so in the returned [`UpdateStatus`] and
//! the [`UpdateReport`]; bad construction returns a typed
//! [`EstimationError`].
//!
//! ```
//! use armctl_estimation::{FixedRls, Guards, ParamBound, RecursiveEstimator};
//!
//! // Koivo–Guo (22): θ = [a², b⁰, b¹, h], φ(k−1) = [v(k−2), u(k−1), u(k−2), 1].
//! let mut est = FixedRls::<4>::from_array(0.95, [1.0, 0.0, 0.0, 0.0], 1e4, Guards::default())?;
//! est.set_bound(1, ParamBound::at_least(1e-3))?; // b̂⁰ > 0, kept off zero
//! let status = est.update(&[0.1, 2.0, 1.5, 1.0], 0.3)?;
//! assert!(status.is_applied());
//! let theta = est.parameters(); // [â², b̂⁰, b̂¹, ĥ]
//! assert!(theta[1] >= 1e-3);
//! let report = est.last_report().unwrap(); // residuals, μ_eff, guard activity
//! assert!(report.prior_residual.is_finite());
//! # Ok::<(), armctl_estimation::EstimationError>(())
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
// Index loops mirror the equations; `!(x > 0.0)` is deliberate: it is also
// true for NaN, which is exactly what the breakdown checks must catch.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "batch")]
mod batch;
mod common;
mod covariance;
mod error;
mod estimator;
mod guards;
#[cfg(feature = "identification")]
pub mod identification;
mod linalg;
mod report;
#[cfg(feature = "std")]
mod structured;
mod traits;
mod ud;
mod update;
mod vector_output;

#[cfg(feature = "batch")]
pub use batch::{BatchLeastSquares, BatchMethod, BatchOptions, BatchSolution};
pub use error::EstimationError;
pub use estimator::{
    Covariance, CovarianceForm, FixedMultiRls, FixedRls, FixedUdRls, MultiRls, OutputShape, Outputs, Rls,
    Single, UdFactors, UdRls,
};
#[cfg(feature = "std")]
pub use estimator::{DynMultiRls, DynRls, DynUdRls};
pub use guards::{Forgetting, Guards, ParamBound, ResetPolicy, TraceCeiling};
pub use report::{EstimatorStats, SkipReason, UpdateReport, UpdateStatus};
#[cfg(feature = "std")]
pub use structured::{
    koivo_guo_block_selection, StructuredRls, KOIVO_GUO_BLOCK_OUTPUTS, KOIVO_GUO_BLOCK_PARAMS_PER_OUTPUT,
    KOIVO_GUO_BLOCK_REGRESSORS,
};
pub use traits::{EstimatorDiagnostics, MultiOutputDiagnostics, MultiOutputEstimator, RecursiveEstimator};

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
