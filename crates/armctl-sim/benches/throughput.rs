//! Throughput of the closed loop (criterion): simulated seconds per wall
//! second for the PUMA 560 and the UR5 under computed-torque control (RK4 at
//! 2.5 ms, controller at 16 ms), and the runner's overhead: one plant RK4
//! step against the four forward-dynamics evaluations it contains.
//! `docs/performance.md` ("Simulation") reports the ratios, next to
//! MuJoCo's RK4 step on the same UR5 measured in the same session.
//!
//! `cargo bench -p armctl-sim --bench throughput`

use armctl_control::{ComputedTorque, Controller};
use armctl_dynamics::{aba, robots, Model};
use armctl_sim::NoObserver;
use armctl_sim::{Plant, RigidBodyPlant, RunConfig, Runner, TrajectoryReference};
use armctl_trajectory::QuinticJoint;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DVector;
use std::hint::black_box;

fn closed_loop(c: &mut Criterion) {
    let q_target = [0.3, -0.4, 0.5, 0.2, 0.3, -0.2];
    for (name, model) in [("puma560", robots::puma560()), ("ur5", robots::ur5())] {
        // computed torque (kp 100, kv 20) at 16 ms on the free arm, RK4 at
        // 2.5 ms, a 1 s rest-to-rest quintic from zero to `q_target`
        let n = model.nv();
        let path =
            QuinticJoint::rest_to_rest(&DVector::zeros(n), &DVector::from_row_slice(&q_target), 1.0).unwrap();
        let controller = ComputedTorque::new(model.clone(), 0.016, &[100.0; 6], &[20.0; 6]).unwrap();
        let plant = free_plant(model);
        let mut runner = Runner::new(
            plant,
            controller,
            TrajectoryReference::joint(path),
            RunConfig::new(0.0025, 1.0),
        )
        .unwrap();
        let q0 = vec![0.0; n];
        let mut log = runner.new_log();
        // one simulated second (400 plant steps, 63 controller samples) per iteration
        c.bench_function(&format!("closed_loop_1s/{name}"), |b| {
            b.iter(|| {
                runner.plant.set_state(0.0, &q0, &q0).unwrap();
                runner.controller.reset();
                log = runner.new_log();
                runner.run_into(&mut log, &mut NoObserver).unwrap();
                black_box(log.len())
            })
        });
    }
}

fn free_plant(model: Model) -> RigidBodyPlant {
    RigidBodyPlant::torque_driven(model).unwrap()
}

fn step_overhead(c: &mut Criterion) {
    // 100 consecutive RK4 steps of the free arm from a fixed start, against
    // 4 ABA calls at each of the 100 states that trajectory visits (same
    // states, same work for the kernel; the difference is the plant's own).
    const STEPS: usize = 100;
    for (name, model) in [("puma560", robots::puma560()), ("ur5", robots::ur5())] {
        let n = model.nv();
        let q0: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
        let qd0: Vec<f64> = (0..n).map(|i| 0.2 - 0.05 * i as f64).collect();
        let tau: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
        let mut plant = free_plant(model.clone());
        plant.set_state(0.0, &q0, &qd0).unwrap();
        let mut states = Vec::with_capacity(STEPS);
        for _ in 0..STEPS {
            states.push((plant.q().to_vec(), plant.qd().to_vec()));
            plant.step(&tau, 0.0025).unwrap();
        }
        c.bench_function(&format!("plant_rk4_100_steps/{name}"), |b| {
            b.iter(|| {
                plant.set_state(0.0, &q0, &qd0).unwrap();
                for _ in 0..STEPS {
                    plant.step(black_box(&tau), 0.0025).unwrap();
                }
                black_box(plant.q()[0])
            })
        });
        let mut data = model.data();
        c.bench_function(&format!("aba_x4_100_states/{name}"), |b| {
            b.iter(|| {
                for (q, qd) in &states {
                    for _ in 0..4 {
                        black_box(aba(&model, &mut data, black_box(q), qd, &tau).unwrap()[0]);
                    }
                }
            })
        });
    }
}

criterion_group!(benches, closed_loop, step_overhead);
criterion_main!(benches);
