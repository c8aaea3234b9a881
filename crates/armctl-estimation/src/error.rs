//! Typed errors of the estimation crate.
//!
//! Construction problems (forgetting factor out of range, a non-positive-definite
//! initial covariance, inconsistent dimensions) and misuse at run time (a
//! regressor of the wrong length) are reported as [`EstimationError`]. Bad *data*
//! (a non-finite regressor or target) is not an error: the update is skipped and
//! the skip is reported in the [`UpdateReport`](crate::UpdateReport).

use core::fmt;

/// Everything that can go wrong when building or driving an estimator.
///
/// The type is opaque with respect to dependencies: it never carries a
/// nalgebra or faer type.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum EstimationError {
    /// The forgetting factor μ of Koivo–Guo (12) must satisfy 0 < μ ≤ 1.
    ForgettingFactorOutOfRange {
        /// The rejected value.
        mu: f64,
    },
    /// The initial covariance P(0) is not symmetric positive definite.
    NotPositiveDefinite {
        /// The first pivot (0-based) of the LDLᵀ factorisation that was not
        /// strictly positive, or the first entry that broke symmetry.
        index: usize,
        /// The offending pivot or asymmetry.
        value: f64,
    },
    /// The initial covariance P(0) is not symmetric.
    NotSymmetric {
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// |P(row, col) − P(col, row)|.
        asymmetry: f64,
    },
    /// Two quantities that must agree in size do not.
    DimensionMismatch {
        /// What was being checked, e.g. `"regressor"`.
        what: &'static str,
        /// The size the estimator expects.
        expected: usize,
        /// The size it was given.
        got: usize,
    },
    /// An index (parameter, regressor entry, output) is out of range.
    IndexOutOfRange {
        /// What the index refers to, e.g. `"parameter"`.
        what: &'static str,
        /// The rejected index.
        index: usize,
        /// The number of valid indices.
        len: usize,
    },
    /// A construction input (initial estimate, covariance, bound, guard
    /// setting) is not a finite number or is otherwise invalid.
    InvalidSetting {
        /// Which setting.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A lower bound exceeds its upper bound.
    EmptyBound {
        /// Parameter index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// Batch least squares: the regressor matrix is too ill-conditioned for
    /// the requested solver.
    IllConditioned {
        /// Estimated 2-norm condition number of the matrix the solver factors
        /// (Φ for QR, ΦᵀΦ for the normal equations).
        condition: f64,
        /// The limit it exceeded.
        limit: f64,
    },
    /// Batch least squares: fewer rows (samples) than unknowns.
    Underdetermined {
        /// Number of samples.
        rows: usize,
        /// Number of parameters.
        cols: usize,
    },
    /// Batch least squares: a non-finite entry in the data.
    NonFiniteData {
        /// Row (sample index, 0-based) of the first non-finite entry.
        row: usize,
        /// Column of the first non-finite entry (`usize::MAX` for the target).
        col: usize,
    },
}

impl fmt::Display for EstimationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::ForgettingFactorOutOfRange { mu } => {
                write!(f, "forgetting factor mu = {mu} is outside (0, 1]")
            }
            Self::NotPositiveDefinite { index, value } => write!(
                f,
                "initial covariance is not positive definite (LDL pivot {index} = {value})"
            ),
            Self::NotSymmetric { row, col, asymmetry } => write!(
                f,
                "initial covariance is not symmetric: |P({row},{col}) - P({col},{row})| = {asymmetry}"
            ),
            Self::DimensionMismatch { what, expected, got } => {
                write!(f, "{what}: expected {expected} entries, got {got}")
            }
            Self::IndexOutOfRange { what, index, len } => {
                write!(f, "{what} index {index} out of range (len {len})")
            }
            Self::InvalidSetting { what, value } => write!(f, "invalid {what}: {value}"),
            Self::EmptyBound { index, lower, upper } => write!(
                f,
                "parameter {index}: lower bound {lower} exceeds upper bound {upper}"
            ),
            Self::IllConditioned { condition, limit } => write!(
                f,
                "least-squares problem is ill-conditioned: condition number {condition:e} exceeds {limit:e}"
            ),
            Self::Underdetermined { rows, cols } => write!(
                f,
                "least-squares problem is underdetermined: {rows} samples for {cols} parameters"
            ),
            Self::NonFiniteData { row, col } => {
                if *col == usize::MAX {
                    write!(f, "non-finite target at sample {row}")
                } else {
                    write!(f, "non-finite regressor entry at sample {row}, column {col}")
                }
            }
        }
    }
}

/// The lowest cause of any error chain that reaches the estimators (no
/// variant wraps another error), so `source()` is `None`. `core::error`,
/// so `no_std` users have it too.
impl core::error::Error for EstimationError {}
