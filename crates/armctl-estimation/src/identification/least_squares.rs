//! Offline (weighted) least squares on a stacked base regressor, with the
//! statistics an identification report needs: standard deviations and
//! relative standard deviations (%σ) of the estimates, and residuals per
//! joint.
//!
//! Rows are stacked sample-major: row s·n + j is joint j of sample s (what
//! [`super::IdentificationData`] and `torque_regressor_into` on row blocks
//! produce). Ordinary LS: β̂ = argmin ‖W β − τ‖², σ̂² = ‖r‖² / (N − r),
//! cov β̂ = σ̂² (WᵀW)⁻¹. Weighted LS (Gautier 1990, per joint): an OLS pass
//! gives each joint's residual σ̂_j; the rows of joint j are divided by σ̂_j
//! and solved again; cov β̂ = σ̂_w² (W_wᵀ W_w)⁻¹ with σ̂_w² the weighted
//! residual variance (≈ 1). Solved by Householder QR (faer), so
//! (WᵀW)⁻¹ = R⁻¹R⁻ᵀ without forming WᵀW; the condition number of the
//! (weighted) base regressor is checked against a limit first.

use faer::linalg::solvers::SolveLstsq;
use faer::Mat;
use nalgebra::{DMatrix, DVector};

use super::error::IdentificationError;

/// How rows are weighted.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub enum Weighting {
    /// Ordinary least squares.
    None,
    /// Per joint, by the inverse of that joint's OLS residual σ̂_j (the
    /// default: joints' torque noise differs by orders of magnitude).
    #[default]
    PerJoint,
    /// Given weights per row (each > 0; a row is multiplied by its weight).
    Rows(Vec<f64>),
}

/// Options of [`least_squares`].
#[derive(Debug, Clone, PartialEq)]
pub struct LeastSquaresOptions {
    /// Row weighting.
    pub weighting: Weighting,
    /// Largest accepted 2-norm condition number of the (weighted) regressor.
    /// Default 1e8.
    pub max_condition: f64,
}

impl Default for LeastSquaresOptions {
    fn default() -> Self {
        LeastSquaresOptions {
            weighting: Weighting::PerJoint,
            max_condition: 1e8,
        }
    }
}

/// The estimate and its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct LsEstimate {
    /// β̂.
    pub parameters: DVector<f64>,
    /// Standard deviation of each estimate.
    pub std_dev: DVector<f64>,
    /// Covariance of β̂.
    pub covariance: DMatrix<f64>,
    /// Unweighted residual RMS per joint (N m or N).
    pub residual_rms: Vec<f64>,
    /// The per-joint σ̂_j used for the weights (the residual RMS of the
    /// last weighted solve, corrected for the degrees of freedom); all ones
    /// for the other weightings.
    pub joint_sigma: Vec<f64>,
    /// 2-norm condition number of the (weighted) regressor.
    pub condition: f64,
    /// Rows used.
    pub rows: usize,
}

impl LsEstimate {
    /// Relative standard deviation in percent, 100 σ / |β̂| (∞ for β̂ = 0).
    pub fn relative_std_percent(&self) -> DVector<f64> {
        self.std_dev.zip_map(&self.parameters, |s, b| 100.0 * s / b.abs())
    }
}

/// Weighted least squares of `tau` (length rows) on `w` (rows × r), rows
/// stacked sample-major over `joints` joints.
pub fn least_squares(
    w: &DMatrix<f64>,
    tau: &[f64],
    joints: usize,
    options: &LeastSquaresOptions,
) -> Result<LsEstimate, IdentificationError> {
    let (rows, r) = w.shape();
    if tau.len() != rows {
        return Err(IdentificationError::DimensionMismatch {
            what: "torque samples",
            expected: rows,
            got: tau.len(),
        });
    }
    if joints == 0 || rows % joints != 0 {
        return Err(IdentificationError::DimensionMismatch {
            what: "rows (a multiple of the joint count)",
            expected: joints.max(1) * (rows / joints.max(1)),
            got: rows,
        });
    }
    if rows <= r {
        return Err(IdentificationError::Underdetermined { rows, cols: r });
    }
    if let Some(k) = w.iter().position(|x| !x.is_finite()) {
        return Err(IdentificationError::NonFiniteData {
            what: "regressor",
            index: k % rows,
        });
    }
    if let Some(k) = tau.iter().position(|x| !x.is_finite()) {
        return Err(IdentificationError::NonFiniteData {
            what: "torque",
            index: k,
        });
    }
    let max_condition = options.max_condition;
    if !(max_condition.is_finite() && max_condition > 1.0) {
        return Err(IdentificationError::InvalidSetting {
            what: "max_condition",
            value: max_condition,
        });
    }
    let row_weights: Vec<f64> = match &options.weighting {
        Weighting::None => vec![1.0; rows],
        Weighting::Rows(given) => {
            if given.len() != rows {
                return Err(IdentificationError::DimensionMismatch {
                    what: "row weights",
                    expected: rows,
                    got: given.len(),
                });
            }
            if let Some(k) = given.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(IdentificationError::NonFiniteData {
                    what: "weights",
                    index: k,
                });
            }
            given.clone()
        }
        Weighting::PerJoint => {
            // Gautier's weighting, iterated: σ̂_j from the residual of the
            // previous solve (OLS first) until the σ̂_j settle (the OLS
            // residual of a quiet joint is inflated by the noisy joints'
            // effect on the OLS estimate).
            let mut weights = vec![1.0; rows];
            for _ in 0..10 {
                let fit = solve(w, tau, &weights, max_condition)?;
                let sigma = joint_sigma(&fit.residual, joints, rows, r);
                // A joint with an exact fit (σ̂ = 0) keeps the smallest non-zero σ̂.
                let floor = sigma
                    .iter()
                    .copied()
                    .filter(|s| *s > 0.0)
                    .fold(f64::INFINITY, f64::min);
                let floor = if floor.is_finite() { floor } else { 1.0 };
                let next: Vec<f64> = (0..rows).map(|k| 1.0 / sigma[k % joints].max(floor)).collect();
                let change = next
                    .iter()
                    .zip(&weights)
                    .map(|(a, b)| (a / b - 1.0).abs())
                    .fold(0.0, f64::max);
                weights = next;
                if change < 1e-3 {
                    break;
                }
            }
            weights
        }
    };
    let fit = solve(w, tau, &row_weights, max_condition)?;
    // σ̂_w² from the weighted residual, cov = σ̂_w² R⁻¹R⁻ᵀ.
    let weighted_ss: f64 = fit
        .residual
        .iter()
        .zip(&row_weights)
        .map(|(e, wk)| (e * wk) * (e * wk))
        .sum();
    let sigma_w2 = weighted_ss / (rows - r) as f64;
    let covariance = &fit.r_inv * fit.r_inv.transpose() * sigma_w2;
    let std_dev = covariance.diagonal().map(|v| v.max(0.0).sqrt());
    let residual_rms = (0..joints)
        .map(|j| {
            let (s, c) = fit
                .residual
                .iter()
                .skip(j)
                .step_by(joints)
                .fold((0.0, 0usize), |(s, c), e| (s + e * e, c + 1));
            (s / c as f64).sqrt()
        })
        .collect();
    let joint_sigma = match options.weighting {
        Weighting::PerJoint => (0..joints).map(|j| 1.0 / row_weights[j]).collect(),
        _ => vec![1.0; joints],
    };
    Ok(LsEstimate {
        parameters: fit.beta,
        std_dev,
        covariance,
        residual_rms,
        joint_sigma,
        condition: fit.condition,
        rows,
    })
}

/// σ̂_j = sqrt(Σ_rows of j e² / (N_j − r/n)): the residual RMS with the
/// degrees of freedom shared evenly among the joints.
fn joint_sigma(residual: &[f64], joints: usize, rows: usize, r: usize) -> Vec<f64> {
    let per_joint = (rows / joints) as f64;
    let dof = (per_joint - r as f64 / joints as f64).max(1.0);
    (0..joints)
        .map(|j| {
            let s: f64 = residual.iter().skip(j).step_by(joints).map(|e| e * e).sum();
            (s / dof).sqrt()
        })
        .collect()
}

struct Fit {
    beta: DVector<f64>,
    residual: Vec<f64>,
    r_inv: DMatrix<f64>,
    condition: f64,
}

/// QR solve of diag(weights) W β = diag(weights) τ; residual unweighted.
fn solve(
    w: &DMatrix<f64>,
    tau: &[f64],
    weights: &[f64],
    max_condition: f64,
) -> Result<Fit, IdentificationError> {
    let (rows, r) = w.shape();
    let a = Mat::<f64>::from_fn(rows, r, |i, j| weights[i] * w[(i, j)]);
    let b = Mat::<f64>::from_fn(rows, 1, |i, _| weights[i] * tau[i]);
    let qr = a.qr();
    let rr = qr.thin_R();
    let sv = rr
        .singular_values()
        .map_err(|_| IdentificationError::IllConditioned {
            condition: f64::INFINITY,
            limit: max_condition,
        })?;
    let (hi, lo) = sv
        .iter()
        .fold((0.0f64, f64::INFINITY), |(h, l), s| (h.max(*s), l.min(*s)));
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if !(condition <= max_condition) {
        return Err(IdentificationError::IllConditioned {
            condition,
            limit: max_condition,
        });
    }
    let x = qr.solve_lstsq(b);
    let beta = DVector::from_fn(r, |i, _| x[(i, 0)]);
    let residual: Vec<f64> = (0..rows)
        .map(|i| tau[i] - (0..r).map(|j| w[(i, j)] * beta[j]).sum::<f64>())
        .collect();
    // R⁻¹ by back substitution (r × r, upper triangular).
    let mut r_inv = DMatrix::<f64>::zeros(r, r);
    for c in 0..r {
        for i in (0..=c).rev() {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for k in i + 1..=c {
                s -= rr[(i, k)] * r_inv[(k, c)];
            }
            r_inv[(i, c)] = s / rr[(i, i)];
        }
    }
    Ok(Fit {
        beta,
        residual,
        r_inv,
        condition,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use armctl_rng::SplitMix64;

    /// A linear model with known Gaussian noise per "joint": the estimate is
    /// within its standard deviations, the σ̂_j recover the noise levels and
    /// WLS weights them.
    #[test]
    fn recovers_parameters_and_noise_levels() {
        let (joints, samples, r) = (2, 2000, 3);
        let mut rng = SplitMix64::new(9);
        let mut normal = || {
            // Box–Muller
            let u1 = rng.uniform_in(f64::MIN_POSITIVE, 1.0);
            let u2 = rng.uniform_in(0.0, 1.0);
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let truth = [1.5, -0.7, 0.25];
        let sigma = [0.01, 0.5];
        let rows = joints * samples;
        let mut w = DMatrix::zeros(rows, r);
        let mut tau = vec![0.0; rows];
        for k in 0..rows {
            for c in 0..r {
                w[(k, c)] = normal();
            }
            tau[k] = (0..r).map(|c| w[(k, c)] * truth[c]).sum::<f64>() + sigma[k % joints] * normal();
        }
        let est = least_squares(&w, &tau, joints, &LeastSquaresOptions::default()).unwrap();
        for j in 0..joints {
            assert!(
                (est.joint_sigma[j] / sigma[j] - 1.0).abs() < 0.1,
                "{:?}",
                est.joint_sigma
            );
            assert!((est.residual_rms[j] / sigma[j] - 1.0).abs() < 0.1);
        }
        for c in 0..r {
            let z = (est.parameters[c] - truth[c]) / est.std_dev[c];
            assert!(z.abs() < 4.0, "parameter {c}: z = {z}");
        }
        let ols = least_squares(
            &w,
            &tau,
            joints,
            &LeastSquaresOptions {
                weighting: Weighting::None,
                ..Default::default()
            },
        )
        .unwrap();
        // Weighting by the noise level shrinks the uncertainty a lot here.
        assert!(est.std_dev[0] < 0.2 * ols.std_dev[0]);
        assert!(est.relative_std_percent()[0] < 1.0);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let w = DMatrix::from_element(4, 2, 1.0);
        let o = LeastSquaresOptions::default();
        assert!(matches!(
            least_squares(&w, &[1.0; 3], 1, &o),
            Err(IdentificationError::DimensionMismatch { .. })
        ));
        assert!(matches!(
            least_squares(&w, &[1.0; 4], 1, &o),
            Err(IdentificationError::IllConditioned { .. })
        ));
        let mut tau = [1.0; 4];
        tau[2] = f64::NAN;
        let w = DMatrix::from_fn(4, 2, |i, j| (i * 2 + j) as f64 + (i * j) as f64 * 0.5);
        assert!(matches!(
            least_squares(&w, &tau, 1, &o),
            Err(IdentificationError::NonFiniteData {
                what: "torque",
                index: 2
            })
        ));
        assert!(matches!(
            least_squares(&w.rows(0, 2).into_owned(), &[1.0; 2], 1, &o),
            Err(IdentificationError::Underdetermined { .. })
        ));
    }
}
