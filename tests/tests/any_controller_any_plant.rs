//! Any controller drives any plant: every controller of `armctl-control`
//! on every plant kind of `armctl-sim` (ideal torque source, torque source
//! with geared rotors and friction, voltage-driven DC motors), through an
//! adapter where the command kinds differ (`torque_to_voltage`: the inverse
//! motor model; `voltage_to_torque`: the forward motor model). Each
//! combination runs the same task through the scenario API — a 10 cm hand
//! line on the PUMA 560 in 1 s, held 0.5 s, with both the hand path and its
//! IK joint reference provided — and must finish without divergence, with
//! finite metrics, the hand brought near the end point, and the log sized as
//! planned. The same controllers also drive a plant of a user's own that
//! implements only `Plant`'s five required methods and the tip pose.

use armctl_scenario::{build, load_str, run_built};
use armctl_sim::{Plant, Runner};
use std::path::Path;

const PLANTS: &[(&str, &str)] = &[
    ("ideal torque", "kind = \"torque\""),
    (
        "torque + rotors + friction",
        "kind = \"torque\"\nmotors = \"puma560\"\nfriction = true",
    ),
    (
        "DC motors",
        "kind = \"dc_motor\"\nmotors = \"puma560\"\nvoltage_limit_v = 40.0",
    ),
];

/// (kind, output is voltage, its settings in `[controller]` with `{W}` = the
/// wrist-gain scale: the bare PUMA wrist inertias are tiny (down to ~4e-5
/// kg m², docs/papers.md "Practical notes"), so joint-space gains there are 1000× smaller without
/// the reflected rotor inertia)
const CONTROLLERS: &[(&str, bool, &str)] = &[
    ("koivo_guo_siso", true, "[controller.stc]\npreset = \"guarded\""),
    ("koivo_guo_mimo", true, "[controller.stc]\npreset = \"guarded\""),
    (
        "li_han",
        false,
        "gain = { nonlinear = { k = 300.0, c = 0.07 } }\njoint_damping = [30, 30, 30, {1}, {1}, {1}]",
    ),
    (
        "joint_pd",
        false,
        "kp = [2000, 2000, 2000, {50}, {50}, {50}]\nkv = [80, 80, 80, {4}, {4}, {4}]",
    ),
    (
        "pd_gravity",
        false,
        "kp = [400, 400, 400, {30}, {30}, {30}]\nkv = [40, 40, 40, {3}, {3}, {3}]",
    ),
    ("computed_torque", false, "kp = 400.0\nkv = 40.0"),
    (
        "rmrc",
        false,
        "task_gain = 10.0\nkp = [200, 200, 200, {20}, {20}, {20}]\nkv = [40, 40, 40, {3}, {3}, {3}]",
    ),
    ("osc", false, "kp = 200.0\nkv = 30.0\nnull_damping = {2}"),
];

/// Replaces `{x}` by x·scale.
fn wrist_gains(table: &str, scale: f64) -> String {
    let mut out = String::new();
    let mut rest = table;
    while let Some(a) = rest.find('{') {
        let b = rest[a..].find('}').expect("closing brace") + a;
        out.push_str(&rest[..a]);
        match rest[a + 1..b].parse::<f64>() {
            Ok(v) => out.push_str(&format!("{}", v * scale)),
            // an inline table, not a placeholder
            Err(_) => out.push_str(&rest[a..=b]),
        }
        rest = &rest[b + 1..];
    }
    out.push_str(rest);
    out
}

fn scenario(plant: &str, kind: &str, adapter: &str, table: &str) -> String {
    format!(
        r#"
seed = 7
[robot]
model = "puma560"
[plant]
dt_s = 0.001
[plant.drive]
{plant}
[plant.sensors]
position_sigma_revolute_rad = 1e-4
[controller]
kind = "{kind}"
period_s = 0.005
adapter = {adapter}
{table}
[reference]
kind = "line"
from_m = [0.45, -0.15, 0.35]
to_m = [0.45, -0.05, 0.35]
duration_s = 1.0
hold = 0.5
provide = "both"
ik_seed = [0.0, 0.8, -2.4, 0.0, 0.6, 0.0]
"#
    )
}

#[test]
fn every_controller_runs_on_every_plant() {
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for (plant_name, plant) in PLANTS {
        let plant_is_voltage = plant.contains("dc_motor");
        for (kind, voltage, table) in CONTROLLERS {
            let (name, adapter) = match (voltage, plant_is_voltage) {
                // the PUMA motors' gain (0.75 N m/V at the wrist) would fling the bare
                // wrist (4e-5 kg m²) before the estimator learns; a weaker amplifier
                (true, false) if !plant.contains("motors") => (
                    "voltage_to_torque",
                    "{ voltage_to_torque = { torque_per_volt = [5, 5, 5, 0.01, 0.01, 0.01] } }",
                ),
                (true, false) => (
                    "voltage_to_torque",
                    "{ voltage_to_torque = { motors = \"puma560\" } }",
                ),
                (false, true) => ("torque_to_voltage", "\"torque_to_voltage\""),
                _ => ("none", "\"none\""),
            };
            let scale = if plant.contains("motors") { 1.0 } else { 1e-3 };
            let text = scenario(plant, kind, adapter, &wrist_gains(table, scale));
            let label = format!("{kind} on {plant_name} (adapter {name})");
            let loaded = load_str(&text, &label, Path::new(".")).unwrap();
            let mut built = match build(&loaded) {
                Ok(b) => b,
                Err(e) => {
                    failures.push(format!("{label}: build: {}", armctl_scenario::error_chain(&e)));
                    continue;
                }
            };
            let planned = built.runner.samples();
            let out = run_built(&mut built, &mut armctl_sim::NoObserver);
            let s = &out.summary;
            report.push(format!(
                "{label:70} status {:9} max hand err {:.4} m, final {:.4} m",
                s.status, s.all.max_hand_error_m, s.all.final_hand_error_m
            ));
            if let Some(e) = &s.error {
                failures.push(format!("{label}: {e}"));
                continue;
            }
            let finite = s.all.max_error_per_joint.iter().all(|x| x.is_finite())
                && s.all.max_hand_error_m.is_finite()
                && s.all.actuator_work_j.is_finite();
            if !finite || out.log.len() != planned {
                failures.push(format!(
                    "{label}: non-finite metrics or {} of {planned} samples",
                    out.log.len()
                ));
            }
            // the hand ends near the end point (the start is 10 cm away)
            if s.all.final_hand_error_m > 0.03 {
                failures.push(format!(
                    "{label}: final hand error {:.4} m",
                    s.all.final_hand_error_m
                ));
            }
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(report.len(), PLANTS.len() * CONTROLLERS.len());
}

#[test]
fn a_mismatched_command_kind_without_adapter_is_refused_before_the_run() {
    let text = scenario(
        PLANTS[2].1,
        "computed_torque",
        "\"none\"",
        &wrist_gains(CONTROLLERS[5].2, 1.0),
    );
    let e = build(&load_str(&text, "t", Path::new(".")).unwrap()).expect_err("refused");
    let e = armctl_scenario::error_chain(&e);
    assert!(e.contains("outputs Torque but the plant takes Voltage"), "{e}");
}

/// A plant of one's own, as a user outside the workspace would write it:
/// the rigid arm by ABA, semi-implicit Euler, perfect sensors, the five
/// required `Plant` methods and, of `PlantIntrospection`, only the tip pose
/// — the crate's example, included here so both stay one piece of code.
#[path = "../../crates/armctl-sim/examples/own_plant.rs"]
mod own_plant;
use own_plant::MyArm;

/// Every controller (through its adapter where it outputs voltages) drives
/// the user's own plant above through `Runner` — no `RigidBodyPlant`, no
/// scenario plant: the controller and reference come from the same
/// scenario as above, the plant is swapped in. Each run finishes with the
/// hand near the end point; the columns the plant cannot fill are NaN.
#[test]
fn every_controller_runs_on_a_plant_of_ones_own() {
    let mut failures = Vec::new();
    for (kind, voltage, table) in CONTROLLERS {
        let adapter = if *voltage {
            "{ voltage_to_torque = { torque_per_volt = [5, 5, 5, 0.01, 0.01, 0.01] } }"
        } else {
            "\"none\""
        };
        let text = scenario(PLANTS[0].1, kind, adapter, &wrist_gains(table, 1e-3));
        let built = build(&load_str(&text, kind, Path::new(".")).unwrap()).unwrap();
        let config = *built.runner.config();
        let model = built.true_model.clone();
        let (plant, controller, reference) = built.runner.into_parts();
        let mut arm = MyArm::new(model);
        arm.set_state(0.0, plant.q(), plant.qd()).unwrap();
        let mut runner = Runner::new(arm, controller, reference, config).unwrap();
        let planned = runner.samples();
        let log = match runner.run() {
            Ok(log) => log,
            Err(f) => {
                failures.push(format!("{kind}: {}", armctl_scenario::error_chain(&f.error)));
                continue;
            }
        };
        let l = log.layout;
        let last = log.row(log.len() - 1);
        let hand: f64 = (0..3)
            .map(|c| (last[l.tip() + c] - last[l.tipref() + c]).powi(2))
            .sum::<f64>()
            .sqrt();
        if log.len() != planned || hand.is_nan() || hand >= 0.03 {
            failures.push(format!(
                "{kind}: {} of {planned} samples, final hand error {hand} m",
                log.len()
            ));
        }
        // no energy from this plant; its torques are its input (a torque plant)
        assert!(last[l.energy()].is_nan(), "{kind}");
        assert_eq!(&last[l.tau()..l.tau() + 6], &last[l.ua()..l.ua() + 6], "{kind}");
        assert_eq!(log.joint_names[0], "joint 0", "{kind}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
