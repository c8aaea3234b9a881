//! The closed loop of `benches/throughput.rs` (computed torque at 16 ms, RK4
//! at 2.5 ms, a 1 s quintic, full log), run for a given number of simulated
//! seconds, for instruction counting and profiling (the criterion bench is
//! for timing). The measured work is the never-inlined `run_seconds`, so
//!
//! ```text
//! cargo build --profile bench -p armctl-sim --example closed_loop_count
//! valgrind --tool=callgrind --toggle-collect='*run_seconds*' \
//!     target/release/examples/closed_loop_count ur5 10     # and … ur5 0
//! ```
//!
//! gives the instructions of one simulated second as (Ir(10) − Ir(0)) / 10,
//! and `callgrind_annotate --inclusive=yes` splits them between the plant's
//! ABA, the controller, the log row (tip FK, reference FK, energy) and the
//! runner. Usage: `closed_loop_count ROBOT SECONDS`, ROBOT = `ur5` |
//! `puma560` | any built-in name.

use std::hint::black_box;

use armctl_control::{ComputedTorque, Controller};
use armctl_dynamics::robots;
use armctl_sim::runner::NoObserver;
use armctl_sim::{Log, Plant, RigidBodyPlant, RunConfig, Runner, TrajectoryReference};
use armctl_trajectory::QuinticJoint;
use nalgebra::DVector;

/// One run of the bench's simulated second from rest into `log` (a fresh
/// log from `Runner::new_log`, made outside so its allocation is not counted).
#[inline(never)]
fn run_seconds<P: Plant, C: Controller>(
    runner: &mut Runner<P, C, TrajectoryReference>,
    log: &mut Log,
    q0: &[f64],
) -> Result<usize, Box<dyn std::error::Error>> {
    runner.plant.set_state(0.0, q0, q0)?;
    runner.controller.reset();
    runner.run_into(log, &mut NoObserver)?;
    Ok(black_box(log.len()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(robot), Some(seconds)) = (args.get(1), args.get(2)) else {
        return Err("usage: closed_loop_count ROBOT SECONDS".into());
    };
    let seconds: usize = seconds.parse()?;
    let model = robots::by_name(robot)?;
    let n = model.nv();
    let q_target = [0.3, -0.4, 0.5, 0.2, 0.3, -0.2];
    let goal: Vec<f64> = (0..n).map(|i| q_target[i % q_target.len()]).collect();
    let path = QuinticJoint::rest_to_rest(&DVector::zeros(n), &DVector::from_row_slice(&goal), 1.0)?;
    let controller = ComputedTorque::new(model.clone(), 0.016, &vec![100.0; n], &vec![20.0; n])?;
    let plant = RigidBodyPlant::torque_driven(model)?;
    let mut runner = Runner::new(
        plant,
        controller,
        TrajectoryReference::joint(path),
        RunConfig::new(0.0025, 1.0),
    )?;
    let q0 = vec![0.0; n];
    let mut rows = 0;
    for _ in 0..seconds {
        let mut log = runner.new_log();
        rows += run_seconds(&mut runner, &mut log, &q0)?;
    }
    println!(
        "{robot}: {seconds} simulated s, {rows} log rows, {} forward-dynamics evaluations",
        runner.plant.evaluations()
    );
    Ok(())
}
