//! Converts the papers' reference paths to joint space on the robots the
//! experiments use and prints what the conversion reports: joint ranges,
//! peak joint speeds, the smallest Jacobian singular value, limit
//! violations and IK failures.
//!
//! `cargo run --release -p armctl-trajectory --example paper_paths`

use armctl_dynamics::{robots, Model};
use armctl_trajectory::{
    cartesian_to_joint, paper, CartesianTrajectory, ConversionOptions, JointPath, OrientationMode,
    TrajectoryError,
};

fn report(
    name: &str,
    model: &Model,
    path: &dyn CartesianTrajectory,
    seed: &[f64],
    mode: OrientationMode,
) -> Result<JointPath, TrajectoryError> {
    let mut opts = ConversionOptions::new(0.002);
    opts.orientation = mode;
    let out = cartesian_to_joint(model, model.tip(), path, seed, &opts)?;
    let r = &out.report;
    println!("== {name} on {} ({} samples, T = 2 ms)", model.name(), r.samples);
    println!(
        "   max IK residual {:.1e} m / {:.1e} rad; min singular value {:.4} at t = {:.3} s; max joint step {:.4} (joint {}) at t = {:.3} s; {} IK failures",
        r.max_position_residual, r.max_orientation_residual, r.min_singular_value.0, r.min_singular_value.1,
        r.max_joint_step.0, r.max_joint_step.1 + 1, r.max_joint_step.2, r.ik_failures.len()
    );
    for (j, ((lo, hi), v)) in r.joint_ranges.iter().zip(&r.max_joint_speed).enumerate() {
        let prismatic = model.joints()[j].joint_type.is_prismatic();
        let (unit, scale) = if prismatic {
            ("m", 1.0)
        } else {
            ("deg", 180.0 / std::f64::consts::PI)
        };
        println!(
            "   q{}: [{:9.3}, {:9.3}] {unit} (span {:8.3}), peak |q̇| {:7.3} {}/s",
            j + 1,
            lo * scale,
            hi * scale,
            (hi - lo) * scale,
            v,
            if prismatic { "m" } else { "rad" }
        );
    }
    for v in &r.limit_violations {
        println!(
            "   LIMIT: {} outside [{:.4}, {:.4}] from t = {:.3} s for {} samples, worst {:.4} at t = {:.3} s",
            v.name, v.lower, v.upper, v.first_time, v.samples, v.worst_value, v.worst_time
        );
    }
    Ok(out)
}

fn main() -> Result<(), TrajectoryError> {
    let stanford = robots::stanford();
    let (line_seed, circle_seed) = (paper::seeds::KOIVO_GUO_LINE, paper::seeds::KOIVO_GUO_CIRCLE);
    report(
        "Koivo-Guo line (0.6 s + hold)",
        &stanford,
        &paper::koivo_guo_line_run()?,
        &line_seed,
        OrientationMode::FollowPath,
    )?;
    report(
        "Koivo-Guo circle (0.8 s + hold)",
        &stanford,
        &paper::koivo_guo_circle_run()?,
        &circle_seed,
        OrientationMode::FollowPath,
    )?;
    let li_han = robots::li_han_3dof();
    let q0 = paper::seeds::LI_HAN;
    report(
        "Li-Han smooth curve 0.2 m/s",
        &li_han,
        &paper::li_han_smooth_curve(0.2)?,
        &q0,
        OrientationMode::PositionOnly,
    )?;
    let seeds = paper::seeds::LI_HAN_LINES;
    for (i, line) in paper::li_han_lines()?.iter().enumerate() {
        report(
            &format!("Li-Han line {}", i + 1),
            &li_han,
            line,
            &seeds[i],
            OrientationMode::PositionOnly,
        )?;
    }
    report(
        "Li-Han triangle",
        &li_han,
        &paper::li_han_triangle()?,
        &q0,
        OrientationMode::PositionOnly,
    )?;
    report(
        "Li-Han moving target",
        &li_han,
        &paper::li_han_moving_target()?,
        &paper::seeds::LI_HAN_MOVING_TARGET,
        OrientationMode::PositionOnly,
    )?;
    let puma = robots::puma560();
    let qp = paper::seeds::PUMA_CURVE17;
    report(
        "Li-Han curve (17) as written",
        &puma,
        &paper::li_han_curve17_puma(None)?,
        &qp,
        OrientationMode::PositionOnly,
    )?;
    report(
        "Li-Han curve (17) at 0.5 m/s",
        &puma,
        &paper::li_han_curve17_puma(Some(0.5))?,
        &qp,
        OrientationMode::PositionOnly,
    )?;
    Ok(())
}
