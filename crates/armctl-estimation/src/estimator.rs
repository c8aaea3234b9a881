//! The one recursive least-squares estimator type, [`Rls<D, F, O>`], over
//! three axes: size `D` (nalgebra `Const<N>` on the stack and `no_std`, or
//! `Dyn` on the heap, allocated once), covariance form `F` ([`Covariance`],
//! P itself, or [`UdFactors`], Bierman's P = U D Uᵀ) and output shape `O`
//! ([`Single`], or [`Outputs<M>`]: m outputs sharing φ and P, θ is p × m).
//! Construction, validation, bounds, accessors and the trait impls are
//! written once here; the update path is in `update.rs`, the form-specific
//! kernels in `covariance.rs` and `ud.rs`.

use core::fmt::Debug;
use core::marker::PhantomData;

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OMatrix, OVector, U1};

use crate::common::{check_index, check_len, Core};
use crate::error::EstimationError;
use crate::guards::{Guards, ParamBound};
use crate::linalg::{check_symmetric, first_non_finite, udu_factor};
use crate::report::{EstimatorStats, UpdateReport, UpdateStatus};
use crate::traits::{EstimatorDiagnostics, MultiOutputDiagnostics, MultiOutputEstimator, RecursiveEstimator};

pub use crate::covariance::Covariance;
pub use crate::ud::UdFactors;

/// How the covariance P(k) is stored and propagated: [`Covariance`] (P
/// itself) or [`UdFactors`] (Bierman's U D Uᵀ). Sealed: the update path
/// relies on each form implementing exactly Koivo–Guo (11)–(12) with the
/// shared guard plan.
pub trait CovarianceForm<D: Dim>: Clone + Debug + form::FormOps<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
}

/// How many outputs share the regressor and the covariance: [`Single`] or
/// [`Outputs<M>`]. Sealed.
pub trait OutputShape: Clone + Debug + form::SealedShape {
    /// The number of columns of θ (nalgebra `U1` for one output).
    type Dim: Dim;
}

/// One output: θ is a p-vector ([`RecursiveEstimator`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Single;

/// `M` outputs sharing one regressor and one covariance: θ is p × m
/// ([`MultiOutputEstimator`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outputs<M: Dim>(PhantomData<M>);

impl OutputShape for Single {
    type Dim = U1;
}
impl<M: Dim> OutputShape for Outputs<M> {
    type Dim = M;
}

/// The operations the update path needs from a covariance form. A public
/// trait in a private module: nameable by the crate only (sealed).
pub(crate) mod form {
    use nalgebra::allocator::Allocator;
    use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector};

    use crate::linalg::Plan;

    pub trait SealedShape {}
    impl SealedShape for super::Single {}
    impl<M: Dim> SealedShape for super::Outputs<M> {}

    pub trait FormOps<D: Dim>: Sized
    where
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        /// From a validated P(0) and its factors P(0) = U diag(d) Uᵀ.
        fn from_initial(p0: OMatrix<f64, D, D>, u: OMatrix<f64, D, D>, d: OVector<f64, D>) -> Self;
        /// g = P(k−1)φ into scratch; returns (r = φᵀg, tr P(k−1)).
        fn gain(&mut self, phi: &[f64]) -> (f64, f64);
        /// gᵀg of the last [`gain`](Self::gain) (summed in index order).
        fn gg(&self) -> f64;
        /// The g of the last [`gain`](Self::gain).
        fn g(&self) -> &[f64];
        /// Whether the step `plan` keeps P positive definite and finite and
        /// `step_bound · gᵢ` finite (the largest θ̂ increment). Leaves P(k−1)
        /// as it is (a form may prepare the candidate P(k) in scratch).
        fn precheck(&mut self, plan: &Plan, step_bound: f64) -> bool;
        /// Apply the covariance step `plan`; only ever called right after a
        /// successful [`precheck`](Self::precheck) of the same plan.
        /// Returns `true` if the result left the positive finite range and
        /// was replaced by P(0).
        fn commit(&mut self, plan: &Plan) -> bool;
        /// tr P(k).
        fn trace(&self) -> f64;
        /// P(k)[i, j], in range.
        fn entry(&self, i: usize, j: usize) -> f64;
        /// P ← P(0).
        fn restore(&mut self);
    }
}

/// Recursive least squares with forgetting, Koivo–Guo (11)–(12), with guards.
///
/// Model: y(k) = Θᵀ φ(k−1) + e(k) (Koivo–Guo (9)). Each update performs
///
/// ```text
/// θ̂(k) = θ̂(k−1) + P(k) φ(k−1) [y(k) − θ̂ᵀ(k−1) φ(k−1)]                 (11)
/// P(k)  = (1/μ) [P(k−1) − P(k−1) φ φᵀ P(k−1) / (μ + φᵀ P(k−1) φ)]      (12)
/// ```
///
/// (note (11) uses the *updated* P(k)), followed by the guards of
/// [`Guards`] and the projection bounds. No allocation per update.
///
/// Use the aliases: [`FixedRls<N>`] / [`DynRls`] (covariance form, one
/// output), [`FixedUdRls<N>`] / [`DynUdRls`] (UD form), [`MultiRls`] /
/// [`FixedMultiRls`] / [`DynMultiRls`] (m outputs sharing φ and P).
#[derive(Debug, Clone)]
pub struct Rls<D: Dim, F = Covariance<D>, O: OutputShape = Single>
where
    F: CovarianceForm<D>,
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, O::Dim> + Allocator<O::Dim>,
{
    pub(crate) core: Core,
    pub(crate) form: F,
    pub(crate) theta: OMatrix<f64, D, O::Dim>,
    pub(crate) theta0: OMatrix<f64, D, O::Dim>,
    pub(crate) lower: OMatrix<f64, D, O::Dim>,
    pub(crate) upper: OMatrix<f64, D, O::Dim>,
    /// Some bound is not `ParamBound::FREE` (else projection is skipped).
    pub(crate) bounded: bool,
    /// A-priori and a-posteriori residuals of the last applied update.
    pub(crate) prior: OVector<f64, O::Dim>,
    pub(crate) post: OVector<f64, O::Dim>,
    pub(crate) shape: PhantomData<O>,
}

/// Bierman UD-form RLS (same interface, update and guards as [`Rls`]).
pub type UdRls<D> = Rls<D, UdFactors<D>>;

/// Fixed-size covariance-form RLS with `N` parameters (no heap, `no_std`).
pub type FixedRls<const N: usize> = Rls<Const<N>>;

/// Run-time-size covariance-form RLS (heap storage allocated once).
#[cfg(feature = "std")]
pub type DynRls = Rls<nalgebra::Dyn>;

/// Fixed-size UD-form RLS with `N` parameters (no heap, `no_std`).
pub type FixedUdRls<const N: usize> = UdRls<Const<N>>;

/// Run-time-size UD-form RLS.
#[cfg(feature = "std")]
pub type DynUdRls = UdRls<nalgebra::Dyn>;

/// Multi-output RLS, covariance form, shared P: Koivo–Guo (11)–(12) with θ a
/// p × m matrix ("all outputs that share one regressor share one P"). Column
/// i of θ̂ is the parameter vector of output i; every column gets the same
/// gain P(k)φ(k−1). A non-finite target in any output skips the whole sample
/// (the outputs share P, so updating only some would make P inconsistent).
pub type MultiRls<P, M> = Rls<P, Covariance<P>, Outputs<M>>;

/// Fixed-size shared-covariance multi-output RLS: `P` regressors, `M`
/// outputs.
pub type FixedMultiRls<const P: usize, const M: usize> = MultiRls<Const<P>, Const<M>>;

/// Run-time-size shared-covariance multi-output RLS.
#[cfg(feature = "std")]
pub type DynMultiRls = MultiRls<nalgebra::Dyn, nalgebra::Dyn>;

impl<D: Dim, F: CovarianceForm<D>, O: OutputShape> Rls<D, F, O>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, O::Dim> + Allocator<O::Dim>,
{
    /// Build with initial estimate Θ̂(0) (p × m; a p-vector for one output)
    /// and P(0) = `p0_scale` · I (the paper uses 10⁴).
    ///
    /// Errors: `p0_scale` not finite and positive, and those of
    /// [`with_covariance`](Self::with_covariance).
    pub fn new(
        mu: f64,
        theta0: OMatrix<f64, D, O::Dim>,
        p0_scale: f64,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        if !(p0_scale.is_finite() && p0_scale > 0.0) {
            return Err(EstimationError::NotPositiveDefinite {
                index: 0,
                value: p0_scale,
            });
        }
        let (dim, _) = theta0.shape_generic();
        let p0 = OMatrix::<f64, D, D>::from_diagonal_element_generic(dim, dim, p0_scale);
        Self::with_covariance(mu, theta0, p0, guards)
    }

    /// Build with a full initial covariance P(0) (symmetric to a relative
    /// 1e-12, then symmetrised exactly; positive definite, checked by a
    /// UDUᵀ factorisation with a relative pivot test).
    ///
    /// Errors: no parameters or outputs, P(0) of the wrong size, a
    /// non-finite Θ̂(0), μ ∉ (0, 1], P(0) not symmetric or not positive
    /// definite, invalid guard settings.
    pub fn with_covariance(
        mu: f64,
        theta0: OMatrix<f64, D, O::Dim>,
        mut p0: OMatrix<f64, D, D>,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        let (dim, outs) = theta0.shape_generic();
        if theta0.nrows() == 0 || theta0.ncols() == 0 {
            return Err(EstimationError::DimensionMismatch {
                what: "initial estimate",
                expected: 1,
                got: 0,
            });
        }
        check_len("initial covariance rows", theta0.nrows(), p0.nrows())?;
        check_len("initial covariance columns", theta0.nrows(), p0.ncols())?;
        if let Some(i) = first_non_finite(theta0.as_slice()) {
            return Err(EstimationError::InvalidSetting {
                what: "initial estimate",
                value: theta0.as_slice()[i],
            });
        }
        check_symmetric(&mut p0)?;
        let mut u = p0.clone();
        let mut d = OVector::<f64, D>::zeros_generic(dim, U1);
        udu_factor(&p0, &mut u, &mut d)?;
        let core = Core::new(mu, guards, p0.trace())?;
        Ok(Self {
            core,
            form: F::from_initial(p0, u, d),
            theta: theta0.clone(),
            theta0,
            lower: OMatrix::from_element_generic(dim, outs, f64::NEG_INFINITY),
            upper: OMatrix::from_element_generic(dim, outs, f64::INFINITY),
            bounded: false,
            prior: OVector::zeros_generic(outs, U1),
            post: OVector::zeros_generic(outs, U1),
            shape: PhantomData,
        })
    }

    /// The current estimate Θ̂(k) (a p-vector for one output, p × m else).
    pub fn theta(&self) -> &OMatrix<f64, D, O::Dim> {
        &self.theta
    }

    /// Overwrite Θ̂ (column-major p × m; length p for one output), then
    /// project onto the bounds. The covariance is kept.
    pub fn set_parameters(&mut self, theta: &[f64]) -> Result<(), EstimationError> {
        check_len("parameters", self.theta.len(), theta.len())?;
        if let Some(i) = first_non_finite(theta) {
            return Err(EstimationError::InvalidSetting {
                what: "parameter value",
                value: theta[i],
            });
        }
        self.theta.as_mut_slice().copy_from_slice(theta);
        self.project();
        Ok(())
    }

    /// Reset P to P(0), keeping Θ̂ (covariance resetting by hand; counted in
    /// the stats).
    pub fn reset_covariance(&mut self) {
        self.form.restore();
        self.core.stats.resets += 1;
    }

    /// The nominal forgetting factor μ.
    pub fn forgetting_factor(&self) -> f64 {
        self.core.mu
    }

    /// The guard configuration.
    pub fn guards(&self) -> &Guards {
        &self.core.guards
    }

    /// The absolute trace ceiling in force (∞ if none).
    pub fn trace_ceiling(&self) -> f64 {
        self.core.forget.ceiling
    }

    /// tr P(k).
    pub fn covariance_trace(&self) -> f64 {
        self.form.trace()
    }

    /// P(k)[row, col] (`None` if out of range).
    pub fn covariance_entry(&self, row: usize, col: usize) -> Option<f64> {
        let n = self.theta.nrows();
        (row < n && col < n).then(|| self.form.entry(row, col))
    }

    /// Running counters.
    pub fn stats(&self) -> EstimatorStats {
        self.core.stats
    }

    /// Report of the last update (`None` before the first one and after a
    /// reset).
    pub fn last_report(&self) -> Option<UpdateReport> {
        self.core.last
    }

    /// Clip Θ̂ into the box; returns whether anything moved. Written as
    /// selects (x < lower ? lower : x, then > upper) so it vectorises; the
    /// same result as [`ParamBound::project`] entry by entry. Skipped while
    /// every bound is free.
    #[inline]
    pub(crate) fn project(&mut self) -> bool {
        if !self.bounded {
            return false;
        }
        let mut moved = 0u8;
        for ((t, &lower), &upper) in self
            .theta
            .as_mut_slice()
            .iter_mut()
            .zip(self.lower.as_slice())
            .zip(self.upper.as_slice())
        {
            let x = *t;
            let below = x < lower;
            let above = x > upper;
            *t = if below {
                lower
            } else if above {
                upper
            } else {
                x
            };
            moved |= (below | above) as u8;
        }
        moved != 0
    }

    /// Set the bound of the entry at column-major `index` and project it.
    fn set_bound_at(
        &mut self,
        index: usize,
        bound: ParamBound,
        report_index: usize,
    ) -> Result<(), EstimationError> {
        bound.validate(report_index)?;
        self.lower[index] = bound.lower;
        self.upper[index] = bound.upper;
        self.bounded = self.lower.iter().any(|&l| l > f64::NEG_INFINITY)
            || self.upper.iter().any(|&u| u < f64::INFINITY);
        let t = &mut self.theta[index];
        *t = bound.project(*t).0;
        Ok(())
    }

    fn bound_at(&self, index: usize) -> ParamBound {
        ParamBound {
            lower: self.lower[index],
            upper: self.upper[index],
        }
    }

    fn reset_all(&mut self) {
        self.theta.copy_from(&self.theta0);
        self.project();
        self.form.restore();
        self.prior.fill(0.0);
        self.post.fill(0.0);
        self.core.stats = EstimatorStats::default();
        self.core.last = None;
    }
}

impl<const N: usize, F: CovarianceForm<Const<N>>> Rls<Const<N>, F, Single> {
    /// Convenience constructor from an array: P(0) = `p0_scale` · I.
    pub fn from_array(
        mu: f64,
        theta0: [f64; N],
        p0_scale: f64,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        Self::new(mu, OVector::<f64, Const<N>>::from(theta0), p0_scale, guards)
    }
}

#[cfg(feature = "std")]
impl<F: CovarianceForm<nalgebra::Dyn>> Rls<nalgebra::Dyn, F, Single> {
    /// Convenience constructor from a slice: P(0) = `p0_scale` · I, the
    /// number of parameters is `theta0.len()` (at least 1).
    pub fn from_slice(
        mu: f64,
        theta0: &[f64],
        p0_scale: f64,
        guards: Guards,
    ) -> Result<Self, EstimationError> {
        Self::new(mu, nalgebra::DVector::from_column_slice(theta0), p0_scale, guards)
    }
}

impl<D: Dim, F: CovarianceForm<D>> RecursiveEstimator for Rls<D, F, Single>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn n_params(&self) -> usize {
        self.theta.nrows()
    }

    fn parameters(&self) -> &[f64] {
        self.theta.as_slice()
    }

    #[inline]
    fn update(&mut self, phi: &[f64], y: f64) -> Result<UpdateStatus, EstimationError> {
        self.step(phi, core::slice::from_ref(&y))
    }

    fn set_bound(&mut self, index: usize, bound: ParamBound) -> Result<(), EstimationError> {
        check_index("parameter", index, self.theta.nrows())?;
        self.set_bound_at(index, bound, index)
    }

    fn reset(&mut self) {
        self.reset_all();
    }
}

impl<D: Dim, F: CovarianceForm<D>> EstimatorDiagnostics for Rls<D, F, Single>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn last_report(&self) -> Option<UpdateReport> {
        self.core.last
    }

    fn stats(&self) -> EstimatorStats {
        self.core.stats
    }

    fn forgetting_factor(&self) -> f64 {
        self.core.mu
    }

    fn guards(&self) -> &Guards {
        &self.core.guards
    }

    fn trace_ceiling(&self) -> f64 {
        self.core.forget.ceiling
    }

    fn bound(&self, index: usize) -> Option<ParamBound> {
        (index < self.theta.nrows()).then(|| self.bound_at(index))
    }

    fn covariance_trace(&self) -> f64 {
        self.form.trace()
    }

    fn covariance_entry(&self, row: usize, col: usize) -> Option<f64> {
        let n = self.theta.nrows();
        (row < n && col < n).then(|| self.form.entry(row, col))
    }
}

impl<D: Dim, F: CovarianceForm<D>, M: Dim> MultiOutputEstimator for Rls<D, F, Outputs<M>>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, M> + Allocator<M>,
{
    fn n_regressors(&self) -> usize {
        self.theta.nrows()
    }

    fn n_outputs(&self) -> usize {
        self.theta.ncols()
    }

    #[inline]
    fn update(&mut self, phi: &[f64], y: &[f64]) -> Result<UpdateStatus, EstimationError> {
        self.step(phi, y)
    }

    fn parameters(&self) -> &[f64] {
        self.theta.as_slice()
    }

    fn set_bound(
        &mut self,
        regressor: usize,
        output: usize,
        bound: ParamBound,
    ) -> Result<(), EstimationError> {
        let (n, m) = self.theta.shape();
        check_index("regressor", regressor, n)?;
        check_index("output", output, m)?;
        self.set_bound_at(regressor + output * n, bound, regressor)
    }

    fn reset(&mut self) {
        self.reset_all();
    }
}

impl<D: Dim, F: CovarianceForm<D>, M: Dim> MultiOutputDiagnostics for Rls<D, F, Outputs<M>>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, M> + Allocator<M>,
{
    fn last_report(&self) -> Option<UpdateReport> {
        self.core.last
    }

    fn stats(&self) -> EstimatorStats {
        self.core.stats
    }

    fn prior_residual(&self, output: usize) -> Option<f64> {
        self.core.last.filter(UpdateReport::is_applied)?;
        self.prior.as_slice().get(output).copied()
    }

    fn posterior_residual(&self, output: usize) -> Option<f64> {
        self.core.last.filter(UpdateReport::is_applied)?;
        self.post.as_slice().get(output).copied()
    }
}
