//! Structured multi-output estimation for the block-MIMO self-tuning
//! controller, Koivo–Guo (25)–(28).
//!
//! Each output i regresses on its own subset S_i of the shared regressor
//! φ(k−1); the entries outside S_i are structural zeros of Θ, stored as exact
//! zeros and never estimated. Because the least-squares cost
//! Σ_k Σ_i (y_i(k) − θ_iᵀ φ_{S_i}(k−1))² separates over outputs, one small
//! RLS per output on φ_{S_i} is the *exact* structured least-squares
//! estimator, not an approximation; each output therefore has its own
//! |S_i| × |S_i| covariance (a shared P is impossible when the subsets
//! differ, as they do for the diagonal B matrices of (25)).

use crate::common::{check_index, check_len};
use crate::error::EstimationError;
use crate::guards::ParamBound;
use crate::report::{EstimatorStats, SkipReason, UpdateReport, UpdateStatus};
use crate::traits::{EstimatorDiagnostics, MultiOutputDiagnostics, MultiOutputEstimator, RecursiveEstimator};

/// Number of regressor entries of the block model (28):
/// φ(k−1) = [v(k−2) (6); u(k−1) (6); u(k−2) (6); 1].
pub const KOIVO_GUO_BLOCK_REGRESSORS: usize = 19;

/// Number of outputs (joint velocities) of the block model (26).
pub const KOIVO_GUO_BLOCK_OUTPUTS: usize = 6;

/// Free parameters per output in the block model: the 3 entries of its row
/// of the group's A2 block, b⁰ᵢ, b¹ᵢ and hᵢ (36 in all, Koivo–Guo (27)).
pub const KOIVO_GUO_BLOCK_PARAMS_PER_OUTPUT: usize = 6;

/// Regressor indices of output `i` (0-based joint) in the block model (28),
/// in the order of its local parameter vector
/// [A2(i, 3g), A2(i, 3g+1), A2(i, 3g+2), b⁰ᵢ, b¹ᵢ, hᵢ], where g = i / 3 is the
/// joint's group (positioning joints 1–3, orientation joints 4–6).
///
/// Returns `None` for `i ≥ 6`.
pub fn koivo_guo_block_selection(output: usize) -> Option<[usize; 6]> {
    (output < KOIVO_GUO_BLOCK_OUTPUTS).then(|| {
        let g = 3 * (output / 3);
        [g, g + 1, g + 2, 6 + output, 12 + output, 18]
    })
}

/// Per-output estimators on regressor subsets, behind the
/// [`MultiOutputEstimator`] trait.
///
/// Generic over the single-output estimator `E` (covariance or UD form,
/// fixed or dynamic size, or a user's own [`RecursiveEstimator`]), so each
/// output keeps its own guards, forgetting and projection bounds. Non-finite
/// entries only skip the outputs whose subset contains them; the per-output
/// reports are [`output_report`](Self::output_report) (when `E` also
/// implements [`EstimatorDiagnostics`]). No allocation per update.
#[derive(Debug, Clone)]
pub struct StructuredRls<E: RecursiveEstimator> {
    n_regressors: usize,
    selections: Vec<Vec<usize>>,
    estimators: Vec<E>,
    /// Θ̂ column-major, n_regressors × m, structural zeros exactly zero.
    theta: Vec<f64>,
    sub: Vec<f64>,
    /// Per-output status of the last update, regressor indices in the full φ.
    status: Vec<UpdateStatus>,
    updated: bool,
}

impl<E: RecursiveEstimator> StructuredRls<E> {
    /// Build from (selection, estimator) pairs, one per output. Each
    /// selection lists distinct regressor indices `< n_regressors`, in the
    /// order of that estimator's parameters.
    pub fn new(n_regressors: usize, outputs: Vec<(Vec<usize>, E)>) -> Result<Self, EstimationError> {
        if outputs.is_empty() || n_regressors == 0 {
            return Err(EstimationError::DimensionMismatch {
                what: "structured outputs",
                expected: 1,
                got: 0,
            });
        }
        let m = outputs.len();
        let mut selections = Vec::with_capacity(m);
        let mut estimators = Vec::with_capacity(m);
        let mut max_len = 0;
        for (sel, est) in outputs {
            check_selection(&sel, n_regressors, est.n_params())?;
            max_len = max_len.max(sel.len());
            selections.push(sel);
            estimators.push(est);
        }
        let mut me = Self {
            n_regressors,
            selections,
            estimators,
            theta: vec![0.0; n_regressors * m],
            sub: vec![0.0; max_len],
            status: vec![UpdateStatus::Applied; m],
            updated: false,
        };
        me.sync();
        Ok(me)
    }

    /// The Koivo–Guo block model (25)–(28): 19 regressors, 6 outputs, 36 free
    /// parameters. `make(i, θ̂ᵢ(0))` builds the estimator of output `i` from
    /// the paper's initial estimate (A2 = I inside the group, B0 = B1 = 0,
    /// h = 0), in the local order of [`koivo_guo_block_selection`]; set the
    /// b⁰ᵢ floor (local index 3) there.
    pub fn koivo_guo_block<F>(mut make: F) -> Result<Self, EstimationError>
    where
        F: FnMut(usize, [f64; 6]) -> Result<E, EstimationError>,
    {
        let mut outputs = Vec::with_capacity(KOIVO_GUO_BLOCK_OUTPUTS);
        for i in 0..KOIVO_GUO_BLOCK_OUTPUTS {
            let sel = koivo_guo_block_selection(i).unwrap_or_default();
            let mut theta0 = [0.0; 6];
            theta0[i % 3] = 1.0;
            outputs.push((sel.to_vec(), make(i, theta0)?));
        }
        Self::new(KOIVO_GUO_BLOCK_REGRESSORS, outputs)
    }

    /// The estimator of output `i`.
    pub fn output(&self, i: usize) -> Option<&E> {
        self.estimators.get(i)
    }

    /// Mutable access to the estimator of output `i` (set bounds, reset).
    /// Call [`sync`](Self::sync) after changing its parameters directly.
    pub fn output_mut(&mut self, i: usize) -> Option<&mut E> {
        self.estimators.get_mut(i)
    }

    /// Refresh the full Θ̂ from the per-output estimators.
    pub fn sync(&mut self) {
        for i in 0..self.estimators.len() {
            self.scatter(i);
        }
    }

    /// Regressor indices of output `i`.
    pub fn selection(&self, i: usize) -> Option<&[usize]> {
        self.selections.get(i).map(Vec::as_slice)
    }

    /// Total number of free (estimated) parameters, Σ |S_i|.
    pub fn n_free_parameters(&self) -> usize {
        self.selections.iter().map(Vec::len).sum()
    }

    fn scatter(&mut self, i: usize) {
        let p = self.n_regressors;
        let th = self.estimators[i].parameters();
        for (k, &j) in self.selections[i].iter().enumerate() {
            self.theta[j + i * p] = th[k];
        }
    }
}

impl<E: RecursiveEstimator + EstimatorDiagnostics> StructuredRls<E> {
    /// The report of output `i` in the last update (`None` before the first
    /// update or for `i` out of range), regressor indices in the full φ.
    pub fn output_report(&self, i: usize) -> Option<UpdateReport> {
        if !self.updated {
            return None;
        }
        let mut rep = self.estimators.get(i)?.last_report()?;
        rep.status = self.status[i];
        Some(rep)
    }
}

fn check_selection(sel: &[usize], n: usize, n_params: usize) -> Result<(), EstimationError> {
    if sel.len() != n_params {
        return Err(EstimationError::DimensionMismatch {
            what: "regressor selection",
            expected: n_params,
            got: sel.len(),
        });
    }
    for (k, &j) in sel.iter().enumerate() {
        if j >= n {
            return Err(EstimationError::IndexOutOfRange {
                what: "regressor",
                index: j,
                len: n,
            });
        }
        if sel[..k].contains(&j) {
            return Err(EstimationError::InvalidSetting {
                what: "duplicate regressor index in selection",
                value: j as f64,
            });
        }
    }
    Ok(())
}

impl<E: RecursiveEstimator> MultiOutputEstimator for StructuredRls<E> {
    fn n_regressors(&self) -> usize {
        self.n_regressors
    }

    fn n_outputs(&self) -> usize {
        self.estimators.len()
    }

    fn update(&mut self, phi: &[f64], y: &[f64]) -> Result<UpdateStatus, EstimationError> {
        let (p, m) = (self.n_regressors, self.estimators.len());
        check_len("regressor", p, phi.len())?;
        check_len("targets", m, y.len())?;
        let mut overall = UpdateStatus::Applied;
        let outputs = self
            .estimators
            .iter_mut()
            .zip(&self.selections)
            .zip(self.theta.chunks_exact_mut(p))
            .zip(y.iter().zip(self.status.iter_mut()));
        for (i, (((est, sel), column), (&yi, last))) in outputs.enumerate() {
            let sub = &mut self.sub[..sel.len()];
            for (s, &j) in sub.iter_mut().zip(sel) {
                *s = phi[j];
            }
            // Report indices in the full φ and the output's own index, not
            // the subset's.
            let status = match est.update(sub, yi)? {
                UpdateStatus::Applied => {
                    for (&j, &t) in sel.iter().zip(est.parameters()) {
                        column[j] = t;
                    }
                    UpdateStatus::Applied
                }
                UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index }) => {
                    UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index: sel[index] })
                }
                UpdateStatus::Skipped(SkipReason::NonFiniteTarget { .. }) => {
                    UpdateStatus::Skipped(SkipReason::NonFiniteTarget { output: i })
                }
                skipped => skipped,
            };
            *last = status;
            if overall == UpdateStatus::Applied {
                overall = status;
            }
        }
        self.updated = true;
        Ok(overall)
    }

    fn parameters(&self) -> &[f64] {
        &self.theta
    }

    fn set_bound(
        &mut self,
        regressor: usize,
        output: usize,
        bound: ParamBound,
    ) -> Result<(), EstimationError> {
        check_index("output", output, self.estimators.len())?;
        let Some(local) = self.selections[output].iter().position(|&j| j == regressor) else {
            return Err(EstimationError::InvalidSetting {
                what: "bound on a structural zero (regressor index)",
                value: regressor as f64,
            });
        };
        self.estimators[output].set_bound(local, bound)?;
        self.scatter(output);
        Ok(())
    }

    fn reset(&mut self) {
        for e in &mut self.estimators {
            e.reset();
        }
        self.sync();
        self.status.fill(UpdateStatus::Applied);
        self.updated = false;
    }
}

impl<E: RecursiveEstimator + EstimatorDiagnostics> MultiOutputDiagnostics for StructuredRls<E> {
    /// The outputs' reports combined: status `Applied` if every output was
    /// updated, else the first output's reason for skipping; over the
    /// updated outputs, the residuals of largest magnitude, the largest
    /// excitation, the smallest effective forgetting factor and any guard
    /// activity.
    fn last_report(&self) -> Option<UpdateReport> {
        if !self.updated {
            return None;
        }
        let mut agg = UpdateReport {
            status: UpdateStatus::Applied,
            prior_residual: 0.0,
            posterior_residual: 0.0,
            excitation: 0.0,
            effective_forgetting: 1.0,
            ceiling_active: false,
            projected: false,
            covariance_reset: false,
        };
        for (i, &status) in self.status.iter().enumerate() {
            if status != UpdateStatus::Applied {
                if agg.status == UpdateStatus::Applied {
                    agg.status = status;
                }
                continue;
            }
            let Some(rep) = self.estimators[i].last_report() else {
                continue;
            };
            if rep.prior_residual.abs() > agg.prior_residual.abs() {
                agg.prior_residual = rep.prior_residual;
            }
            if rep.posterior_residual.abs() > agg.posterior_residual.abs() {
                agg.posterior_residual = rep.posterior_residual;
            }
            agg.excitation = agg.excitation.max(rep.excitation);
            agg.effective_forgetting = agg.effective_forgetting.min(rep.effective_forgetting);
            agg.ceiling_active |= rep.ceiling_active;
            agg.projected |= rep.projected;
            agg.covariance_reset |= rep.covariance_reset;
        }
        Some(agg)
    }

    fn stats(&self) -> EstimatorStats {
        let mut s = EstimatorStats::default();
        for e in &self.estimators {
            let t = e.stats();
            s.applied += t.applied;
            s.skipped_non_finite += t.skipped_non_finite;
            s.breakdowns += t.breakdowns;
            s.ceiling_hits += t.ceiling_hits;
            s.projections += t.projections;
            s.resets += t.resets;
        }
        s
    }

    fn prior_residual(&self, output: usize) -> Option<f64> {
        self.output_report(output)
            .filter(UpdateReport::is_applied)
            .map(|r| r.prior_residual)
    }

    fn posterior_residual(&self, output: usize) -> Option<f64> {
        self.output_report(output)
            .filter(UpdateReport::is_applied)
            .map(|r| r.posterior_residual)
    }
}
