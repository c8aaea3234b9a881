//! `armctl dynamics` run as a process (the built binary): it reproduces the
//! Pinocchio fixtures (UR5, Panda) and the Robotics Toolbox PUMA 560 and
//! Stanford fixtures from their own state lines, and every kind of bad input
//! gives one clear line on stderr and a non-zero exit, never a panic.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use serde_json::Value;

fn armctl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armctl"))
        .args(args)
        .output()
        .expect("run armctl")
}

fn dynamics_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../armctl-dynamics")
}

fn fixture(name: &str) -> String {
    dynamics_dir()
        .join("tests/fixtures")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn urdf(name: &str) -> String {
    dynamics_dir()
        .join("urdf")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

/// A fresh temporary file with `contents`.
fn temp_file(contents: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let path = std::env::temp_dir().join(format!(
        "armctl-cli-dynamics-{}-{}.jsonl",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::write(&path, contents).unwrap();
    path
}

fn numbers(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("no `{key}`"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Runs `armctl dynamics` on a fixture's own states and compares every
/// output key, scaled by the reference magnitude.
fn reproduces(model: &str, tip: Option<&str>, fixture_name: &str) {
    let path = fixture(fixture_name);
    let mut args = vec!["dynamics", "--model", model, "--states", &path];
    if let Some(tip) = tip {
        args.extend(["--tip", tip]);
    }
    let out = armctl(&args);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let ours: Vec<Value> = stdout.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let text = std::fs::read_to_string(&path).unwrap();
    let reference: Vec<Value> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(ours.len(), reference.len(), "one line per state + header");
    assert_eq!(ours[0]["joint_names"], reference[0]["joint_names"]);
    assert_eq!(
        ours[0].as_object().unwrap().len(),
        1,
        "header has only joint_names"
    );
    let keys = [
        "q",
        "qd",
        "qdd",
        "tau",
        "tip_pose",
        "jacobian",
        "mass_matrix",
        "inverse_dynamics",
        "gravity",
        "coriolis_times_qd",
        "forward_dynamics",
    ];
    for (line, (a, b)) in ours.iter().zip(&reference).enumerate().skip(1) {
        for key in keys {
            let (x, y) = (numbers(a, key), numbers(b, key));
            assert_eq!(x.len(), y.len(), "line {line} {key}");
            let scale = y.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let err = x.iter().zip(&y).fold(0.0f64, |m, (p, r)| m.max((p - r).abs())) / scale;
            assert!(err <= 1e-9, "{fixture_name} line {line} {key}: {err:e}");
        }
        // Inputs are echoed bit-exactly.
        assert_eq!(numbers(a, "q"), numbers(b, "q"), "line {line} q round trip");
    }
}

#[test]
fn reproduces_the_ur5_pinocchio_fixture() {
    reproduces(&urdf("ur5.urdf"), Some("tool0"), "ur5.jsonl");
}

#[test]
fn reproduces_the_panda_pinocchio_fixture() {
    reproduces(&urdf("panda.urdf"), Some("panda_hand"), "panda.jsonl");
}

#[test]
fn reproduces_the_puma560_robotics_toolbox_fixture() {
    // Built-in by name, default tip (the link-6 frame).
    reproduces("puma560", None, "puma560_rtb.jsonl");
}

#[test]
fn reproduces_the_stanford_robotics_toolbox_fixture() {
    reproduces("stanford", None, "stanford_rtb.jsonl");
}

/// `--regressor` adds Pinocchio's `computeJointTorqueRegressor` (row-major)
/// and the model's parameters, so the line's inverse dynamics is Y π.
#[test]
fn regressor_option_reproduces_the_pinocchio_regressor_fixture() {
    for (robot, fixture_name) in [
        ("ur5.urdf", "regressor_ur5.jsonl"),
        ("panda.urdf", "regressor_panda.jsonl"),
    ] {
        let path = fixture(fixture_name);
        let out = armctl(&[
            "dynamics",
            "--regressor",
            "--model",
            &urdf(robot),
            "--states",
            &path,
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let ours: Vec<Value> = String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        let text = std::fs::read_to_string(&path).unwrap();
        let reference: Vec<Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(ours.len(), reference.len());
        let pi_ref = numbers(&reference[0], "dynamic_parameters");
        for (line, (a, b)) in ours.iter().zip(&reference).enumerate().skip(1) {
            let (y, y_ref) = (numbers(a, "torque_regressor"), numbers(b, "torque_regressor"));
            assert_eq!(y.len(), y_ref.len());
            let scale = y_ref.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let err = y
                .iter()
                .zip(&y_ref)
                .fold(0.0f64, |m, (p, r)| m.max((p - r).abs()))
                / scale;
            assert!(err <= 1e-9, "{fixture_name} line {line}: {err:e}");
            let pi = numbers(a, "dynamic_parameters");
            assert!(pi
                .iter()
                .zip(&pi_ref)
                .all(|(p, r)| (p - r).abs() <= 1e-12 * r.abs().max(1.0)));
            let n = numbers(a, "q").len();
            let tau = numbers(a, "inverse_dynamics");
            for (i, t) in tau.iter().enumerate() {
                let yp: f64 = (0..10 * n).map(|c| y[i * 10 * n + c] * pi[c]).sum();
                assert!((yp - t).abs() <= 1e-10 * t.abs().max(1.0), "line {line} row {i}");
            }
        }
    }
    // Without the option the keys are absent.
    let out = armctl(&[
        "dynamics",
        "--model",
        "planar_2r",
        "--states",
        &fixture("regressor_ur5.jsonl"),
    ]);
    assert!(!out.status.success(), "6-joint states on a 2-joint model");
    let states = temp_file("{\"q\": [0.1, 0.2]}\n");
    let out = armctl(&[
        "dynamics",
        "--model",
        "planar_2r",
        "--states",
        states.to_str().unwrap(),
    ]);
    let line: Value =
        serde_json::from_str(String::from_utf8(out.stdout).unwrap().lines().nth(1).unwrap()).unwrap();
    assert!(line.get("torque_regressor").is_none() && line.get("dynamic_parameters").is_none());
    std::fs::remove_file(states).ok();
}

#[test]
fn missing_keys_default_to_zero_and_other_keys_are_ignored() {
    let states = temp_file("{\"q\": [0.1, 0.2], \"note\": \"x\"}\n\n{\"q\": [0, 0], \"qd\": [1, 0]}\n");
    let out = armctl(&[
        "dynamics",
        "--model",
        "planar_2r",
        "--states",
        states.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["joint_names"], serde_json::json!(["joint1", "joint2"]));
    // At rest, RNEA is gravity, and C q̇ is zero.
    assert_eq!(
        numbers(&lines[1], "inverse_dynamics"),
        numbers(&lines[1], "gravity")
    );
    assert_eq!(numbers(&lines[1], "coriolis_times_qd"), vec![0.0, 0.0]);
    // Stretched along x with q̇₁ = 1: C q̇ = (0, m₂ l₁ l₂ sin(0) q̇₁²) = 0, and
    // the 2R tip is at (2, 0, 0).
    let pose = numbers(&lines[2], "tip_pose");
    assert!((pose[3] - 2.0).abs() < 1e-15 && pose[7].abs() < 1e-15);
    std::fs::remove_file(states).ok();
}

/// Runs on `contents` and returns (exit code, stderr) after checking the
/// common contract: failure, no panic, one line on stderr.
fn fails_with(model: &str, tip: Option<&str>, contents: &str) -> (i32, String) {
    let states = temp_file(contents);
    let path = states.to_str().unwrap().to_string();
    let mut args = vec!["dynamics", "--model", model, "--states", &path];
    if let Some(tip) = tip {
        args.extend(["--tip", tip]);
    }
    let out = armctl(&args);
    std::fs::remove_file(&states).ok();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "should fail: {contents:?}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    (out.status.code().unwrap_or(-1), stderr)
}

#[test]
fn bad_json_names_the_line() {
    let (code, err) = fails_with(
        "planar_2r",
        None,
        "{\"q\": [0, 0]}\n{\"q\": [0, 0]}\n{\"q\": [0, 0}\n",
    );
    assert_eq!(code, 3, "invalid input");
    assert!(err.contains(":3: not valid JSON (column 12)"), "{err}");
    assert!(!err.contains("line 1"), "no confusing inner line number: {err}");
}

#[test]
fn wrong_vector_length_names_the_key_and_line() {
    let (_, err) = fails_with("puma560", None, "{\"q\": [0, 0, 0, 0, 0, 0], \"qd\": [1, 2]}\n");
    assert!(
        err.contains(":1:") && err.contains("`qd` has length 2, expected 6") && err.contains("6 joints"),
        "{err}"
    );
}

#[test]
fn nan_and_infinite_inputs_are_rejected() {
    // JSON has no NaN literal: a bare NaN is a parse error on that line.
    let (_, err) = fails_with("planar_2r", None, "{\"q\": [0, 0]}\n{\"q\": [NaN, 0]}\n");
    assert!(err.contains(":2: not valid JSON"), "{err}");
    // A number too large for f64 is not silently infinite.
    let (_, err) = fails_with("planar_2r", None, "{\"q\": [0, 1e999]}\n");
    assert!(err.contains(":1:"), "{err}");
    // null is not a number either, and the message names the joint.
    let (_, err) = fails_with("planar_2r", None, "{\"q\": [0, null]}\n");
    assert!(err.contains("`q`[1]") && err.contains("joint2"), "{err}");
}

#[test]
fn non_object_and_missing_q_are_rejected() {
    let (_, err) = fails_with("planar_2r", None, "[1, 2]\n");
    assert!(err.contains(":1:") && err.contains("object"), "{err}");
    let (_, err) = fails_with("planar_2r", None, "{\"qd\": [0, 0]}\n");
    assert!(err.contains("missing key `q`"), "{err}");
}

#[test]
fn unknown_model_lists_the_built_ins() {
    let (code, err) = fails_with("puma650", None, "{\"q\": [0, 0]}\n");
    assert_eq!(code, 3, "invalid input");
    for name in ["puma560", "stanford", "li_han_3dof", "planar_2r"] {
        assert!(err.contains(name), "{err}");
    }
}

#[test]
fn missing_tip_is_named() {
    let (_, err) = fails_with(&urdf("ur5.urdf"), Some("flange"), "{\"q\": [0, 0, 0, 0, 0, 0]}\n");
    assert!(err.contains("flange"), "{err}");
}

#[test]
fn missing_states_file_and_missing_option() {
    let out = armctl(&[
        "dynamics",
        "--model",
        "puma560",
        "--states",
        "/no/such/states.jsonl",
    ]);
    assert_eq!(out.status.code(), Some(5), "I/O error");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/no/such/states.jsonl"), "{err}");
    let out = armctl(&["dynamics", "--model", "puma560"]);
    assert_eq!(out.status.code(), Some(2), "usage error");
    assert!(String::from_utf8_lossy(&out.stderr).contains("--states"));
}

proptest! {
    // Each case spawns a process: keep the count small.
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Arbitrary bytes in the states file never crash the CLI: it either
    /// succeeds with one output line per state or fails with one line.
    #[test]
    fn arbitrary_lines_never_panic(lines in proptest::collection::vec(
        prop_oneof![
            Just("{\"q\": [0.5, -1]}".to_string()),
            Just("{\"q\": [1e308, 1e308], \"qd\": [1e308, 1e308]}".to_string()),
            Just("{\"q\": [0.5, -1], \"tau\": [\"a\", 2]}".to_string()),
            Just("{\"q\": {}}".to_string()),
            "[ -~]{0,40}",
        ],
        1..5,
    )) {
        let states = temp_file(&lines.join("\n"));
        let out = armctl(&["dynamics", "--model", "planar_2r", "--states", states.to_str().unwrap()]);
        std::fs::remove_file(&states).ok();
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!stderr.contains("panicked"), "{}", stderr);
        if !out.status.success() {
            prop_assert_eq!(stderr.trim_end().lines().count(), 1, "{}", stderr);
        }
    }
}
