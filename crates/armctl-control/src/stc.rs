//! The Koivo–Guo explicit self-tuning controllers: decentralised SISO
//! (Koivo–Guo (22)–(24)) and block MIMO (Koivo–Guo (25)–(30)), each joint's
//! velocity model identified online by recursive least squares with
//! forgetting (`armctl-estimation`, Koivo–Guo (11)–(12)).
//!
//! # Timing (sample k)
//! 1. measure y(k), v(k);
//! 2. update the estimator with φ(k−1) = [v(k−2), u(k−1), u(k−2), 1] and
//!    target v(k) (skipped on the first two samples: no history yet);
//! 3. velocity reference with position correction
//!    v*(k+1) = v_d(k+1) + c [y_d(k−1) − y(k−1)] / T (papers.md *use*
//!    reading; v_d(k+1) ≈ q̇_d(k) + T q̈_d(k), exact for piecewise-constant
//!    acceleration such as the triangle profile), or the literal
//!    v*(k+1) = v_d(k) + c [...] / T ([`VelocityReference::Literal`]);
//! 4. the law (24) / (30) on the prediction
//!    v(k+1) = a² v(k−1) + b⁰ u(k) + b¹ u(k−1) + h;
//! 5. clamp |u| ≤ the voltage limit (40 V in the paper).
//!
//! # The paper's 0/0
//! With the paper's θ̂(0) = [1, 0, 0, 0] and ε = b̂⁰², (24) is 0/0 on the
//! first step. Decision (docs/control.md): [`DegeneratePolicy::Error`]
//! (default of [`SisoStcConfig::paper_literal`]) returns
//! [`ControlError::DegenerateLaw`] — the literal scheme *stops*, as the
//! prototype in papers.md does; [`DegeneratePolicy::ZeroCommand`] outputs
//! u = 0 for that joint and that sample and carries on (the count is in
//! [`SisoStc::degenerate_steps`]). Never NaN.

use crate::interface::{Actuation, ControlError, Controller, Measurement, Reference, ReferenceKind};
use crate::util;
use armctl_estimation::{
    DynRls, FixedRls, Guards, MultiOutputEstimator, ParamBound, RecursiveEstimator, StructuredRls,
};
use armctl_trajectory::JointSample;

/// The input weight ε of the SISO cost (23). In a scenario file:
/// `"b0_squared"`, `"zero"` or `{ constant = ε }`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum EpsilonPolicy {
    /// ε(k) = [b̂⁰(k−1)]²: the paper's Example 1 (so (24) is u = [...]/(2b̂⁰)).
    #[cfg_attr(feature = "serde", serde(rename = "b0_squared"))]
    PaperBSquared,
    /// A constant ε ≥ 0.
    Constant(f64),
    /// ε = 0: one-step-ahead deadbeat (minimum variance) control.
    Zero,
}

/// How the velocity reference v*(k+1) is formed (`"nominal"`, `"literal"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum VelocityReference {
    /// v*(k+1) = v_d(k+1) + c [y_d(k−1) − y(k−1)]/T (papers.md *use*).
    Nominal,
    /// v*(k+1) = v_d(k) + c [y_d(k−1) − y(k−1)]/T (the paper as printed).
    Literal,
}

/// What to do when the law divides by zero (b̂⁰² + ε = 0): `"error"`,
/// `"zero_command"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum DegeneratePolicy {
    /// Return [`ControlError::DegenerateLaw`].
    Error,
    /// Command u = 0 for that joint this sample and count it.
    ZeroCommand,
}

/// The b̂⁰ guard: its known sign and the floor |b̂⁰| ≥ floor, enforced by
/// projection in the estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainFloor {
    /// Floor on |b̂⁰| (rad/s per V per sample), > 0.
    pub floor: f64,
}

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
    /// velocity reference keeps the papers.md *use* reading; set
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

/// Shared validation of the STC settings.
#[allow(clippy::too_many_arguments)]
fn validate_common(
    n: usize,
    period: f64,
    b0_sign: &[f64],
    b0_floor: Option<GainFloor>,
    position_gain: f64,
    voltage_limit: f64,
) -> Result<(), ControlError> {
    util::period(period)?;
    if n == 0 {
        return Err(ControlError::InvalidParameter {
            name: "dof".to_string(),
            reason: "at least one joint".to_string(),
        });
    }
    if b0_sign.len() != n {
        return Err(ControlError::DimensionMismatch {
            what: "b0_sign".to_string(),
            expected: n,
            got: b0_sign.len(),
        });
    }
    for (j, &s) in b0_sign.iter().enumerate() {
        if s != 1.0 && s != -1.0 {
            return Err(ControlError::InvalidParameter {
                name: format!("b0_sign[{j}]"),
                reason: format!("must be +1 or -1, got {s}"),
            });
        }
    }
    if let Some(f) = b0_floor {
        util::positive("b0_floor", f.floor)?;
    }
    util::non_negative("position_gain", position_gain)?;
    if voltage_limit.is_nan() || voltage_limit <= 0.0 {
        return Err(ControlError::InvalidParameter {
            name: "voltage_limit".to_string(),
            reason: format!("must be positive (or infinite), got {voltage_limit}"),
        });
    }
    Ok(())
}

fn estimation_error(t: f64, index: usize) -> impl Fn(armctl_estimation::EstimationError) -> ControlError {
    move |e| ControlError::Estimation {
        t,
        index,
        message: e.to_string(),
    }
}

fn floor_bound(sign: f64, floor: f64) -> ParamBound {
    if sign > 0.0 {
        ParamBound::at_least(floor)
    } else {
        ParamBound::at_most(-floor)
    }
}

/// Per-joint signal memory: v(k−1), v(k−2), u(k−1), u(k−2), y(k−1), y_d(k−1).
#[derive(Debug, Clone, Copy, Default)]
struct History {
    v1: f64,
    v2: f64,
    u1: f64,
    u2: f64,
    y1: f64,
    yd1: f64,
}

/// The velocity reference v*(k+1) of Koivo–Guo (eq. after (24)).
fn velocity_reference(
    kind: VelocityReference,
    c: f64,
    period: f64,
    reference: &JointSample,
    j: usize,
    h: &History,
) -> f64 {
    let vd = match kind {
        VelocityReference::Nominal => reference.qd[j] + period * reference.qdd[j],
        VelocityReference::Literal => reference.qd[j],
    };
    vd + c * (h.yd1 - h.y1) / period
}

/// Koivo–Guo (24): u = b̂⁰ / (b̂⁰² + ε) · e, with e = v* − â² v(k−1) − b̂¹ u(k−1) − ĥ.
/// Returns `None` at 0/0 (b̂⁰² + ε not positive). Public for tests and
/// for users who run their own estimator.
pub fn koivo_guo_law(b0: f64, epsilon: f64, innovation: f64) -> Option<f64> {
    let denom = b0 * b0 + epsilon;
    if denom.is_nan() || denom <= 0.0 || denom.is_infinite() {
        return None;
    }
    Some(b0 / denom * innovation)
}

/// The command of joint `joint` from the law's value: a degenerate law
/// (`None`) follows `policy` — a typed error, or 0 V counted in
/// `degenerate` — and a non-finite value is an error, never a command.
/// Shared by the SISO (24) and block (30) controllers.
fn resolve_law(
    law: Option<f64>,
    policy: DegeneratePolicy,
    degenerate: &mut u64,
    t: f64,
    joint: usize,
    what: &'static str,
) -> Result<f64, ControlError> {
    let u = match law {
        Some(u) => u,
        None => match policy {
            DegeneratePolicy::Error => return Err(ControlError::DegenerateLaw { t, joint, what }),
            DegeneratePolicy::ZeroCommand => {
                *degenerate += 1;
                0.0
            }
        },
    };
    if u.is_finite() {
        Ok(u)
    } else {
        Err(ControlError::NonFiniteCommand { t, joint })
    }
}

/// Decentralised Koivo–Guo STC: one RLS estimator and one law (24) per
/// joint, output = joint velocity, input = motor voltage.
///
/// After a step returns an error the joints before the failing one have
/// already advanced; call [`Controller::reset`] before reusing it.
#[derive(Debug, Clone)]
pub struct SisoStc {
    cfg: SisoStcConfig,
    estimators: Vec<FixedRls<4>>,
    initial: Vec<FixedRls<4>>,
    history: Vec<History>,
    b0_prev: Vec<f64>,
    /// u(k) as computed (before the clamp) — the literal regressor.
    raw: Vec<f64>,
    samples: u64,
    degenerate: u64,
    n: usize,
}

impl SisoStc {
    /// `n` joints with `config`; validates every setting.
    pub fn new(n: usize, config: SisoStcConfig) -> Result<Self, ControlError> {
        validate_common(
            n,
            config.period,
            &config.b0_sign,
            config.b0_floor,
            config.position_gain,
            config.voltage_limit,
        )?;
        match config.epsilon {
            EpsilonPolicy::Constant(e) => {
                util::non_negative("epsilon", e)?;
            }
            EpsilonPolicy::PaperBSquared | EpsilonPolicy::Zero => {}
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
            let mut est =
                FixedRls::<4>::from_array(config.forgetting, theta, config.initial_covariance, config.guards)
                    .map_err(|e| ControlError::InvalidParameter {
                        name: format!("estimator[{j}]"),
                        reason: e.to_string(),
                    })?;
            if let Some(f) = config.b0_floor {
                est.set_bound(1, floor_bound(config.b0_sign[j], f.floor))
                    .map_err(estimation_error(f64::NAN, j))?;
            }
            estimators.push(est);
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
            n,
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
    pub fn estimator(&self, j: usize) -> Option<&FixedRls<4>> {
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

impl Controller for SisoStc {
    fn name(&self) -> &str {
        "koivo_guo_siso"
    }
    fn dof(&self) -> usize {
        self.n
    }
    fn period(&self) -> f64 {
        self.cfg.period
    }
    fn reference_kind(&self) -> ReferenceKind {
        ReferenceKind::Joint
    }
    fn output_kind(&self) -> Actuation {
        Actuation::Voltage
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
        let (n, t, period) = (self.n, m.t, self.cfg.period);
        util::check_command(command, n)?;
        util::check_measurement(m, n)?;
        let r = util::joint_reference(reference, n)?;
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
        (0..self.n)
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

/// The input weight R of the block cost (29), R = diag(‖B̂₀‖²).
///
/// Koivo–Guo (29) is ambiguous about what ‖B̂₀‖ is; both readings are here.
/// With b̂⁰(k−1) in R (as ε in the SISO case) and diagonal B̂₀, (30) is,
/// per joint j of a group g, uⱼ = b̂⁰ⱼ / (b̂⁰ⱼ² + Rⱼⱼ) · eⱼ:
///
/// * [`BlockWeight::PerJointSquared`] (the default of
///   [`BlockStcConfig::guarded`]): Rⱼⱼ = b̂⁰ⱼ², so uⱼ = eⱼ / (2 b̂⁰ⱼ) —
///   exactly the SISO law (24) with ε = b̂⁰²;
/// * [`BlockWeight::GroupFrobeniusSquared`]: Rⱼⱼ = Σ_{l∈g} b̂⁰ₗ², so with
///   three similar gains uⱼ ≈ eⱼ / (4 b̂⁰ⱼ): half the SISO loop gain.
///
/// Measured (docs/control.md): on the Koivo–Guo line the group reading
/// tracks ten times worse than SISO (max hand error 0.51 m vs 0.045 m for
/// the per-joint reading, 0.049 m for SISO).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum BlockWeight {
    /// R = ‖B̂₀,g‖² I per group g, ‖·‖ the Frobenius norm of the group's
    /// diagonal B̂₀ (= √Σ b̂⁰ⱼ²); for a single joint it is the SISO
    /// ε = b̂⁰². Halves the loop gain of a group of three similar joints
    /// relative to SISO. Was the default before the per-joint reading.
    GroupFrobeniusSquared,
    /// R = diag(b̂⁰ⱼ²): each joint weighted by its own gain, so (30) reduces
    /// row by row to the SISO law (24) with ε = b̂⁰² (the default).
    #[default]
    PerJointSquared,
    /// R = r I, r ≥ 0.
    Constant(f64),
}

/// Settings of [`BlockStc`].
#[derive(Debug, Clone)]
pub struct BlockStcConfig {
    /// Sample period T (s).
    pub period: f64,
    /// Joint groups (a partition of 0..n); the paper: `[[0, 1, 2], [3, 4, 5]]`.
    pub groups: Vec<Vec<usize>>,
    /// Forgetting factor μ.
    pub forgetting: f64,
    /// Initial diagonal of Â₂ (off-diagonals start at 0).
    pub initial_a2: f64,
    /// Initial b̂⁰ (times the joint's sign).
    pub initial_b0: f64,
    /// P(0) = this · I per output.
    pub initial_covariance: f64,
    /// Covariance guards.
    pub guards: Guards,
    /// Known sign of b⁰ per joint.
    pub b0_sign: Vec<f64>,
    /// Floor on |b̂⁰|.
    pub b0_floor: Option<GainFloor>,
    /// R of (29).
    pub weight: BlockWeight,
    /// c of the velocity reference.
    pub position_gain: f64,
    /// Velocity reference reading.
    pub velocity_reference: VelocityReference,
    /// |u| ≤ this (V).
    pub voltage_limit: f64,
    /// Regress on the saturated / applied u.
    pub regress_on_applied: bool,
    /// What to do at 0/0.
    pub on_degenerate: DegeneratePolicy,
}

impl BlockStcConfig {
    /// The paper's two groups (joints 1–3, 4–6) with the guarded settings
    /// of [`SisoStcConfig::guarded`] and R = diag(b̂⁰ⱼ²)
    /// ([`BlockWeight::PerJointSquared`], the reading that reduces to the
    /// SISO law; see [`BlockWeight`]).
    pub fn guarded(period: f64) -> Self {
        BlockStcConfig {
            period,
            groups: vec![vec![0, 1, 2], vec![3, 4, 5]],
            forgetting: 0.95,
            initial_a2: 1.0,
            initial_b0: 0.05,
            initial_covariance: 1e4,
            guards: Guards::default(),
            b0_sign: vec![1.0; 6],
            b0_floor: Some(GainFloor { floor: 5e-3 }),
            weight: BlockWeight::default(),
            position_gain: 0.5,
            velocity_reference: VelocityReference::Nominal,
            voltage_limit: 40.0,
            regress_on_applied: true,
            on_degenerate: DegeneratePolicy::ZeroCommand,
        }
    }

    /// The paper's literal start for the block case: Â₂(0) = I, B̂ = 0,
    /// ĥ = 0, P(0) = 10⁴ I, μ = 0.95, no guards; 0/0 is an error. R as in
    /// [`BlockStcConfig::guarded`].
    pub fn paper_literal(period: f64) -> Self {
        BlockStcConfig {
            initial_b0: 0.0,
            guards: Guards::none(),
            b0_floor: None,
            regress_on_applied: false,
            on_degenerate: DegeneratePolicy::Error,
            ..BlockStcConfig::guarded(period)
        }
    }
}

/// Block MIMO Koivo–Guo STC (25)–(30): within a group of m joints,
/// v(k) = A₂ v(k−2) + B₀ u(k−1) + B₁ u(k−2) + h + e(k) with A₂ a full m×m
/// block and B₀, B₁ diagonal; no coupling between groups.
///
/// Identification: `armctl_estimation::StructuredRls` over the full
/// regressor φ(k−1) = [v(k−2); u(k−1); u(k−2); 1] (3n + 1 entries, (28));
/// output j regresses on its subset [v_group(k−2); uⱼ(k−1); uⱼ(k−2); 1]
/// (m + 3 entries): row j of Â₂, b̂⁰ⱼ, b̂¹ⱼ, ĥⱼ. The structural zeros of (25)
/// and of the diagonal B's stay exactly zero (never estimated): 6 free
/// parameters per output, 36 for the paper's 6 joints (27). Since B̂₀ and R
/// are diagonal, (30) u* = [B̂₀² + R]⁻¹ B̂₀ [v* − Â₂ v(k−1) − B̂₁ u(k−1) − ĥ]
/// is evaluated per row without a matrix inverse.
#[derive(Debug, Clone)]
pub struct BlockStc {
    cfg: BlockStcConfig,
    /// Group and position within the group, per joint.
    membership: Vec<(usize, usize)>,
    estimator: StructuredRls<DynRls>,
    initial: StructuredRls<DynRls>,
    history: Vec<History>,
    b0_prev: Vec<f64>,
    group_weight: Vec<f64>,
    regressor: Vec<f64>,
    samples: u64,
    degenerate: u64,
    n: usize,
}

impl BlockStc {
    /// Builds from `config`; the groups must partition 0..n.
    pub fn new(config: BlockStcConfig) -> Result<Self, ControlError> {
        let n: usize = config.groups.iter().map(Vec::len).sum();
        validate_common(
            n,
            config.period,
            &config.b0_sign,
            config.b0_floor,
            config.position_gain,
            config.voltage_limit,
        )?;
        if let BlockWeight::Constant(r) = config.weight {
            util::non_negative("weight", r)?;
        }
        for (name, v) in [
            ("initial_a2", config.initial_a2),
            ("initial_b0", config.initial_b0),
        ] {
            if !v.is_finite() {
                return Err(ControlError::InvalidParameter {
                    name: name.to_string(),
                    reason: "must be finite".to_string(),
                });
            }
        }
        let mut membership = vec![(usize::MAX, 0); n];
        for (g, group) in config.groups.iter().enumerate() {
            if group.is_empty() {
                return Err(ControlError::InvalidParameter {
                    name: format!("groups[{g}]"),
                    reason: "empty group".to_string(),
                });
            }
            for (pos, &j) in group.iter().enumerate() {
                if j >= n || membership[j].0 != usize::MAX {
                    return Err(ControlError::InvalidParameter {
                        name: format!("groups[{g}]"),
                        reason: format!(
                            "joint {j} out of range or in two groups (groups must partition 0..{n})"
                        ),
                    });
                }
                membership[j] = (g, pos);
            }
        }
        let mut outputs = Vec::with_capacity(n);
        for j in 0..n {
            let (g, pos) = membership[j];
            let group = &config.groups[g];
            let m = group.len();
            let mut theta = vec![0.0; m + 3];
            theta[pos] = config.initial_a2;
            theta[m] = config.initial_b0 * config.b0_sign[j];
            let mut est = DynRls::from_slice(
                config.forgetting,
                &theta,
                config.initial_covariance,
                config.guards,
            )
            .map_err(|e| ControlError::InvalidParameter {
                name: format!("estimator[{j}]"),
                reason: e.to_string(),
            })?;
            if let Some(f) = config.b0_floor {
                est.set_bound(m, floor_bound(config.b0_sign[j], f.floor))
                    .map_err(estimation_error(f64::NAN, j))?;
            }
            // Koivo–Guo (28) subset: v_group(k−2), uⱼ(k−1), uⱼ(k−2), 1.
            let mut selection: Vec<usize> = group.clone();
            selection.extend([n + j, 2 * n + j, 3 * n]);
            outputs.push((selection, est));
        }
        let estimator =
            StructuredRls::new(3 * n + 1, outputs).map_err(|e| ControlError::InvalidParameter {
                name: "groups".to_string(),
                reason: e.to_string(),
            })?;
        let b0_prev = (0..n)
            .map(|j| {
                let m = config.groups[membership[j].0].len();
                estimator.output(j).map_or(0.0, |e| e.parameters()[m])
            })
            .collect();
        Ok(BlockStc {
            initial: estimator.clone(),
            estimator,
            history: vec![History::default(); n],
            b0_prev,
            group_weight: vec![0.0; config.groups.len()],
            regressor: vec![0.0; 3 * n + 1],
            samples: 0,
            degenerate: 0,
            membership,
            n,
            cfg: config,
        })
    }

    /// Row j of Â₂ (group-local columns), b̂⁰ⱼ, b̂¹ⱼ, ĥⱼ as one slice.
    pub fn estimate(&self, j: usize) -> Option<&[f64]> {
        self.estimator.output(j).map(|e| e.parameters())
    }

    /// The structured estimator: Θ̂ (3n+1 × n, structural zeros exact) via
    /// `MultiOutputEstimator::parameters`, per-output covariances and stats.
    pub fn estimator(&self) -> &StructuredRls<DynRls> {
        &self.estimator
    }

    /// Samples where (30) was 0/0 and [`DegeneratePolicy::ZeroCommand`] applied.
    pub fn degenerate_steps(&self) -> u64 {
        self.degenerate
    }

    fn b0_index(&self, j: usize) -> usize {
        self.cfg.groups[self.membership[j].0].len()
    }
}

impl Controller for BlockStc {
    fn name(&self) -> &str {
        "koivo_guo_block"
    }
    fn dof(&self) -> usize {
        self.n
    }
    fn period(&self) -> f64 {
        self.cfg.period
    }
    fn reference_kind(&self) -> ReferenceKind {
        ReferenceKind::Joint
    }
    fn output_kind(&self) -> Actuation {
        Actuation::Voltage
    }
    fn reset(&mut self) {
        self.estimator.clone_from(&self.initial);
        self.history.iter_mut().for_each(|h| *h = History::default());
        for j in 0..self.n {
            self.b0_prev[j] = self.estimate(j).map_or(0.0, |p| p[self.b0_index(j)]);
        }
        self.samples = 0;
        self.degenerate = 0;
    }
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        let (n, t, period) = (self.n, m.t, self.cfg.period);
        util::check_command(command, n)?;
        util::check_measurement(m, n)?;
        let r = util::joint_reference(reference, n)?;
        if self.samples == 0 {
            for j in 0..n {
                self.history[j] = History {
                    v1: m.qd[j],
                    v2: m.qd[j],
                    u1: 0.0,
                    u2: 0.0,
                    y1: m.q[j],
                    yd1: r.q[j],
                };
            }
        }
        // 1. Koivo–Guo (26)–(28): φ(k−1) = [v(k−2); u(k−1); u(k−2); 1], target v(k).
        if self.samples >= 2 {
            for j in 0..n {
                let h = &self.history[j];
                self.regressor[j] = h.v2;
                self.regressor[n + j] = h.u1;
                self.regressor[2 * n + j] = h.u2;
            }
            self.regressor[3 * n] = 1.0;
            self.estimator
                .update(&self.regressor, m.qd.as_slice())
                .map_err(estimation_error(t, 0))?;
        }
        // 2. R of (29) per group, from b̂⁰(k−1).
        for (g, group) in self.cfg.groups.iter().enumerate() {
            self.group_weight[g] = match self.cfg.weight {
                BlockWeight::GroupFrobeniusSquared => {
                    group.iter().map(|&j| self.b0_prev[j] * self.b0_prev[j]).sum()
                }
                BlockWeight::PerJointSquared | BlockWeight::Constant(_) => 0.0,
            };
        }
        // 3. Law (30), row by row (B̂₀ and R diagonal).
        for j in 0..n {
            let (g, _) = self.membership[j];
            let group = &self.cfg.groups[g];
            let mg = group.len();
            let Some(est) = self.estimator.output(j) else {
                return Err(ControlError::Other(format!("no estimator for joint {j}")));
            };
            let theta = est.parameters();
            if theta.iter().any(|x| !x.is_finite()) {
                return Err(ControlError::NonFiniteCommand { t, joint: j });
            }
            let h = self.history[j];
            let mut a2v = 0.0;
            for (c, &l) in group.iter().enumerate() {
                a2v += theta[c] * self.history[l].v1;
            }
            let (b0, b1, hh) = (theta[mg], theta[mg + 1], theta[mg + 2]);
            let weight = match self.cfg.weight {
                BlockWeight::GroupFrobeniusSquared => self.group_weight[g],
                BlockWeight::PerJointSquared => self.b0_prev[j] * self.b0_prev[j],
                BlockWeight::Constant(r) => r,
            };
            let vstar = velocity_reference(
                self.cfg.velocity_reference,
                self.cfg.position_gain,
                period,
                r,
                j,
                &h,
            );
            let innovation = vstar - a2v - b1 * h.u1 - hh;
            let u = resolve_law(
                koivo_guo_law(b0, weight, innovation),
                self.cfg.on_degenerate,
                &mut self.degenerate,
                t,
                j,
                "B̂₀² + R singular in Koivo–Guo (30)",
            )?;
            let limit = self.cfg.voltage_limit;
            command[j] = u.clamp(-limit, limit);
            self.b0_prev[j] = b0;
            // Stash u for the shift below (u1 must stay u(k−1) until all rows are done).
            self.history[j].u2 = if self.cfg.regress_on_applied {
                command[j]
            } else {
                u
            };
        }
        // 4. Shift histories (u2 holds the new u(k) from step 3).
        for j in 0..n {
            let h = self.history[j];
            self.history[j] = History {
                v1: m.qd[j],
                v2: h.v1,
                u1: h.u2,
                u2: h.u1,
                y1: m.q[j],
                yd1: r.q[j],
            };
        }
        self.samples += 1;
        util::check_finite_command(t, command)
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
        let mut names = Vec::new();
        for j in 0..self.n {
            let (g, _) = self.membership[j];
            for &l in &self.cfg.groups[g] {
                names.push(format!("joint{j}.a2[{l}]"));
            }
            for p in ["b0", "b1", "h"] {
                names.push(format!("joint{j}.{p}"));
            }
        }
        names
    }
    fn parameters(&self, out: &mut [f64]) {
        let mut i = 0;
        for e in (0..self.n).filter_map(|j| self.estimator.output(j)) {
            for &p in e.parameters() {
                if i < out.len() {
                    out[i] = p;
                }
                i += 1;
            }
        }
    }
}
