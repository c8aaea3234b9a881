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
//!    v*(k+1) = v_d(k+1) + c [y_d(k−1) − y(k−1)] / T (docs/papers.md *use*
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
//! [`ControlError::DegenerateLaw`] — the literal scheme *stops*, as
//! docs/papers.md ("Hazards") predicts; [`DegeneratePolicy::ZeroCommand`] outputs
//! u = 0 for that joint and that sample and carries on (the count is in
//! [`SisoStc::degenerate_steps`]). Never NaN.
//!
//! # Files
//! `siso.rs` (the decentralised controller and its settings), `block.rs`
//! (the block MIMO controller and its settings), this file: the policies,
//! the law (24) and what both share (validation, signal memory, velocity
//! reference, degenerate-law handling).
//!
//! Both controllers are generic over the recursive estimator
//! (`armctl_estimation::RecursiveEstimator`), so the UD form plugs in:
//! `SisoStc::<FixedUdRls<4>>::new_in_form`, `BlockStc::<DynUdRls>::new_in_form`.

mod block;
mod siso;

pub use block::{BlockStc, BlockStcConfig, BlockWeight};
pub use siso::{SisoStc, SisoStcConfig};

use crate::util::joint_reference;

use crate::interface::ControlError;
use crate::util;
use armctl_estimation::ParamBound;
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
    /// v*(k+1) = v_d(k+1) + c [y_d(k−1) − y(k−1)]/T (docs/papers.md *use*).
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

/// Shared validation of the STC settings.
#[allow(clippy::too_many_arguments)]
pub(super) fn validate_common(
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

pub(super) fn estimation_error(
    t: f64,
    index: usize,
) -> impl Fn(armctl_estimation::EstimationError) -> ControlError {
    move |source| ControlError::Estimation { t, index, source }
}

pub(super) fn floor_bound(sign: f64, floor: f64) -> ParamBound {
    if sign > 0.0 {
        ParamBound::at_least(floor)
    } else {
        ParamBound::at_most(-floor)
    }
}

/// Per-joint signal memory: v(k−1), v(k−2), u(k−1), u(k−2), y(k−1), y_d(k−1).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct History {
    pub(super) v1: f64,
    pub(super) v2: f64,
    pub(super) u1: f64,
    pub(super) u2: f64,
    pub(super) y1: f64,
    pub(super) yd1: f64,
}

/// The velocity reference v*(k+1) of Koivo–Guo (eq. after (24)).
pub(super) fn velocity_reference(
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
pub(super) fn resolve_law(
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
