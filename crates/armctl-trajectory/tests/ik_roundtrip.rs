//! IK round trip on random reachable poses: draw q inside the limits, take
//! its FK pose (or position), solve from an independent random seed inside
//! the limits, and count solves within 1e-9 m / 1e-9 rad (the issue asks
//! for ≥ 99.5 %). Success rates and residuals are printed
//! (`cargo test -p armctl-trajectory --test ik_roundtrip -- --nocapture`).

mod common;

use armctl_dynamics::{forward_kinematics, frame_pose, Model};
use armctl_trajectory::{IkOptions, IkSolver, IkTarget};
use common::Rng;

const POSES: usize = 400;

fn round_trip(name: &str, model: &Model, position_only: bool, seed: u64) -> f64 {
    let mut rng = Rng::new(seed);
    let mut solver = IkSolver::for_tip(model, IkOptions::default()).unwrap();
    let mut data = model.data();
    let (mut ok, mut worst_p, mut worst_o, mut iters, mut attempts) = (0, 0.0f64, 0.0f64, 0, 0);
    for _ in 0..POSES {
        let q = rng.configuration(model, 0.0);
        forward_kinematics(model, &mut data, q.as_slice()).unwrap();
        let pose = frame_pose(model, &data, model.tip()).unwrap();
        let target = if position_only {
            IkTarget::Position(pose.translation.vector)
        } else {
            IkTarget::Pose(pose)
        };
        let seed_q = rng.configuration(model, 0.0);
        match solver.solve(model, &target, seed_q.as_slice()) {
            Ok(stats) => {
                // Independent check of the residual with a fresh FK.
                forward_kinematics(model, &mut data, solver.solution().as_slice()).unwrap();
                let got = frame_pose(model, &data, model.tip()).unwrap();
                let ep = (got.translation.vector - pose.translation.vector).norm();
                let eo = if position_only {
                    0.0
                } else {
                    got.rotation.angle_to(&pose.rotation)
                };
                worst_p = worst_p.max(ep);
                worst_o = worst_o.max(eo);
                iters += stats.iterations;
                attempts += stats.attempts;
                if ep <= 1e-9 && eo <= 1e-9 {
                    ok += 1;
                }
                for (j, joint) in model.joints().iter().enumerate() {
                    let x = solver.solution()[j];
                    assert!(
                        x >= joint.limits.lower && x <= joint.limits.upper,
                        "limit violated"
                    );
                }
            }
            Err(e) => {
                assert!(e.closest.iter().all(|x| x.is_finite()));
                assert!(e.position_residual.is_finite());
            }
        }
    }
    let rate = ok as f64 / POSES as f64;
    println!(
        "{name}: {ok}/{POSES} = {:.1} % within 1e-9; worst residual {worst_p:.2e} m, {worst_o:.2e} rad; \
         mean {:.1} iterations, {:.2} attempts per solve",
        100.0 * rate,
        iters as f64 / ok.max(1) as f64,
        attempts as f64 / ok.max(1) as f64
    );
    rate
}

#[test]
fn puma560_full_pose() {
    assert!(round_trip("PUMA 560 pose", &common::puma(), false, 1) >= 0.995);
}

#[test]
fn ur5_full_pose() {
    assert!(round_trip("UR5 pose (tool0)", &common::ur5(), false, 2) >= 0.995);
}

#[test]
fn li_han_position_only() {
    assert!(round_trip("Li-Han 3-DOF position", &common::li_han(), true, 3) >= 0.995);
}

#[test]
fn stanford_full_pose() {
    assert!(round_trip("Stanford pose", &common::stanford(), false, 4) >= 0.995);
}
