//! Scenario files: every shipped example builds; bad input is rejected
//! before the run with the key (and line/column) named; the same scenario
//! twice gives a byte-identical log; a diverging run names the time step
//! and joint and keeps its partial log.

use armctl_scenario::{self as scenario, build, error_chain, load_str, load_with_overrides, RunStatus};
use std::path::{Path, PathBuf};

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn example_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(examples_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_shipped_example_builds_and_runs_briefly() {
    let files = example_files();
    assert!(files.len() >= 10);
    let short = vec![("sim.duration_s".to_string(), toml::Value::Float(0.1))];
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        if text.lines().any(|l| l.starts_with("base =")) {
            // a sweep file: its jobs must all load and build
            let jobs = scenario::sweep::jobs_from_files(std::slice::from_ref(&f)).unwrap();
            assert!(!jobs.is_empty(), "{}", f.display());
            for j in jobs {
                let l = load_with_overrides(&j.path, &j.overrides)
                    .unwrap_or_else(|e| panic!("{}: {}", j.label, error_chain(&e)));
                build(&l).unwrap_or_else(|e| panic!("{}: {}", j.label, error_chain(&e)));
            }
            continue;
        }
        let loaded = load_with_overrides(&f, &short)
            .unwrap_or_else(|e| panic!("{}: {}", f.display(), error_chain(&e)));
        let out = scenario::run(&loaded).unwrap_or_else(|e| panic!("{}: {}", f.display(), error_chain(&e)));
        let literal = f.to_string_lossy().contains("literal");
        // the paper-literal STC stops at its 0/0 by design (controller_failed); all else runs
        assert!(out.is_ok() || literal, "{}: {:?}", f.display(), out.summary.error);
        if literal {
            assert_eq!(out.summary.status, RunStatus::ControllerFailed, "{}", f.display());
        }
    }
}

const PD: &str = r#"
seed = 3
[robot]
model = "puma560"
[plant]
dt_s = 0.0025
[plant.drive]
motors = "puma560"
[plant.sensors]
position_sigma_revolute_rad = 0.001
velocity_sigma_revolute_rad_s = 0.002
[controller]
kind = "pd_gravity"
period_s = 0.01
kp = [200, 200, 200, 20, 20, 20]
kv = [20, 20, 20, 2, 2, 2]

[reference]
kind = "joint_quintic"
q_start = [0, 0, 0, 0, 0, 0]
q_target = [0.3, -0.4, 0.5, 0.2, 0.3, -0.2]
duration_s = 0.5
hold = 0.2
"#;

fn err_of(text: &str) -> String {
    match load_str(text, "t.toml", Path::new(".")) {
        Err(e) => error_chain(&e),
        Ok(l) => match build(&l) {
            Err(e) => error_chain(&e),
            Ok(_) => panic!("accepted:\n{text}"),
        },
    }
}

#[test]
fn bad_input_is_rejected_before_the_run() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "kind = \"pd_gravity\"",
            "kind = \"pid\"",
            "unknown controller kind `pid`",
        ),
        ("model = \"puma560\"", "model = \"puma9000\"", "unknown robot"),
        (
            "period_s = 0.01",
            "period_s = 0.001",
            "longer than the controller period",
        ),
        (
            "position_sigma_revolute_rad = 0.001",
            "position_sigma_revolute_rad = -0.001",
            "invalid setting `plant.sensors`: invalid setting `sensors of joint 0",
        ),
        (
            "kp = [200, 200, 200, 20, 20, 20]",
            "kp = [200, nan, 200, 20, 20, 20]",
            "kp[1]",
        ),
        (
            "kp = [200, 200, 200, 20, 20, 20]",
            "kp = [200, 200]",
            "has 2 entries",
        ),
        (
            "duration_s = 0.5",
            "duration_s = 0.5\nspeed = 3",
            "t.toml:23:1: unexpected keys in table: speed",
        ),
        ("hold = 0.2", "hold = \"long\"", "t.toml:23:8:"),
        (
            "kind = \"joint_quintic\"",
            "kind = \"joint_quintc\"",
            "t.toml:19:8: unknown variant",
        ),
        (
            "period_s = 0.01",
            "period_s = 0.01\nreset_at_repeats = true",
            "controller.reset_at_repeats",
        ),
    ];
    for (from, to, expect) in cases {
        assert!(PD.contains(from), "{from}");
        let e = err_of(&PD.replacen(from, to, 1));
        assert!(
            e.contains(expect),
            "`{to}`: got `{e}`, expected it to mention `{expect}`"
        );
    }
    // a voltage law on a torque plant without an adapter
    let stc = PD
        .replace("kind = \"pd_gravity\"", "kind = \"koivo_guo_siso\"")
        .replace(
            "kp = [200, 200, 200, 20, 20, 20]\nkv = [20, 20, 20, 2, 2, 2]\n",
            "",
        );
    let e = err_of(&stc);
    assert!(e.contains("outputs Voltage but the plant takes Torque"), "{e}");
    // … and with the adapter (and motors to emulate) it builds
    let adapted = stc.replace(
        "period_s = 0.01",
        "period_s = 0.01\nadapter = { voltage_to_torque = \"plant_motors\" }",
    );
    build(&load_str(&adapted, "t.toml", Path::new(".")).unwrap()).unwrap();
}

#[test]
fn a_constructors_error_is_the_source_of_the_scenario_error() {
    let e = build(
        &load_str(
            &PD.replace("kv = [20, 20, 20, 2, 2, 2]", "kv = -1.0"),
            "t.toml",
            Path::new("."),
        )
        .unwrap(),
    )
    .unwrap_err();
    // the scenario names the table, the controller its gain: the chain has both
    assert!(e.to_string().contains("`controller`"), "{e}");
    let cause = std::error::Error::source(&e).expect("a source");
    let lowest = std::iter::successors(Some(cause), |c| c.source()).last().unwrap();
    assert!(lowest.to_string().contains("kv[0]"), "lowest cause: {lowest}");
    assert!(lowest.downcast_ref::<armctl_control::ControlError>().is_some());
}

#[test]
fn same_scenario_twice_gives_byte_identical_log() {
    let run = || {
        let l = load_str(PD, "pd.toml", Path::new(".")).unwrap();
        let out = scenario::run(&l).unwrap();
        assert!(out.is_ok(), "{:?}", out.summary.error);
        out.log.to_csv()
    };
    let (a, b) = (run(), run());
    assert!(a.len() > 1000);
    assert_eq!(a, b);
    // and the noise really is there (a different seed changes the log)
    let l = load_str(&PD.replace("seed = 3", "seed = 4"), "pd.toml", Path::new(".")).unwrap();
    assert_ne!(scenario::run(&l).unwrap().log.to_csv(), a);
}

#[test]
fn koivo_guo_example_is_deterministic_with_overrides() {
    let f = examples_dir().join("koivo_guo_line_siso.toml");
    let ov = vec![("sim.duration_s".to_string(), toml::Value::Float(0.3))];
    let a = scenario::run(&load_with_overrides(&f, &ov).unwrap()).unwrap();
    let b = scenario::run(&load_with_overrides(&f, &ov).unwrap()).unwrap();
    assert_eq!(a.log.to_csv(), b.log.to_csv());
    assert_eq!(a.log.len(), 31);
}

#[test]
fn divergence_names_step_and_joint_and_keeps_partial_log() {
    // absurd gains at a slow sample rate: the sampled loop is unstable
    let text = PD
        .replace("kp = [200, 200, 200, 20, 20, 20]", "kp = 1e6")
        .replace("kv = [20, 20, 20, 2, 2, 2]", "kv = 1e5")
        .replace("hold = 0.2", "hold = 5.0");
    let l = load_str(&text, "div.toml", Path::new(".")).unwrap();
    let out = scenario::run(&l).unwrap();
    assert_eq!(out.summary.status, RunStatus::Diverged, "{:?}", out.summary.error);
    let e = out.summary.error.unwrap();
    assert!(e.contains("plant step") && e.contains("joint"), "{e}");
    assert!(
        !out.log.is_empty() && out.log.len() < 571,
        "{} rows",
        out.log.len()
    );
}

#[test]
fn summary_has_halves_parts_and_settling() {
    let text = format!("{PD}\n[metrics]\nsettling_time_s = 0.3\nwindows_s = [[0.0, 0.1]]\nwithin_m = 0.01\n");
    let out = scenario::run(&load_str(&text, "pd.toml", Path::new(".")).unwrap()).unwrap();
    let s = &out.summary;
    assert_eq!(s.parts.len(), 2);
    assert!(s.after_settling.is_some());
    assert_eq!(s.windows.len(), 1);
    assert_eq!(s.first_half.samples + s.second_half.samples, s.all.samples);
    let json = serde_json::to_string(s).unwrap();
    assert!(json.contains("\"first_half\""));
}

#[test]
fn period_not_a_multiple_of_dt_is_rejected_or_stepped_short() {
    let odd = PD.replace("period_s = 0.01", "period_s = 0.016");
    let e = err_of(&format!("{odd}\n[sim]\nfractional_period = \"reject\"\n"));
    assert!(e.contains("not a whole multiple"), "{e}");
    // default: whole 2.5 ms steps plus one 1 ms step per 16 ms interval
    let mut built = build(&load_str(&odd, "t.toml", Path::new(".")).unwrap()).unwrap();
    let plan = built.runner.step_plan();
    assert_eq!(plan.full, 6);
    assert!((plan.remainder - 0.001).abs() < 1e-12);
    let out = scenario::run_built(&mut built, &mut armctl_sim::NoObserver);
    assert!(out.is_ok());
    let t_last = out.log.row(out.log.len() - 1)[0];
    use armctl_sim::Plant;
    assert!(
        (built.runner.plant.time() - t_last).abs() < 1e-9,
        "plant time {} vs last sample {t_last}",
        built.runner.plant.time()
    );
}

const SLOTINE_LI: &str = r#"
[robot]
model = "puma560"
[plant]
dt_s = 0.001
[controller]
kind = "slotine_li"
period_s = 0.001
lambda = 5.0
kd_bandwidth = 20.0
adaptation_rate = 2.0
initial_mass_scale = 1.5
[reference]
kind = "joint_fourier"
base_hz = 0.25
periods = 1.0
q_centre = [0.0, -0.6, 0.4, 0.0, 0.5, 0.0]
a = [[0.4, 0.2], [0.3, -0.2], [-0.4, 0.3], [0.6, 0.3], [-0.5, 0.4], [0.6, -0.3]]
b = [[0.2, -0.1], [-0.3, 0.2], [0.2, 0.2], [-0.3, 0.4], [0.4, 0.2], [0.3, 0.5]]
"#;

#[test]
fn slotine_li_on_a_fourier_excitation_runs_and_bad_settings_name_their_key() {
    let loaded = load_str(SLOTINE_LI, "t.toml", Path::new(".")).unwrap();
    let out = scenario::run(&loaded).unwrap();
    assert_eq!(out.summary.status, RunStatus::Ok);
    // one period of 4 s at 1 ms, starting on the reference
    assert_eq!(out.summary.samples, 4001);
    assert!(out.summary.all.rms_error_revolute_rad < 0.05);
    assert_eq!(out.log.layout.p, 60, "θ̂ logged");
    let cases: &[(&str, &str, &str)] = &[
        ("kd_bandwidth = 20.0", "kd_bandwidth = 20.0\nkd = 3.0", "not both"),
        ("kd_bandwidth = 20.0", "", "controller.kd"),
        (
            "adaptation_rate = 2.0",
            "adaptation_rate = -2.0",
            "controller.adaptation_rate",
        ),
        ("lambda = 5.0", "lambda = 0.0", "lambda[0]"),
        (
            "initial_mass_scale = 1.5",
            "initial_mass_scale = 0.0",
            "controller.initial_mass_scale",
        ),
        ("base_hz = 0.25", "base_hz = -1.0", "reference"),
        ("[0.4, 0.2], [0.3, -0.2],", "[0.4, 0.2],", "reference"),
        (
            "initial_mass_scale = 1.5",
            "initial_mass_scale = 1.5\n[controller.composite]\nfilter_bandwidth = 20.0\nkappa = 0.1\ntypo = 1",
            "typo",
        ),
        (
            "initial_mass_scale = 1.5",
            "initial_mass_scale = 1.5\n[controller.composite]\nfilter_bandwidth = 0.0\nkappa = 0.1",
            "composite.filter_bandwidth",
        ),
        (
            "initial_mass_scale = 1.5",
            "initial_mass_scale = 1.5\n[controller.composite]\nfilter_bandwidth = 20.0\nkappa = -1.0",
            "composite.kappa",
        ),
    ];
    for (from, to, expect) in cases {
        assert!(SLOTINE_LI.contains(from), "{from}");
        let e = err_of(&SLOTINE_LI.replacen(from, to, 1));
        assert!(e.contains(expect), "`{to}`: got `{e}`, expected `{expect}`");
    }
}

/// `[controller.composite]` makes the same kind the composite law: it runs,
/// logs θ̂ and is named `composite_slotine_li`.
#[test]
fn slotine_li_with_a_composite_table_is_the_composite_law() {
    let text = SLOTINE_LI.replacen(
        "initial_mass_scale = 1.5",
        "initial_mass_scale = 1.5\n[controller.composite]\nfilter_bandwidth = 20.0\nkappa = 0.1",
        1,
    );
    let loaded = load_str(&text, "t.toml", Path::new(".")).unwrap();
    let built = build(&loaded).unwrap();
    assert_eq!(
        armctl_control::Controller::info(&built.runner.controller).name(),
        "composite_slotine_li"
    );
    let out = scenario::run(&loaded).unwrap();
    assert_eq!(out.summary.status, RunStatus::Ok);
    assert!(out.summary.all.rms_error_revolute_rad < 0.05);
    assert_eq!(out.log.layout.p, 60, "θ̂ logged");
}

#[test]
fn simulated_state_outside_the_joint_limits_is_a_warning_and_a_metric() {
    // inside the limits: nothing reported
    let inside = scenario::run(&load_str(PD, "pd.toml", Path::new(".")).unwrap()).unwrap();
    assert_eq!(inside.summary.max_joint_limit_violation, 0.0);
    assert!(inside
        .summary
        .joint_limit_violation_per_joint
        .iter()
        .all(|v| *v == 0.0));
    assert!(!inside
        .summary
        .warnings
        .iter()
        .any(|w| w.contains("simulated state")));
    // joint 1 of the PUMA 560 is driven to 3.0 rad, beyond its +160° (2.7925 rad)
    let text = PD.replace(
        "q_target = [0.3, -0.4, 0.5, 0.2, 0.3, -0.2]",
        "q_target = [3.0, -0.4, 0.5, 0.2, 0.3, -0.2]",
    );
    let out = scenario::run(&load_str(&text, "pd.toml", Path::new(".")).unwrap()).unwrap();
    assert!(out.is_ok(), "{:?}", out.summary.error);
    let s = &out.summary;
    let upper = 160f64.to_radians();
    let q1_max = out
        .log
        .rows()
        .map(|r| r[out.log.layout.q()])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(q1_max > upper + 0.1, "joint 0 reached {q1_max}");
    // the worst excursion is the logged one (or a plant step between samples beyond it)
    let v = s.joint_limit_violation_per_joint[0];
    assert!(
        v >= q1_max - upper - 1e-12 && v < q1_max - upper + 0.05,
        "{v} vs {}",
        q1_max - upper
    );
    assert_eq!(s.max_joint_limit_violation, v);
    assert!(s.joint_limit_violation_per_joint[1..].iter().all(|x| *x == 0.0));
    let w: Vec<&String> = s
        .warnings
        .iter()
        .filter(|w| w.contains("simulated state"))
        .collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("joint 0 `link1`"), "{}", w[0]);
}

/// A Cartesian controller on a hand path with no `[initial]` starts where
/// the project's IK puts the hand on the path's start point, inside the
/// joint limits; a start point out of reach is an IK error at `initial.q`
/// carrying the solver's error (closest configuration, residual).
#[test]
fn a_hand_path_starts_at_its_ik_solution_or_names_initial_q() {
    // the example without its `[initial]` (it ships the reproduction's start)
    let example = std::fs::read_to_string(examples_dir().join("li_han_3dof_curve.toml")).unwrap();
    let (before, after) = example
        .split_once("[initial]\n")
        .expect("the example has [initial]");
    let after = after.split_once('\n').map_or("", |(_, rest)| rest);
    let text = format!("{before}{after}\n[sim]\nduration_s = 0.01\n");
    let out = scenario::run(&load_str(&text, "curve.toml", Path::new(".")).unwrap()).unwrap();
    assert!(out.is_ok(), "{:?}", out.summary.error);
    let (l, row) = (&out.log.layout, out.log.row(0));
    let gap: f64 = (0..3)
        .map(|c| (row[l.tip() + c] - row[l.tipref() + c]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(gap < 1e-9, "start hand error {gap} m");
    let model = armctl_dynamics::robots::li_han_3dof();
    for (j, joint) in model.joints().iter().enumerate() {
        let q = row[l.q() + j];
        assert!(q >= joint.limits.lower && q <= joint.limits.upper, "q[{j}] = {q}");
    }

    let far = text.replace(
        "kind = \"li_han_smooth_curve\"\nspeed_m_s = 0.2",
        "kind = \"line\"\nfrom_m = [5.0, 0.0, 0.0]\nto_m = [5.0, 0.1, 0.0]\nduration_s = 1.0",
    );
    assert_ne!(far, text);
    let e = build(&load_str(&far, "far.toml", Path::new(".")).unwrap()).unwrap_err();
    assert!(error_chain(&e).contains("initial.q"), "{}", error_chain(&e));
    let ik = std::error::Error::source(&e).expect("a source");
    let ik = ik
        .downcast_ref::<armctl_trajectory::IkError>()
        .expect("the IK's error");
    assert!(ik.position_residual > 4.0, "{ik:?}");
}
