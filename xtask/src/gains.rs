//! The reproduce scenarios' gains by the rules of `armctl_control::tuning`,
//! so no number in `xtask/scenarios/*.toml` is hand-tuned: `cargo xtask
//! gains` prints them, and a test checks the files against them.
//!
//! The rules (Li–Han K_d from the joint inertia and the spring's reach,
//! critically damped PD at 20 rad/s, computed torque) are documented there;
//! here they are evaluated at the stated configurations (zero, Stanford with
//! the prismatic joint at 0.6 m), with the armature the plant has (PUMA 560:
//! RTB drive data; Stanford: the `stanford` motor preset).

use armctl_control::tuning::{computed_torque, joint_pd, li_han_damping};
use armctl_control::ControlError;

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
pub fn scenario_gains() -> Result<Vec<ScenarioGain>, ControlError> {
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
        .map(|m| m.reflected_inertia())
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
