//! What an update did: residuals, effective forgetting, guard activity.

/// Why a sample was not used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SkipReason {
    /// A regressor entry is NaN or ±∞ (index of the first one).
    NonFiniteRegressor {
        /// Index of the first non-finite entry.
        index: usize,
    },
    /// The target (measured output) is NaN or ±∞ (index of the output for
    /// multi-output estimators, 0 for single-output ones).
    NonFiniteTarget {
        /// Output index.
        output: usize,
    },
    /// The update would have made P or θ̂ non-finite, or P lost positive
    /// definiteness (e.g. the paper-literal μ⁻ᵏ growth reaching overflow).
    /// The estimate and covariance are untouched unless the reset policy
    /// says to reset P (then [`UpdateReport::covariance_reset`] is set).
    NumericalBreakdown,
}

/// Outcome of one update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UpdateStatus {
    /// The sample was used.
    Applied,
    /// The sample was skipped; θ̂ is unchanged.
    Skipped(SkipReason),
}

impl UpdateStatus {
    /// Whether the sample was used.
    #[inline]
    pub fn is_applied(&self) -> bool {
        *self == UpdateStatus::Applied
    }
}

/// Report of one estimator update (Koivo–Guo (11)–(12)).
///
/// For multi-output estimators the residual fields hold the entry of largest
/// magnitude; the per-output residuals are available from the estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateReport {
    /// Applied or skipped (and why).
    pub status: UpdateStatus,
    /// A-priori residual (prediction error) y(k) − θ̂ᵀ(k−1) φ(k−1), the
    /// bracket of (11). 0 when skipped for non-finite input.
    pub prior_residual: f64,
    /// A-posteriori residual y(k) − θ̂ᵀ(k) φ(k−1) (after projection).
    /// Equals the prior residual when the sample was skipped.
    pub posterior_residual: f64,
    /// φᵀ P(k−1) φ, the normalised excitation of this sample.
    pub excitation: f64,
    /// The forgetting factor actually used (μ unless the trace ceiling
    /// raised it; 1 − (1 − μ)/φᵀPφ along φ for directional forgetting is
    /// reported as μ).
    pub effective_forgetting: f64,
    /// The trace ceiling limited the forgetting this sample.
    pub ceiling_active: bool,
    /// At least one parameter was clipped by its projection bound.
    pub projected: bool,
    /// The covariance was reset to P(0) after this sample.
    pub covariance_reset: bool,
}

impl UpdateReport {
    /// Whether the sample was used.
    #[inline]
    pub fn is_applied(&self) -> bool {
        self.status == UpdateStatus::Applied
    }

    pub(crate) fn skipped(reason: SkipReason, mu: f64) -> Self {
        Self {
            status: UpdateStatus::Skipped(reason),
            prior_residual: 0.0,
            posterior_residual: 0.0,
            excitation: 0.0,
            effective_forgetting: mu,
            ceiling_active: false,
            projected: false,
            covariance_reset: false,
        }
    }
}

/// Running counters of an estimator, for logging and health monitoring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EstimatorStats {
    /// Samples used.
    pub applied: u64,
    /// Samples skipped because of non-finite input.
    pub skipped_non_finite: u64,
    /// Samples refused because of a numerical breakdown.
    pub breakdowns: u64,
    /// Samples on which the trace ceiling limited forgetting.
    pub ceiling_hits: u64,
    /// Samples on which projection clipped at least one parameter.
    pub projections: u64,
    /// Covariance resets.
    pub resets: u64,
}
