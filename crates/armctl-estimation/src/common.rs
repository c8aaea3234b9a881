//! State shared by every single-output estimator form: forgetting factor,
//! guards, projection bounds and counters.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

use crate::error::EstimationError;
use crate::guards::{Guards, ParamBound};
use crate::linalg::{abs, check_mu};
use crate::report::EstimatorStats;

#[derive(Debug, Clone)]
pub(crate) struct Core<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    pub mu: f64,
    pub guards: Guards,
    /// Absolute trace ceiling (∞ if none).
    pub ceiling: f64,
    pub lower: OVector<f64, D>,
    pub upper: OVector<f64, D>,
    pub stats: EstimatorStats,
}

impl<D: Dim> Core<D>
where
    DefaultAllocator: Allocator<D>,
{
    pub fn new(dim: D, mu: f64, guards: Guards, trace0: f64) -> Result<Self, EstimationError> {
        check_mu(mu)?;
        let ceiling = guards.resolve_ceiling(trace0)?;
        Ok(Self {
            mu,
            guards,
            ceiling,
            lower: OVector::from_element_generic(dim, nalgebra::U1, f64::NEG_INFINITY),
            upper: OVector::from_element_generic(dim, nalgebra::U1, f64::INFINITY),
            stats: EstimatorStats::default(),
        })
    }

    /// Clip θ̂ into the box; returns whether anything moved.
    #[inline]
    pub fn project(&self, theta: &mut OVector<f64, D>) -> bool {
        let mut moved = false;
        for i in 0..theta.len() {
            let b = ParamBound {
                lower: self.lower[i],
                upper: self.upper[i],
            };
            let (v, m) = b.project(theta[i]);
            theta[i] = v;
            moved |= m;
        }
        moved
    }

    pub fn set_bound(
        &mut self,
        index: usize,
        bound: ParamBound,
        theta: &mut OVector<f64, D>,
    ) -> Result<(), EstimationError> {
        let len = self.lower.len();
        if index >= len {
            return Err(EstimationError::IndexOutOfRange {
                what: "parameter",
                index,
                len,
            });
        }
        bound.validate(index)?;
        self.lower[index] = bound.lower;
        self.upper[index] = bound.upper;
        self.project(theta);
        Ok(())
    }

    pub fn bound(&self, index: usize) -> Option<ParamBound> {
        (index < self.lower.len()).then(|| ParamBound {
            lower: self.lower[index],
            upper: self.upper[index],
        })
    }

    /// Whether the reset policy asks for a reset after an applied update.
    #[inline]
    pub fn wants_reset(&self, prior_residual: f64, trace: f64) -> bool {
        let r = &self.guards.reset;
        if let Some(n) = r.every {
            if self.stats.applied % n == 0 {
                return true;
            }
        }
        if let Some(t) = r.trace_below {
            if trace < t {
                return true;
            }
        }
        if let Some(t) = r.prior_residual_above {
            if abs(prior_residual) > t {
                return true;
            }
        }
        false
    }
}

/// Check a regressor slice against the dimension.
#[inline]
pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), EstimationError> {
    if expected == got {
        Ok(())
    } else {
        Err(EstimationError::DimensionMismatch { what, expected, got })
    }
}
