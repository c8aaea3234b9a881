//! Physically consistent estimates: every body's pseudo-inertia positive
//! semi-definite (Wensing, Kim & Slotine 2017), by construction.
//!
//! A body's ten parameters (m, h = m c, I about the body origin) are
//! physically consistent — realisable by a non-negative mass density —
//! exactly when the pseudo-inertia
//!
//! J = [[Σ, h], [hᵀ, m]],  Σ = ½ tr(I) 1 − I,
//!
//! is positive semi-definite (for m > 0 this is the triangle inequality on
//! the principal moments about the centre of mass). The fit parametrises
//! each body by the log-Cholesky factor of Rucker & Wensing (2022),
//! J = U Uᵀ with U = e^α [[e^{d₁}, s₁₂, s₁₃, t₁], [0, e^{d₂}, s₂₃, t₂],
//! [0, 0, e^{d₃}, t₃], [0, 0, 0, 1]] — ten unconstrained numbers, J ≻ 0 for
//! every value — and the per-joint terms (armature, viscous, Coulomb) as
//! squares θ² ≥ 0, then minimises the weighted least-squares cost
//! ‖W π(θ) − τ‖² + γ ‖π(θ) − π₀‖² by Levenberg–Marquardt (Marquardt's
//! diagonal scaling, Nielsen's damping update), with analytic Jacobians.
//! The data fix the base parameters; the small prior term (γ relative to
//! the data's curvature, default 1e-6) picks the unidentifiable directions
//! from a prior π₀ (a CAD model, a nominal model), as in Wensing's
//! formulation. The cost is evaluated on the QR-compressed problem
//! (‖R π − Qᵀ τ‖², R the p × p factor of the weighted regressor), so an
//! iteration costs O(p³), independent of the number of samples.
//!
//! An LMI formulation with a conic solver (Clarabel) would solve the same
//! problem with the PSD constraint explicit; it is not used: the
//! log-Cholesky form needs no dependency (Clarabel adds ~20 crates to a
//! 2-core build), and it is exact, since the parametrisation covers the
//! whole open PSD cone.

use faer::Mat;
use nalgebra::{DMatrix, DVector, Matrix4};

use super::error::IdentificationError;

const BODY: usize = 10;

/// The pseudo-inertia J of one body's parameters `[m, h_x, h_y, h_z, I_xx,
/// I_xy, I_yy, I_xz, I_yz, I_zz]` (inertia about the body origin).
pub fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let (m, h) = (p[0], [p[1], p[2], p[3]]);
    let i = [[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]];
    let half_trace = 0.5 * (p[4] + p[6] + p[9]);
    Matrix4::from_fn(|r, c| match (r, c) {
        (3, 3) => m,
        (3, k) | (k, 3) => h[k],
        (r, c) => {
            let s = if r == c { half_trace } else { 0.0 };
            s - i[r][c]
        }
    })
}

/// The ten parameters of a pseudo-inertia (the inverse of [`pseudo_inertia`]).
fn parameters_of(j: &Matrix4<f64>) -> [f64; BODY] {
    let tr = j[(0, 0)] + j[(1, 1)] + j[(2, 2)];
    let i = |r: usize, c: usize| if r == c { tr - j[(r, c)] } else { -j[(r, c)] };
    [
        j[(3, 3)],
        j[(0, 3)],
        j[(1, 3)],
        j[(2, 3)],
        i(0, 0),
        i(0, 1),
        i(1, 1),
        i(0, 2),
        i(1, 2),
        i(2, 2),
    ]
}

/// Smallest eigenvalue of each body's pseudo-inertia, relative to its
/// largest (≥ 0 for a physically consistent body; ≥ −1e-12 is rounding).
/// `pi` holds `bodies` blocks of ten (extra per-joint entries are ignored).
pub fn pseudo_inertia_min_eigenvalues(pi: &[f64], bodies: usize) -> Vec<f64> {
    (0..bodies)
        .map(|b| {
            let e = pseudo_inertia(&pi[BODY * b..BODY * (b + 1)]).symmetric_eigenvalues();
            let (lo, hi) = e
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(l, h), x| (l.min(*x), h.max(x.abs())));
            if hi > 0.0 {
                lo / hi
            } else {
                0.0
            }
        })
        .collect()
}

/// Options of [`physically_consistent_fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalOptions {
    /// The prior π₀ (full length: bodies × 10 then the per-joint terms).
    /// Also the starting point (bodies made strictly consistent first).
    pub prior: DVector<f64>,
    /// γ relative to the mean diagonal of the data's normal matrix.
    pub prior_weight: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Stop when the relative cost decrease of an accepted step is below this.
    pub tolerance: f64,
}

impl PhysicalOptions {
    /// Defaults around a prior: γ = 1e-6, 500 iterations, tolerance 1e-10.
    pub fn with_prior(prior: DVector<f64>) -> Self {
        PhysicalOptions {
            prior,
            prior_weight: 1e-6,
            max_iterations: 500,
            tolerance: 1e-10,
        }
    }
}

/// The result of [`physically_consistent_fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalEstimate {
    /// The full parameter vector π (bodies × 10, then per-joint terms ≥ 0).
    pub parameters: DVector<f64>,
    /// Minimum pseudo-inertia eigenvalue per body, relative (all ≥ 0).
    pub min_eigenvalues: Vec<f64>,
    /// Weighted data cost ‖W π − τ‖² (without the prior term).
    pub data_cost: f64,
    /// Iterations made.
    pub iterations: usize,
    /// True if a stopping test (relative decrease below the tolerance, or a
    /// vanishing gradient) ended the iterations, false if the limit did. A
    /// solution on the boundary of the cone (a body that wants zero mass or
    /// a flat inertia) is approached only asymptotically in log-Cholesky
    /// coordinates; the estimate is consistent either way.
    pub converged: bool,
    /// Relative cost decrease of the last accepted step.
    pub last_decrease: f64,
}

/// Per-body log-Cholesky block and the per-joint square roots.
struct Parametrisation {
    bodies: usize,
    extra: usize,
}

impl Parametrisation {
    /// π(θ) and the Jacobian dπ/dθ (block diagonal).
    fn eval(&self, theta: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let p = BODY * self.bodies + self.extra;
        let mut pi = DVector::zeros(p);
        let mut jac = DMatrix::zeros(p, p);
        for b in 0..self.bodies {
            let t = &theta[BODY * b..BODY * (b + 1)];
            let u = factor(t);
            let j = u * u.transpose();
            pi.rows_mut(BODY * b, BODY).copy_from_slice(&parameters_of(&j));
            for (k, du) in factor_derivatives(t, &u).iter().enumerate() {
                let dj = du * u.transpose() + u * du.transpose();
                let d = parameters_of(&dj);
                for r in 0..BODY {
                    jac[(BODY * b + r, BODY * b + k)] = d[r];
                }
            }
        }
        for e in 0..self.extra {
            let k = BODY * self.bodies + e;
            pi[k] = theta[k] * theta[k];
            jac[(k, k)] = 2.0 * theta[k];
        }
        (pi, jac)
    }

    /// θ of a prior (bodies nudged strictly inside the PSD cone).
    fn invert(&self, prior: &DVector<f64>) -> Vec<f64> {
        let mut theta = vec![0.0; prior.len()];
        for b in 0..self.bodies {
            let mut j = pseudo_inertia(&prior.as_slice()[BODY * b..BODY * (b + 1)]);
            // Strictly positive definite: lift the spectrum to ≥ 1e-6 of its scale.
            let e = j.symmetric_eigen();
            let scale = e.eigenvalues.amax().max(1e-9);
            let lifted = e.eigenvalues.map(|x| x.max(1e-6 * scale));
            j = e.eigenvectors * Matrix4::from_diagonal(&lifted) * e.eigenvectors.transpose();
            // J = U Uᵀ, U upper triangular: Cholesky of the index-reversed J.
            let rev = Matrix4::from_fn(|r, c| j[(3 - r, 3 - c)]);
            let l = rev.cholesky().map(|c| c.l()).unwrap_or_else(Matrix4::identity);
            let u = Matrix4::from_fn(|r, c| l[(3 - r, 3 - c)]);
            let ea = u[(3, 3)];
            let t = &mut theta[BODY * b..BODY * (b + 1)];
            t[0] = ea.ln();
            t[1] = (u[(0, 0)] / ea).ln();
            t[2] = (u[(1, 1)] / ea).ln();
            t[3] = (u[(2, 2)] / ea).ln();
            t[4] = u[(0, 1)] / ea;
            t[5] = u[(1, 2)] / ea;
            t[6] = u[(0, 2)] / ea;
            t[7] = u[(0, 3)] / ea;
            t[8] = u[(1, 3)] / ea;
            t[9] = u[(2, 3)] / ea;
        }
        for e in 0..self.extra {
            let k = BODY * self.bodies + e;
            theta[k] = prior[k].max(0.0).sqrt().max(1e-6);
        }
        theta
    }
}

/// U(θ) of one body: θ = (α, d₁, d₂, d₃, s₁₂, s₂₃, s₁₃, t₁, t₂, t₃).
fn factor(t: &[f64]) -> Matrix4<f64> {
    let ea = t[0].exp();
    ea * Matrix4::new(
        t[1].exp(),
        t[4],
        t[6],
        t[7], //
        0.0,
        t[2].exp(),
        t[5],
        t[8], //
        0.0,
        0.0,
        t[3].exp(),
        t[9], //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// dU/dθ_k for the ten parameters.
fn factor_derivatives(t: &[f64], u: &Matrix4<f64>) -> [Matrix4<f64>; BODY] {
    let ea = t[0].exp();
    let unit = |r: usize, c: usize, v: f64| {
        let mut m = Matrix4::zeros();
        m[(r, c)] = v;
        m
    };
    [
        *u,
        unit(0, 0, ea * t[1].exp()),
        unit(1, 1, ea * t[2].exp()),
        unit(2, 2, ea * t[3].exp()),
        unit(0, 1, ea),
        unit(1, 2, ea),
        unit(0, 2, ea),
        unit(0, 3, ea),
        unit(1, 3, ea),
        unit(2, 3, ea),
    ]
}

/// The physically consistent estimate from the full stacked regressor `w`
/// (rows × p, p = 10·bodies + per-joint columns), torques `tau` and
/// per-row weights (e.g. 1/σ̂_j of the weighted LS, or all ones).
pub fn physically_consistent_fit(
    w: &DMatrix<f64>,
    tau: &[f64],
    row_weights: &[f64],
    bodies: usize,
    options: &PhysicalOptions,
) -> Result<PhysicalEstimate, IdentificationError> {
    let (rows, p) = w.shape();
    for (what, got, expected) in [
        ("torque samples", tau.len(), rows),
        ("row weights", row_weights.len(), rows),
        ("prior", options.prior.len(), p),
    ] {
        if got != expected {
            return Err(IdentificationError::DimensionMismatch { what, expected, got });
        }
    }
    if BODY * bodies > p {
        return Err(IdentificationError::DimensionMismatch {
            what: "regressor columns (10 per body at least)",
            expected: BODY * bodies,
            got: p,
        });
    }
    if rows < p {
        return Err(IdentificationError::Underdetermined { rows, cols: p });
    }
    for (what, value) in [
        ("prior_weight", options.prior_weight),
        ("tolerance", options.tolerance),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(IdentificationError::InvalidSetting { what, value });
        }
    }
    if let Some(index) = options.prior.iter().position(|x| !x.is_finite()) {
        return Err(IdentificationError::NonFiniteData { what: "prior", index });
    }
    // Compress: ‖W_w π − τ_w‖² = ‖R π − z‖² + (‖τ_w‖² − ‖z‖²).
    let a = Mat::<f64>::from_fn(rows, p, |i, j| row_weights[i] * w[(i, j)]);
    let qr = a.qr();
    let r_f = qr.thin_R();
    let r = DMatrix::from_fn(p, p, |i, j| r_f[(i, j)]);
    let b = Mat::<f64>::from_fn(rows, 1, |i, _| row_weights[i] * tau[i]);
    let qtb = qr.compute_thin_Q().transpose() * &b;
    let z = DVector::from_fn(p, |i, _| qtb[(i, 0)]);
    let total: f64 = (0..rows).map(|i| b[(i, 0)] * b[(i, 0)]).sum();
    let offset = (total - z.norm_squared()).max(0.0);
    let curvature = (r.transpose() * &r).diagonal().mean().max(f64::MIN_POSITIVE);
    let gamma = options.prior_weight * curvature;
    let sqrt_gamma = gamma.sqrt();

    let param = Parametrisation {
        bodies,
        extra: p - BODY * bodies,
    };
    let residual = |pi: &DVector<f64>| -> DVector<f64> {
        let mut res = DVector::zeros(2 * p);
        res.rows_mut(0, p).copy_from(&(&r * pi - &z));
        res.rows_mut(p, p)
            .copy_from(&((pi - &options.prior) * sqrt_gamma));
        res
    };
    let mut theta = DVector::from_vec(param.invert(&options.prior));
    let (mut pi, mut dpi) = param.eval(theta.as_slice());
    let mut res = residual(&pi);
    let mut cost = res.norm_squared();
    let (mut lambda, mut nu) = (1e-3, 2.0);
    let mut iterations = 0;
    let mut converged = false;
    let mut last_decrease = f64::INFINITY;
    while iterations < options.max_iterations {
        iterations += 1;
        let mut jr = DMatrix::zeros(2 * p, p);
        jr.rows_mut(0, p).copy_from(&(&r * &dpi));
        jr.rows_mut(p, p).copy_from(&(&dpi * sqrt_gamma));
        let jtj = jr.transpose() * &jr;
        let g = jr.transpose() * &res;
        if g.amax() <= 1e-15 * (1.0 + cost) {
            converged = true;
            break;
        }
        let mut accepted = false;
        for _ in 0..40 {
            let mut a = jtj.clone();
            for k in 0..p {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12 * curvature);
            }
            let Some(chol) = a.cholesky() else {
                lambda *= nu;
                nu *= 2.0;
                continue;
            };
            let step = chol.solve(&(-&g));
            let trial = &theta + &step;
            let (pi_t, dpi_t) = param.eval(trial.as_slice());
            let res_t = residual(&pi_t);
            let cost_t = res_t.norm_squared();
            // Gain ratio against the linear model's predicted decrease.
            let predicted = -(2.0 * g.dot(&step) + step.dot(&(&jtj * &step)));
            if cost_t.is_finite() && cost_t < cost {
                let rho = (cost - cost_t) / predicted.max(f64::MIN_POSITIVE);
                lambda *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                nu = 2.0;
                last_decrease = (cost - cost_t) / cost.max(f64::MIN_POSITIVE);
                theta = trial;
                pi = pi_t;
                dpi = dpi_t;
                res = res_t;
                cost = cost_t;
                accepted = true;
                break;
            }
            lambda *= nu;
            nu *= 2.0;
        }
        if !accepted || last_decrease < options.tolerance {
            converged = true;
            break;
        }
    }
    let data_cost = (&r * &pi - &z).norm_squared() + offset;
    Ok(PhysicalEstimate {
        min_eigenvalues: pseudo_inertia_min_eigenvalues(pi.as_slice(), bodies),
        parameters: pi,
        data_cost,
        iterations,
        converged,
        last_decrease,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_cholesky_round_trips_and_its_jacobian_matches_finite_differences() {
        // A consistent body: 2 kg at c = (0.1, −0.05, 0.2) with a solid-ish I_c.
        let (m, c) = (2.0, [0.1, -0.05, 0.2]);
        let ic = [[0.05, 0.004, -0.002], [0.004, 0.04, 0.001], [-0.002, 0.001, 0.03]];
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let io = |r: usize, k: usize| ic[r][k] + m * (if r == k { cc } else { 0.0 } - c[r] * c[k]);
        let pi = [
            m,
            m * c[0],
            m * c[1],
            m * c[2],
            io(0, 0),
            io(0, 1),
            io(1, 1),
            io(0, 2),
            io(1, 2),
            io(2, 2),
        ];
        assert!(pseudo_inertia_min_eigenvalues(&pi, 1)[0] > 0.0);
        let param = Parametrisation { bodies: 1, extra: 1 };
        let prior = DVector::from_iterator(11, pi.iter().copied().chain([0.3]));
        let theta = param.invert(&prior);
        let (back, jac) = param.eval(&theta);
        assert!((&back - &prior).amax() < 1e-12, "{}", (&back - &prior).amax());
        let h = 1e-6;
        for k in 0..11 {
            let mut tp = theta.clone();
            let mut tm = theta.clone();
            tp[k] += h;
            tm[k] -= h;
            let fd = (param.eval(&tp).0 - param.eval(&tm).0) / (2.0 * h);
            assert!((fd - jac.column(k)).amax() < 1e-7, "column {k}");
        }
    }

    #[test]
    fn an_inconsistent_body_is_detected() {
        // I_c = diag(0.1, 0.01, 0.01): 0.01 + 0.01 < 0.1 breaks the triangle inequality.
        let pi = [1.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.01, 0.0, 0.0, 0.01];
        assert!(pseudo_inertia_min_eigenvalues(&pi, 1)[0] < 0.0);
        let pi = [1.0, 0.0, 0.0, 0.0, 0.05, 0.0, 0.03, 0.0, 0.0, 0.03];
        assert!(pseudo_inertia_min_eigenvalues(&pi, 1)[0] >= 0.0);
    }

    /// With data that determine every parameter, the fit is the consistent
    /// truth; with the truth outside the cone it lands on the boundary.
    #[test]
    fn fits_consistent_truth_and_stays_consistent_otherwise() {
        use armctl_rng::SplitMix64;
        let mut rng = SplitMix64::new(5);
        let rows = 200;
        let w = DMatrix::from_fn(rows, 10, |_, _| rng.uniform_in(-1.0, 1.0));
        let truth = DVector::from_column_slice(&[2.0, 0.2, -0.1, 0.4, 0.2, 0.008, 0.19, -0.04, 0.02, 0.12]);
        assert!(pseudo_inertia_min_eigenvalues(truth.as_slice(), 1)[0] > 0.0);
        let tau: Vec<f64> = (&w * &truth).iter().copied().collect();
        let prior = DVector::from_column_slice(&[1.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.1, 0.0, 0.0, 0.1]);
        let fit = physically_consistent_fit(
            &w,
            &tau,
            &vec![1.0; rows],
            1,
            &PhysicalOptions::with_prior(prior.clone()),
        )
        .unwrap();
        assert!(
            fit.converged && fit.iterations < 50,
            "{} iterations",
            fit.iterations
        );
        assert!((&fit.parameters - &truth).amax() < 1e-4, "{}", fit.parameters);
        // Truth with a negative mass: the estimate stays physical.
        let bad = DVector::from_column_slice(&[-1.0, 0.2, -0.1, 0.4, 0.2, 0.0, 0.19, 0.0, 0.0, 0.12]);
        let tau: Vec<f64> = (&w * &bad).iter().copied().collect();
        let fit = physically_consistent_fit(
            &w,
            &tau,
            &vec![1.0; rows],
            1,
            &PhysicalOptions::with_prior(prior.clone()),
        )
        .unwrap();
        assert!(fit.min_eigenvalues[0] >= -1e-12, "{:?}", fit.min_eigenvalues);
        assert!(fit.parameters[0] >= 0.0);
        // The boundary solution: better than the prior, approached slowly.
        let prior_cost: f64 = (&w * &prior - DVector::from_vec(tau.clone())).norm_squared();
        assert!(
            fit.data_cost < 0.5 * prior_cost,
            "{} vs {prior_cost}",
            fit.data_cost
        );
    }
}
