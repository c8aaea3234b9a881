//! Offline identification of rigid-body (and drive) parameters from the
//! joint-torque regressor τ = Y(q, q̇, q̈) π of `armctl-dynamics` (feature
//! `identification`):
//!
//! * [`IdentificationData`] — stacks Y and τ of measured samples;
//! * [`BaseParameters`] — the identifiable combinations β = K π, by QR with
//!   column pivoting, with the regrouping matrix K and names;
//! * [`least_squares`] — (weighted) LS on the base regressor with σ and %σ
//!   of every estimate and residuals per joint;
//! * [`ZeroPhaseLowPass`], [`joint_derivatives`] — q̇ and q̈ from measured q;
//! * [`physically_consistent_fit`] — every body's pseudo-inertia PSD.
//!
//! Design and the numbers measured with it: `docs/identification.md`.

mod base_parameters;
mod error;
mod filtering;
mod least_squares;
mod physical;

pub use base_parameters::{BaseParameterOptions, BaseParameters};
pub use error::IdentificationError;
pub use filtering::{central_difference, joint_derivatives, second_difference, ZeroPhaseLowPass};
pub use least_squares::{least_squares, LeastSquaresOptions, LsEstimate, Weighting};
pub use physical::{
    physically_consistent_fit, pseudo_inertia, pseudo_inertia_min_eigenvalues, PhysicalEstimate,
    PhysicalOptions,
};

use armctl_dynamics::{torque_regressor_into, Data, JointTerms, Model};
use nalgebra::DMatrix;

/// Samples (q, q̇, q̈, τ) stacked into W (rows s·n + j) and τ, for a model
/// and a choice of per-joint terms. Growing doubles the row capacity, so
/// pushing N samples costs O(N) copies; reserve with
/// [`IdentificationData::with_capacity`] when N is known.
#[derive(Debug, Clone)]
pub struct IdentificationData {
    model: Model,
    data: Data,
    terms: JointTerms,
    w: DMatrix<f64>,
    tau: Vec<f64>,
    samples: usize,
}

impl IdentificationData {
    /// Empty, for `model` with columns `terms.columns(model)`.
    pub fn new(model: &Model, terms: JointTerms) -> Self {
        Self::with_capacity(model, terms, 0)
    }

    /// Empty, with room for `samples` samples.
    pub fn with_capacity(model: &Model, terms: JointTerms, samples: usize) -> Self {
        IdentificationData {
            model: model.clone(),
            data: model.data(),
            terms,
            w: DMatrix::zeros(samples * model.nv(), terms.columns(model)),
            tau: Vec::with_capacity(samples * model.nv()),
            samples: 0,
        }
    }

    /// Adds one sample: the regressor at (q, q̇, q̈) and the measured τ.
    pub fn push(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &[f64],
    ) -> Result<(), IdentificationError> {
        let n = self.model.nv();
        if tau.len() != n {
            return Err(IdentificationError::DimensionMismatch {
                what: "torques per sample",
                expected: n,
                got: tau.len(),
            });
        }
        if let Some(j) = tau.iter().position(|x| !x.is_finite()) {
            return Err(IdentificationError::NonFiniteData {
                what: "torque",
                index: self.samples * n + j,
            });
        }
        let row = self.samples * n;
        if row + n > self.w.nrows() {
            let rows = (2 * self.w.nrows()).max(row + n).max(64 * n);
            let old = std::mem::replace(&mut self.w, DMatrix::zeros(0, 0));
            self.w = old.resize_vertically(rows, 0.0);
        }
        torque_regressor_into(
            &self.model,
            &mut self.data,
            q,
            qd,
            qdd,
            self.terms,
            self.w.rows_mut(row, n),
        )
        .map_err(|source| IdentificationError::Regressor {
            sample: self.samples,
            source,
        })?;
        self.tau.extend_from_slice(tau);
        self.samples += 1;
        Ok(())
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The per-joint terms of the columns.
    pub fn terms(&self) -> JointTerms {
        self.terms
    }
    /// Samples pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }
    /// The stacked regressor (samples · n rows).
    pub fn regressor(&self) -> DMatrix<f64> {
        self.w.rows(0, self.samples * self.model.nv()).into_owned()
    }
    /// The stacked torques.
    pub fn torques(&self) -> &[f64] {
        &self.tau
    }
    /// The full parameter vector of `model` for these columns: its
    /// [`Model::dynamic_parameters`], its armature, then `viscous` and
    /// `coulomb` (per joint, N m s/rad and N m) where the terms ask for them.
    pub fn parameters_of(
        model: &Model,
        terms: JointTerms,
        viscous: &[f64],
        coulomb: &[f64],
    ) -> Result<nalgebra::DVector<f64>, IdentificationError> {
        let n = model.nv();
        for (what, v) in [("viscous friction", viscous), ("Coulomb friction", coulomb)] {
            if v.len() != n {
                return Err(IdentificationError::DimensionMismatch {
                    what,
                    expected: n,
                    got: v.len(),
                });
            }
        }
        terms
            .parameters(model, viscous, coulomb)
            .map_err(|source| IdentificationError::Regressor { sample: 0, source })
    }
}
