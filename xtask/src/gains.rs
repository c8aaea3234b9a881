//! The reproduce scenarios' gains and start configurations, so no number in
//! `xtask/scenarios/*.toml` is hand-tuned: `cargo xtask gains` prints them,
//! and a test checks the files against them.
//!
//! The gain rules are `armctl_control::tuning`'s; here they are evaluated
//! for each scenario, with the experiment's settings:
//!
//! * Start configurations: every run starts at rest inside the joint
//!   limits, at the IK solution of its path's start point from a stated
//!   seed (which picks the branch), limits enforced
//!   ([`start_configuration`]); `initial.q` in the files, 6 decimals.
//! * Li–Han K_d: *balanced damping* (`tuning::li_han_damping_balanced`,
//!   stated in `docs/reproduce.md` before its results were seen): each joint
//!   the Cartesian spring reaches gets the ζ solving `2 ζ = exp(−ζ ω t_s)`
//!   for the experiment's settling window t_s ([`LH3_SETTLING_S`],
//!   [`PUMA_SETTLING_S`]), a joint it does not reach (PUMA wrist, hand =
//!   wrist centre) a 0.1 s time constant; β is the constant gain, or
//!   β(0) = k (1 + 1/c) for the nonlinear gain (18) (its value at the small
//!   errors of tracking); at the run's start configuration.
//! * Joint PD and computed torque: `tuning::joint_pd` (critically damped at
//!   20 rad/s, each joint alone) and `tuning::computed_torque`.
//!
//! `M_ii` includes the reflected rotor inertia G²Jm when the plant has it
//! (PUMA 560 with rotor inertia: RTB drive data; Stanford: the `stanford`
//! motor preset).

use armctl_control::tuning::{computed_torque, joint_pd, li_han_damping_balanced};
use armctl_dynamics::Model;

/// Settling window of the 3-DOF curve, speed sweep, lines and triangle (s):
/// the "start transient" excluded from the curve's max error.
pub const LH3_SETTLING_S: f64 = 1.0;
/// Settling window of the PUMA curve (17) runs (s).
pub const PUMA_SETTLING_S: f64 = 2.0;
/// β(0) of the nonlinear gain (18), 300 (1 + 1/0.07) N/m.
pub const BETA18_AT_ZERO: f64 = 300.0 * (1.0 + 1.0 / 0.07);
/// The constant gain of the Li–Han runs, the base gain k of (18) (N/m).
pub const BETA_CONSTANT: f64 = 300.0;

fn text(e: armctl_control::ControlError) -> String {
    e.to_string()
}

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
        li_han_damping_balanced(m, q, arm, beta, ts)
            .map(|(k, _)| k)
            .map_err(text)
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
        .map(|m| m.reflected_inertia())
        .collect();
    let qs = [0.0, 0.0, 0.6, 0.0, 0.0, 0.0];
    let (kp3, kv3) = joint_pd(&lh3, &[0.0; 3], &[]).map_err(text)?;
    let (kpp, kvp) = joint_pd(&puma, &starts.puma, &[]).map_err(text)?;
    let (kps, kvs) = joint_pd(&stanford, &qs, &stanford_arm).map_err(text)?;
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
