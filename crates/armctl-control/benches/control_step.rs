//! One control step of every controller on the PUMA 560 (Slotine–Li
//! included), with one RNEA
//! pass (inverse dynamics) measured in the same run as the peer:
//! docs/performance.md reports each step as a multiple of it.

use armctl_control::*;
use armctl_dynamics::{self as dynamics, robots};
use armctl_trajectory::{CartesianSample, JointSample};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use std::hint::black_box;

fn inputs() -> (Measurement, Reference) {
    let q = [0.3, -0.6, 0.9, 0.4, -0.5, 0.7];
    let qd = [0.1, -0.2, 0.3, 0.0, 0.5, -0.1];
    let m = Measurement {
        t: 0.0,
        q: DVector::from_column_slice(&q),
        qd: DVector::from_column_slice(&qd),
    };
    let mut js = JointSample::zeros(6);
    js.q = DVector::from_column_slice(&[0.25, -0.55, 0.95, 0.35, -0.45, 0.75]);
    js.qd = DVector::from_element(6, 0.05);
    js.qdd = DVector::from_element(6, 0.1);
    let mut cs = CartesianSample::at_rest(Vector3::new(0.4, 0.1, 0.3));
    cs.velocity = Vector3::new(0.05, 0.0, 0.02);
    cs.orientation = Some(UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3));
    (
        m,
        Reference {
            joint: Some(js),
            cartesian: Some(cs),
        },
    )
}

fn bench(c: &mut Criterion) {
    let model = robots::puma560();
    let n = model.nv();
    let t = 0.001;
    let (m, r) = inputs();
    let mut g = c.benchmark_group("control_step_puma560");

    let mut data = model.data();
    let zeros = vec![0.0; n];
    g.bench_function("peer_rnea", |b| {
        b.iter(|| {
            let tau = dynamics::rnea(
                &model,
                &mut data,
                black_box(m.q.as_slice()),
                m.qd.as_slice(),
                &zeros,
            )
            .unwrap();
            black_box(tau[0])
        })
    });

    let kd = vec![2.0, 2.0, 1.0, 0.05, 0.05, 0.02];
    let motors = vec![
        MotorParameters {
            torque_constant: 0.228,
            back_emf: 0.228,
            resistance: 1.6,
            gear_ratio: 62.6,
            rotor_inertia: 2e-4,
            viscous: 1.5e-3,
            coulomb: (0.4, -0.43),
        };
        n
    ];
    let controllers: Vec<(&str, Box<dyn Controller>)> = vec![
        (
            "li_han_position_eq18",
            Box::new(
                LiHanController::new(
                    model.clone(),
                    LiHanConfig::position(t, LiHanGain::PAPER_NONLINEAR, kd.clone()),
                )
                .unwrap(),
            ),
        ),
        (
            "li_han_pose",
            Box::new(
                LiHanController::new(
                    model.clone(),
                    LiHanConfig {
                        space: TaskSpace::Pose,
                        orientation_gain: LiHanGain::Constant(20.0),
                        ..LiHanConfig::position(t, LiHanGain::PAPER_NONLINEAR, kd.clone())
                    },
                )
                .unwrap(),
            ),
        ),
        (
            "joint_pd",
            Box::new(JointPd::new(t, &[100.0; 6], &[10.0; 6]).unwrap()),
        ),
        (
            "pd_gravity",
            Box::new(JointPd::with_gravity(t, &[100.0; 6], &[10.0; 6], model.clone()).unwrap()),
        ),
        (
            "computed_torque",
            Box::new(ComputedTorque::new(model.clone(), t, &[100.0; 6], &[20.0; 6]).unwrap()),
        ),
        (
            "resolved_rate_dls_pose",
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
        ),
        (
            "operational_space_pose",
            Box::new(
                OperationalSpace::new(
                    model.clone(),
                    OperationalSpaceConfig {
                        period: t,
                        space: TaskSpace::Pose,
                        kp: 100.0,
                        kv: 20.0,
                        damping: 1e-3,
                        null_damping: 0.0,
                        tip: None,
                    },
                )
                .unwrap(),
            ),
        ),
        (
            "koivo_guo_siso",
            Box::new(SisoStc::new(n, SisoStcConfig::guarded(0.016, n)).unwrap()),
        ),
        (
            "koivo_guo_block",
            Box::new(BlockStc::new(BlockStcConfig::guarded(0.016)).unwrap()),
        ),
        (
            "computed_torque+voltage_adapter",
            Box::new(
                TorqueToVoltage::new(
                    ComputedTorque::new(model.clone(), t, &[100.0; 6], &[20.0; 6]).unwrap(),
                    motors,
                    InverseMotorTerms::default(),
                    40.0,
                )
                .unwrap(),
            ),
        ),
        (
            // every body parameter adapted (60 columns): the regressor
            // Y(q, q̇, q̇_r, q̈_r), τ = Y θ̂ − K_D s and θ̂ += T (−Γ Yᵀ s)
            "slotine_li",
            Box::new({
                let theta0 = model.dynamic_parameters();
                let gamma = relative_gamma(theta0.as_slice(), n, 1e-3);
                let mut config = SlotineLiConfig::new(t, vec![5.0; n], kd.clone(), 0.0);
                config.gamma = gamma;
                SlotineLi::new(model.clone(), config).unwrap()
            }),
        ),
        (
            // the same plus the composite part: Y_p, Y_ct and Y_g, the
            // filters of W and τ_f, and θ̂ −= T κ Γ Wᵀ e
            "composite_slotine_li",
            Box::new({
                let theta0 = model.dynamic_parameters();
                let gamma = relative_gamma(theta0.as_slice(), n, 1e-3);
                let mut config = SlotineLiConfig::new(t, vec![5.0; n], kd.clone(), 0.0);
                config.gamma = gamma;
                config.composite = Some(armctl_control::CompositeConfig {
                    filter_bandwidth: 20.0,
                    kappa: 1e-3,
                });
                SlotineLi::new(model.clone(), config).unwrap()
            }),
        ),
    ];
    for (name, mut ctrl) in controllers {
        let mut cmd = vec![0.0; n];
        // Warm the STCs past their start-up so the estimator update runs.
        for _ in 0..5 {
            ctrl.step(&m, &r, &mut cmd).unwrap();
        }
        g.bench_function(name, |b| {
            b.iter(|| {
                ctrl.step(black_box(&m), black_box(&r), &mut cmd).unwrap();
                black_box(cmd[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
