//! The rules the reproduce scenarios' gains come from, so no number in
//! `xtask/scenarios/*.toml` is hand-tuned: `cargo xtask gains` prints them,
//! and a test checks the files against them.
//!
//! The papers give no damping for Li–Han (14) and no baseline gains at all.
//! The rules use the joint-space inertia at a stated configuration:
//!
//! * Li–Han K_d: the Cartesian spring β acts on joint i like a torsional
//!   spring of stiffness `K_ii = β (JᵀJ)_ii` (J the 3×n position Jacobian);
//!   `K_d,i = 2 ζ √(K_ii M_ii)` with ζ = 0.7 gives each joint, alone, a
//!   damping ratio of 0.7. A joint the spring does not reach (a PUMA wrist
//!   joint when the hand point is the wrist centre) gets
//!   `K_d,i = M_ii / 0.1 s` (its speed decays with a 0.1 s time constant).
//!   β is the constant gain, or β(0) = k (1 + 1/c) for the nonlinear gain (18)
//!   (its value at the small errors of tracking).
//! * Joint PD (N m/rad, N m s/rad): `kp_i = ω² M_ii`, `kv_i = 2 ζ ω M_ii`
//!   with ω = 20 rad/s, ζ = 1 (critically damped, each joint alone).
//! * Computed torque (1/s², 1/s): `kp = ω²`, `kv = 2 ζ ω`, same ω, ζ.
//!
//! `M_ii` includes the reflected rotor inertia G²Jm when the plant has it
//! (PUMA 560: RTB drive data; Stanford: the `stanford` motor preset of
//! `armctl-sim`).

use armctl_dynamics::{crba, frame_position_jacobian, Model};

/// Damping ratio of the Li–Han rule.
pub const LI_HAN_ZETA: f64 = 0.7;
/// Time constant of an unsprung joint's damping (s).
pub const UNSPRUNG_TIME_CONSTANT: f64 = 0.1;
/// Bandwidth of the baseline servos (rad/s).
pub const SERVO_OMEGA: f64 = 20.0;
/// Damping ratio of the baseline servos.
pub const SERVO_ZETA: f64 = 1.0;

/// Diagonal of M(q) plus `armature`, and diag(JᵀJ) of the tip position Jacobian.
pub fn diagonals(model: &Model, q: &[f64], armature: &[f64]) -> Result<(Vec<f64>, Vec<f64>), String> {
    let mut data = model.data();
    let m = crba(model, &mut data, q).map_err(|e| e.to_string())?.clone();
    let (_, j) = frame_position_jacobian(model, &mut data, q, model.tip()).map_err(|e| e.to_string())?;
    let n = model.nv();
    let mii = (0..n)
        .map(|i| m[(i, i)] + armature.get(i).copied().unwrap_or(0.0))
        .collect();
    let jtj = (0..n).map(|i| j.column(i).norm_squared()).collect();
    Ok((mii, jtj))
}

/// Li–Han joint damping by the rule above.
pub fn li_han_damping(model: &Model, q: &[f64], armature: &[f64], beta: f64) -> Result<Vec<f64>, String> {
    let (mii, jtj) = diagonals(model, q, armature)?;
    Ok(mii
        .iter()
        .zip(&jtj)
        .map(|(&m, &s)| {
            if s > 1e-6 {
                2.0 * LI_HAN_ZETA * (beta * s * m).sqrt()
            } else {
                m / UNSPRUNG_TIME_CONSTANT
            }
        })
        .collect())
}

/// Joint PD gains (kp, kv) by the rule above.
pub fn joint_pd(model: &Model, q: &[f64], armature: &[f64]) -> Result<(Vec<f64>, Vec<f64>), String> {
    let (mii, _) = diagonals(model, q, armature)?;
    let w = SERVO_OMEGA;
    Ok((
        mii.iter().map(|m| w * w * m).collect(),
        mii.iter().map(|m| 2.0 * SERVO_ZETA * w * m).collect(),
    ))
}

/// Computed-torque gains (kp, kv).
pub fn computed_torque() -> (f64, f64) {
    (SERVO_OMEGA * SERVO_OMEGA, 2.0 * SERVO_ZETA * SERVO_OMEGA)
}

/// Rounds to 3 significant digits (what the scenario files hold).
pub fn round3(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = x.abs().log10().floor() as i32 - 2;
    let s = 10f64.powi(e);
    (x / s).round() * s
}

/// `(scenario file, dotted key, values)`.
pub type ScenarioGain = (&'static str, &'static str, Vec<f64>);

/// Every gain the reproduce scenario files hold, as `(file, dotted key,
/// values)` by the rules above, rounded to 3 significant digits. A test
/// checks the files against this list; `cargo xtask gains` prints it.
pub fn scenario_gains() -> Result<Vec<ScenarioGain>, String> {
    use armctl_dynamics::robots;
    let r = |v: Vec<f64>| v.into_iter().map(round3).collect::<Vec<f64>>();
    let beta18 = 300.0 * (1.0 + 1.0 / 0.07);
    let lh3 = robots::li_han_3dof();
    let q3 = [0.0; 3];
    let puma = robots::puma560();
    let q6 = [0.0; 6];
    let arm: Vec<f64> = robots::puma560_drives()
        .iter()
        .map(|d| d.reflected_inertia())
        .collect();
    let stanford = robots::stanford();
    let stanford_arm: Vec<f64> = armctl_control::MotorPreset::Stanford
        .motors()
        .iter()
        .map(|m| m.rotor_inertia * m.gear_ratio * m.gear_ratio)
        .collect();
    let qs = [0.0, 0.0, 0.6, 0.0, 0.0, 0.0];
    let kd3_const = r(li_han_damping(&lh3, &q3, &[], 300.0)?);
    let kd3_18 = r(li_han_damping(&lh3, &q3, &[], beta18)?);
    let (kp3, kv3) = joint_pd(&lh3, &q3, &[])?;
    let (kpp, kvp) = joint_pd(&puma, &q6, &arm)?;
    let (kps, kvs) = joint_pd(&stanford, &qs, &stanford_arm)?;
    let (ct_kp, ct_kv) = computed_torque();
    let mut out = Vec::new();
    for f in [
        "lh3_curve.toml",
        "lh3_lines.toml",
        "lh3_triangle.toml",
        "lh3_moving_target.toml",
    ] {
        out.push((f, "controller.joint_damping", kd3_const.clone()));
    }
    out.push(("lh3_curve_gain18.toml", "controller.joint_damping", kd3_18));
    out.push((
        "puma_curve17.toml",
        "controller.joint_damping",
        r(li_han_damping(&puma, &q6, &arm, beta18)?),
    ));
    out.push((
        "puma_curve17_constant.toml",
        "controller.joint_damping",
        r(li_han_damping(&puma, &q6, &arm, 300.0)?),
    ));
    out.push(("lh3_joint_pd.toml", "controller.kp", r(kp3)));
    out.push(("lh3_joint_pd.toml", "controller.kv", r(kv3)));
    out.push(("puma_joint_pd.toml", "controller.kp", r(kpp)));
    out.push(("puma_joint_pd.toml", "controller.kv", r(kvp)));
    out.push(("kg_joint_pd.toml", "controller.kp", r(kps)));
    out.push(("kg_joint_pd.toml", "controller.kv", r(kvs)));
    for f in [
        "lh3_computed_torque.toml",
        "puma_computed_torque.toml",
        "kg_computed_torque.toml",
    ] {
        out.push((f, "controller.kp", vec![ct_kp]));
        out.push((f, "controller.kv", vec![ct_kv]));
    }
    Ok(out)
}

/// Formats a value as the scenario files write it (3 significant digits).
pub fn format3(x: f64) -> String {
    let x = round3(x);
    if x == 0.0 {
        return "0.0".into();
    }
    let digits = (2 - x.abs().log10().floor() as i32).max(1) as usize;
    format!("{x:.digits$}")
}
