//! Each control law checked against an independent computation: finite
//! differences of the potential (Li–Han), forward dynamics (computed torque,
//! operational space incl. full pose and the null-space projection on a
//! redundant task), the Jacobian (resolved rate, position and pose), the
//! motor's forward and inverse model (adapter), a closed-form AR plant
//! (Koivo–Guo), the SISO law against the block law's two R readings, and the
//! typed errors.
#![allow(clippy::needless_range_loop)]

use armctl_control::*;
use armctl_dynamics::{self as dynamics, robots, Model};
use armctl_trajectory::{orientation_error, CartesianSample, JointSample};
use nalgebra::{DVector, UnitQuaternion, Vector3};

const Q6: [f64; 6] = [0.3, -0.6, 0.9, 0.4, -0.5, 0.7];

fn meas(q: &[f64], qd: &[f64]) -> Measurement {
    Measurement {
        t: 0.0,
        q: DVector::from_column_slice(q),
        qd: DVector::from_column_slice(qd),
    }
}

fn cart(x: CartesianSample) -> Reference {
    Reference {
        joint: None,
        cartesian: Some(x),
    }
}

fn tip_pose(model: &Model, q: &[f64]) -> nalgebra::Isometry3<f64> {
    let mut d = model.data();
    dynamics::forward_kinematics(model, &mut d, q).unwrap();
    dynamics::frame_pose(model, &d, model.tip()).unwrap()
}

/// −∇_q of a scalar function of the tip pose by central differences.
fn neg_gradient(model: &Model, q: &[f64], f: &dyn Fn(&nalgebra::Isometry3<f64>) -> f64) -> Vec<f64> {
    let h = 1e-6;
    (0..q.len())
        .map(|i| {
            let mut qp = q.to_vec();
            let mut qm = q.to_vec();
            qp[i] += h;
            qm[i] -= h;
            -(f(&tip_pose(model, &qp)) - f(&tip_pose(model, &qm))) / (2.0 * h)
        })
        .collect()
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol * (1.0 + y.abs()), "{what}[{i}]: {x} vs {y}");
    }
}

#[test]
fn li_han_force_is_minus_gradient_of_the_potential() {
    let model = robots::puma560();
    let target = Vector3::new(0.35, -0.2, 0.25);
    let mut xd = CartesianSample::at_rest(target);
    let qdes = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
    xd.orientation = Some(qdes);
    for (space, pgain, ogain) in [
        (
            TaskSpace::Position,
            LiHanGain::Constant(400.0),
            LiHanGain::Constant(1.0),
        ),
        (
            TaskSpace::Position,
            LiHanGain::PAPER_NONLINEAR,
            LiHanGain::Constant(1.0),
        ),
        (
            TaskSpace::Pose,
            LiHanGain::Constant(250.0),
            LiHanGain::Nonlinear { k: 20.0, c: 0.1 },
        ),
    ] {
        let cfg = LiHanConfig {
            space,
            orientation_gain: ogain,
            gravity: GravityCompensation::None,
            ..LiHanConfig::position(0.001, pgain, vec![0.0; 6])
        };
        let mut c = LiHanController::new(model.clone(), cfg).unwrap();
        let mut tau = [0.0; 6];
        c.step(&meas(&Q6, &[0.0; 6]), &cart(xd), &mut tau).unwrap();
        let expected = neg_gradient(&model, &Q6, &|pose| {
            let mut p = pgain.potential((pose.translation.vector - target).norm());
            if space == TaskSpace::Pose {
                p += ogain.potential(orientation_error(&pose.rotation, &qdes).norm());
            }
            p
        });
        assert_close(&tau, &expected, 1e-5, &format!("{space:?} {pgain:?}"));
        // The Lyapunov function agrees with the potential at rest.
        let v = c.lyapunov(&Q6, &[0.0; 6], &xd).unwrap();
        assert_eq!(v.kinetic, 0.0);
        assert!(v.potential > 0.0);
    }
}

#[test]
fn li_han_damping_and_gravity_terms() {
    let model = robots::puma560();
    let heavy = model.with_payload(2.0, Vector3::new(0.0, 0.0, 0.05)).unwrap();
    let pose = tip_pose(&model, &Q6);
    let xd = CartesianSample::at_rest(pose.translation.vector);
    let qd = [0.1, -0.2, 0.3, 0.0, 0.5, -0.1];
    let kd = [3.0, 2.0, 1.0, 0.1, 0.1, 0.05];
    let cfg = LiHanConfig {
        gravity: GravityCompensation::Model(Box::new(heavy.clone())),
        ..LiHanConfig::position(0.001, LiHanGain::Constant(300.0), kd.to_vec())
    };
    let mut c = LiHanController::new(model.clone(), cfg).unwrap();
    let mut tau = [0.0; 6];
    c.step(&meas(&Q6, &qd), &cart(xd), &mut tau).unwrap();
    let mut d = heavy.data();
    let g = dynamics::gravity(&heavy, &mut d, &Q6).unwrap().clone();
    let expected: Vec<f64> = (0..6).map(|j| g[j] - kd[j] * qd[j]).collect();
    assert_close(&tau, &expected, 1e-9, "at target: G_model(q) − K_d q̇");
}

#[test]
fn computed_torque_with_the_exact_model_imposes_the_commanded_acceleration() {
    let model = robots::puma560();
    let kp = [100.0, 120.0, 90.0, 60.0, 50.0, 40.0];
    let kv = [20.0, 22.0, 19.0, 15.0, 14.0, 13.0];
    let mut c = ComputedTorque::new(model.clone(), 0.001, &kp, &kv).unwrap();
    let qd = [0.2, -0.1, 0.3, 0.4, -0.2, 0.1];
    let mut js = JointSample::zeros(6);
    for j in 0..6 {
        js.q[j] = Q6[j] + 0.05 * (j as f64 - 2.0);
        js.qd[j] = 0.1 * j as f64;
        js.qdd[j] = -0.3 + 0.1 * j as f64;
    }
    let mut tau = [0.0; 6];
    let r = Reference {
        joint: Some(js.clone()),
        cartesian: None,
    };
    c.step(&meas(&Q6, &qd), &r, &mut tau).unwrap();
    let mut d = model.data();
    let qdd = dynamics::aba(&model, &mut d, &Q6, &qd, &tau).unwrap().clone();
    let expected: Vec<f64> = (0..6)
        .map(|j| js.qdd[j] + kv[j] * (js.qd[j] - qd[j]) + kp[j] * (js.q[j] - Q6[j]))
        .collect();
    assert_close(qdd.as_slice(), &expected, 1e-8, "q̈ (ABA) vs commanded");
}

#[test]
fn operational_space_imposes_the_task_acceleration_on_a_square_arm() {
    let model = robots::li_han_3dof();
    let q = [0.4, -0.7, 1.1];
    let qd = [0.3, -0.2, 0.5];
    let cfg = OperationalSpaceConfig {
        period: 0.001,
        space: TaskSpace::Position,
        kp: 80.0,
        kv: 15.0,
        damping: 0.0,
        null_damping: 0.0,
        tip: None,
    };
    let mut c = OperationalSpace::new(model.clone(), cfg).unwrap();
    let mut xd = CartesianSample::at_rest(Vector3::new(0.3, 0.2, 0.1));
    xd.velocity = Vector3::new(0.1, 0.0, -0.1);
    xd.acceleration = Vector3::new(0.5, -0.2, 0.3);
    let mut tau = [0.0; 3];
    c.step(&meas(&q, &qd), &cart(xd), &mut tau).unwrap();
    let mut d = model.data();
    let qdd = dynamics::aba(&model, &mut d, &q, &qd, &tau).unwrap().clone();
    let jac = dynamics::frame_jacobian(
        &model,
        &mut d,
        &q,
        model.tip(),
        dynamics::ReferenceFrame::WorldAligned,
    )
    .unwrap()
    .clone();
    let jdqd = *dynamics::jacobian_dot_times_qd(&model, &mut d, &q, &qd, model.tip()).unwrap();
    let x = tip_pose(&model, &q).translation.vector;
    let xdot = jac.fixed_rows::<3>(0) * DVector::from_column_slice(&qd);
    let xddot = jac.fixed_rows::<3>(0) * &qdd + jdqd.fixed_rows::<3>(0);
    for r in 0..3 {
        let want = xd.acceleration[r] + 15.0 * (xd.velocity[r] - xdot[r]) + 80.0 * (xd.position[r] - x[r]);
        assert!(
            (xddot[r] - want).abs() < 1e-7 * (1.0 + want.abs()),
            "ẍ[{r}] = {} vs {want}",
            xddot[r]
        );
    }
}

#[test]
fn resolved_rate_joint_velocity_reproduces_the_task_velocity() {
    let model = robots::li_han_3dof();
    let q = [0.4, -0.7, 1.1];
    let cfg = ResolvedRateConfig {
        period: 0.001,
        space: TaskSpace::Position,
        task_gain: 4.0,
        damping: 0.0,
        kp: vec![0.0; 3],
        kv: vec![1.0; 3],
        gravity: false,
        tip: None,
    };
    let mut c = ResolvedRate::new(model.clone(), cfg).unwrap();
    let mut xd = CartesianSample::at_rest(Vector3::new(0.3, 0.2, 0.1));
    xd.velocity = Vector3::new(0.1, 0.05, -0.1);
    let mut tau = [0.0; 3];
    c.step(&meas(&q, &[0.0; 3]), &cart(xd), &mut tau).unwrap();
    let qdr = DVector::from_column_slice(c.joint_velocity_reference());
    // With Kv = 1, q̇ = 0 and no gravity the torque is q̇_r itself.
    assert_close(&tau, qdr.as_slice(), 1e-12, "τ = Kv q̇_r");
    let mut d = model.data();
    let jac = dynamics::frame_jacobian(
        &model,
        &mut d,
        &q,
        model.tip(),
        dynamics::ReferenceFrame::WorldAligned,
    )
    .unwrap()
    .clone();
    let v = jac.fixed_rows::<3>(0) * qdr;
    let x = tip_pose(&model, &q).translation.vector;
    let want = xd.velocity - 4.0 * (x - xd.position);
    assert_close(v.as_slice(), want.as_slice(), 1e-9, "J q̇_r");
}

#[test]
fn voltage_adapter_delivers_the_inner_torque_through_the_motor() {
    let model = robots::puma560();
    let inner = JointPd::with_gravity(0.001, &[50.0; 6], &[5.0; 6], model).unwrap();
    let motor = MotorParameters {
        torque_constant: 0.228,
        back_emf: 0.228,
        resistance: 1.6,
        gear_ratio: 62.6,
        rotor_inertia: 2e-4,
        viscous: 1.5e-3,
        coulomb: (0.4, -0.43),
    };
    let mut c =
        TorqueToVoltage::new(inner, vec![motor; 6], InverseMotorTerms::default(), f64::INFINITY).unwrap();
    assert_eq!(c.info().output(), Actuation::Voltage);
    let qd = [0.1, -0.2, 0.0, 0.3, 0.0, -0.1];
    let mut js = JointSample::zeros(6);
    js.q = DVector::from_column_slice(&[0.35, -0.5, 0.8, 0.5, -0.4, 0.6]);
    let r = Reference {
        joint: Some(js),
        cartesian: None,
    };
    let mut v = [0.0; 6];
    c.step(&meas(&Q6, &qd), &r, &mut v).unwrap();
    let tau = c.last_torque().to_vec();
    for j in 0..6 {
        let delivered = motor.joint_torque(v[j], qd[j], 0.0);
        assert!(
            (delivered - tau[j]).abs() < 1e-9 * (1.0 + tau[j].abs()),
            "joint {j}"
        );
    }
    assert!(TorqueToVoltage::new(
        SisoStc::new(6, SisoStcConfig::guarded(0.016, 6)).unwrap(),
        vec![motor; 6],
        InverseMotorTerms::default(),
        40.0
    )
    .is_err());
}

#[test]
fn koivo_guo_law_closed_form() {
    // (24) with ε = b̂⁰²: u = e / (2 b̂⁰).
    assert_eq!(koivo_guo_law(0.5, 0.25, 2.0), Some(2.0));
    assert_eq!(koivo_guo_law(0.5, 0.0, 2.0), Some(4.0));
    assert_eq!(koivo_guo_law(0.0, 1.0, 2.0), Some(0.0));
    assert_eq!(koivo_guo_law(0.0, 0.0, 2.0), None);
    assert_eq!(koivo_guo_law(f64::NAN, 0.0, 2.0), None);
}

/// v(k) = a² v(k−2) + b⁰ u(k−1) + b¹ u(k−2) + h, noise-free, started
/// from the true parameters with ε = 0: the law is deadbeat, so the
/// velocity equals the reference one sample after it is asked for.
#[test]
fn siso_stc_with_true_parameters_is_deadbeat_on_its_own_model() {
    let (a2, b0, b1, h) = (0.6, 0.08, 0.03, -0.05);
    let t = 0.01;
    let cfg = SisoStcConfig {
        initial_estimate: [a2, b0, b1, h],
        initial_covariance: 1e-12,
        epsilon: EpsilonPolicy::Zero,
        position_gain: 0.0,
        voltage_limit: f64::INFINITY,
        forgetting: 1.0,
        b0_floor: None,
        ..SisoStcConfig::guarded(t, 1)
    };
    let mut c = SisoStc::new(1, cfg).unwrap();
    let (mut v, mut v1, mut u1, mut y) = (0.0, 0.0, 0.0, 0.0);
    let mut cmd = [0.0];
    let vref = |k: usize| 0.5 * (k as f64 * 0.05).sin();
    for k in 0..200 {
        let mut js = JointSample::zeros(1);
        // v_d(k+1) ≈ q̇_d(k) + T q̈_d(k): give the exact next value via q̈.
        js.qd[0] = vref(k);
        js.qdd[0] = (vref(k + 1) - vref(k)) / t;
        let r = Reference {
            joint: Some(js),
            cartesian: None,
        };
        c.step(&meas(&[y], &[v]), &r, &mut cmd).unwrap();
        if k >= 1 {
            assert!((v - vref(k)).abs() < 1e-9, "k = {k}: v = {v}, v* = {}", vref(k));
        }
        let u = cmd[0];
        let vn = a2 * v1 + b0 * u + b1 * u1 + h;
        v1 = v;
        u1 = u;
        v = vn;
        y += t * v;
    }
}

#[test]
fn paper_literal_stc_stops_at_zero_over_zero_with_a_typed_error() {
    let mut c = SisoStc::new(2, SisoStcConfig::paper_literal(0.016, 2)).unwrap();
    let r = Reference {
        joint: Some(JointSample::zeros(2)),
        cartesian: None,
    };
    let mut u = [0.0; 2];
    let e = c.step(&meas(&[0.0, 0.0], &[0.0, 0.0]), &r, &mut u).unwrap_err();
    assert!(matches!(e, ControlError::DegenerateLaw { joint: 0, .. }), "{e}");
    // The documented fallback: u = 0 and a count.
    let cfg = SisoStcConfig {
        on_degenerate: DegeneratePolicy::ZeroCommand,
        ..SisoStcConfig::paper_literal(0.016, 2)
    };
    let mut c = SisoStc::new(2, cfg).unwrap();
    c.step(&meas(&[0.0, 0.0], &[0.0, 0.0]), &r, &mut u).unwrap();
    assert_eq!(u, [0.0, 0.0]);
    assert_eq!(c.degenerate_steps(), 2);
    // The block form hits the same 0/0 with B̂₀ = 0.
    let mut b = BlockStc::new(BlockStcConfig::paper_literal(0.016)).unwrap();
    let r6 = Reference {
        joint: Some(JointSample::zeros(6)),
        cartesian: None,
    };
    let mut u6 = [0.0; 6];
    assert!(matches!(
        b.step(&meas(&[0.0; 6], &[0.0; 6]), &r6, &mut u6),
        Err(ControlError::DegenerateLaw { .. })
    ));
}

#[test]
fn constructors_reject_bad_settings() {
    let model = robots::puma560();
    let bad_gain = LiHanController::new(
        model.clone(),
        LiHanConfig::position(0.001, LiHanGain::Constant(-1.0), vec![1.0; 6]),
    );
    assert!(matches!(bad_gain, Err(ControlError::InvalidParameter { .. })));
    let nan_damp = LiHanController::new(
        model.clone(),
        LiHanConfig::position(0.001, LiHanGain::Constant(1.0), vec![f64::NAN; 6]),
    );
    assert!(matches!(nan_damp, Err(ControlError::InvalidParameter { .. })));
    let short = LiHanController::new(
        model.clone(),
        LiHanConfig::position(0.001, LiHanGain::Constant(1.0), vec![1.0; 5]),
    );
    assert!(matches!(
        short,
        Err(ControlError::DimensionMismatch {
            expected: 6,
            got: 5,
            ..
        })
    ));
    let no_tip = LiHanController::new(
        model.clone(),
        LiHanConfig {
            tip: Some(10_000),
            ..LiHanConfig::position(0.001, LiHanGain::Constant(1.0), vec![1.0; 6])
        },
    );
    assert!(matches!(
        no_tip,
        Err(ControlError::MissingTipFrame { frame: Some(10_000) })
    ));
    let wrong_gravity = LiHanController::new(
        model.clone(),
        LiHanConfig {
            gravity: GravityCompensation::Model(Box::new(robots::li_han_3dof())),
            ..LiHanConfig::position(0.001, LiHanGain::Constant(1.0), vec![1.0; 6])
        },
    );
    assert!(matches!(
        wrong_gravity,
        Err(ControlError::DimensionMismatch { .. })
    ));
    assert!(JointPd::new(0.0, &[1.0], &[1.0]).is_err());
    assert!(JointPd::new(0.001, &[1.0, 2.0], &[1.0]).is_err());
    assert!(JointPd::with_gravity(0.001, &[1.0; 3], &[1.0; 3], model.clone()).is_err());
    assert!(ComputedTorque::new(model.clone(), 0.001, &[-1.0; 6], &[1.0; 6]).is_err());
    let osc = OperationalSpaceConfig {
        period: 0.001,
        space: TaskSpace::Pose,
        kp: f64::INFINITY,
        kv: 1.0,
        damping: 0.0,
        null_damping: 0.0,
        tip: None,
    };
    assert!(OperationalSpace::new(model.clone(), osc).is_err());
    let mut stc = SisoStcConfig::guarded(0.016, 6);
    stc.b0_sign[2] = 0.5;
    assert!(SisoStc::new(6, stc).is_err());
    assert!(SisoStc::new(6, SisoStcConfig::guarded(0.016, 5)).is_err());
    let mut stc = SisoStcConfig::guarded(0.016, 6);
    stc.forgetting = 1.5;
    assert!(SisoStc::new(6, stc).is_err());
    let mut blk = BlockStcConfig::guarded(0.016);
    blk.groups = vec![vec![0, 1, 2], vec![2, 4, 5]];
    assert!(BlockStc::new(blk).is_err());
}

#[test]
fn steps_report_bad_input_instead_of_nan() {
    let model = robots::puma560();
    let mut c = LiHanController::new(
        model.clone(),
        LiHanConfig {
            space: TaskSpace::Pose,
            ..LiHanConfig::position(0.001, LiHanGain::Constant(1.0), vec![1.0; 6])
        },
    )
    .unwrap();
    let mut tau = [0.0; 6];
    let at_rest = CartesianSample::at_rest(Vector3::new(0.4, 0.0, 0.2));
    let e = c
        .step(&meas(&Q6, &[0.0; 6]), &cart(at_rest), &mut tau)
        .unwrap_err();
    assert!(matches!(e, ControlError::MissingOrientation { .. }), "{e}");
    let none = Reference {
        joint: None,
        cartesian: None,
    };
    assert!(matches!(
        c.step(&meas(&Q6, &[0.0; 6]), &none, &mut tau),
        Err(ControlError::MissingReference {
            needed: ReferenceKind::Cartesian
        })
    ));
    let mut q = Q6;
    q[4] = f64::NAN;
    assert!(matches!(
        c.step(&meas(&q, &[0.0; 6]), &cart(at_rest), &mut tau),
        Err(ControlError::NonFiniteMeasurement { joint: 4, .. })
    ));
    let mut short = [0.0; 5];
    assert!(c.step(&meas(&Q6, &[0.0; 6]), &cart(at_rest), &mut short).is_err());
    // Overflowing velocities: an error, never an infinite torque.
    let mut pd = JointPd::new(0.001, &[1.0; 6], &[1e300; 6]).unwrap();
    let r = Reference {
        joint: Some(JointSample::zeros(6)),
        cartesian: None,
    };
    assert!(matches!(
        pd.step(&meas(&Q6, &[1e300; 6]), &r, &mut tau),
        Err(ControlError::NonFiniteCommand { .. })
    ));
    // Joint controllers name the missing part.
    assert!(matches!(
        pd.step(&meas(&Q6, &[0.0; 6]), &none, &mut tau),
        Err(ControlError::MissingReference {
            needed: ReferenceKind::Joint
        })
    ));
}

/// Issue 10: a NaN target used to be reported as `NonFiniteCommand` while
/// the NaN stayed in the output buffer. On any error the command is zero.
#[test]
fn a_failed_step_leaves_a_zero_command() {
    let mut c = LiHanController::new(
        robots::puma560(),
        LiHanConfig::position(0.001, LiHanGain::Constant(300.0), vec![1.0; 6]),
    )
    .unwrap();
    let nan_target = CartesianSample::at_rest(Vector3::new(f64::NAN, 0.0, 0.2));
    let mut tau = [7.0; 6];
    let e = c
        .step(&meas(&Q6, &[0.0; 6]), &cart(nan_target), &mut tau)
        .unwrap_err();
    assert!(matches!(e, ControlError::NonFiniteCommand { .. }), "{e}");
    assert_eq!(tau, [0.0; 6]);
    // A controller whose model rejects the state: the dynamics error is
    // the source, and the command is zero too.
    let mut ct = ComputedTorque::new(robots::puma560(), 0.001, &[400.0; 6], &[40.0; 6]).unwrap();
    let r = Reference {
        joint: Some(JointSample::zeros(6)),
        cartesian: None,
    };
    let mut tau = [7.0; 6];
    let mut q = Q6;
    q[2] = f64::INFINITY;
    let e = ct.step(&meas(&q, &[0.0; 6]), &r, &mut tau).unwrap_err();
    assert_eq!(tau, [0.0; 6], "{e}");
    // Slotine–Li: velocities that overflow the law
    let mut sl = SlotineLi::new(
        robots::puma560(),
        SlotineLiConfig::new(0.001, vec![5.0; 6], vec![10.0; 6], 1.0),
    )
    .unwrap();
    let mut tau = [7.0; 6];
    assert!(sl.step(&meas(&Q6, &[1e300; 6]), &r, &mut tau).is_err());
    assert_eq!(tau, [0.0; 6]);
}

/// Typed errors keep the lower crate's error as `source()`.
#[test]
fn model_errors_keep_their_source() {
    use std::error::Error;
    // a 2-entry q for a 3-joint arm: the dynamics kernel's length error
    let e = tuning::joint_pd(&robots::li_han_3dof(), &[0.0; 2], &[]).unwrap_err();
    assert!(matches!(e, ControlError::Model { .. }), "{e}");
    let src = e.source().expect("a source");
    assert!(
        matches!(
            src.downcast_ref::<dynamics::DynamicsError>(),
            Some(dynamics::DynamicsError::DimensionMismatch {
                expected: 3,
                got: 2,
                ..
            })
        ),
        "{src}"
    );
}

/// Joint reference of the STC comparisons: three phase-shifted sines.
fn sine_reference(k: usize, t: f64) -> Reference {
    let mut js = JointSample::zeros(3);
    for j in 0..3 {
        js.q[j] = 0.5 * ((k as f64) * 0.02 + j as f64).sin();
        js.qd[j] = 0.5 * 0.02 / t * ((k as f64) * 0.02 + j as f64).cos();
    }
    Reference {
        joint: Some(js),
        cartesian: None,
    }
}

/// Block STC with singleton groups and R = diag(b̂⁰ⱼ²) is the SISO STC with
/// ε = b̂⁰²: the two implementations (fixed-size RLS vs the structured
/// estimator) agree sample by sample.
#[test]
fn block_stc_with_singleton_groups_equals_the_siso_stc() {
    let t = 0.016;
    let mut siso = SisoStc::new(3, SisoStcConfig::guarded(t, 3)).unwrap();
    let block_cfg = BlockStcConfig {
        groups: vec![vec![0], vec![1], vec![2]],
        b0_sign: vec![1.0; 3],
        weight: BlockWeight::PerJointSquared,
        ..BlockStcConfig::guarded(t)
    };
    let mut block = BlockStc::new(block_cfg).unwrap();
    let (mut us, mut ub) = ([0.0; 3], [0.0; 3]);
    let (mut q, mut qd) = ([0.0f64; 3], [0.0f64; 3]);
    for k in 0..400 {
        let r = sine_reference(k, t);
        let m = meas(&q, &qd);
        siso.step(&m, &r, &mut us).unwrap();
        block.step(&m, &r, &mut ub).unwrap();
        for j in 0..3 {
            assert!(
                (us[j] - ub[j]).abs() < 1e-7 * (1.0 + us[j].abs()),
                "k = {k}, joint {j}: {} vs {}",
                us[j],
                ub[j]
            );
            // a simple first-order velocity plant per joint
            qd[j] = 0.7 * qd[j] + 0.05 * us[j] + 0.01 * (j as f64);
            q[j] += t * qd[j];
        }
    }
}

/// The STCs are generic over the estimator: with the UD form (Bierman)
/// in place of the covariance form, the SISO controller gives the same
/// commands on the same closed loop (the two forms are one update, agreeing
/// to 1e-10 in `armctl-estimation`'s tests), and the UD-form SISO STC
/// equals the UD-form block STC with singleton groups. All three regress on
/// the input the plant got, so they see the same data.
#[test]
fn the_ud_form_plugs_into_both_stcs() {
    use armctl_estimation::{DynUdRls, FixedUdRls};
    let t = 0.016;
    let mut cov = SisoStc::new(3, SisoStcConfig::guarded(t, 3)).unwrap();
    let mut ud = SisoStc::<FixedUdRls<4>>::new_in_form(3, SisoStcConfig::guarded(t, 3)).unwrap();
    let block_cfg = BlockStcConfig {
        groups: vec![vec![0], vec![1], vec![2]],
        b0_sign: vec![1.0; 3],
        weight: BlockWeight::PerJointSquared,
        ..BlockStcConfig::guarded(t)
    };
    let mut block_ud = BlockStc::<DynUdRls>::new_in_form(block_cfg).unwrap();
    let (mut uc, mut uu, mut ub) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let (mut q, mut qd) = ([0.0f64; 3], [0.0f64; 3]);
    let mut moved = 0.0f64;
    for k in 0..400 {
        let r = sine_reference(k, t);
        let m = meas(&q, &qd);
        cov.step(&m, &r, &mut uc).unwrap();
        ud.step(&m, &r, &mut uu).unwrap();
        block_ud.step(&m, &r, &mut ub).unwrap();
        // all three regress on the input the plant really got (the UD one's)
        cov.applied(&uu);
        ud.applied(&uu);
        block_ud.applied(&uu);
        for j in 0..3 {
            // measured: 2e-13 (covariance vs UD), 0 (UD SISO vs UD block)
            assert!(
                (uc[j] - uu[j]).abs() < 1e-10 * (1.0 + uc[j].abs()),
                "k = {k}, joint {j}: covariance {} vs UD {}",
                uc[j],
                uu[j]
            );
            assert!(
                (uu[j] - ub[j]).abs() < 1e-12 * (1.0 + uu[j].abs()),
                "k = {k}, joint {j}"
            );
            assert!(
                (uu[j] - ub[j]).abs() < 1e-7 * (1.0 + uu[j].abs()),
                "k = {k}, joint {j}"
            );
            moved = moved.max(uu[j].abs());
            qd[j] = 0.7 * qd[j] + 0.05 * uu[j] + 0.01 * (j as f64);
            q[j] += t * qd[j];
        }
    }
    assert!(moved > 1.0, "the loop was exercised ({moved} V)");
    // a user's own estimators: wrong size is a typed error
    let three = vec![FixedUdRls::<3>::from_array(0.95, [1.0, 0.05, 0.0], 1e4, Default::default()).unwrap()];
    assert!(matches!(
        SisoStc::with_estimators(SisoStcConfig::guarded(t, 1), three),
        Err(ControlError::DimensionMismatch {
            expected: 4,
            got: 3,
            ..
        })
    ));
}

/// The structured estimator keeps the structural zeros of (25) exactly zero
/// and estimates 36 free parameters for the paper's 6 joints (27).
#[test]
fn block_stc_structural_zeros_stay_zero() {
    use armctl_estimation::MultiOutputEstimator;
    let mut c = BlockStc::new(BlockStcConfig::guarded(0.016)).unwrap();
    let mut u = [0.0; 6];
    for k in 0..200 {
        let q: Vec<f64> = (0..6).map(|j| 0.1 * ((k + j) as f64 * 0.1).sin()).collect();
        let qd: Vec<f64> = (0..6)
            .map(|j| 0.3 * ((k * (j + 1)) as f64 * 0.05).cos())
            .collect();
        let mut js = JointSample::zeros(6);
        js.q = DVector::from_element(6, 0.2);
        let r = Reference {
            joint: Some(js),
            cartesian: None,
        };
        c.step(&meas(&q, &qd), &r, &mut u).unwrap();
    }
    let est = c.estimator();
    assert_eq!(est.n_free_parameters(), 36);
    let theta = MultiOutputEstimator::parameters(est);
    let rows = 19;
    for j in 0..6 {
        let sel = est.selection(j).unwrap();
        for r in 0..rows {
            let v = theta[j * rows + r];
            if !sel.contains(&r) {
                assert_eq!(v, 0.0, "Θ̂[{r}, {j}] must be a structural zero");
            }
        }
        // the other group's velocities are never in the selection
        let other = if j < 3 { 3..6 } else { 0..3 };
        assert!(other.clone().all(|l| !sel.contains(&l)));
    }
}

/// R of (29) on a real group of three: with the default
/// [`BlockWeight::PerJointSquared`] the block law (30) is the SISO law (24)
/// with ε = b̂⁰² row by row (u = e/(2b̂⁰)); the group-norm reading
/// R = Σ b̂⁰ₗ² I has half that gain when the three b̂⁰ are equal
/// (u = b/(b² + 3b²) · e = e/(4b̂⁰)). Checked on the first two samples, where
/// no estimator has updated yet and both controllers act on θ̂(0).
#[test]
fn block_stc_weight_readings_against_the_siso_law() {
    let t = 0.01;
    assert_eq!(BlockStcConfig::guarded(t).weight, BlockWeight::PerJointSquared);
    let groups = vec![vec![0, 1, 2]];
    let mut siso = SisoStc::new(3, SisoStcConfig::guarded(t, 3)).unwrap();
    let per_joint = BlockStcConfig {
        groups: groups.clone(),
        b0_sign: vec![1.0; 3],
        ..BlockStcConfig::guarded(t)
    };
    let group_norm = BlockStcConfig {
        weight: BlockWeight::GroupFrobeniusSquared,
        ..per_joint.clone()
    };
    let mut per_joint = BlockStc::new(per_joint).unwrap();
    let mut group_norm = BlockStc::new(group_norm).unwrap();
    let (mut us, mut up, mut ug) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let (q, qd) = ([0.05, -0.02, 0.1], [0.01, 0.0, -0.03]);
    for k in 0..2 {
        let mut js = JointSample::zeros(3);
        for j in 0..3 {
            js.q[j] = q[j] + 0.002 * (j as f64 + 1.0);
            js.qd[j] = 0.1 + 0.05 * (j + k) as f64;
            js.qdd[j] = 0.5;
        }
        let r = Reference {
            joint: Some(js),
            cartesian: None,
        };
        let m = meas(&q, &qd);
        siso.step(&m, &r, &mut us).unwrap();
        per_joint.step(&m, &r, &mut up).unwrap();
        group_norm.step(&m, &r, &mut ug).unwrap();
        for j in 0..3 {
            assert!(us[j].abs() > 1e-3 && us[j].abs() < 40.0, "unsaturated: {us:?}");
            assert!(
                (up[j] - us[j]).abs() <= 1e-12 * us[j].abs(),
                "k = {k}, joint {j}: per-joint {} vs SISO {}",
                up[j],
                us[j]
            );
            assert!(
                (ug[j] - 0.5 * us[j]).abs() <= 1e-12 * us[j].abs(),
                "k = {k}, joint {j}: group norm {} vs SISO/2 {}",
                ug[j],
                0.5 * us[j]
            );
        }
    }
}

/// A torque controller that commands a fixed torque and records what it is
/// told was applied.
struct Recorder {
    tau: Vec<f64>,
    told: Vec<f64>,
    info: ControllerInfo,
}

impl Recorder {
    fn new(tau: Vec<f64>) -> Self {
        let info = ControllerInfo::new(
            "recorder",
            tau.len(),
            0.001,
            ReferenceKind::Joint,
            Actuation::Torque,
        )
        .unwrap();
        Recorder {
            told: vec![f64::NAN; tau.len()],
            tau,
            info,
        }
    }
}

impl Controller for Recorder {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {}
    fn step(&mut self, _: &Measurement, _: &Reference, command: &mut [f64]) -> Result<(), ControlError> {
        command.copy_from_slice(&self.tau);
        Ok(())
    }
    fn applied(&mut self, applied: &[f64]) {
        self.told.copy_from_slice(applied);
    }
}

/// `TorqueToVoltage::applied` inverts the same motor map its step used (rotor
/// inertia with the reference q̈, friction as configured): an unsaturated
/// voltage reports back exactly the commanded torque, for every choice of
/// `InverseMotorTerms`; a clamped one the torque whose voltage is the limit.
/// (The forward model with q̈ = 0, used before, was off by G² Jm q̈_d.)
#[test]
fn voltage_adapter_reports_the_applied_torque_through_its_own_inverse() {
    let motor = MotorParameters {
        torque_constant: 0.2,
        back_emf: 0.2,
        resistance: 1.5,
        gear_ratio: -100.0,
        rotor_inertia: 2e-4,
        viscous: 1e-3,
        coulomb: (0.02, -0.03),
    };
    let tau = vec![3.0, -2.0, 0.5];
    let qd = [0.4, -0.3, 0.0];
    let mut js = JointSample::zeros(3);
    js.qdd = DVector::from_column_slice(&[5.0, -8.0, 2.0]);
    let r = Reference {
        joint: Some(js),
        cartesian: None,
    };
    for (rotor_inertia, friction) in [(true, true), (true, false), (false, true), (false, false)] {
        let terms = InverseMotorTerms {
            rotor_inertia,
            friction,
        };
        let inner = Recorder::new(tau.clone());
        let mut c = TorqueToVoltage::new(inner, vec![motor; 3], terms, f64::INFINITY).unwrap();
        let mut v = [0.0; 3];
        c.step(&meas(&[0.0; 3], &qd), &r, &mut v).unwrap();
        c.applied(&v);
        for j in 0..3 {
            let told = c.inner().told[j];
            assert!(
                (told - tau[j]).abs() < 1e-12 * (1.0 + tau[j].abs()),
                "{terms:?} joint {j}: told {told}, commanded {}",
                tau[j]
            );
        }
        // Clamped: the reported torque maps back to the limit voltage.
        let inner = Recorder::new(vec![300.0, -300.0, 0.5]);
        let mut c = TorqueToVoltage::new(inner, vec![motor; 3], terms, 10.0).unwrap();
        c.step(&meas(&[0.0; 3], &qd), &r, &mut v).unwrap();
        assert_eq!(v[0].abs(), 10.0);
        assert_eq!(v[1].abs(), 10.0);
        c.applied(&v);
        for j in 0..3 {
            let told = c.inner().told[j];
            let back = motor.voltage_for_torque(told, qd[j], r.joint.as_ref().unwrap().qdd[j], terms);
            assert!(
                (back - v[j]).abs() < 1e-9,
                "{terms:?} joint {j}: {back} vs {}",
                v[j]
            );
        }
        assert!(c.inner().told[0].abs() < 300.0 && c.inner().told[1].abs() < 300.0);
    }
    // With both terms and the true q̈ the inverse is the forward model.
    let (v0, qd0, qdd0) = (12.0, 0.3, -4.0);
    let both = InverseMotorTerms::default();
    assert!(
        (motor.torque_for_voltage(v0, qd0, qdd0, both) - motor.joint_torque(v0, qd0, qdd0)).abs() < 1e-12
    );
}

/// World-aligned 6×n tip Jacobian (rows [v; ω]).
fn jacobian(model: &Model, q: &[f64]) -> nalgebra::DMatrix<f64> {
    let mut d = model.data();
    let j = dynamics::frame_jacobian(
        model,
        &mut d,
        q,
        model.tip(),
        dynamics::ReferenceFrame::WorldAligned,
    )
    .unwrap();
    nalgebra::DMatrix::from_fn(6, q.len(), |r, c| j[(r, c)])
}

/// J̇ q̇ by central differences of J along q(t) = q + t q̇ — independent of
/// `dynamics::jacobian_dot_times_qd`, which the controllers use.
fn jdot_qd_fd(model: &Model, q: &[f64], qd: &[f64]) -> nalgebra::DVector<f64> {
    let h = 1e-6;
    let qp: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + h * b).collect();
    let qm: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a - h * b).collect();
    (jacobian(model, &qp) - jacobian(model, &qm)) / (2.0 * h) * DVector::from_column_slice(qd)
}

/// Forward dynamics through ABA.
fn qdd_of(model: &Model, q: &[f64], qd: &[f64], tau: &[f64]) -> DVector<f64> {
    let mut d = model.data();
    dynamics::aba(model, &mut d, q, qd, tau).unwrap().clone()
}

/// Independent rotation-vector error log(R R_dᵀ) from rotation matrices.
fn rotation_error(r: &nalgebra::Rotation3<f64>, rd: &nalgebra::Rotation3<f64>) -> Vector3<f64> {
    (r * rd.transpose()).scaled_axis()
}

fn pose_target() -> CartesianSample {
    let mut xd = CartesianSample::at_rest(Vector3::new(0.45, 0.1, 0.3));
    xd.velocity = Vector3::new(0.1, -0.05, 0.02);
    xd.acceleration = Vector3::new(0.3, 0.2, -0.4);
    xd.orientation = Some(UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0));
    xd.angular_velocity = Vector3::new(0.2, -0.1, 0.3);
    xd.angular_acceleration = Vector3::new(-0.5, 0.4, 0.1);
    xd
}

/// OSC, full pose, PUMA 560 (square, full-rank 6×6 J), exact model, λ = 0:
/// the task acceleration J q̈ + J̇ q̇ with q̈ from ABA and J̇ q̇ by finite
/// differences equals ẍ_cmd = ẍ_d + Kv (ẋ_d − ẋ) − Kp [Δp; log(R R_dᵀ)].
#[test]
fn operational_space_pose_imposes_the_task_acceleration_on_the_puma() {
    let model = robots::puma560();
    let qd = [0.3, -0.2, 0.4, 0.5, -0.3, 0.2];
    let (kp, kv) = (60.0, 12.0);
    let cfg = OperationalSpaceConfig {
        period: 0.001,
        space: TaskSpace::Pose,
        kp,
        kv,
        damping: 0.0,
        null_damping: 0.0,
        tip: None,
    };
    let mut c = OperationalSpace::new(model.clone(), cfg).unwrap();
    let xd = pose_target();
    let mut tau = [0.0; 6];
    c.step(&meas(&Q6, &qd), &cart(xd), &mut tau).unwrap();
    let qdd = qdd_of(&model, &Q6, &qd, &tau);
    let jac = jacobian(&model, &Q6);
    assert!(
        jac.clone().svd(false, false).singular_values.min() > 0.05,
        "non-singular pose"
    );
    let xddot = &jac * &qdd + jdot_qd_fd(&model, &Q6, &qd);
    let xdot = &jac * DVector::from_column_slice(&qd);
    let pose = tip_pose(&model, &Q6);
    let dp = pose.translation.vector - xd.position;
    let phi = rotation_error(
        &pose.rotation.to_rotation_matrix(),
        &xd.orientation.unwrap().to_rotation_matrix(),
    );
    for r in 0..6 {
        let (acc_d, vel_d, e) = if r < 3 {
            (xd.acceleration[r], xd.velocity[r], dp[r])
        } else {
            (
                xd.angular_acceleration[r - 3],
                xd.angular_velocity[r - 3],
                phi[r - 3],
            )
        };
        let want = acc_d + kv * (vel_d - xdot[r]) - kp * e;
        assert!(
            (xddot[r] - want).abs() < 1e-5 * (1.0 + want.abs()),
            "task acceleration [{r}] = {} vs {want}",
            xddot[r]
        );
    }
}

/// OSC null space on a redundant task (PUMA 560, position only: 3 task
/// coordinates, 6 joints). With null-space damping τ₀ = −K_null q̇:
/// (a) the task acceleration is still exactly the commanded one;
/// (b) the extra torque equals Nᵀ τ₀ with Nᵀ = I − Jᵀ Λ J M⁻¹ built densely
///     from CRBA and an explicit inverse (independent of the controller's
///     Cholesky path);
/// (c) that torque accelerates only the null space: J M⁻¹ (Nᵀ τ₀) = 0, while
///     it does move the joints (it is not zero).
#[test]
fn operational_space_null_space_projection_on_a_redundant_task() {
    let model = robots::puma560();
    let qd = [0.3, -0.2, 0.4, 0.5, -0.3, 0.2];
    let (kp, kv, k_null) = (60.0, 12.0, 0.8);
    let cfg = |null_damping| OperationalSpaceConfig {
        period: 0.001,
        space: TaskSpace::Position,
        kp,
        kv,
        damping: 0.0,
        null_damping,
        tip: None,
    };
    let mut with_null = OperationalSpace::new(model.clone(), cfg(k_null)).unwrap();
    let mut without = OperationalSpace::new(model.clone(), cfg(0.0)).unwrap();
    let xd = CartesianSample {
        orientation: None,
        angular_velocity: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
        ..pose_target()
    };
    let (mut tau, mut tau0) = ([0.0; 6], [0.0; 6]);
    with_null.step(&meas(&Q6, &qd), &cart(xd), &mut tau).unwrap();
    without.step(&meas(&Q6, &qd), &cart(xd), &mut tau0).unwrap();

    // (a)
    let qdd = qdd_of(&model, &Q6, &qd, &tau);
    let jac = jacobian(&model, &Q6).rows(0, 3).into_owned();
    let xddot = &jac * &qdd + jdot_qd_fd(&model, &Q6, &qd).rows(0, 3);
    let xdot = &jac * DVector::from_column_slice(&qd);
    let x = tip_pose(&model, &Q6).translation.vector;
    for r in 0..3 {
        let want = xd.acceleration[r] + kv * (xd.velocity[r] - xdot[r]) - kp * (x[r] - xd.position[r]);
        assert!(
            (xddot[r] - want).abs() < 1e-5 * (1.0 + want.abs()),
            "task acceleration [{r}] = {} vs {want}",
            xddot[r]
        );
    }
    // (b)
    let mut d = model.data();
    let mass = dynamics::crba(&model, &mut d, &Q6).unwrap().clone();
    let minv = mass.try_inverse().unwrap();
    let lambda = (&jac * &minv * jac.transpose()).try_inverse().unwrap();
    let nt = nalgebra::DMatrix::<f64>::identity(6, 6) - jac.transpose() * &lambda * &jac * &minv;
    let tau_null_want = &nt * (-k_null * DVector::from_column_slice(&qd));
    let tau_null = DVector::from_column_slice(&tau) - DVector::from_column_slice(&tau0);
    assert_close(
        tau_null.as_slice(),
        tau_null_want.as_slice(),
        1e-9,
        "τ − τ(K_null = 0) vs Nᵀ τ₀",
    );
    assert!(tau_null.norm() > 1e-3 * k_null * DVector::from_column_slice(&qd).norm());
    // (c)
    let task_part = &jac * (&minv * &tau_null);
    assert!(
        task_part.norm() < 1e-9 * (1.0 + (&minv * &tau_null).norm()),
        "J M⁻¹ Nᵀ τ₀ = {task_part}"
    );
}

/// Resolved rate, full pose, PUMA 560, λ = 0: J q̇_r = [v_d; ω_d] − K_x
/// [Δp; log(R R_dᵀ)] with the orientation error computed independently.
#[test]
fn resolved_rate_pose_reproduces_the_task_velocity_on_the_puma() {
    let model = robots::puma560();
    let kx = 3.0;
    let cfg = ResolvedRateConfig {
        period: 0.001,
        space: TaskSpace::Pose,
        task_gain: kx,
        damping: 0.0,
        kp: vec![0.0; 6],
        kv: vec![1.0; 6],
        gravity: false,
        tip: None,
    };
    let mut c = ResolvedRate::new(model.clone(), cfg).unwrap();
    let xd = pose_target();
    let mut tau = [0.0; 6];
    c.step(&meas(&Q6, &[0.0; 6]), &cart(xd), &mut tau).unwrap();
    let qdr = DVector::from_column_slice(c.joint_velocity_reference());
    assert_close(&tau, qdr.as_slice(), 1e-12, "τ = Kv q̇_r");
    let v = jacobian(&model, &Q6) * qdr;
    let pose = tip_pose(&model, &Q6);
    let dp = pose.translation.vector - xd.position;
    let phi = rotation_error(
        &pose.rotation.to_rotation_matrix(),
        &xd.orientation.unwrap().to_rotation_matrix(),
    );
    let mut want = [0.0; 6];
    for r in 0..3 {
        want[r] = xd.velocity[r] - kx * dp[r];
        want[r + 3] = xd.angular_velocity[r] - kx * phi[r];
    }
    assert!(phi.norm() > 0.1, "a real orientation error: {phi}");
    assert_close(v.as_slice(), &want, 1e-9, "J q̇_r (pose)");
}

/// At an exact kinematic singularity (li_han_3dof stretched, q₃ = −π/2:
/// J has rank 2, smallest singular value < 1e-12) with zero damping,
/// resolved rate and operational space report `DegenerateLaw` rather than
/// an astronomically large or non-finite command; with damping both give
/// moderate torques at the same state.
#[test]
fn task_space_baselines_refuse_an_exactly_singular_jacobian_without_damping() {
    let model = robots::li_han_3dof();
    let q = [0.3, 0.4, -std::f64::consts::FRAC_PI_2];
    let svd = jacobian(&model, &q).rows(0, 3).into_owned().svd(false, false);
    assert!(svd.singular_values.min() < 1e-12, "{:?}", svd.singular_values);
    let x = tip_pose(&model, &q).translation.vector;
    let target = CartesianSample::at_rest(x + Vector3::new(0.05, -0.02, 0.03));
    for damping in [0.0, 0.05] {
        let mut rr = ResolvedRate::new(
            model.clone(),
            ResolvedRateConfig {
                period: 0.001,
                space: TaskSpace::Position,
                task_gain: 4.0,
                damping,
                kp: vec![50.0; 3],
                kv: vec![5.0; 3],
                gravity: true,
                tip: None,
            },
        )
        .unwrap();
        let mut osc = OperationalSpace::new(
            model.clone(),
            OperationalSpaceConfig {
                period: 0.001,
                space: TaskSpace::Position,
                kp: 80.0,
                kv: 15.0,
                damping: damping * damping,
                null_damping: 0.0,
                tip: None,
            },
        )
        .unwrap();
        let mut tau = [0.0; 3];
        let m = meas(&q, &[0.0; 3]);
        for (name, c) in [("rmrc", &mut rr as &mut dyn Controller), ("osc", &mut osc)] {
            let out = c.step(&m, &cart(target), &mut tau);
            if damping == 0.0 {
                assert!(
                    matches!(out, Err(ControlError::DegenerateLaw { .. })),
                    "{name}: {out:?}, τ = {tau:?}"
                );
            } else {
                out.unwrap();
                assert!(tau.iter().all(|t| t.abs() < 1e4), "{name}: τ = {tau:?}");
            }
        }
    }
}
