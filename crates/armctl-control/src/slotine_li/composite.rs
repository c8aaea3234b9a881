//! The composite part of Slotine–Li (Slotine & Li 1989, "Composite adaptive
//! control of robot manipulators", Automatica 25(4)): the filtered-torque
//! regression τ_f = W θ, which needs no q̈, and its prediction error.
//!
//! With Ṁ = C + Cᵀ the dynamics read τ = d/dt(M q̇) − Cᵀ q̇ + g (+ F_v q̇ +
//! F_c sign q̇), every term linear in θ: M q̇ = Y_p θ
//! (`momentum_regressor`), Cᵀ q̇ = Y_ct θ (`coriolis_transpose_regressor`),
//! g = Y_g θ (`torque_regressor` at q̇ = q̈ = 0), the friction columns q̇_j
//! and sign q̇_j. The first-order filter H = a/(p + a) on both sides, with
//! p H = a (1 − H), gives
//!
//! ```text
//! τ_f = H[τ] = W θ,   W = a (Y_p − H[Y_p]) + H[D],   D = Y_g − Y_ct + friction columns
//! ```
//!
//! exactly when H[Y_p] starts at Y_p(0) and H[D], H[τ] start at zero (the
//! filters start with the run: `d/dt` of the momentum before t = 0 is not
//! seen).
//!
//! Discretisation, per sample period T, φ = e^{−aT}:
//! - τ_f: the applied torque is held over the period, so
//!   τ_f(k+1) = φ τ_f(k) + (1 − φ) τ(k) is the filter's exact solution;
//! - H[Y_p], H[D]: the regressors are continuous in time and known at the
//!   samples only; they are taken piecewise linear between samples (first-
//!   order hold), for which H[u](k+1) = φ H[u](k) + (1 − φ) u(k) +
//!   β (u(k+1) − u(k)), β = 1 − (1 − φ)/(aT), is exact. The remaining error
//!   of τ_f = W π is the curvature of Y between samples, O(T²).

use crate::interface::ControlError;
use crate::util;
use armctl_dynamics::{self as dynamics, Data, JointTerms, Model};
use nalgebra::DMatrix;

/// Settings of the composite adaptation (Slotine & Li 1989):
/// θ̂̇ = −Γ (Yᵀ s + κ Wᵀ e), e = W θ̂ − τ_f.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompositeConfig {
    /// a (rad/s, > 0): the bandwidth of the filter H = a/(p + a).
    pub filter_bandwidth: f64,
    /// κ (≥ 0): the weight of the prediction error against the tracking
    /// error; 0 is the plain law. The forward-Euler update of θ̂ needs
    /// T κ λ_max(Γ Wᵀ W) < 2.
    pub kappa: f64,
}

/// The filtered-torque regression of one controller: the signals, the
/// filter states and W, τ_f, e at the current sample.
#[derive(Debug, Clone)]
pub(crate) struct FilteredRegression {
    pub(crate) config: CompositeConfig,
    phi: f64,
    beta: f64,
    zeros: Vec<f64>,
    scratch: DMatrix<f64>,
    yp: DMatrix<f64>,
    direct: DMatrix<f64>,
    yp_prev: DMatrix<f64>,
    direct_prev: DMatrix<f64>,
    hp: DMatrix<f64>,
    hd: DMatrix<f64>,
    pub(crate) w: DMatrix<f64>,
    pub(crate) tau_f: Vec<f64>,
    pub(crate) e: Vec<f64>,
    applied: Vec<f64>,
    started: bool,
}

impl FilteredRegression {
    /// Errors: a non-positive or non-finite bandwidth, a negative or
    /// non-finite κ.
    pub(crate) fn new(
        config: CompositeConfig,
        period: f64,
        n: usize,
        p: usize,
    ) -> Result<Self, ControlError> {
        util::positive("composite.filter_bandwidth", config.filter_bandwidth)?;
        util::non_negative("composite.kappa", config.kappa)?;
        let at = config.filter_bandwidth * period;
        let phi = (-at).exp();
        // 1 − (1 − φ)/(aT) without cancellation for small aT.
        let beta = 1.0 + (-at).exp_m1() / at;
        let m = || DMatrix::zeros(n, p);
        Ok(FilteredRegression {
            config,
            phi,
            beta,
            zeros: vec![0.0; n],
            scratch: m(),
            yp: m(),
            direct: m(),
            yp_prev: m(),
            direct_prev: m(),
            hp: m(),
            hd: m(),
            w: m(),
            tau_f: vec![0.0; n],
            e: vec![0.0; n],
            applied: vec![0.0; n],
            started: false,
        })
    }

    /// Back to the start: the next sample restarts the filters.
    pub(crate) fn reset(&mut self) {
        self.started = false;
        self.applied.fill(0.0);
    }

    /// The input applied over the period that follows the last sample.
    pub(crate) fn set_applied(&mut self, tau: &[f64]) {
        self.applied.iter_mut().zip(tau).for_each(|(a, t)| *a = *t);
    }

    /// Advances the filters to the sample at (q, q̇), then W, τ_f and
    /// e = W θ̂ − τ_f at it.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn sample(
        &mut self,
        model: &Model,
        data: &mut Data,
        terms: JointTerms,
        t: f64,
        q: &[f64],
        qd: &[f64],
        theta: &[f64],
    ) -> Result<(), ControlError> {
        signals(
            model,
            data,
            terms,
            q,
            qd,
            &self.zeros,
            &mut self.scratch,
            &mut self.yp,
            &mut self.direct,
        )
        .map_err(util::model_error(t))?;
        let (phi, beta) = (self.phi, self.beta);
        if self.started {
            let foh = |h: &mut DMatrix<f64>, prev: &DMatrix<f64>, now: &DMatrix<f64>| {
                for ((h, p), u) in h.iter_mut().zip(prev.iter()).zip(now.iter()) {
                    *h = phi * *h + (1.0 - phi) * p + beta * (u - p);
                }
            };
            foh(&mut self.hp, &self.yp_prev, &self.yp);
            foh(&mut self.hd, &self.direct_prev, &self.direct);
            for (f, u) in self.tau_f.iter_mut().zip(&self.applied) {
                *f = phi * *f + (1.0 - phi) * u;
            }
        } else {
            self.hp.copy_from(&self.yp);
            self.hd.fill(0.0);
            self.tau_f.fill(0.0);
            self.started = true;
        }
        self.yp_prev.copy_from(&self.yp);
        self.direct_prev.copy_from(&self.direct);
        filtered_regressor(
            self.config.filter_bandwidth,
            &self.yp,
            &self.hp,
            &self.hd,
            &mut self.w,
        );
        prediction_error(&self.w, theta, &self.tau_f, &mut self.e);
        Ok(())
    }
}

/// The unfiltered signals at (q, q̇): Y_p into `yp` and
/// D = Y_g − Y_ct + friction columns into `direct` (both n × p for
/// `terms`); `zeros` is n zeros, `scratch` n × p.
#[allow(clippy::too_many_arguments)]
pub(crate) fn signals(
    model: &Model,
    data: &mut Data,
    terms: JointTerms,
    q: &[f64],
    qd: &[f64],
    zeros: &[f64],
    scratch: &mut DMatrix<f64>,
    yp: &mut DMatrix<f64>,
    direct: &mut DMatrix<f64>,
) -> Result<(), dynamics::DynamicsError> {
    dynamics::momentum_regressor_into(model, data, q, qd, terms, yp.as_view_mut())?;
    dynamics::torque_regressor_into(model, data, q, zeros, zeros, terms, direct.as_view_mut())?;
    dynamics::coriolis_transpose_regressor_into(model, data, q, qd, terms, scratch.as_view_mut())?;
    *direct -= &*scratch;
    // Friction enters τ directly: its columns are q̇_j and sign q̇_j (the
    // regressors above leave them zero at q̇ = 0 / in Cᵀ q̇).
    let n = model.nv();
    let per = terms.per_joint();
    let nb = dynamics::PARAMETERS_PER_BODY * n;
    for j in 0..n {
        let mut c = nb + per * j + usize::from(terms.armature);
        if terms.viscous {
            direct[(j, c)] = qd[j];
            c += 1;
        }
        if terms.coulomb {
            direct[(j, c)] = if qd[j] > 0.0 {
                1.0
            } else if qd[j] < 0.0 {
                -1.0
            } else {
                0.0
            };
        }
    }
    Ok(())
}

/// W = a (Y_p − H[Y_p]) + H[D].
pub(crate) fn filtered_regressor(
    a: f64,
    yp: &DMatrix<f64>,
    hp: &DMatrix<f64>,
    hd: &DMatrix<f64>,
    w: &mut DMatrix<f64>,
) {
    for (((w, y), h), d) in w.iter_mut().zip(yp.iter()).zip(hp.iter()).zip(hd.iter()) {
        *w = a * (y - h) + d;
    }
}

/// e = W θ − τ_f.
pub(crate) fn prediction_error(w: &DMatrix<f64>, theta: &[f64], tau_f: &[f64], e: &mut [f64]) {
    for (i, e) in e.iter_mut().enumerate() {
        *e = -tau_f[i];
    }
    for (column, th) in w.column_iter().zip(theta) {
        for (e, x) in e.iter_mut().zip(column.iter()) {
            *e += x * th;
        }
    }
}

/// θ̂̇ −= κ Γ Wᵀ e.
pub(crate) fn add_prediction_term(
    w: &DMatrix<f64>,
    e: &[f64],
    kappa: f64,
    gamma: &[f64],
    theta_dot: &mut [f64],
) {
    for (c, column) in w.column_iter().enumerate() {
        let we: f64 = column.iter().zip(e).map(|(x, e)| x * e).sum();
        theta_dot[c] -= kappa * gamma[c] * we;
    }
}
