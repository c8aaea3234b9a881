//! The decentralised Koivo–Guo STC (22)–(24): one estimator and one law per
//! joint.

use super::{
    estimation_error, floor_bound, joint_reference, koivo_guo_law, resolve_law, validate_common,
    velocity_reference, DegeneratePolicy, EpsilonPolicy, GainFloor, History, VelocityReference,
};
use crate::interface::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use crate::util;
use armctl_estimation::{CovarianceForm, FixedRls, Guards, RecursiveEstimator, Rls, Single};
use nalgebra::Const;

/// Settings of [`SisoStc`]; see [`SisoStcConfig::guarded`] and
/// [`SisoStcConfig::paper_literal`].
#[derive(Debug, Clone)]
pub struct SisoStcConfig {
    /// Sample period T (s); the paper needs T ≤ 16 ms.
    pub period: f64,
    /// Forgetting factor μ ∈ (0, 1] of (12).
    pub forgetting: f64,
    /// θ̂(0) = [â², b̂⁰, b̂¹, ĥ] for every joint (b̂⁰ multiplied by the joint's sign).
    pub initial_estimate: [f64; 4],
    /// P(0) = this · I.
    pub initial_covariance: f64,
    /// Covariance guards of the estimator.
    pub guards: Guards,
    /// Known sign (+1 or −1) of b⁰ per joint (length n).
    pub b0_sign: Vec<f64>,
    /// Floor on |b̂⁰| with its known sign (None = no projection).
    pub b0_floor: Option<GainFloor>,
    /// ε of (23).
    pub epsilon: EpsilonPolicy,
    /// Position-correction gain c of the velocity reference (0.5 in the paper).
    pub position_gain: f64,
    /// Velocity reference reading.
    pub velocity_reference: VelocityReference,
    /// |u| ≤ this (V); 40 V in the paper.
    pub voltage_limit: f64,
    /// Regress on the saturated / applied u (safe) rather than the computed one (literal).
    pub regress_on_applied: bool,
    /// What to do at 0/0.
    pub on_degenerate: DegeneratePolicy,
}

impl SisoStcConfig {
    /// Safe where the paper is not (the default): b̂⁰(0) = 0.05 of the known
    /// sign (here +1 for every joint) kept above a floor of 5·10⁻³ by
    /// projection, the saturated u fed into the regressor, covariance
    /// guards on ([`Guards::default`]: tr P ≤ tr P(0), reset on breakdown);
    /// otherwise the paper's settings (μ = 0.95, P(0) = 10⁴ I, ε = b̂⁰²,
    /// c = 0.5, 40 V).
    pub fn guarded(period: f64, n: usize) -> Self {
        SisoStcConfig {
            period,
            forgetting: 0.95,
            initial_estimate: [1.0, 0.05, 0.0, 0.0],
            initial_covariance: 1e4,
            guards: Guards::default(),
            b0_sign: vec![1.0; n],
            b0_floor: Some(GainFloor { floor: 5e-3 }),
            epsilon: EpsilonPolicy::PaperBSquared,
            position_gain: 0.5,
            velocity_reference: VelocityReference::Nominal,
            voltage_limit: 40.0,
            regress_on_applied: true,
            on_degenerate: DegeneratePolicy::ZeroCommand,
        }
    }

    /// Koivo–Guo Example 1 exactly: θ̂(0) = [1, 0, 0, 0], P(0) = 10⁴ I,
    /// μ = 0.95, ε = b̂⁰(k−1)², c = 0.5, |u| ≤ 40 V, no guards, no floor,
    /// the computed (unsaturated) u in the regressor; 0/0 is an error. The
    /// velocity reference keeps the docs/papers.md *use* reading; set
    /// `velocity_reference` to [`VelocityReference::Literal`] for the
    /// printed one.
    pub fn paper_literal(period: f64, n: usize) -> Self {
        SisoStcConfig {
            period,
            forgetting: 0.95,
            initial_estimate: [1.0, 0.0, 0.0, 0.0],
            initial_covariance: 1e4,
            guards: Guards::none(),
            b0_sign: vec![1.0; n],
            b0_floor: None,
            epsilon: EpsilonPolicy::PaperBSquared,
            position_gain: 0.5,
            velocity_reference: VelocityReference::Nominal,
            voltage_limit: 40.0,
            regress_on_applied: false,
            on_degenerate: DegeneratePolicy::Error,
        }
    }
}

/// Decentralised Koivo–Guo STC: one RLS estimator and one law (24) per
/// joint, output = joint velocity, input = motor voltage.
///
/// Generic over the estimator `E` of each joint's model (22) (four
/// parameters θ = [a², b⁰, b¹, h]): the covariance form [`FixedRls<4>`] by
/// default, the UD form with `SisoStc::<FixedUdRls<4>>::new_in_form`, or
/// any [`RecursiveEstimator`] of the user's with [`SisoStc::with_estimators`].
///
/// After a step returns an error the joints before the failing one have
/// already advanced; call [`Controller::reset`] before reusing it.
///
/// [`FixedUdRls<4>`]: armctl_estimation::FixedUdRls
#[derive(Debug, Clone)]
pub struct SisoStc<E: RecursiveEstimator = FixedRls<4>> {
    cfg: SisoStcConfig,
    estimators: Vec<E>,
    initial: Vec<E>,
    history: Vec<History>,
    b0_prev: Vec<f64>,
    /// u(k) as computed (before the clamp) — the literal regressor.
    raw: Vec<f64>,
    samples: u64,
    degenerate: u64,
    info: ControllerInfo,
}

impl SisoStc {
    /// `n` joints with `config` and covariance-form estimators; validates
    /// every setting.
    pub fn new(n: usize, config: SisoStcConfig) -> Result<Self, ControlError> {
        Self::new_in_form(n, config)
    }
}

impl<F: CovarianceForm<Const<4>>> SisoStc<Rls<Const<4>, F, Single>> {
    /// `n` joints with `config`, each joint's estimator in the form `F`
    /// (covariance or UD), built from the config's θ̂(0) (b̂⁰ times the
    /// joint's sign), μ, P(0) and guards; validates every setting.
    pub fn new_in_form(n: usize, config: SisoStcConfig) -> Result<Self, ControlError> {
        if config.b0_sign.len() != n {
            return Err(ControlError::DimensionMismatch {
                what: "b0_sign".to_string(),
                expected: n,
                got: config.b0_sign.len(),
            });
        }
        if config.initial_estimate.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::InvalidParameter {
                name: "initial_estimate".to_string(),
                reason: "must be finite".to_string(),
            });
        }
        let mut estimators = Vec::with_capacity(n);
        for j in 0..n {
            let mut theta = config.initial_estimate;
            theta[1] *= config.b0_sign[j];
            let est = Rls::<Const<4>, F, Single>::from_array(
                config.forgetting,
                theta,
                config.initial_covariance,
                config.guards,
            )
            .map_err(estimation_error(f64::NAN, j))?;
            estimators.push(est);
        }
        SisoStc::with_estimators(config, estimators)
    }
}

impl<E: RecursiveEstimator + Clone> SisoStc<E> {
    /// One joint per estimator, each already holding its θ̂(0) and settings
    /// (the config's `initial_estimate`, `forgetting`, `initial_covariance`
    /// and `guards` are not used); the b̂⁰ floor of `config` is set on each.
    pub fn with_estimators(config: SisoStcConfig, mut estimators: Vec<E>) -> Result<Self, ControlError> {
        let n = estimators.len();
        validate_common(
            n,
            config.period,
            &config.b0_sign,
            config.b0_floor,
            config.position_gain,
            config.voltage_limit,
        )?;
        if let EpsilonPolicy::Constant(e) = config.epsilon {
            util::non_negative("epsilon", e)?;
        }
        for (j, est) in estimators.iter_mut().enumerate() {
            if est.n_params() != 4 {
                return Err(ControlError::DimensionMismatch {
                    what: format!("parameters of estimator[{j}] (θ = [a², b⁰, b¹, h])"),
                    expected: 4,
                    got: est.n_params(),
                });
            }
            if let Some(f) = config.b0_floor {
                est.set_bound(1, floor_bound(config.b0_sign[j], f.floor))
                    .map_err(estimation_error(f64::NAN, j))?;
            }
        }
        let b0_prev = estimators.iter().map(|e| e.parameters()[1]).collect();
        Ok(SisoStc {
            initial: estimators.clone(),
            estimators,
            history: vec![History::default(); n],
            b0_prev,
            raw: vec![0.0; n],
            samples: 0,
            degenerate: 0,
            info: ControllerInfo::new(
                "koivo_guo_siso",
                n,
                config.period,
                ReferenceKind::Joint,
                Actuation::Voltage,
            )?,
            cfg: config,
        })
    }

    /// θ̂ = [â², b̂⁰, b̂¹, ĥ] of joint `j`.
    pub fn estimate(&self, j: usize) -> Option<[f64; 4]> {
        self.estimators.get(j).map(|e| {
            let p = e.parameters();
            [p[0], p[1], p[2], p[3]]
        })
    }

    /// The estimator of joint `j` (covariance, stats).
    pub fn estimator(&self, j: usize) -> Option<&E> {
        self.estimators.get(j)
    }

    /// Samples where the law was 0/0 and [`DegeneratePolicy::ZeroCommand`] applied.
    pub fn degenerate_steps(&self) -> u64 {
        self.degenerate
    }

    /// The settings.
    pub fn config(&self) -> &SisoStcConfig {
        &self.cfg
    }
}

impl<E: RecursiveEstimator + Clone> Controller for SisoStc<E> {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.estimators.clone_from(&self.initial);
        self.history.iter_mut().for_each(|h| *h = History::default());
        for (b, e) in self.b0_prev.iter_mut().zip(&self.estimators) {
            *b = e.parameters()[1];
        }
        self.raw.iter_mut().for_each(|v| *v = 0.0);
        self.samples = 0;
        self.degenerate = 0;
    }
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        util::zeroed_on_error(command, |command| {
            let (n, t, period) = (self.info.dof(), m.t, self.cfg.period);
            util::check_command(command, n)?;
            util::check_measurement(m, n)?;
            let r = joint_reference(reference, n)?;
            for j in 0..n {
                let (y, v) = (m.q[j], m.qd[j]);
                if self.samples == 0 {
                    self.history[j] = History {
                        v1: v,
                        v2: v,
                        u1: 0.0,
                        u2: 0.0,
                        y1: y,
                        yd1: r.q[j],
                    };
                }
                let h = self.history[j];
                let est = &mut self.estimators[j];
                if self.samples >= 2 {
                    // Koivo–Guo (11)–(12) on (22): φ(k−1) = [v(k−2), u(k−1), u(k−2), 1].
                    est.update(&[h.v2, h.u1, h.u2, 1.0], v)
                        .map_err(estimation_error(t, j))?;
                }
                let theta = est.parameters();
                let (a2, b0, b1, hh) = (theta[0], theta[1], theta[2], theta[3]);
                if theta.iter().any(|x| !x.is_finite()) {
                    return Err(ControlError::NonFiniteCommand { t, joint: j });
                }
                let eps = match self.cfg.epsilon {
                    EpsilonPolicy::PaperBSquared => self.b0_prev[j] * self.b0_prev[j],
                    EpsilonPolicy::Constant(e) => e,
                    EpsilonPolicy::Zero => 0.0,
                };
                let vstar = velocity_reference(
                    self.cfg.velocity_reference,
                    self.cfg.position_gain,
                    period,
                    r,
                    j,
                    &h,
                );
                // Prediction v(k+1) = a² v(k−1) + b⁰ u(k) + b¹ u(k−1) + h.
                let innovation = vstar - a2 * h.v1 - b1 * h.u1 - hh;
                let u = resolve_law(
                    koivo_guo_law(b0, eps, innovation),
                    self.cfg.on_degenerate,
                    &mut self.degenerate,
                    t,
                    j,
                    "b̂⁰² + ε = 0 in Koivo–Guo (24)",
                )?;
                let limit = self.cfg.voltage_limit;
                let clamped = u.clamp(-limit, limit);
                command[j] = clamped;
                self.raw[j] = if self.cfg.regress_on_applied { clamped } else { u };
                self.b0_prev[j] = b0;
                self.history[j] = History {
                    v1: v,
                    v2: h.v1,
                    u1: self.raw[j],
                    u2: h.u1,
                    y1: y,
                    yd1: r.q[j],
                };
            }
            self.samples += 1;
            util::check_finite_command(t, command)
        })
    }
    fn applied(&mut self, applied: &[f64]) {
        if !self.cfg.regress_on_applied {
            return;
        }
        for (h, &u) in self.history.iter_mut().zip(applied) {
            if u.is_finite() {
                h.u1 = u;
            }
        }
    }
    fn parameter_names(&self) -> Vec<String> {
        (0..self.info.dof())
            .flat_map(|j| ["a2", "b0", "b1", "h"].map(move |p| format!("joint{j}.{p}")))
            .collect()
    }
    fn parameters(&self, out: &mut [f64]) {
        for (chunk, e) in out.chunks_mut(4).zip(&self.estimators) {
            for (o, p) in chunk.iter_mut().zip(e.parameters()) {
                *o = *p;
            }
        }
    }
}
