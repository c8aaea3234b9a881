//! The closed-form PUMA 560 solver against the model's forward kinematics
//! (every branch reproduces the pose; the branch of q gives back q) and
//! against the numerical DLS solver (its answer is one of the eight).

mod common;

use armctl_dynamics::{forward_kinematics, frame_pose, Model};
use armctl_trajectory::{IkOptions, IkSolver, IkTarget, PumaBranch, PumaIk};
use common::Rng;
use nalgebra::Isometry3;
use std::f64::consts::PI;

fn fk(model: &Model, q: &[f64]) -> Isometry3<f64> {
    let mut d = model.data();
    forward_kinematics(model, &mut d, q).unwrap();
    frame_pose(model, &d, model.tip()).unwrap()
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

#[test]
fn every_branch_reproduces_the_pose_and_q_is_recovered() {
    let model = common::puma();
    let ik = PumaIk::puma560().unwrap();
    let mut rng = Rng::new(11);
    let (mut recovered, mut total, mut branches_ok) = (0, 0, 0);
    for _ in 0..300 {
        let q = rng.configuration(&model, 0.0);
        // Skip configurations within 1e-3 rad of the wrist singularity
        // (θ₄, θ₆ not individually defined there).
        if q[4].abs() < 1e-3 {
            continue;
        }
        total += 1;
        let pose = fk(&model, q.as_slice());
        for (b, sol) in PumaBranch::ALL.iter().zip(ik.solve_all(&pose)) {
            let sol = sol.unwrap_or_else(|| panic!("branch {b:?} unreachable for a reachable pose"));
            let (ep, eo) = pose_error(&fk(&model, &sol), &pose);
            assert!(
                ep < 1e-9 && eo < 1e-9,
                "branch {b:?}: residual {ep:e} m {eo:e} rad"
            );
            assert_eq!(
                ik.branch_of(&sol),
                *b,
                "branch_of disagrees with the solved branch"
            );
            branches_ok += 1;
        }
        let qa: [f64; 6] = std::array::from_fn(|i| q[i]);
        let sol = ik.solve(&pose, ik.branch_of(&qa)).unwrap();
        if (0..6).all(|i| angle_diff(sol[i], q[i]) < 1e-7) {
            recovered += 1;
        }
    }
    println!("PUMA analytic: {branches_ok} branch solutions exact; q recovered from its branch in {recovered}/{total}");
    assert_eq!(recovered, total);
}

#[test]
fn dls_agrees_with_an_analytic_branch() {
    let model = common::puma();
    let ik = PumaIk::puma560().unwrap();
    let mut solver = IkSolver::for_tip(&model, IkOptions::default()).unwrap();
    let mut rng = Rng::new(12);
    let (mut agree, mut solved) = (0, 0);
    for _ in 0..200 {
        let q = rng.configuration(&model, 0.0);
        if q[4].abs() < 1e-2 {
            continue;
        }
        let pose = fk(&model, q.as_slice());
        let seed = rng.configuration(&model, 0.0);
        if solver
            .solve(&model, &IkTarget::Pose(pose), seed.as_slice())
            .is_err()
        {
            continue;
        }
        solved += 1;
        let s = solver.solution();
        let matches = ik
            .solve_all(&pose)
            .iter()
            .flatten()
            .any(|a| (0..6).all(|i| angle_diff(a[i], s[i]) < 1e-6));
        if matches {
            agree += 1;
        }
    }
    println!("DLS vs analytic: {agree}/{solved} DLS solutions equal an analytic branch (mod 2π)");
    assert!(solved >= 195);
    assert_eq!(agree, solved);
}

#[test]
fn unreachable_and_bad_input() {
    let ik = PumaIk::puma560().unwrap();
    let far = Isometry3::translation(3.0, 0.0, 0.7);
    for b in PumaBranch::ALL {
        let e = ik.solve(&far, b).unwrap_err();
        assert!(e.position_residual.is_finite() && e.position_residual > 1.0);
    }
    let bad = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert!(ik.solve(&bad, PumaBranch::ALL[0]).is_err());
    let mut stanford = armctl_dynamics::robots::stanford_dh();
    assert!(PumaIk::from_dh(&stanford).is_err());
    stanford.truncate(3);
    assert!(PumaIk::from_dh(&stanford).is_err());
}
