//! Batch (offline) least squares on faer, for identification from a logged
//! experiment: Θ̂ = argmin Σ_k w_k ‖y(k) − Θᵀ φ(k−1)‖², w_k = μ^(N−1−k).
//!
//! Two solvers: Householder QR of Φ (robust, the default) and Cholesky of the
//! normal equations ΦᵀΦ Θ = ΦᵀY (faster, squares the condition number). Both
//! check conditioning first and return [`EstimationError::IllConditioned`]
//! instead of a meaningless answer. Used to validate the recursive
//! estimators (with μ = 1 and a large P(0) RLS converges to this solution)
//! and to compute initial estimates θ̂(0) for them.

use faer::linalg::solvers::{Solve, SolveLstsq};
use faer::{Mat, Side};

use crate::error::EstimationError;

/// Which factorisation solves the batch problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum BatchMethod {
    /// Householder QR of the (weighted) regressor matrix Φ. Conditioning
    /// check: cond₂(Φ) from the singular values of R.
    #[default]
    Qr,
    /// Cholesky (LLᵀ) of ΦᵀΦ. Conditioning check: cond₂(ΦᵀΦ) = cond₂(Φ)²
    /// from its eigenvalues.
    NormalEquations,
}

/// Options of [`BatchLeastSquares::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchOptions {
    /// The solver.
    pub method: BatchMethod,
    /// Largest acceptable 2-norm condition number of the matrix the solver
    /// factors (Φ for QR, ΦᵀΦ for the normal equations). Default 1e10: with
    /// f64 that leaves at least ~6 correct digits.
    pub max_condition: f64,
    /// Exponential weighting μ ∈ (0, 1] of old samples, w_k = μ^(N−1−k),
    /// matching RLS with forgetting factor μ. Default 1 (ordinary LS).
    pub forgetting: f64,
}

impl Default for BatchOptions {
    fn default() -> Self {
        Self {
            method: BatchMethod::Qr,
            max_condition: 1e10,
            forgetting: 1.0,
        }
    }
}

/// The result of a batch solve.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchSolution {
    /// Θ̂ column-major, p × m: entry (j, i) at `j + i·p`.
    pub theta: Vec<f64>,
    /// Number of regressor entries p.
    pub n_regressors: usize,
    /// Number of outputs m.
    pub n_outputs: usize,
    /// The condition number that was checked (see [`BatchOptions::max_condition`]).
    pub condition: f64,
    /// Root-mean-square residual of each output (unweighted), length m.
    pub rms_residual: Vec<f64>,
}

impl BatchSolution {
    /// Θ̂[regressor, output].
    pub fn parameter(&self, regressor: usize, output: usize) -> Option<f64> {
        (regressor < self.n_regressors && output < self.n_outputs)
            .then(|| self.theta[regressor + output * self.n_regressors])
    }

    /// The parameter vector of one output (column of Θ̂).
    pub fn output(&self, output: usize) -> Option<&[f64]> {
        (output < self.n_outputs)
            .then(|| &self.theta[output * self.n_regressors..(output + 1) * self.n_regressors])
    }
}

/// A logged experiment: rows of (φ(k−1), y(k)), collected with
/// [`push`](Self::push) or given at once with [`from_rows`](Self::from_rows).
#[derive(Debug, Clone, PartialEq)]
pub struct BatchLeastSquares {
    p: usize,
    m: usize,
    /// Row-major N × p.
    phi: Vec<f64>,
    /// Row-major N × m.
    y: Vec<f64>,
}

impl BatchLeastSquares {
    /// An empty problem with `n_regressors` regressor entries and
    /// `n_outputs` outputs.
    pub fn new(n_regressors: usize, n_outputs: usize) -> Result<Self, EstimationError> {
        if n_regressors == 0 || n_outputs == 0 {
            return Err(EstimationError::DimensionMismatch {
                what: "batch problem size",
                expected: 1,
                got: 0,
            });
        }
        Ok(Self {
            p: n_regressors,
            m: n_outputs,
            phi: Vec::new(),
            y: Vec::new(),
        })
    }

    /// From row-major data: `phi` is N × p, `y` is N × m. Non-finite entries
    /// are rejected with the sample index.
    pub fn from_rows(
        n_regressors: usize,
        n_outputs: usize,
        phi: Vec<f64>,
        y: Vec<f64>,
    ) -> Result<Self, EstimationError> {
        let mut me = Self::new(n_regressors, n_outputs)?;
        if phi.len() % n_regressors != 0 {
            return Err(EstimationError::DimensionMismatch {
                what: "regressor data (multiple of p)",
                expected: (phi.len() / n_regressors + 1) * n_regressors,
                got: phi.len(),
            });
        }
        let n = phi.len() / n_regressors;
        if y.len() != n * n_outputs {
            return Err(EstimationError::DimensionMismatch {
                what: "target data (N × m)",
                expected: n * n_outputs,
                got: y.len(),
            });
        }
        check_rows(&phi, n_regressors, &y, n_outputs, 0)?;
        me.phi = phi;
        me.y = y;
        Ok(me)
    }

    /// Append one sample.
    pub fn push(&mut self, phi: &[f64], y: &[f64]) -> Result<(), EstimationError> {
        crate::common::check_len("regressor", self.p, phi.len())?;
        crate::common::check_len("targets", self.m, y.len())?;
        check_rows(phi, self.p, y, self.m, self.len())?;
        self.phi.extend_from_slice(phi);
        self.y.extend_from_slice(y);
        Ok(())
    }

    /// Number of samples N.
    pub fn len(&self) -> usize {
        self.phi.len() / self.p
    }

    /// Whether no sample has been pushed.
    pub fn is_empty(&self) -> bool {
        self.phi.is_empty()
    }

    /// Solve for all outputs on the full regressor.
    pub fn solve(&self, options: BatchOptions) -> Result<BatchSolution, EstimationError> {
        let cols: Vec<usize> = (0..self.p).collect();
        let outs: Vec<usize> = (0..self.m).collect();
        let (theta, condition, rms) = self.solve_subset(&cols, &outs, options)?;
        Ok(self.solution(theta, condition, rms))
    }

    /// Structured solve (Koivo–Guo (25)–(28)): output i regresses only on
    /// the regressor indices `selections[i]`; all other entries of Θ̂ are
    /// exact zeros. Per output this is an independent LS problem, exactly
    /// what [`StructuredRls`](crate::StructuredRls) solves recursively.
    pub fn solve_structured(
        &self,
        selections: &[&[usize]],
        options: BatchOptions,
    ) -> Result<BatchSolution, EstimationError> {
        crate::common::check_len("selections", self.m, selections.len())?;
        let mut theta = vec![0.0; self.p * self.m];
        let mut rms = vec![0.0; self.m];
        let mut condition: f64 = 0.0;
        for (i, sel) in selections.iter().enumerate() {
            for &j in sel.iter() {
                if j >= self.p {
                    return Err(EstimationError::IndexOutOfRange {
                        what: "regressor",
                        index: j,
                        len: self.p,
                    });
                }
            }
            let (t, c, r) = self.solve_subset(sel, &[i], options)?;
            for (k, &j) in sel.iter().enumerate() {
                theta[j + i * self.p] = t[k];
            }
            rms[i] = r[0];
            condition = condition.max(c);
        }
        Ok(self.solution(theta, condition, rms))
    }

    fn solution(&self, theta: Vec<f64>, condition: f64, rms_residual: Vec<f64>) -> BatchSolution {
        BatchSolution {
            theta,
            n_regressors: self.p,
            n_outputs: self.m,
            condition,
            rms_residual,
        }
    }

    fn solve_subset(
        &self,
        cols: &[usize],
        outs: &[usize],
        o: BatchOptions,
    ) -> Result<(Vec<f64>, f64, Vec<f64>), EstimationError> {
        let n = self.len();
        let q = cols.len();
        if !(o.forgetting > 0.0 && o.forgetting <= 1.0) {
            return Err(EstimationError::ForgettingFactorOutOfRange { mu: o.forgetting });
        }
        if !(o.max_condition.is_finite() && o.max_condition >= 1.0) {
            return Err(EstimationError::InvalidSetting {
                what: "maximum condition number",
                value: o.max_condition,
            });
        }
        if n < q || q == 0 {
            return Err(EstimationError::Underdetermined { rows: n, cols: q });
        }
        // Row weights √w_k, w_k = μ^(N−1−k).
        let sqrt_mu = o.forgetting.sqrt();
        let mut w = vec![1.0; n];
        for k in (0..n.saturating_sub(1)).rev() {
            w[k] = w[k + 1] * sqrt_mu;
        }
        let a = Mat::<f64>::from_fn(n, q, |k, c| w[k] * self.phi[k * self.p + cols[c]]);
        let b = Mat::<f64>::from_fn(n, outs.len(), |k, c| w[k] * self.y[k * self.m + outs[c]]);
        let ill = |condition: f64| EstimationError::IllConditioned {
            condition,
            limit: o.max_condition,
        };
        let (x, condition) = match o.method {
            BatchMethod::Qr => {
                let qr = a.qr();
                let sv = qr.thin_R().singular_values().map_err(|_| ill(f64::INFINITY))?;
                let cond = condition_from(&sv);
                if !(cond <= o.max_condition) {
                    return Err(ill(cond));
                }
                (qr.solve_lstsq(&b), cond)
            }
            BatchMethod::NormalEquations => {
                let g = a.transpose() * &a;
                let ev = g
                    .self_adjoint_eigenvalues(Side::Lower)
                    .map_err(|_| ill(f64::INFINITY))?;
                let cond = condition_from(&ev);
                if !(cond <= o.max_condition) {
                    return Err(ill(cond));
                }
                let rhs = a.transpose() * &b;
                let llt = g.llt(Side::Lower).map_err(|_| ill(f64::INFINITY))?;
                (llt.solve(&rhs), cond)
            }
        };
        let mut theta = vec![0.0; q * outs.len()];
        let mut rms = vec![0.0; outs.len()];
        for (c, &out) in outs.iter().enumerate() {
            for j in 0..q {
                theta[j + c * q] = x[(j, c)];
            }
            let mut ss = 0.0;
            for k in 0..n {
                let mut e = self.y[k * self.m + out];
                for j in 0..q {
                    e -= x[(j, c)] * self.phi[k * self.p + cols[j]];
                }
                ss += e * e;
            }
            rms[c] = (ss / n as f64).sqrt();
        }
        Ok((theta, condition, rms))
    }
}

/// max/min of non-negative spectral values (∞ if the smallest is 0).
fn condition_from(values: &[f64]) -> f64 {
    let max = values.iter().cloned().fold(0.0f64, |a, b| a.max(b.abs()));
    let min = values.iter().cloned().fold(f64::INFINITY, |a, b| a.min(b.abs()));
    if min > 0.0 && max.is_finite() {
        max / min
    } else {
        f64::INFINITY
    }
}

fn check_rows(phi: &[f64], p: usize, y: &[f64], m: usize, first_row: usize) -> Result<(), EstimationError> {
    if let Some(i) = phi.iter().position(|v| !v.is_finite()) {
        return Err(EstimationError::NonFiniteData {
            row: first_row + i / p,
            col: i % p,
        });
    }
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(EstimationError::NonFiniteData {
            row: first_row + i / m,
            col: usize::MAX,
        });
    }
    Ok(())
}
