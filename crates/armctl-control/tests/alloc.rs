//! Every controller's `step` (and `applied`) allocates nothing: a counting
//! global allocator around a warm-started loop of steps on the PUMA 560.
//! Only allocations of the measuring thread count (a thread-local flag), so
//! the test harness's own threads cannot pollute the counter under load.

use armctl_control::*;
use armctl_dynamics::robots;
use armctl_test_support::{count_allocations, CountingAllocator};
use armctl_trajectory::{CartesianSample, JointSample};
use nalgebra::{UnitQuaternion, Vector3};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn measurement(k: usize) -> Measurement {
    let mut m = Measurement::zeros(6);
    m.t = k as f64 * 0.001;
    for j in 0..6 {
        m.q[j] = 0.3 + 0.1 * j as f64 + 0.01 * (k as f64).sin();
        m.qd[j] = 0.2 * ((j + k) as f64 * 0.7).cos();
    }
    m
}

fn reference(k: usize) -> Reference {
    let mut js = JointSample::zeros(6);
    for j in 0..6 {
        js.q[j] = 0.25 + 0.1 * j as f64;
        js.qd[j] = 0.1 * (k as f64 * 0.01).sin();
        js.qdd[j] = 0.05;
    }
    let mut cs = CartesianSample::at_rest(Vector3::new(0.4, 0.1, 0.3));
    cs.velocity = Vector3::new(0.01, 0.0, -0.02);
    cs.orientation = Some(UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3));
    Reference {
        joint: Some(js),
        cartesian: Some(cs),
    }
}

/// Steps `c` 50 times to warm up, then counts allocations over 200 steps.
fn allocations_per_run(c: &mut dyn Controller) -> usize {
    let mut command = vec![0.0; c.info().dof()];
    let applied = vec![1.0; c.info().dof()];
    let ms: Vec<Measurement> = (0..250).map(measurement).collect();
    let rs: Vec<Reference> = (0..250).map(reference).collect();
    for k in 0..50 {
        c.step(&ms[k], &rs[k], &mut command).expect("step");
        c.applied(&applied);
    }
    count_allocations(|| {
        for k in 50..250 {
            c.step(&ms[k], &rs[k], &mut command).expect("step");
            c.applied(&applied);
        }
    })
    .1
}

#[test]
fn every_controller_steps_without_allocating() {
    // the counter is installed and sees an allocation (else every count is 0)
    assert!(count_allocations(|| std::hint::black_box(vec![1u8; 8])).1 > 0);
    let model = robots::puma560();
    let n = model.nv();
    let t = 0.001;
    let kd = vec![2.0; n];
    let mut controllers: Vec<Box<dyn Controller>> = vec![
        Box::new(
            LiHanController::new(
                model.clone(),
                LiHanConfig::position(t, LiHanGain::PAPER_NONLINEAR, kd.clone()),
            )
            .unwrap(),
        ),
        Box::new(
            LiHanController::new(
                model.clone(),
                LiHanConfig {
                    space: TaskSpace::Pose,
                    task_damping: 5.0,
                    gravity: GravityCompensation::Model(Box::new(
                        model.with_payload(1.0, Vector3::zeros()).unwrap(),
                    )),
                    ..LiHanConfig::position(t, LiHanGain::Constant(500.0), kd.clone())
                },
            )
            .unwrap(),
        ),
        Box::new(JointPd::new(t, &[100.0; 6], &[10.0; 6]).unwrap()),
        Box::new(JointPd::with_gravity(t, &[100.0; 6], &[10.0; 6], model.clone()).unwrap()),
        Box::new(ComputedTorque::new(model.clone(), t, &[100.0; 6], &[20.0; 6]).unwrap()),
        Box::new(
            ResolvedRate::new(
                model.clone(),
                ResolvedRateConfig {
                    period: t,
                    space: TaskSpace::Pose,
                    task_gain: 5.0,
                    damping: 0.05,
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
                    space: TaskSpace::Position,
                    kp: 100.0,
                    kv: 20.0,
                    damping: 1e-3,
                    null_damping: 1.0,
                    tip: None,
                },
            )
            .unwrap(),
        ),
        Box::new(
            SlotineLi::new(
                model.scale_masses(1.5).unwrap(),
                SlotineLiConfig {
                    terms: armctl_dynamics::JointTerms::ALL,
                    ..SlotineLiConfig::new(t, vec![5.0; n], vec![20.0; n], 0.1)
                },
            )
            .unwrap(),
        ),
        // composite: three more regressors, the filters and κ Γ Wᵀ e
        Box::new(
            SlotineLi::new(
                model.scale_masses(1.5).unwrap(),
                SlotineLiConfig {
                    terms: armctl_dynamics::JointTerms::ALL,
                    composite: Some(armctl_control::CompositeConfig {
                        filter_bandwidth: 20.0,
                        kappa: 1e-3,
                    }),
                    ..SlotineLiConfig::new(t, vec![5.0; n], vec![20.0; n], 0.1)
                },
            )
            .unwrap(),
        ),
        Box::new(SisoStc::new(n, SisoStcConfig::guarded(0.016, n)).unwrap()),
        // resets inside the counted window (samples at k ms, 50..250)
        Box::new(
            ResetSchedule::new(
                SisoStc::new(n, SisoStcConfig::guarded(0.016, n)).unwrap(),
                vec![0.1, 0.2],
            )
            .unwrap(),
        ),
        Box::new(BlockStc::new(BlockStcConfig::guarded(0.016)).unwrap()),
    ];
    let motors = vec![
        MotorParameters {
            torque_constant: 0.228,
            back_emf: 0.228,
            resistance: 1.6,
            gear_ratio: 60.0,
            rotor_inertia: 2e-4,
            viscous: 1.5e-3,
            coulomb: (0.4, -0.4),
        };
        n
    ];
    let inner = ComputedTorque::new(model.clone(), t, &[100.0; 6], &[20.0; 6]).unwrap();
    controllers.push(Box::new(
        TorqueToVoltage::new(inner, motors, InverseMotorTerms::default(), 40.0).unwrap(),
    ));
    for c in controllers.iter_mut() {
        let name = c.info().name().to_string();
        let count = allocations_per_run(c.as_mut());
        assert_eq!(count, 0, "{name} allocated {count} times in 200 steps");
    }
}
