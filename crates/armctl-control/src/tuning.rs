//! Gain rules for the gains the papers do not give, as functions a user can
//! call for any robot: each uses the joint-space inertia at a stated
//! configuration, so a gain follows from the arm, never from a result.
//!
//! * Li–Han K_d ([`li_han_damping`]): the Cartesian spring β acts on joint i
//!   like a torsional spring of stiffness `K_ii = β (JᵀJ)_ii` (J the 3×n
//!   position Jacobian of the tip); `K_d,i = 2 ζ √(K_ii M_ii)` gives each
//!   joint, alone, the damping ratio ζ ([`LI_HAN_ZETA`] = 0.7). A joint the
//!   spring does not reach (a PUMA wrist joint when the hand point is the
//!   wrist centre) gets `K_d,i = M_ii / τ` ([`UNSPRUNG_TIME_CONSTANT`]
//!   τ = 0.1 s: its speed decays with that time constant). For the
//!   nonlinear gain (18) use its value at small errors, β(0) = k (1 + 1/c)
//!   ([`crate::LiHanGain::beta`] at 0).
//! * Li–Han K_d, *balanced damping* ([`li_han_damping_balanced`]): the
//!   same springs, but each sprung joint gets the ζ solving
//!   `2 ζ = exp(−ζ ω t_s)` for the experiment's settling window t_s
//!   ([`balanced_damping_ratio`]): the lightest damping whose start-up
//!   oscillation has decayed to the damping lag when the error is judged.
//!   The fixed ζ = 0.7 makes the tracking lag K_d q̇ / β large on a moving
//!   target; the Li–Han reproduction uses this rule.
//! * Joint PD ([`joint_pd`], N m/rad and N m s/rad): `kp_i = ω² M_ii`,
//!   `kv_i = 2 ζ ω M_ii` with ω = [`SERVO_OMEGA`] = 20 rad/s and
//!   ζ = [`SERVO_ZETA`] = 1 (critically damped, each joint alone).
//! * Computed torque ([`computed_torque`], 1/s² and 1/s): `kp = ω²`,
//!   `kv = 2 ζ ω`, same ω and ζ.
//!
//! `M_ii` includes the armature (reflected rotor inertia G²J_m) the plant
//! has: pass it as `armature` (e.g. [`crate::MotorParameters::reflected_inertia`]
//! of each motor). `cargo xtask gains` prints the reproduction's gains by
//! these rules, and a test ties its scenario files to them.
//!
//! ```
//! use armctl_control::tuning;
//! use armctl_dynamics::robots;
//!
//! let arm = robots::li_han_3dof();
//! let kd = tuning::li_han_damping(&arm, &[0.0; 3], &[], 300.0)?;
//! let (kp, kv) = tuning::joint_pd(&arm, &[0.0; 3], &[])?;
//! assert!(kd.iter().chain(&kp).chain(&kv).all(|g| *g > 0.0));
//! # Ok::<(), armctl_control::ControlError>(())
//! ```

use crate::interface::ControlError;
use crate::util;
use armctl_dynamics::{crba, frame_position_jacobian, Model};

/// Damping ratio of the Li–Han rule.
pub const LI_HAN_ZETA: f64 = 0.7;
/// Time constant of an unsprung joint's damping (s).
pub const UNSPRUNG_TIME_CONSTANT: f64 = 0.1;
/// Bandwidth of the baseline servos (rad/s).
pub const SERVO_OMEGA: f64 = 20.0;
/// Damping ratio of the baseline servos.
pub const SERVO_ZETA: f64 = 1.0;
/// (JᵀJ)_ii below this (m²) counts as a joint the Cartesian spring does not reach.
pub const UNSPRUNG_THRESHOLD: f64 = 1e-6;

/// The diagonal of M(q) plus `armature` (one entry per joint, or empty for
/// none), and diag(JᵀJ) of the tip's position Jacobian, at `q`.
pub fn diagonals(model: &Model, q: &[f64], armature: &[f64]) -> Result<(Vec<f64>, Vec<f64>), ControlError> {
    let n = model.nv();
    if !armature.is_empty() {
        util::joint_gains("armature", armature, n)?;
    }
    let mut data = model.data();
    let err = util::model_error(f64::NAN);
    let m = crba(model, &mut data, q).map_err(&err)?.clone();
    let (_, j) = frame_position_jacobian(model, &mut data, q, model.tip()).map_err(&err)?;
    let mii = (0..n)
        .map(|i| m[(i, i)] + armature.get(i).copied().unwrap_or(0.0))
        .collect();
    let jtj = (0..n).map(|i| j.column(i).norm_squared()).collect();
    Ok((mii, jtj))
}

/// Li–Han K_d per joint for the spring constant `beta` (N/m) at `q` (module docs).
pub fn li_han_damping(
    model: &Model,
    q: &[f64],
    armature: &[f64],
    beta: f64,
) -> Result<Vec<f64>, ControlError> {
    util::positive("beta", beta)?;
    let (mii, jtj) = diagonals(model, q, armature)?;
    Ok(mii
        .iter()
        .zip(&jtj)
        .map(|(&m, &s)| {
            if s > UNSPRUNG_THRESHOLD {
                2.0 * LI_HAN_ZETA * (beta * s * m).sqrt()
            } else {
                m / UNSPRUNG_TIME_CONSTANT
            }
        })
        .collect())
}

/// The damping ratio of the Li–Han *balanced damping* rule: the ζ ∈ (0, ½]
/// that solves `2 ζ = exp(−ζ ω t_s)` for a joint of natural frequency `ω`
/// (rad/s) judged after a settling window `t_s` (s).
///
/// Why: on a moving target law (14) settles onto a lag of about
/// `2 ζ v / ω` (damping costs accuracy in proportion), while the start-up
/// oscillation, of size ≈ `v / ω`, decays as `exp(−ζ ω t)`. This ζ makes the
/// two equal at `t_s`: the lightest damping whose start-up oscillation has
/// shrunk to the damping lag by the time the error is judged. It depends on
/// `ω t_s` only (not on the speed). Bisection, 200 halvings.
pub fn balanced_damping_ratio(omega: f64, settling_s: f64) -> Result<f64, ControlError> {
    let wt = omega * settling_s;
    if !(wt.is_finite() && wt > 0.0) {
        return Err(ControlError::InvalidParameter {
            name: "omega * settling_s".into(),
            reason: format!(
                "balanced damping needs ω t_s > 0 and finite (ω = {omega} rad/s, t_s = {settling_s} s)"
            ),
        });
    }
    // f(ζ) = 2ζ − exp(−ζ ω t_s) rises from −1 at 0 to 1 − exp(−ω t_s / 2) > 0 at ½.
    let (mut lo, mut hi) = (0.0f64, 0.5f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if 2.0 * mid > (-mid * wt).exp() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Li–Han K_d per joint by the *balanced damping* rule
/// ([`balanced_damping_ratio`]) for an experiment judged after `settling_s`:
/// each joint the Cartesian spring reaches gets `K_d,i = 2 ζ_i √(K_ii M_ii)`
/// with `K_ii = β (JᵀJ)_ii`, `ω_i = √(K_ii / M_ii)` and ζ_i from `ω_i t_s`;
/// a joint it does not reach gets `M_ii / τ` as in [`li_han_damping`].
/// Evaluated at `q` (the run's start configuration), `M_ii` plus `armature`.
/// Returns `(K_d, ζ)`, ζ NaN for the unsprung joints.
///
/// Unlike the fixed ζ of [`li_han_damping`], which makes the tracking lag
/// K_d q̇ / β large on a moving target, this is the lightest damping that
/// has settled the start-up transient when the error is judged; the
/// reproduction of Li–Han uses it (`docs/reproduce.md`).
pub fn li_han_damping_balanced(
    model: &Model,
    q: &[f64],
    armature: &[f64],
    beta: f64,
    settling_s: f64,
) -> Result<(Vec<f64>, Vec<f64>), ControlError> {
    util::positive("beta", beta)?;
    util::positive("settling_s", settling_s)?;
    let (mii, jtj) = diagonals(model, q, armature)?;
    let mut kd = Vec::with_capacity(mii.len());
    let mut zeta = Vec::with_capacity(mii.len());
    for (&m, &s) in mii.iter().zip(&jtj) {
        if s > UNSPRUNG_THRESHOLD {
            let k = beta * s;
            let z = balanced_damping_ratio((k / m).sqrt(), settling_s)?;
            kd.push(2.0 * z * (k * m).sqrt());
            zeta.push(z);
        } else {
            kd.push(m / UNSPRUNG_TIME_CONSTANT);
            zeta.push(f64::NAN);
        }
    }
    Ok((kd, zeta))
}

/// Joint PD gains `(kp, kv)` per joint at `q` (module docs).
pub fn joint_pd(model: &Model, q: &[f64], armature: &[f64]) -> Result<(Vec<f64>, Vec<f64>), ControlError> {
    let (mii, _) = diagonals(model, q, armature)?;
    let w = SERVO_OMEGA;
    Ok((
        mii.iter().map(|m| w * w * m).collect(),
        mii.iter().map(|m| 2.0 * SERVO_ZETA * w * m).collect(),
    ))
}

/// Computed-torque gains `(kp, kv)`, the same for every joint (module docs).
pub fn computed_torque() -> (f64, f64) {
    (SERVO_OMEGA * SERVO_OMEGA, 2.0 * SERVO_ZETA * SERVO_OMEGA)
}

#[cfg(test)]
mod tests {
    use super::*;
    use armctl_dynamics::robots;

    #[test]
    fn one_joint_alone_gets_the_stated_damping_ratio() {
        // planar 2R: joint 2 alone is a pendulum with inertia M_22 and the
        // spring's stiffness β (JᵀJ)_22; ζ = K_d / (2 √(K M)) must be 0.7
        let arm = robots::planar_2r(1.0, 1.0, 1.0, 1.0);
        let q = [0.3, 0.8];
        let beta = 250.0;
        let kd = li_han_damping(&arm, &q, &[], beta).unwrap();
        let (m, jtj) = diagonals(&arm, &q, &[]).unwrap();
        let zeta = kd[1] / (2.0 * (beta * jtj[1] * m[1]).sqrt());
        assert!((zeta - LI_HAN_ZETA).abs() < 1e-12);
        // for the 2R arm with point masses at the link ends, M_22 = m₂ l₂² = 1
        // and (JᵀJ)_22 = l₂² = 1 (closed form)
        assert!(
            (m[1] - 1.0).abs() < 1e-12 && (jtj[1] - 1.0).abs() < 1e-12,
            "{m:?} {jtj:?}"
        );
    }

    #[test]
    fn pd_is_critically_damped_at_the_servo_bandwidth() {
        let arm = robots::planar_2r(1.0, 1.0, 1.0, 1.0);
        let (kp, kv) = joint_pd(&arm, &[0.0, 0.5], &[0.2, 0.1]).unwrap();
        let (m, _) = diagonals(&arm, &[0.0, 0.5], &[0.2, 0.1]).unwrap();
        for i in 0..2 {
            let omega = (kp[i] / m[i]).sqrt();
            let zeta = kv[i] / (2.0 * (kp[i] * m[i]).sqrt());
            assert!((omega - SERVO_OMEGA).abs() < 1e-9 && (zeta - SERVO_ZETA).abs() < 1e-12);
        }
        assert_eq!(computed_torque(), (400.0, 40.0));
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let arm = robots::planar_2r(1.0, 1.0, 1.0, 1.0);
        assert!(matches!(
            li_han_damping(&arm, &[0.0, 0.0], &[], -1.0),
            Err(ControlError::InvalidParameter { .. })
        ));
        assert!(matches!(
            joint_pd(&arm, &[0.0, 0.0], &[1.0]),
            Err(ControlError::DimensionMismatch { .. })
        ));
        assert!(matches!(
            joint_pd(&arm, &[0.0], &[]),
            Err(ControlError::Model { .. })
        ));
    }

    #[test]
    fn balanced_ratio_solves_its_equation() {
        for wt in [0.5, 4.94, 43.8, 400.0] {
            let z = balanced_damping_ratio(wt, 1.0).unwrap();
            assert!(z > 0.0 && z <= 0.5);
            assert!((2.0 * z - (-z * wt).exp()).abs() < 1e-12, "ω t_s = {wt}: ζ = {z}");
        }
        // a longer window allows lighter damping
        assert!(balanced_damping_ratio(20.0, 5.0).unwrap() < balanced_damping_ratio(20.0, 2.0).unwrap());
        assert!(balanced_damping_ratio(0.0, 1.0).is_err());
        assert!(balanced_damping_ratio(f64::NAN, 1.0).is_err());
    }

    #[test]
    fn balanced_damping_gives_each_sprung_joint_its_ratio_and_the_wrist_a_time_constant() {
        // Hand = wrist centre: the PUMA wrist joints are unsprung.
        let puma = robots::puma560();
        let q = [0.3, 0.9, -3.5, 0.0, 0.5, 0.0];
        let (beta, ts) = (4586.0, 2.0);
        let (kd, zeta) = li_han_damping_balanced(&puma, &q, &[], beta, ts).unwrap();
        let (mii, jtj) = diagonals(&puma, &q, &[]).unwrap();
        for i in 3..6 {
            assert!(zeta[i].is_nan());
            assert!((kd[i] - mii[i] / UNSPRUNG_TIME_CONSTANT).abs() < 1e-15);
        }
        for i in 0..3 {
            let k = beta * jtj[i];
            let z = kd[i] / (2.0 * (k * mii[i]).sqrt());
            assert!(
                (z - zeta[i]).abs() < 1e-12 && zeta[i] > 0.0 && zeta[i] < 0.1,
                "joint {}: ζ = {z}",
                i + 1
            );
            assert!((2.0 * z - (-z * (k / mii[i]).sqrt() * ts).exp()).abs() < 1e-12);
        }
        assert!(li_han_damping_balanced(&puma, &q, &[], beta, 0.0).is_err());
    }
}
