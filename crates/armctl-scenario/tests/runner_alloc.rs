//! The runner's per-step path allocates nothing: a counting global
//! allocator wraps `Runner::run_into` (measure → reference → controller →
//! saturate → log row → plant steps) for several plant/controller/reference
//! combinations built from scenarios. Building the run allocates; running it
//! must not.

use armctl_scenario::{build, load_str};
use armctl_sim::NoObserver;
use armctl_test_support::{count_allocations, CountingAllocator};
use std::path::Path;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const CASES: &[(&str, &str)] = &[
    (
        "Koivo–Guo SISO STC, Stanford, DC motors, noise, IK joint reference",
        r#"
seed = 1
[robot]
model = "stanford"
[plant.drive]
kind = "dc_motor"
motors = "stanford"
[plant.sensors]
preset = "koivo_guo"
[controller]
kind = "koivo_guo_siso"
period_s = 0.01
[reference]
kind = "koivo_guo_line"
hold = "as_long_as_move"
"#,
    ),
    (
        "block MIMO STC, one-sample delay, RK45",
        r#"
[robot]
model = "stanford"
[plant]
integrator = { rk45 = { rtol = 1e-06, atol = 1e-08 } }
[plant.drive]
kind = "dc_motor"
motors = "stanford"
[controller]
kind = "koivo_guo_mimo"
period_s = 0.01
delay_samples = 1
[reference]
kind = "koivo_guo_circle"
"#,
    ),
    (
        "computed torque, PUMA 560 with rotor inertia (CRBA path), payload, joint stops",
        r#"
[robot]
model = "puma560"
[plant]
payload_kg = 1.0
joint_stops = { stiffness = 2e4, damping = 100 }
[plant.drive]
motors = "puma560"
[controller]
kind = "computed_torque"
period_s = 0.01
kp = 400.0
kv = 40.0

[reference]
kind = "li_han_curve17"
origin_m = [0.0, 0.0, 0.6718]   # curve (17) in a frame at the PUMA shoulder (docs/reproduce.md)
provide = "joint"
[sim]
duration_s = 0.5
"#,
    ),
    (
        "Li–Han (18), 3-DOF arm, Cartesian reference (ABA path), semi-implicit Euler",
        r#"
[robot]
model = "li_han_3dof"
[plant]
integrator = "semi_implicit_euler"
dt_s = 0.001
[controller]
kind = "li_han"
period_s = 0.005
gain = { nonlinear = { k = 300.0, c = 0.07 } }
joint_damping = [20.0, 20.0, 10.0]

[reference]
kind = "li_han_smooth_curve"
[sim]
duration_s = 0.5
"#,
    ),
    (
        "PD through the inverse motor model on PUMA DC motors, encoder quantisation",
        r#"
[robot]
model = "puma560"
[plant.drive]
kind = "dc_motor"
motors = "puma560"
[plant.sensors]
encoder_counts_per_rev = 4096
[controller]
kind = "pd_gravity"
period_s = 0.005
adapter = "torque_to_voltage"
kp = [100, 100, 100, 10, 10, 10]
kv = [10, 10, 10, 1, 1, 1]

[reference]
kind = "joint_quintic"
q_target = [0.2, -0.2, 0.2, 0.1, 0.1, 0.1]
duration_s = 0.3
"#,
    ),
];

#[test]
fn the_counter_sees_allocations() {
    let (v, n) = count_allocations(|| std::hint::black_box(vec![1u64, 2, 3]));
    assert_eq!(v.len(), 3);
    assert!(n > 0);
}

#[test]
fn runner_step_path_allocates_nothing() {
    for (label, text) in CASES {
        let loaded = load_str(text, label, Path::new(".")).unwrap();
        let mut built = build(&loaded).unwrap_or_else(|e| panic!("{label}: {e}"));
        let mut log = built.runner.new_log();
        let (result, allocs) = count_allocations(|| built.runner.run_into(&mut log, &mut NoObserver));
        result.unwrap_or_else(|e| panic!("{label}: {e}"));
        assert!(log.len() > 10, "{label}: only {} samples", log.len());
        assert_eq!(
            allocs,
            0,
            "{label}: {allocs} allocations in {} samples",
            log.len()
        );
    }
}
