//! Throughput of the closed loop (criterion): simulated seconds per wall
//! second for the PUMA 560 and the UR5 under computed-torque control (RK4 at
//! 2.5 ms, controller at 16 ms), and the runner's overhead: one plant RK4
//! step against the four forward-dynamics evaluations it contains.
//! `docs/performance.md` ("Simulation") reports the ratios, next to
//! MuJoCo's RK4 step on the same UR5 measured in the same session.
//!
//! `cargo bench -p armctl-sim --bench throughput`

use armctl_dynamics::{aba, robots, Model};
use armctl_sim::runner::NoObserver;
use armctl_sim::scenario::{build, load_str};
use armctl_sim::{Plant, RigidBodyPlant};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;

fn scenario(robot: &str, q_target: &str) -> String {
    format!(
        r#"
[robot]
model = "{robot}"
[plant]
dt_s = 0.0025
integrator = "rk4"
[controller]
kind = "computed_torque"
period_s = 0.016
[controller.pd]
kp = 100.0
kv = 20.0
[reference]
path = "joint_quintic"
q_target = {q_target}
duration_s = 1.0
[sim]
duration_s = 1.0
"#
    )
}

fn ur5_path() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/../armctl-dynamics/urdf/ur5.urdf").to_string()
}

fn closed_loop(c: &mut Criterion) {
    let q6 = "[0.3, -0.4, 0.5, 0.2, 0.3, -0.2]";
    for (name, robot) in [("puma560", "puma560".to_string()), ("ur5", ur5_path())] {
        let text = scenario(&robot, q6);
        let loaded = load_str(&text, name, Path::new(".")).unwrap();
        let mut built = build(&loaded).unwrap();
        let q0: Vec<f64> = built.runner.plant.q().to_vec();
        let zeros = vec![0.0; q0.len()];
        let mut log = built.runner.new_log();
        // one simulated second (400 plant steps, 63 controller samples) per iteration
        c.bench_function(&format!("closed_loop_1s/{name}"), |b| {
            b.iter(|| {
                built.runner.plant.set_state(0.0, &q0, &zeros).unwrap();
                built.runner.controller.reset();
                log = built.runner.new_log();
                built.runner.run_into(&mut log, &mut NoObserver).unwrap();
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
    for (name, model) in [
        ("puma560", robots::puma560()),
        ("ur5", Model::from_urdf_file(ur5_path()).unwrap()),
    ] {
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
