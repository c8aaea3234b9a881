//! Fuzzing every controller with random (including extreme) states and
//! references: a step either writes a finite command or returns a typed
//! error — never a panic, never NaN. Includes singular configurations with
//! zero damping (resolved rate, operational space) and huge velocities.

use armctl_control::*;
use armctl_dynamics::robots;
use armctl_trajectory::{CartesianSample, JointSample};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn all_controllers(damping: f64) -> Vec<Box<dyn Controller>> {
    let model = robots::puma560();
    let n = 6;
    let t = 1e-3;
    vec![
        Box::new(
            LiHanController::new(
                model.clone(),
                LiHanConfig::position(t, LiHanGain::PAPER_NONLINEAR, vec![1.0; n]),
            )
            .unwrap(),
        ),
        Box::new(
            LiHanController::new(
                model.clone(),
                LiHanConfig {
                    space: TaskSpace::Pose,
                    task_damping: 3.0,
                    ..LiHanConfig::position(t, LiHanGain::Constant(100.0), vec![1.0; n])
                },
            )
            .unwrap(),
        ),
        Box::new(JointPd::with_gravity(t, &[100.0; 6], &[10.0; 6], model.clone()).unwrap()),
        Box::new(ComputedTorque::new(model.clone(), t, &[100.0; 6], &[20.0; 6]).unwrap()),
        Box::new(
            ResolvedRate::new(
                model.clone(),
                ResolvedRateConfig {
                    period: t,
                    space: TaskSpace::Pose,
                    task_gain: 5.0,
                    damping,
                    kp: vec![50.0; n],
                    kv: vec![5.0; n],
                    gravity: true,
                    tip: None,
                },
            )
            .unwrap(),
        ),
        Box::new(
            OperationalSpace::new(
                model.clone(),
                OperationalSpaceConfig {
                    period: t,
                    space: TaskSpace::Pose,
                    kp: 100.0,
                    kv: 20.0,
                    damping,
                    null_damping: 0.0,
                    tip: None,
                },
            )
            .unwrap(),
        ),
        Box::new(SisoStc::new(n, SisoStcConfig::guarded(0.016, n)).unwrap()),
        Box::new(SisoStc::new(n, SisoStcConfig::paper_literal(0.016, n)).unwrap()),
        Box::new(BlockStc::new(BlockStcConfig::guarded(0.016)).unwrap()),
    ]
}

fn config() -> Config {
    Config {
        cases: 64,
        rng_seed: RngSeed::Fixed(0xC0_17_C0),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn steps_are_finite_or_typed_errors(
        q in prop::collection::vec(-10.0f64..10.0, 6),
        qd_scale in prop_oneof![Just(0.0), Just(1.0), Just(1e3), Just(1e150)],
        qd in prop::collection::vec(-1.0f64..1.0, 6),
        target in (-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0),
        rot in (-3.2f64..3.2, -1.5f64..1.5, -3.2f64..3.2),
        singular in any::<bool>(),
        damping in prop_oneof![Just(0.0), Just(1e-3)],
        steps in 1usize..20,
    ) {
        let mut q = q;
        if singular {
            // PUMA wrist singularity: q5 = 0 aligns joints 4 and 6.
            q[4] = 0.0;
        }
        let mut js = JointSample::zeros(6);
        js.q = DVector::from_column_slice(&q).map(|v| v * 0.5);
        let mut cs = CartesianSample::at_rest(Vector3::new(target.0, target.1, target.2));
        cs.orientation = Some(UnitQuaternion::from_euler_angles(rot.0, rot.1, rot.2));
        let r = Reference { joint: Some(js), cartesian: Some(cs) };
        for mut c in all_controllers(damping) {
            let mut cmd = vec![0.0; 6];
            for k in 0..steps {
                let m = Measurement {
                    t: k as f64 * 1e-3,
                    q: DVector::from_column_slice(&q),
                    qd: DVector::from_iterator(6, qd.iter().map(|v| v * qd_scale * (1.0 + k as f64))),
                };
                cmd.iter_mut().for_each(|c| *c = f64::NAN);
                match c.step(&m, &r, &mut cmd) {
                    Ok(()) => {
                        prop_assert!(cmd.iter().all(|v| v.is_finite()), "{}: {:?}", c.info().name(), cmd);
                        c.applied(&cmd);
                    }
                    Err(e) => {
                        // typed, with a readable message
                        prop_assert!(!e.to_string().is_empty());
                    }
                }
            }
        }
    }
}

/// Every built-in controller and both adapters, used on their own (no
/// runner to check lengths first), refuse a wrong-length command or
/// measurement with a typed `DimensionMismatch` and leave the command all
/// zeros; their `info()` names six joints and a positive period.
#[test]
fn wrong_lengths_are_typed_errors_outside_a_runner() {
    let mut all = all_controllers(1e-3);
    let motors = MotorPreset::Puma560.motors();
    let stc = SisoStc::new(6, SisoStcConfig::guarded(0.016, 6)).unwrap();
    all.push(Box::new(VoltageToTorque::new(stc, motors.clone()).unwrap()));
    let pd = JointPd::new(1e-3, &[10.0; 6], &[1.0; 6]).unwrap();
    all.push(Box::new(
        TorqueToVoltage::new(pd, motors, InverseMotorTerms::default(), f64::INFINITY).unwrap(),
    ));
    let r = Reference {
        joint: Some(JointSample::zeros(6)),
        cartesian: Some(CartesianSample::at_rest(Vector3::new(0.3, 0.2, 0.1))),
    };
    for mut c in all {
        let info = c.info().clone();
        assert_eq!(info.dof(), 6, "{}", info.name());
        assert!(info.period() > 0.0 && info.period().is_finite());
        // (command length, measurement length, the wrong one)
        for (command, measured, got) in [(5, 6, 5), (6, 7, 7)] {
            let mut cmd = vec![f64::NAN; command];
            let e = c.step(&Measurement::zeros(measured), &r, &mut cmd);
            assert!(
                matches!(e, Err(ControlError::DimensionMismatch { expected: 6, got: g, .. }) if g == got),
                "{}: {e:?}",
                info.name()
            );
            assert!(cmd.iter().all(|&v| v == 0.0), "{}: {cmd:?}", info.name());
        }
    }
}

/// `ControllerInfo::new` refuses a period that is not finite and positive;
/// an adapter's info keeps dof, period and reference kind.
#[test]
fn controller_info_validates_its_period() {
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = ControllerInfo::new("x", 2, bad, ReferenceKind::Joint, Actuation::Torque);
        assert!(
            matches!(&e, Err(ControlError::InvalidParameter { name, .. }) if name == "period"),
            "{bad}: {e:?}"
        );
    }
    let info = ControllerInfo::new("x", 2, 0.01, ReferenceKind::Cartesian, Actuation::Torque).unwrap();
    let a = info.adapted("x+motor", Actuation::Voltage);
    assert_eq!((a.name(), a.dof(), a.period()), ("x+motor", 2, 0.01));
    assert_eq!(
        (a.reference(), a.output()),
        (ReferenceKind::Cartesian, Actuation::Voltage)
    );
}
