//! State and checks shared by every recursive estimator: forgetting factor,
//! guards, counters, the last report, and the index and length checks.

use crate::error::EstimationError;
use crate::guards::Guards;
use crate::linalg::{abs, check_mu, Forget};
use crate::report::{EstimatorStats, SkipReason, UpdateReport};

/// Settings and counters of one estimator (any form, size or output shape).
#[derive(Debug, Clone)]
pub(crate) struct Core {
    pub mu: f64,
    pub guards: Guards,
    /// The forgetting step's constants, resolved once at construction.
    pub forget: Forget,
    pub stats: EstimatorStats,
    pub last: Option<UpdateReport>,
    /// Some reset rule looks at applied updates (period, trace floor,
    /// residual threshold); else `wants_reset` is one branch.
    reset_rules: bool,
}

impl Core {
    /// Validate μ and the guards for an initial covariance of trace `trace0`.
    pub fn new(mu: f64, guards: Guards, trace0: f64) -> Result<Self, EstimationError> {
        check_mu(mu)?;
        let ceiling = guards.resolve_ceiling(trace0)?;
        Ok(Self {
            mu,
            guards,
            forget: Forget::new(guards.forgetting, mu, ceiling),
            stats: EstimatorStats::default(),
            last: None,
            reset_rules: guards.reset.every.is_some()
                || guards.reset.trace_below.is_some()
                || guards.reset.prior_residual_above.is_some(),
        })
    }

    /// Count and report a skipped sample.
    #[inline]
    pub fn skip(&mut self, reason: SkipReason) {
        self.stats.skipped_non_finite += 1;
        self.last = Some(UpdateReport::skipped(reason, self.mu));
    }

    /// Whether the reset policy asks for a reset after an applied update
    /// (`stats.applied` already counts it). `trace` is only evaluated when a
    /// trace floor is set.
    #[inline]
    pub fn wants_reset(&self, largest_prior_residual: f64, trace: impl FnOnce() -> f64) -> bool {
        if !self.reset_rules {
            return false;
        }
        let r = &self.guards.reset;
        r.every.is_some_and(|n| self.stats.applied % n == 0)
            || r.prior_residual_above
                .is_some_and(|t| abs(largest_prior_residual) > t)
            || r.trace_below.is_some_and(|t| trace() < t)
    }
}

/// Check a slice length against the dimension.
#[inline]
pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), EstimationError> {
    if expected == got {
        Ok(())
    } else {
        Err(EstimationError::DimensionMismatch { what, expected, got })
    }
}

/// Check an index against its range.
#[inline]
pub(crate) fn check_index(what: &'static str, index: usize, len: usize) -> Result<(), EstimationError> {
    if index < len {
        Ok(())
    } else {
        Err(EstimationError::IndexOutOfRange { what, index, len })
    }
}
