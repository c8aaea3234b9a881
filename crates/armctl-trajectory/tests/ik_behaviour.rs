//! IK and conversion behaviour beyond round trips: bad input and
//! unreachable targets give typed errors with a finite closest solution and
//! residual; arms with fewer joints than task rows (JᵀJ form); singular
//! targets; limits enforced; determinism.

mod common;

use armctl_dynamics::{forward_kinematics, frame_position, robots};
use armctl_trajectory::{
    cartesian_to_joint, paper, ConversionOptions, IkErrorKind, IkOptions, IkSolver, IkTarget, LimitPolicy,
    OrientationMode, TrajectoryError,
};
use nalgebra::{Isometry3, Vector3};

#[test]
fn bad_input_is_typed() {
    let model = common::puma();
    assert!(matches!(
        IkSolver::new(&model, 10_000, IkOptions::default()),
        Err(TrajectoryError::Dynamics { .. })
    ));
    let bad_opts = IkOptions {
        max_step: 0.0,
        ..IkOptions::default()
    };
    assert!(matches!(
        IkSolver::for_tip(&model, bad_opts),
        Err(TrajectoryError::NotPositive { .. })
    ));
    let mut s = IkSolver::for_tip(&model, IkOptions::default()).unwrap();
    let target = IkTarget::Position(Vector3::new(0.5, 0.0, 0.5));
    let e = s.solve(&model, &target, &[0.0; 5]).unwrap_err();
    assert!(matches!(e.kind, IkErrorKind::BadInput { .. }));
    let e = s
        .solve(&model, &target, &[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0])
        .unwrap_err();
    assert!(matches!(e.kind, IkErrorKind::BadInput { .. }));
    let e = s
        .solve(
            &model,
            &IkTarget::Position(Vector3::new(f64::INFINITY, 0.0, 0.0)),
            &[0.0; 6],
        )
        .unwrap_err();
    assert!(matches!(e.kind, IkErrorKind::BadInput { .. }));
    let line = paper::koivo_guo_line().unwrap();
    let opts = ConversionOptions::new(0.01);
    let st = robots::stanford();
    assert!(matches!(
        cartesian_to_joint(&st, st.tip(), &line, &[0.0; 3], &opts),
        Err(TrajectoryError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        cartesian_to_joint(&st, st.tip(), &line, &[f64::NAN; 6], &opts),
        Err(TrajectoryError::NonFinite { .. })
    ));
    assert!(cartesian_to_joint(
        &st,
        st.tip(),
        &line,
        &paper::seeds::KOIVO_GUO_LINE,
        &ConversionOptions::new(-1.0)
    )
    .is_err());
}

#[test]
fn unreachable_target_returns_closest_and_residual() {
    let model = common::li_han();
    let mut s = IkSolver::for_tip(
        &model,
        IkOptions {
            restarts: 3,
            ..IkOptions::default()
        },
    )
    .unwrap();
    // 2 m away; the arm reaches 0.8636 m: the best is the arm stretched out.
    let target = Vector3::new(2.0, 0.0, 0.0);
    let e = s
        .solve(&model, &IkTarget::Position(target), &[0.0, 0.2, -1.2])
        .unwrap_err();
    assert!(matches!(e.kind, IkErrorKind::NotConverged));
    assert!(e.closest.iter().all(|x| x.is_finite()));
    // Near the optimum the arm is stretched (singular), so damped steps creep
    // towards it; the closest found is within a few mm of the true optimum.
    let optimum = 2.0 - 2.0 * 0.4318;
    assert!(
        e.position_residual >= optimum - 1e-12 && e.position_residual < optimum + 1e-2,
        "{}",
        e.position_residual
    );
    let mut d = model.data();
    forward_kinematics(&model, &mut d, e.closest.as_slice()).unwrap();
    let p = frame_position(&model, &d, model.tip()).unwrap();
    assert!(((p - target).norm() - e.position_residual).abs() < 1e-12);
    // PUMA full pose, out of reach: still finite.
    let puma = common::puma();
    let mut s = IkSolver::for_tip(
        &puma,
        IkOptions {
            restarts: 2,
            ..IkOptions::default()
        },
    )
    .unwrap();
    let e = s
        .solve(
            &puma,
            &IkTarget::Pose(Isometry3::translation(3.0, 1.0, 0.0)),
            &[0.0; 6],
        )
        .unwrap_err();
    assert!(
        e.closest.iter().all(|x| x.is_finite())
            && e.position_residual.is_finite()
            && e.orientation_residual.is_finite()
    );
}

#[test]
fn fewer_joints_than_task_rows_and_singular_targets() {
    // Planar 2R, 3-D position target in its plane: n = 2 < 3 rows (JᵀJ form).
    let arm = robots::planar_2r(0.5, 0.4, 1.0, 1.0);
    let mut s = IkSolver::for_tip(&arm, IkOptions::default()).unwrap();
    let q = [0.4, 1.1];
    let mut d = arm.data();
    forward_kinematics(&arm, &mut d, &q).unwrap();
    let p = frame_position(&arm, &d, arm.tip()).unwrap();
    let stats = s.solve(&arm, &IkTarget::Position(p), &[0.0, 0.3]).unwrap();
    assert!(stats.position_residual < 1e-10);
    // Li–Han arm: the singular origin itself and a point on the base axis.
    let li = common::li_han();
    let mut s = IkSolver::for_tip(&li, IkOptions::default()).unwrap();
    for target in [Vector3::zeros(), Vector3::new(0.0, 0.0, 0.5)] {
        let stats = s
            .solve(&li, &IkTarget::Position(target), &[0.3, 0.5, 1.0])
            .unwrap();
        assert!(stats.position_residual < 1e-10);
        assert!(
            stats.min_singular_value < 1e-4,
            "σ_min {} at {target:?}",
            stats.min_singular_value
        );
    }
}

#[test]
fn limits_enforced_and_deterministic() {
    let model = common::stanford();
    let opts = IkOptions::default();
    let mut a = IkSolver::for_tip(&model, opts).unwrap();
    let mut b = IkSolver::for_tip(&model, opts).unwrap();
    // A point 0.15 m from the shoulder needs the boom below its 0.3048 m limit.
    let target = IkTarget::Position(Vector3::new(0.0, 0.154, 0.412 + 0.15));
    let ra = a.solve(&model, &target, &[0.0, 0.5, 0.5, 0.0, 0.5, 0.0]);
    let rb = b.solve(&model, &target, &[0.0, 0.5, 0.5, 0.0, 0.5, 0.0]);
    assert_eq!(ra, rb, "same inputs, same result");
    let e = ra.unwrap_err();
    assert!(
        e.closest[2] >= 0.3048 - 1e-15,
        "boom {} below its limit",
        e.closest[2]
    );
    assert!(e.position_residual > 0.1);
    // The paper's line read in the base frame (not the shoulder frame the
    // reproduction uses) retracts the boom to 0.176 m: converted with limits
    // enforced it leaves a path error but stays inside.
    let law = armctl_trajectory::TimeLaw::triangular(0.6, 0.33).unwrap();
    let line = armctl_trajectory::LinePath::new(paper::koivo_guo_p1(), paper::koivo_guo_p2(), law).unwrap();
    let mut opts = ConversionOptions::new(0.005);
    opts.limits = LimitPolicy::Enforce;
    opts.orientation = OrientationMode::PositionOnly;
    let out = cartesian_to_joint(&model, model.tip(), &line, &paper::seeds::KOIVO_GUO_LINE, &opts).unwrap();
    assert!(out.report.limit_violations.is_empty());
    assert!(!out.report.ik_failures.is_empty() && out.report.max_position_residual > 0.05);
    assert!(out.report.ensure_clean().is_err());
}
