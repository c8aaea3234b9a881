//! The rules the reproduce scenarios' gains and start configurations come
//! from, so no number in `xtask/scenarios/*.toml` is hand-tuned: `cargo
//! xtask gains` prints them, and a test checks the files against them.
//!
//! The papers give no damping for Li–Han (14), no start configuration and
//! no baseline gains at all. The rules:
//!
//! * Start configurations: every run starts at rest inside the joint
//!   limits, at the IK solution of its path's start point from a stated
//!   seed (which picks the branch), limits enforced
//!   ([`start_configuration`]); `initial.q` in the files, 6 decimals.
//! * Li–Han K_d, *balanced damping* ([`li_han_damping_balanced`], stated in
//!   `docs/reproduce.md` before its results were seen): the Cartesian spring
//!   β acts on joint i like a torsional spring `K_ii = β (JᵀJ)_ii` (J the
//!   3×n position Jacobian), natural frequency `ω_i = √(K_ii / M_ii)`; the
//!   joint gets the damping ratio ζ_i solving `2 ζ = exp(−ζ ω_i t_s)`
//!   ([`balanced_damping_ratio`]) for the experiment's settling window t_s,
//!   `K_d,i = 2 ζ_i √(K_ii M_ii)`. A joint the spring does not reach (a
//!   PUMA wrist joint when the hand point is the wrist centre) gets
//!   `K_d,i = M_ii / 0.1 s`. β is the constant gain, or β(0) = k (1 + 1/c)
//!   for the nonlinear gain (18) (its value at the small errors of
//!   tracking). Evaluated at the run's start configuration.
//! * Joint PD (N m/rad, N m s/rad): `kp_i = ω² M_ii`, `kv_i = 2 ζ ω M_ii`
//!   with ω = 20 rad/s, ζ = 1 (critically damped, each joint alone).
//! * Computed torque (1/s², 1/s): `kp = ω²`, `kv = 2 ζ ω`, same ω, ζ.
//!
//! `M_ii` includes the reflected rotor inertia G²Jm when the plant has it
//! (PUMA 560 with rotor inertia: RTB drive data; Stanford: the `stanford`
//! motor preset).

use armctl_dynamics::{crba, frame_position_jacobian, Model};

/// Time constant of an unsprung joint's damping (s).
pub const UNSPRUNG_TIME_CONSTANT: f64 = 0.1;
/// Bandwidth of the baseline servos (rad/s).
pub const SERVO_OMEGA: f64 = 20.0;
/// Damping ratio of the baseline servos.
pub const SERVO_ZETA: f64 = 1.0;
/// Settling window of the 3-DOF curve, speed sweep, lines and triangle (s):
/// the "start transient" excluded from the curve's max error.
pub const LH3_SETTLING_S: f64 = 1.0;
/// Settling window of the PUMA curve (17) runs (s).
pub const PUMA_SETTLING_S: f64 = 2.0;
/// β(0) of the nonlinear gain (18), 300 (1 + 1/0.07) N/m.
pub const BETA18_AT_ZERO: f64 = 300.0 * (1.0 + 1.0 / 0.07);
/// The constant gain of the Li–Han runs, the base gain k of (18) (N/m).
pub const BETA_CONSTANT: f64 = 300.0;

/// A run's start configuration, at rest at `point` (m, base frame): position
/// IK with `armctl_trajectory::IkSolver` from `seed` (which picks the
/// branch), limits enforced, no global restarts (a restart could jump to
/// another branch). Errors if it does not converge or lands outside the
/// limits. The reproduce scenario files hold these as `initial.q`.
pub fn start_configuration(
    model: &Model,
    point: nalgebra::Vector3<f64>,
    seed: &[f64],
) -> Result<Vec<f64>, String> {
    use armctl_trajectory::{IkOptions, IkSolver, IkTarget};
    let options = IkOptions {
        restarts: 0,
        ..IkOptions::default()
    };
    let mut solver = IkSolver::for_tip(model, options).map_err(|e| e.to_string())?;
    solver
        .solve(model, &IkTarget::Position(point), seed)
        .map_err(|e| format!("start configuration at {point:?} from seed {seed:?}: {e}"))?;
    let q: Vec<f64> = solver.solution().iter().copied().collect();
    for (i, (x, j)) in q.iter().zip(model.joints()).enumerate() {
        if *x < j.limits.lower || *x > j.limits.upper {
            return Err(format!(
                "start configuration at {point:?}: joint {} at {x} is outside [{}, {}]",
                i + 1,
                j.limits.lower,
                j.limits.upper
            ));
        }
    }
    Ok(q)
}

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
pub fn balanced_damping_ratio(omega: f64, settling_s: f64) -> Result<f64, String> {
    let wt = omega * settling_s;
    if !(wt.is_finite() && wt > 0.0) {
        return Err(format!(
            "balanced damping needs ω t_s > 0 and finite (ω = {omega} rad/s, t_s = {settling_s} s)"
        ));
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

/// Li–Han joint damping by the balanced rule ([`balanced_damping_ratio`]):
/// each joint the Cartesian spring reaches (`(JᵀJ)_ii > 1e-6`) gets
/// `K_d,i = 2 ζ_i √(K_ii M_ii)` with `K_ii = β (JᵀJ)_ii`,
/// `ω_i = √(K_ii / M_ii)` and ζ_i from `ω_i t_s`; a joint it does not reach
/// gets `M_ii / 0.1 s`. Evaluated at `q` (the run's start configuration),
/// `M_ii` plus `armature`. Returns `(K_d, ζ)`, ζ NaN for unsprung joints.
pub fn li_han_damping_balanced(
    model: &Model,
    q: &[f64],
    armature: &[f64],
    beta: f64,
    settling_s: f64,
) -> Result<(Vec<f64>, Vec<f64>), String> {
    let (mii, jtj) = diagonals(model, q, armature)?;
    let mut kd = Vec::with_capacity(mii.len());
    let mut zeta = Vec::with_capacity(mii.len());
    for (&m, &s) in mii.iter().zip(&jtj) {
        if s > 1e-6 {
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

/// Rounds to 6 decimals (the start configurations in the files, rad or m).
pub fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6 + 0.0 // no −0.0
}

/// The start configurations of the Li–Han runs, exact (not rounded).
#[derive(Debug, Clone)]
pub struct Starts {
    /// 3-DOF arm at the start of the smooth curve.
    pub curve: Vec<f64>,
    /// 3-DOF arm at the start of the triangle.
    pub triangle: Vec<f64>,
    /// 3-DOF arm at the start of each Fig. 4 line.
    pub lines: Vec<Vec<f64>>,
    /// PUMA 560 at the start of curve (17).
    pub puma: Vec<f64>,
}

/// [`start_configuration`] of every Li–Han run's path start, from the seeds
/// of `armctl_trajectory::paper::seeds`. (The Koivo–Guo runs start on their
/// IK reference, which is solved inside the limits.)
pub fn starts() -> Result<Starts, String> {
    use armctl_dynamics::robots;
    use armctl_trajectory::{paper, CartesianTrajectory};
    let lh3 = robots::li_han_3dof();
    let puma = robots::puma560();
    let e = |e: armctl_trajectory::TrajectoryError| e.to_string();
    let curve_start = paper::li_han_smooth_curve(paper::LI_HAN_FIG3_SPEED)
        .map_err(e)?
        .sample(0.0)
        .position;
    let tri_start = paper::li_han_triangle().map_err(e)?.sample(0.0).position;
    let puma_start = paper::li_han_curve17_puma(None).map_err(e)?.sample(0.0).position;
    let mut lines = Vec::new();
    for l in paper::li_han_lines().map_err(e)? {
        lines.push(start_configuration(
            &lh3,
            l.start(),
            &paper::seeds::LI_HAN_LINE_ELBOW_UP,
        )?);
    }
    Ok(Starts {
        curve: start_configuration(&lh3, curve_start, &paper::seeds::LI_HAN)?,
        triangle: start_configuration(&lh3, tri_start, &paper::seeds::LI_HAN_TRIANGLE)?,
        lines,
        puma: start_configuration(&puma, puma_start, &paper::seeds::PUMA_CURVE17)?,
    })
}

/// Li–Han K_d of the headline settings, by the balanced rule (not rounded).
#[derive(Debug, Clone)]
pub struct LiHanDamping {
    /// 3-DOF arm, constant β, at the curve start, t_s = 1 s.
    pub lh3_constant: Vec<f64>,
    /// 3-DOF arm, gain (18).
    pub lh3_gain18: Vec<f64>,
    /// PUMA rigid body (the headline model), gain (18), t_s = 2 s.
    pub puma_gain18: Vec<f64>,
    /// PUMA with the reflected rotor inertia G²Jm, gain (18).
    pub puma_rotor_gain18: Vec<f64>,
    /// PUMA rigid body, constant β.
    pub puma_constant: Vec<f64>,
}

/// The balanced-rule K_d of every Li–Han scenario.
pub fn li_han_dampings(s: &Starts) -> Result<LiHanDamping, String> {
    use armctl_dynamics::robots;
    let lh3 = robots::li_han_3dof();
    let puma = robots::puma560();
    let rotor: Vec<f64> = robots::puma560_drives()
        .iter()
        .map(|d| d.reflected_inertia())
        .collect();
    let kd = |m: &Model, q: &[f64], arm: &[f64], beta: f64, ts: f64| {
        li_han_damping_balanced(m, q, arm, beta, ts).map(|(k, _)| k)
    };
    Ok(LiHanDamping {
        lh3_constant: kd(&lh3, &s.curve, &[], BETA_CONSTANT, LH3_SETTLING_S)?,
        lh3_gain18: kd(&lh3, &s.curve, &[], BETA18_AT_ZERO, LH3_SETTLING_S)?,
        puma_gain18: kd(&puma, &s.puma, &[], BETA18_AT_ZERO, PUMA_SETTLING_S)?,
        puma_rotor_gain18: kd(&puma, &s.puma, &rotor, BETA18_AT_ZERO, PUMA_SETTLING_S)?,
        puma_constant: kd(&puma, &s.puma, &[], BETA_CONSTANT, PUMA_SETTLING_S)?,
    })
}

/// Every gain and start configuration the reproduce scenario files hold, as
/// `(file, dotted key, values)` by the rules above, gains rounded to 3
/// significant digits, start configurations to 6 decimals. A test checks the
/// files against this list; `cargo xtask gains` prints it.
pub fn scenario_gains() -> Result<Vec<ScenarioGain>, String> {
    use armctl_dynamics::robots;
    let r = |v: &[f64]| v.iter().copied().map(round3).collect::<Vec<f64>>();
    let r6 = |v: &[f64]| v.iter().copied().map(round6).collect::<Vec<f64>>();
    let starts = starts()?;
    let kd = li_han_dampings(&starts)?;
    let lh3 = robots::li_han_3dof();
    let puma = robots::puma560();
    let stanford = robots::stanford();
    let stanford_arm: Vec<f64> = armctl_control::MotorPreset::Stanford
        .motors()
        .iter()
        .map(|m| m.rotor_inertia * m.gear_ratio * m.gear_ratio)
        .collect();
    let qs = [0.0, 0.0, 0.6, 0.0, 0.0, 0.0];
    let (kp3, kv3) = joint_pd(&lh3, &[0.0; 3], &[])?;
    let (kpp, kvp) = joint_pd(&puma, &starts.puma, &[])?;
    let (kps, kvs) = joint_pd(&stanford, &qs, &stanford_arm)?;
    let (ct_kp, ct_kv) = computed_torque();
    let mut out = Vec::new();
    for f in [
        "lh3_curve.toml",
        "lh3_lines.toml",
        "lh3_triangle.toml",
        "lh3_moving_target.toml",
    ] {
        out.push((f, "controller.joint_damping", r(&kd.lh3_constant)));
    }
    out.push((
        "lh3_curve_gain18.toml",
        "controller.joint_damping",
        r(&kd.lh3_gain18),
    ));
    out.push((
        "puma_curve17.toml",
        "controller.joint_damping",
        r(&kd.puma_gain18),
    ));
    out.push((
        "puma_curve17_rotor.toml",
        "controller.joint_damping",
        r(&kd.puma_rotor_gain18),
    ));
    out.push((
        "puma_curve17_constant.toml",
        "controller.joint_damping",
        r(&kd.puma_constant),
    ));
    for f in ["lh3_curve.toml", "lh3_curve_gain18.toml"] {
        out.push((f, "initial.q", r6(&starts.curve)));
    }
    out.push(("lh3_lines.toml", "initial.q", r6(&starts.lines[0])));
    out.push(("lh3_triangle.toml", "initial.q", r6(&starts.triangle)));
    for f in [
        "puma_curve17.toml",
        "puma_curve17_rotor.toml",
        "puma_curve17_constant.toml",
    ] {
        out.push((f, "initial.q", r6(&starts.puma)));
    }
    out.push(("lh3_joint_pd.toml", "controller.kp", r(&kp3)));
    out.push(("lh3_joint_pd.toml", "controller.kv", r(&kv3)));
    out.push(("puma_joint_pd.toml", "controller.kp", r(&kpp)));
    out.push(("puma_joint_pd.toml", "controller.kv", r(&kvp)));
    out.push(("kg_joint_pd.toml", "controller.kp", r(&kps)));
    out.push(("kg_joint_pd.toml", "controller.kv", r(&kvs)));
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

#[cfg(test)]
mod tests {
    use super::*;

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
    fn balanced_damping_on_the_puma_wrist_is_a_time_constant() {
        // Hand = wrist centre: the wrist joints are unsprung.
        let puma = armctl_dynamics::robots::puma560();
        let q = [0.3, 0.9, -3.5, 0.0, 0.5, 0.0];
        let (kd, zeta) = li_han_damping_balanced(&puma, &q, &[], 4586.0, 2.0).unwrap();
        let (mii, _) = diagonals(&puma, &q, &[]).unwrap();
        for i in 3..6 {
            assert!(zeta[i].is_nan());
            assert!((kd[i] - mii[i] / UNSPRUNG_TIME_CONSTANT).abs() < 1e-15);
        }
        for (i, z) in zeta.iter().take(3).enumerate() {
            assert!(*z > 0.0 && *z < 0.1, "joint {}: ζ = {z}", i + 1);
        }
    }
}
