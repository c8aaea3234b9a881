//! The Slotine–Li adaptive controller (Slotine & Li 1987, "On the adaptive
//! control of robot manipulators"), driven by the rigid-body regressor of
//! `armctl-dynamics`:
//!
//! ```text
//! e = q − q_d,  q̇_r = q̇_d − Λ e,  q̈_r = q̈_d − Λ ė,  s = q̇ − q̇_r = ė + Λ e
//! τ    = Y(q, q̇, q̇_r, q̈_r) θ̂ − K_D s
//! θ̂̇   = −Γ Yᵀ s
//! ```
//!
//! with Y θ = M(q) q̈_r + C(q, q̇) q̇_r + g(q) (+ armature, viscous and
//! Coulomb columns, [`JointTerms`]) and C Christoffel-consistent, so
//! Ṁ − 2C is skew and along the closed loop with the true θ
//! V = ½ sᵀ M s + ½ θ̃ᵀ Γ⁻¹ θ̃ has V̇ = −sᵀ K_D s ≤ 0 (θ̃ = θ̂ − θ; with
//! viscous friction in the plant and its column in Y, −sᵀ(K_D + F_v)s).
//!
//! Discrete time: [`Controller::step`] evaluates the law at θ̂(k) and then
//! integrates the adaptation by forward Euler over the period,
//! θ̂(k+1) = θ̂(k) + T θ̂̇(k), so the sampled loop is the continuous one up
//! to O(T). [`SlotineLi::law`] is the continuous-time law itself (for
//! analysis and for integrating θ̂ with the plant), [`SlotineLi::lyapunov`]
//! the V above. A Γ entry of zero freezes that parameter; Γ = 0 is the same
//! controller with adaptation off (a fixed-model passivity-based law).
//! Every step is allocation-free.
//!
//! **Composite adaptation** ([`SlotineLiConfig::composite`]; Slotine & Li
//! 1989, "Composite adaptive control of robot manipulators", Automatica
//! 25(4)): the same law, with the prediction error of the filtered-torque
//! regression τ_f = W θ added to the adaptation,
//!
//! ```text
//! θ̂̇ = −Γ (Yᵀ s + κ Wᵀ e),   e = W θ̂ − τ_f
//! ```
//!
//! W and τ_f = H[τ] (H = a/(p + a), τ the torque the actuators applied,
//! [`Controller::applied`]) are built in the `composite` module without q̈
//! (its docs give the identity and the discretisation). Along the loop
//! e = W θ̃, so V̇ = −sᵀ K_D s − κ |e|² ≤ 0: the same V, and the parameters
//! also converge in the directions the torque excites, not only those the
//! tracking error does.

use crate::interface::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use crate::util;
use armctl_dynamics::{self as dynamics, Data, JointTerms, Model};
use armctl_trajectory::JointSample;
use nalgebra::DMatrix;

mod composite;

pub use composite::CompositeConfig;
use composite::FilteredRegression;

/// Settings of [`SlotineLi`].
#[derive(Debug, Clone, PartialEq)]
pub struct SlotineLiConfig {
    /// Sample period T (s).
    pub period: f64,
    /// Λ, per joint (1/s, > 0): the sliding variable s = ė + Λ e.
    pub lambda: Vec<f64>,
    /// K_D, per joint (N m s/rad, ≥ 0).
    pub kd: Vec<f64>,
    /// Γ's diagonal, one entry per regressor column (≥ 0), or a single
    /// entry used for every column.
    pub gamma: Vec<f64>,
    /// Per-joint columns beside the ten body columns per joint.
    pub terms: JointTerms,
    /// θ̂(0); `None` takes the controller's model ([`JointTerms::parameters`]
    /// with zero friction).
    pub initial: Option<Vec<f64>>,
    /// Composite adaptation (module docs); `None` is the plain law.
    pub composite: Option<CompositeConfig>,
}

impl SlotineLiConfig {
    /// Body columns only, θ̂(0) from the model, one Γ for every column.
    pub fn new(period: f64, lambda: Vec<f64>, kd: Vec<f64>, gamma: f64) -> Self {
        SlotineLiConfig {
            period,
            lambda,
            kd,
            gamma: vec![gamma],
            terms: JointTerms::NONE,
            initial: None,
            composite: None,
        }
    }
}

/// A Γ that adapts every parameter at the same *relative* rate:
/// Γ_c = `rate` · max(|θ₀_c|, 10⁻³ · max_{c' ∈ body} |θ₀_c'|)², over the
/// ten columns of each body (then each per-joint column on its own, with
/// the same floor relative to the largest of them, and 10⁻⁶ if all are
/// zero). A uniform Γ would move a wrist inertia of 10⁻⁴ kg m² as fast as a
/// shoulder mass of 17 kg and make it negative within a few samples. With
/// this Γ, θ̃ᵀ Γ⁻¹ θ̃ is `1/rate` times the sum of squared relative errors.
pub fn relative_gamma(theta0: &[f64], bodies: usize, rate: f64) -> Vec<f64> {
    let nb = (dynamics::PARAMETERS_PER_BODY * bodies).min(theta0.len());
    let mut out = vec![0.0; theta0.len()];
    let mut fill = |range: core::ops::Range<usize>, chunk: usize| {
        for start in range.clone().step_by(chunk.max(1)) {
            let end = (start + chunk).min(range.end);
            let big = theta0[start..end].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let floor = if big > 0.0 { 1e-3 * big } else { 1e-6 };
            for c in start..end {
                let scale = theta0[c].abs().max(floor);
                out[c] = rate * scale * scale;
            }
        }
    };
    fill(0..nb, dynamics::PARAMETERS_PER_BODY);
    fill(nb..theta0.len(), theta0.len() - nb);
    out
}

/// The model-dependent part: regressor, reference and buffers (split from
/// θ̂ so the law can be evaluated at any estimate).
#[derive(Debug, Clone)]
struct Law {
    model: Model,
    data: Data,
    terms: JointTerms,
    lambda: Vec<f64>,
    kd: Vec<f64>,
    gamma: Vec<f64>,
    /// Y(q, q̇, q̇_r, q̈_r), n × p.
    y: DMatrix<f64>,
    qd_ref: Vec<f64>,
    qdd_ref: Vec<f64>,
    s: Vec<f64>,
}

impl Law {
    /// q̇_r, q̈_r and s for (q, q̇) against `r`.
    fn reference(&mut self, q: &[f64], qd: &[f64], r: &JointSample) {
        for j in 0..q.len() {
            let e = q[j] - r.q[j];
            let ed = qd[j] - r.qd[j];
            self.qd_ref[j] = r.qd[j] - self.lambda[j] * e;
            self.qdd_ref[j] = r.qdd[j] - self.lambda[j] * ed;
            self.s[j] = ed + self.lambda[j] * e;
        }
    }

    /// τ = Y θ − K_D s and θ̇ = −Γ Yᵀ s.
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        r: &JointSample,
        theta: &[f64],
        tau: &mut [f64],
        theta_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        self.reference(q, qd, r);
        dynamics::slotine_li_regressor_into(
            &self.model,
            &mut self.data,
            q,
            qd,
            &self.qd_ref,
            &self.qdd_ref,
            self.terms,
            self.y.as_view_mut(),
        )
        .map_err(util::model_error(t))?;
        let n = q.len();
        tau.fill(0.0);
        for (c, (&th, column)) in theta.iter().zip(self.y.column_iter()).enumerate() {
            let mut ys = 0.0;
            for i in 0..n {
                tau[i] += column[i] * th;
                ys += column[i] * self.s[i];
            }
            theta_dot[c] = -self.gamma[c] * ys;
        }
        for i in 0..n {
            tau[i] -= self.kd[i] * self.s[i];
        }
        util::check_finite_command(t, tau)
    }
}

/// The Slotine–Li adaptive controller (module docs), on the joint
/// reference, commanding torques.
#[derive(Debug, Clone)]
pub struct SlotineLi {
    law: Law,
    info: ControllerInfo,
    theta: Vec<f64>,
    theta0: Vec<f64>,
    theta_dot: Vec<f64>,
    names: Vec<String>,
    composite: Option<FilteredRegression>,
}

impl SlotineLi {
    /// A controller whose initial model is `model` (its π and armature give
    /// θ̂(0) unless `config.initial` does).
    ///
    /// Errors: a non-positive period or Λ entry, negative or non-finite
    /// K_D / Γ entries, wrong lengths (Λ, K_D: one per joint; Γ: one or p;
    /// θ̂(0): p), a non-finite θ̂(0).
    pub fn new(model: Model, config: SlotineLiConfig) -> Result<Self, ControlError> {
        let n = model.nv();
        let terms = config.terms;
        let p = terms.columns(&model);
        let lambda = util::joint_gains("lambda", &config.lambda, n)?;
        for (j, &l) in lambda.iter().enumerate() {
            util::positive(&format!("lambda[{j}]"), l)?;
        }
        let kd = util::joint_gains("kd", &config.kd, n)?;
        let gamma = match config.gamma.len() {
            1 => vec![util::non_negative("gamma", config.gamma[0])?; p],
            _ => util::joint_gains("gamma", &config.gamma, p)?,
        };
        let theta0 = match config.initial {
            Some(v) => {
                if v.len() != p {
                    return Err(ControlError::DimensionMismatch {
                        what: "initial parameters".to_string(),
                        expected: p,
                        got: v.len(),
                    });
                }
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    return Err(ControlError::InvalidParameter {
                        name: format!("initial[{i}]"),
                        reason: format!("must be finite, got {}", v[i]),
                    });
                }
                v
            }
            None => {
                let zeros = vec![0.0; n];
                terms
                    .parameters(&model, &zeros, &zeros)
                    .map_err(util::model_error(f64::NAN))?
                    .as_slice()
                    .to_vec()
            }
        };
        let names = terms.parameter_names(&model);
        let data = model.data();
        let composite = match config.composite {
            Some(c) => Some(FilteredRegression::new(c, config.period, n, p)?),
            None => None,
        };
        let name = if composite.is_some() {
            "composite_slotine_li"
        } else {
            "slotine_li"
        };
        Ok(SlotineLi {
            law: Law {
                data,
                terms,
                lambda,
                kd,
                gamma,
                y: DMatrix::zeros(n, p),
                qd_ref: vec![0.0; n],
                qdd_ref: vec![0.0; n],
                s: vec![0.0; n],
                model,
            },
            info: ControllerInfo::new(name, n, config.period, ReferenceKind::Joint, Actuation::Torque)?,
            theta: theta0.clone(),
            theta_dot: vec![0.0; p],
            theta0,
            names,
            composite,
        })
    }

    /// Number of adapted parameters p (regressor columns).
    pub fn n_params(&self) -> usize {
        self.theta.len()
    }

    /// θ̂(k), in the order of [`JointTerms::parameter_names`].
    pub fn estimate(&self) -> &[f64] {
        &self.theta
    }

    /// Overwrite θ̂ (e.g. from an offline identification).
    ///
    /// Errors: wrong length, a non-finite entry.
    pub fn set_estimate(&mut self, theta: &[f64]) -> Result<(), ControlError> {
        self.check_theta("estimate", theta)?;
        self.theta.copy_from_slice(theta);
        Ok(())
    }

    /// Γ's diagonal (length p).
    pub fn gamma(&self) -> &[f64] {
        &self.law.gamma
    }

    /// The controller's model (kinematics; its inertial parameters are
    /// θ̂(0), not θ̂(k)).
    pub fn model(&self) -> &Model {
        &self.law.model
    }

    /// The regressor columns (per-joint terms).
    pub fn terms(&self) -> JointTerms {
        self.law.terms
    }

    /// The continuous-time law at (q, q̇) for the reference `r` with the
    /// estimate `theta`: τ into `tau` (length n), θ̂̇ = −Γ Yᵀ s into
    /// `theta_dot` (length p). Does not change the controller's state
    /// beyond its scratch. Allocation-free.
    ///
    /// Errors: wrong lengths, a state the model rejects, a non-finite τ.
    pub fn law(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &JointSample,
        theta: &[f64],
        tau: &mut [f64],
        theta_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        let n = self.law.model.nv();
        check_state(q, qd, r, n)?;
        util::check_command(tau, n)?;
        self.check_theta("estimate", theta)?;
        if theta_dot.len() != theta.len() {
            return Err(ControlError::DimensionMismatch {
                what: "theta_dot".to_string(),
                expected: theta.len(),
                got: theta_dot.len(),
            });
        }
        self.law.evaluate(f64::NAN, q, qd, r, theta, tau, theta_dot)
    }

    /// The composite settings, if any.
    pub fn composite(&self) -> Option<CompositeConfig> {
        self.composite.as_ref().map(|c| c.config)
    }

    /// The filtered-torque regression at the last sample of a composite
    /// controller: (W, τ_f, e = W θ̂ − τ_f), W n × p; `None` for the plain
    /// law or before the first step.
    pub fn filtered_regression(&self) -> Option<(&DMatrix<f64>, &[f64], &[f64])> {
        self.composite
            .as_ref()
            .map(|c| (&c.w, c.tau_f.as_slice(), c.e.as_slice()))
    }

    /// The unfiltered signals of the composite regression at (q, q̇), for a
    /// caller that integrates the filters itself: Y_p (M q̇ = Y_p θ) into
    /// `yp` and D = Y_g − Y_ct (+ friction columns) into `direct`, both
    /// n × p; then W = a (Y_p − H[Y_p]) + H[D] (`composite` module docs).
    /// Allocation-free; uses the regressor scratch.
    ///
    /// Errors: wrong lengths, a state the model rejects.
    pub fn composite_signals(
        &mut self,
        q: &[f64],
        qd: &[f64],
        yp: &mut DMatrix<f64>,
        direct: &mut DMatrix<f64>,
    ) -> Result<(), ControlError> {
        check_lengths(&[("q", q.len()), ("qd", qd.len())], self.law.model.nv())?;
        let law = &mut self.law;
        for (what, m) in [("yp", &*yp), ("direct", &*direct)] {
            if m.shape() != law.y.shape() {
                return Err(ControlError::DimensionMismatch {
                    what: what.to_string(),
                    expected: law.y.len(),
                    got: m.len(),
                });
            }
        }
        // q̇ = q̈ = 0 for the gravity columns: the reference scratch, zeroed.
        law.qd_ref.fill(0.0);
        composite::signals(
            &law.model,
            &mut law.data,
            law.terms,
            q,
            qd,
            &law.qd_ref,
            &mut law.y,
            yp,
            direct,
        )
        .map_err(util::model_error(f64::NAN))
    }

    /// The continuous-time composite law: [`SlotineLi::law`], then
    /// θ̂̇ −= κ Γ Wᵀ (W θ̂ − τ_f) with the caller's W (n × p) and τ_f.
    /// Allocation-free.
    ///
    /// Errors: those of [`SlotineLi::law`]; a controller without composite
    /// settings; wrong shapes of W or τ_f.
    #[allow(clippy::too_many_arguments)]
    pub fn composite_law(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &JointSample,
        theta: &[f64],
        w: &DMatrix<f64>,
        tau_f: &[f64],
        tau: &mut [f64],
        theta_dot: &mut [f64],
        e: &mut [f64],
    ) -> Result<(), ControlError> {
        let Some(kappa) = self.composite.as_ref().map(|c| c.config.kappa) else {
            return Err(ControlError::InvalidParameter {
                name: "composite".to_string(),
                reason: "the controller has no composite settings".to_string(),
            });
        };
        if w.shape() != self.law.y.shape() {
            return Err(ControlError::DimensionMismatch {
                what: "W".to_string(),
                expected: self.law.y.len(),
                got: w.len(),
            });
        }
        check_lengths(&[("tau_f", tau_f.len()), ("e", e.len())], self.law.model.nv())?;
        self.law(q, qd, r, theta, tau, theta_dot)?;
        composite::prediction_error(w, theta, tau_f, e);
        composite::add_prediction_term(w, e, kappa, &self.law.gamma, theta_dot);
        Ok(())
    }

    /// V = ½ sᵀ M(q) s + ½ θ̃ᵀ Γ⁻¹ θ̃ with θ̃ = `theta` − `truth`, M(q) s
    /// from the momentum regressor with the true parameters (so M is the
    /// plant's, armature included when the terms have it); parameters with
    /// Γ = 0 are frozen and left out of the sum. Allocation-free; uses the
    /// regressor scratch.
    ///
    /// Errors: wrong lengths, a state the model rejects.
    pub fn lyapunov(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &JointSample,
        theta: &[f64],
        truth: &[f64],
    ) -> Result<f64, ControlError> {
        let n = self.law.model.nv();
        check_state(q, qd, r, n)?;
        self.check_theta("estimate", theta)?;
        self.check_theta("true parameters", truth)?;
        let law = &mut self.law;
        law.reference(q, qd, r);
        dynamics::momentum_regressor_into(
            &law.model,
            &mut law.data,
            q,
            &law.s,
            law.terms,
            law.y.as_view_mut(),
        )
        .map_err(util::model_error(f64::NAN))?;
        let mut kinetic = 0.0;
        let mut parameter = 0.0;
        for (c, column) in law.y.column_iter().enumerate() {
            let sy: f64 = (0..n).map(|i| law.s[i] * column[i]).sum();
            kinetic += sy * truth[c];
            if law.gamma[c] > 0.0 {
                let d = theta[c] - truth[c];
                parameter += d * d / law.gamma[c];
            }
        }
        Ok(0.5 * kinetic + 0.5 * parameter)
    }

    fn check_theta(&self, what: &str, theta: &[f64]) -> Result<(), ControlError> {
        if theta.len() != self.theta.len() {
            return Err(ControlError::DimensionMismatch {
                what: what.to_string(),
                expected: self.theta.len(),
                got: theta.len(),
            });
        }
        if let Some(i) = theta.iter().position(|x| !x.is_finite()) {
            return Err(ControlError::InvalidParameter {
                name: format!("{what}[{i}]"),
                reason: format!("must be finite, got {}", theta[i]),
            });
        }
        Ok(())
    }
}

/// Every (name, length) is `n` long.
fn check_lengths(items: &[(&str, usize)], n: usize) -> Result<(), ControlError> {
    match items.iter().find(|(_, len)| *len != n) {
        Some(&(what, got)) => Err(ControlError::DimensionMismatch {
            what: what.to_string(),
            expected: n,
            got,
        }),
        None => Ok(()),
    }
}

/// Lengths and finiteness of (q, q̇) and the reference's lengths.
fn check_state(q: &[f64], qd: &[f64], r: &JointSample, n: usize) -> Result<(), ControlError> {
    check_lengths(&[("q", q.len()), ("qd", qd.len())], n)?;
    util::check_joint_sample(r, n)?;
    if let Some(joint) = (0..n).find(|&j| !(q[j].is_finite() && qd[j].is_finite())) {
        return Err(ControlError::NonFiniteMeasurement { t: f64::NAN, joint });
    }
    Ok(())
}

impl Controller for SlotineLi {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.theta.copy_from_slice(&self.theta0);
        if let Some(c) = &mut self.composite {
            c.reset();
        }
    }
    fn applied(&mut self, applied: &[f64]) {
        if let Some(c) = &mut self.composite {
            c.set_applied(applied);
        }
    }
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        // on any error the command is left all zeros (`Controller::step`)
        let result = util::zeroed_on_error(command, |command| {
            let n = self.info.dof();
            util::check_command(command, n)?;
            util::check_measurement(m, n)?;
            let r = util::joint_reference(reference, n)?;
            self.law.evaluate(
                m.t,
                m.q.as_slice(),
                m.qd.as_slice(),
                r,
                &self.theta,
                command,
                &mut self.theta_dot,
            )?;
            if let Some(c) = &mut self.composite {
                let law = &mut self.law;
                c.sample(
                    &law.model,
                    &mut law.data,
                    law.terms,
                    m.t,
                    m.q.as_slice(),
                    m.qd.as_slice(),
                    &self.theta,
                )?;
                composite::add_prediction_term(&c.w, &c.e, c.config.kappa, &law.gamma, &mut self.theta_dot);
                // Until `applied` says otherwise, the command is what the
                // actuators apply over the next period.
                c.set_applied(command);
            }
            if let Some(c) = self.theta_dot.iter().position(|x| !x.is_finite()) {
                return Err(ControlError::NonFiniteAdaptation { t: m.t, parameter: c });
            }
            for (th, d) in self.theta.iter_mut().zip(&self.theta_dot) {
                *th += self.info.period() * d;
            }
            Ok(())
        });
        if result.is_err() {
            if let Some(c) = &mut self.composite {
                c.set_applied(command);
            }
        }
        result
    }
    fn parameter_names(&self) -> Vec<String> {
        self.names.clone()
    }
    fn parameters(&self, out: &mut [f64]) {
        out.iter_mut().zip(&self.theta).for_each(|(o, t)| *o = *t);
    }
}
