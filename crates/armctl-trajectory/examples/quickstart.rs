//! Build a path, sample it at a controller period, solve IK along it.
//!
//! `cargo run -p armctl-trajectory --example quickstart`

use armctl_dynamics::robots;
use armctl_dynamics::units::{inches3, to_inches};
use armctl_trajectory::{
    paper, CartesianTrajectory, IkOptions, IkSolver, IkTarget, LinePath, TimeLaw, TrajectoryError,
};

fn main() -> Result<(), TrajectoryError> {
    // A line given in inches, as a paper would, with a trapezoidal profile.
    let line = LinePath::new(
        inches3(20.0, 0.0, 10.0),
        inches3(20.0, 10.0, 15.0),
        TimeLaw::trapezoidal(1.0, 0.25)?,
    )?;
    println!("line: {:.3} m, peak {:.3} m/s", line.length(), line.peak_speed());

    // Koivo–Guo trajectory 1, as the experiments use it.
    let kg = paper::koivo_guo_line()?;
    let peak = kg.sample(paper::KOIVO_GUO_LINE_PEAK_TIME).velocity.norm();
    println!(
        "Koivo-Guo line: peak {peak:.2} m/s = {:.0} in/s (the paper's text says 98 in/s)",
        to_inches(peak)
    );

    // IK along Li–Han curve (17) on the PUMA 560, warm-started sample to sample.
    let puma = robots::puma560();
    let curve = paper::li_han_curve17_puma(None)?;
    let mut ik = IkSolver::for_tip(&puma, IkOptions::path_following())?;
    let mut q = paper::seeds::PUMA_CURVE17.to_vec();
    // The solver enforces joint limits: curve (17) circles the base axis once,
    // joint 1 of the PUMA covers only ±160°, so the IK reports failures (with
    // the closest solution) once joint 1 reaches its limit.
    let (mut worst, mut failures, mut first_failure) = (0.0f64, 0, None);
    for (t, s) in curve.samples(0.1)? {
        match ik.solve(&puma, &IkTarget::Position(s.position), &q) {
            Ok(stats) => {
                worst = worst.max(stats.position_residual);
                q.copy_from_slice(ik.solution().as_slice());
            }
            Err(e) => {
                failures += 1;
                first_failure.get_or_insert((t, e.to_string()));
                q.copy_from_slice(e.closest.as_slice());
            }
        }
    }
    println!("curve (17) on the PUMA 560: worst residual of the converged solves {worst:.1e} m; {failures} samples failed");
    if let Some((t, e)) = first_failure {
        println!("  first failure at t = {t:.1} s: {e}");
    }
    Ok(())
}
