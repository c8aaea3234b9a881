//! `armctl identify` end to end through the binary: the files it writes
//! (REPORT.md, identification.json, figures, a reloadable identified.urdf),
//! exit statuses (0 ok, 2 usage, 3 invalid scenario with file:line:column,
//! 4 failed estimation, 5 unreadable file), `--force`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn armctl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armctl"))
        .args(args)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armctl-cli-identify-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A short UR5 identification (one 4 s period, a short search): the files
/// and statuses, not accuracy (tests/tests/identification.rs checks that).
const SCENARIO: &str = r#"
seed = 5
[robot]
model = "ur5"
[plant]
dt_s = 0.002
[excitation]
period_s = 4.0
periods = 1.0
position_bound = 2.5
evaluations = 4
[noise]
position_sigma = 1e-4
velocity_sigma = 1e-3
torque_sigma = [0.5, 0.5, 0.5, 0.05, 0.05, 0.05]
[tracking]
kind = "computed_torque"
period_s = 0.002
kp = 100.0
kv = 20.0
[filter]
cutoff_hz = 10.0
decimate = 5
trim_s = 0.5
[estimator.physical]
prior_mass_scale = 1.3
max_iterations = 30
[validation]
evaluations = 2
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn identify_writes_report_json_figures_and_urdf() {
    let d = tmp("ok");
    let f = write(&d, "id.toml", SCENARIO);
    let out = d.join("out");
    let o = armctl(&["identify", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("within 3σ"), "{}", text(&o));
    for name in [
        "REPORT.md",
        "identification.json",
        "identified.urdf",
        "validation_torques.png",
        "validation_torques.svg",
        "base_parameter_errors.png",
    ] {
        assert!(out.join(name).is_file(), "{name}");
    }
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    for section in [
        "## Base parameters",
        "## Physical consistency",
        "## Validation",
        "validation_torques.png",
    ] {
        assert!(report.contains(section), "{section}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("identification.json")).unwrap()).unwrap();
    assert_eq!(json["base_parameters"], 36);
    assert_eq!(json["rows"].as_array().unwrap().len(), 36);
    assert_eq!(json["consistent_min_eigenvalues"].as_array().unwrap().len(), 6);
    // the URDF loads (inspect reads it like any model)
    let o = armctl(&[
        "inspect",
        "--model",
        out.join("identified.urdf").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // a second run into the same directory needs --force
    let o = armctl(&["identify", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let o = armctl(&[
        "identify",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--force",
        "--no-plots",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!out.join("validation_torques.png").exists());
}

#[test]
fn identify_exit_statuses() {
    let d = tmp("errors");
    // unknown key: 3, at its line and column
    let f = write(&d, "typo.toml", &SCENARIO.replace("decimate = 5", "decimat = 5"));
    let o = armctl(&[
        "identify",
        f.to_str().unwrap(),
        "--out",
        d.join("o1").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(text(&o).contains("typo.toml:23:1"), "{}", text(&o));
    // a setting out of range: 3, named by its key
    let f = write(
        &d,
        "bad.toml",
        &SCENARIO.replace("cutoff_hz = 10.0", "cutoff_hz = 400.0"),
    );
    let o = armctl(&[
        "identify",
        f.to_str().unwrap(),
        "--out",
        d.join("o2").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(text(&o).contains("filter.cutoff_hz"), "{}", text(&o));
    // noise in [plant.sensors] instead of [noise]: 3
    let f = write(
        &d,
        "sensors.toml",
        &format!("{SCENARIO}\n[plant.sensors]\nposition_sigma_revolute_rad = 1e-3\n"),
    );
    let o = armctl(&[
        "identify",
        f.to_str().unwrap(),
        "--out",
        d.join("o3").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(text(&o).contains("plant.sensors"), "{}", text(&o));
    // too little data for the unknowns: the estimation fails, 4
    let f = write(
        &d,
        "short.toml",
        &SCENARIO
            .replace("period_s = 4.0", "period_s = 1.2")
            .replace("decimate = 5", "decimate = 100"),
    );
    let o = armctl(&[
        "identify",
        f.to_str().unwrap(),
        "--out",
        d.join("o4").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", text(&o));
    // missing file: 5; missing --out: 2
    let o = armctl(&[
        "identify",
        d.join("nope.toml").to_str().unwrap(),
        "--out",
        d.join("o5").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(5), "{}", text(&o));
    let o = armctl(&["identify", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}
