//! Guards: the settings that keep recursive least squares alive in a real
//! control loop.
//!
//! The textbook update, Koivo–Guo (11)–(12), divides the covariance by μ every
//! sample. With μ = 0.95 and a joint at rest the covariance grows like μ⁻ᵏ in
//! the unexcited directions and overflows f64 after ~14 000 samples (under
//! four minutes at T = 16 ms). [`Guards::default`] bounds it; [`Guards::none`]
//! is the paper-literal update and is documented (and tested) to blow up.

use crate::error::EstimationError;

/// How old information is discounted.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Forgetting {
    /// Koivo–Guo (12): the whole covariance is divided by μ each sample,
    /// i.e. the information matrix is R(k) = μ R(k−1) + φφᵀ. Forgets in every
    /// direction, excited or not.
    Exponential,
    /// Directional forgetting (Kulhavý 1987; Bittanti, Bolzern & Campi 1990):
    /// information is forgotten only along the current regressor,
    /// R(k) = R(k−1) − (1−μ) φφᵀ / (φᵀP(k−1)φ) + φφᵀ. With no excitation the
    /// covariance does not change at all. The gain equals the exponential
    /// one, P(k)φ = P(k−1)φ / (μ + φᵀP(k−1)φ).
    Directional,
}

/// Upper bound on the covariance trace (hence on its largest eigenvalue,
/// since P is positive definite: λ_max ≤ tr P).
///
/// When the forgetting step would push tr P(k) above the ceiling, the
/// effective forgetting factor is raised towards 1 just enough to land on the
/// ceiling (and to 1 if the measurement update alone already exceeds it):
/// "forget only while there is room". The step is then an exact RLS update,
/// Koivo–Guo (11)–(12), with the forgetting factor μ_eff ∈ [μ, 1] for which
/// tr P(k) = ceiling (the positive root of a quadratic; docs/estimation.md),
/// reported in
/// [`UpdateReport::effective_forgetting`](crate::UpdateReport::effective_forgetting).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum TraceCeiling {
    /// No ceiling (paper-literal).
    None,
    /// Ceiling = factor × tr P(0). The default is 1.0: the covariance never
    /// exceeds its initial size, which was chosen as "large" by the user.
    RelativeToInitial(f64),
    /// An absolute ceiling on tr P.
    Absolute(f64),
}

/// When to reset the covariance to P(0) (covariance resetting).
///
/// Resetting restores alertness after the covariance has collapsed (long,
/// rich excitation with μ close to 1) or after an abrupt change signalled by a
/// large prediction error. The estimate θ̂ is kept.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ResetPolicy {
    /// Reset every `n` applied updates.
    pub every: Option<u64>,
    /// Reset when tr P(k) falls below this value.
    pub trace_below: Option<f64>,
    /// Reset when |a-priori residual| exceeds this value (same units as the
    /// target).
    pub prior_residual_above: Option<f64>,
    /// On a numerical breakdown (a covariance pivot ≤ 0, or an overflow that
    /// would make P or θ̂ non-finite) reset P to P(0) instead of refusing all
    /// further updates. The offending sample is always skipped.
    pub on_breakdown: bool,
}

/// The guard configuration of one estimator.
///
/// Per-parameter projection bounds are set on the estimator itself
/// ([`RecursiveEstimator::set_bound`](crate::RecursiveEstimator::set_bound)),
/// because they have one entry per parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guards {
    /// How old information is discounted.
    pub forgetting: Forgetting,
    /// Bounded covariance.
    pub trace_ceiling: TraceCeiling,
    /// Covariance resetting.
    pub reset: ResetPolicy,
}

impl Default for Guards {
    /// Safe defaults that never blow up: exponential forgetting as in the
    /// paper, the trace of P capped at tr P(0), reset to P(0) on a numerical
    /// breakdown. With these, 10⁶ samples of zero excitation leave P bounded,
    /// symmetric and positive definite (tested).
    fn default() -> Self {
        Self {
            forgetting: Forgetting::Exponential,
            trace_ceiling: TraceCeiling::RelativeToInitial(1.0),
            reset: ResetPolicy {
                on_breakdown: true,
                ..ResetPolicy::default()
            },
        }
    }
}

impl Guards {
    /// Paper-literal Koivo–Guo (11)–(12): exponential forgetting, no ceiling,
    /// no resetting. Non-finite input is still skipped, and an overflow is
    /// still detected and reported (the sample is refused, never turned into
    /// NaN), but nothing prevents the μ⁻ᵏ growth that leads to it.
    pub fn none() -> Self {
        Self {
            forgetting: Forgetting::Exponential,
            trace_ceiling: TraceCeiling::None,
            reset: ResetPolicy::default(),
        }
    }

    /// The defaults with directional forgetting instead of exponential.
    pub fn directional() -> Self {
        Self {
            forgetting: Forgetting::Directional,
            ..Self::default()
        }
    }

    /// Builder: replace the forgetting mode.
    pub fn with_forgetting(mut self, forgetting: Forgetting) -> Self {
        self.forgetting = forgetting;
        self
    }

    /// Builder: replace the trace ceiling.
    pub fn with_trace_ceiling(mut self, ceiling: TraceCeiling) -> Self {
        self.trace_ceiling = ceiling;
        self
    }

    /// Builder: replace the reset policy.
    pub fn with_reset(mut self, reset: ResetPolicy) -> Self {
        self.reset = reset;
        self
    }

    /// Check the settings; returns the absolute trace ceiling for an initial
    /// trace `trace0` (`f64::INFINITY` when there is none).
    pub(crate) fn resolve_ceiling(&self, trace0: f64) -> Result<f64, EstimationError> {
        let positive = |what, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(EstimationError::InvalidSetting { what, value: v })
            }
        };
        if let Some(t) = self.reset.trace_below {
            positive("reset trace threshold", t)?;
        }
        if let Some(t) = self.reset.prior_residual_above {
            positive("reset residual threshold", t)?;
        }
        if self.reset.every == Some(0) {
            return Err(EstimationError::InvalidSetting {
                what: "reset period",
                value: 0.0,
            });
        }
        match self.trace_ceiling {
            TraceCeiling::None => Ok(f64::INFINITY),
            TraceCeiling::RelativeToInitial(f) => Ok(positive("trace ceiling factor", f)? * trace0),
            TraceCeiling::Absolute(c) => positive("trace ceiling", c),
        }
    }
}

/// A projection constraint on one parameter: after each update the estimate
/// is clipped into `[lower, upper]` (Euclidean projection onto a box).
///
/// The self-tuning controller of Koivo–Guo (24) divides by b̂⁰; keep it away
/// from zero with its known sign using [`ParamBound::at_least`] (positive
/// gain) or [`ParamBound::at_most`] (negative gain).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamBound {
    /// Lower bound (may be −∞).
    pub lower: f64,
    /// Upper bound (may be +∞).
    pub upper: f64,
}

impl ParamBound {
    /// No constraint.
    pub const FREE: Self = Self {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
    };

    /// `lower ≤ θ ≤ upper`.
    pub fn interval(lower: f64, upper: f64) -> Self {
        Self { lower, upper }
    }

    /// `θ ≥ floor` — a positive sign with a floor when `floor > 0`.
    pub fn at_least(floor: f64) -> Self {
        Self {
            lower: floor,
            upper: f64::INFINITY,
        }
    }

    /// `θ ≤ ceiling` — a negative sign with a margin when `ceiling < 0`.
    pub fn at_most(ceiling: f64) -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: ceiling,
        }
    }

    pub(crate) fn validate(&self, index: usize) -> Result<(), EstimationError> {
        if self.lower.is_nan() || self.upper.is_nan() || self.lower > self.upper {
            return Err(EstimationError::EmptyBound {
                index,
                lower: self.lower,
                upper: self.upper,
            });
        }
        if self.lower == f64::INFINITY || self.upper == f64::NEG_INFINITY {
            return Err(EstimationError::EmptyBound {
                index,
                lower: self.lower,
                upper: self.upper,
            });
        }
        Ok(())
    }

    /// Clip `x` into the bound. Returns the clipped value and whether it moved.
    #[inline]
    pub fn project(&self, x: f64) -> (f64, bool) {
        if x < self.lower {
            (self.lower, true)
        } else if x > self.upper {
            (self.upper, true)
        } else {
            (x, false)
        }
    }
}

impl Default for ParamBound {
    fn default() -> Self {
        Self::FREE
    }
}
