//! [`IdentificationError`]: what can go wrong in offline identification
//! (base parameters, least squares, physically consistent estimates,
//! filtering), with the dynamics or estimation error underneath as its
//! `source()`.

use std::fmt;

use armctl_dynamics::DynamicsError;

use crate::EstimationError;

/// An error of the identification layer.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum IdentificationError {
    /// Evaluating the regressor failed at a sample.
    Regressor {
        /// Sample index (0-based) in the data set, or in the random states.
        sample: usize,
        /// The kernel's error.
        source: DynamicsError,
    },
    /// Two sizes that must agree do not.
    DimensionMismatch {
        /// What was checked.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Given size.
        got: usize,
    },
    /// Too few rows for the unknowns.
    Underdetermined {
        /// Rows of the stacked regressor.
        rows: usize,
        /// Unknowns.
        cols: usize,
    },
    /// A non-finite number in the data.
    NonFiniteData {
        /// What held it (`regressor`, `torque`, `weights`, `signal`).
        what: &'static str,
        /// Index of the first non-finite entry (row for matrices).
        index: usize,
    },
    /// An option out of range.
    InvalidSetting {
        /// Which option.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The regressor has no identifiable combination (all columns zero).
    NothingIdentifiable,
    /// The (base) regressor is too ill-conditioned for a meaningful estimate.
    IllConditioned {
        /// Its 2-norm condition number.
        condition: f64,
        /// The accepted limit.
        limit: f64,
    },
    /// A linear-algebra failure in the estimation layer.
    Estimation(EstimationError),
}

impl fmt::Display for IdentificationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Regressor { sample, .. } => write!(f, "regressor at sample {sample}"),
            Self::DimensionMismatch { what, expected, got } => {
                write!(f, "{what}: expected {expected}, got {got}")
            }
            Self::Underdetermined { rows, cols } => {
                write!(f, "underdetermined: {rows} rows for {cols} unknowns")
            }
            Self::NonFiniteData { what, index } => write!(f, "non-finite {what} at index {index}"),
            Self::InvalidSetting { what, value } => write!(f, "invalid {what}: {value}"),
            Self::NothingIdentifiable => write!(f, "no parameter combination is identifiable"),
            Self::IllConditioned { condition, limit } => write!(
                f,
                "base regressor condition number {condition:e} exceeds {limit:e}: the data does not excite the base parameters"
            ),
            Self::Estimation(_) => write!(f, "least-squares solve failed"),
        }
    }
}

impl std::error::Error for IdentificationError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Regressor { source, .. } => Some(source),
            Self::Estimation(e) => Some(e),
            _ => None,
        }
    }
}

impl From<EstimationError> for IdentificationError {
    fn from(e: EstimationError) -> Self {
        Self::Estimation(e)
    }
}
