//! `armctl run` and `armctl sweep` end to end through the binary: outputs
//! written, exit statuses (0 ok, 2 usage, 3 invalid scenario, 4 diverged run), error
//! messages with file:line:column, partial logs of diverged runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn armctl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_armctl"))
}

/// `armctl SUBCOMMAND FILE --out OUT EXTRA...`, run to completion.
fn armctl_on(subcommand: &str, file: &Path, out: &Path, extra: &[&str]) -> Output {
    armctl()
        .args([subcommand, file.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armctl-cli-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SCENARIO: &str = r#"
seed = 2
[robot]
model = "puma560"
[plant.drive]
motors = "puma560"
[plant.sensors]
position_sigma_revolute_rad = 1e-4
[controller]
kind = "pd_gravity"
period_s = 0.005
kp = [400, 400, 400, 30, 30, 30]
kv = [40, 40, 40, 3, 3, 3]

[reference]
kind = "joint_quintic"
q_start = [0, 0, 0, 0, 0, 0]
q_target = [0.2, -0.2, 0.3, 0.1, 0.2, -0.1]
duration_s = 0.4
hold = 0.1
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn run_writes_log_summary_and_figures() {
    let d = tmp("ok");
    let f = write(&d, "pd.toml", SCENARIO);
    let out = d.join("out");
    let r = armctl_on("run", &f, &out, &[]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for file in [
        "log.csv",
        "summary.json",
        "joints.png",
        "joints.svg",
        "errors.png",
        "cartesian.png",
        "commands.svg",
    ] {
        let p = out.join(file);
        assert!(
            p.is_file() && std::fs::metadata(&p).unwrap().len() > 100,
            "{file}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "ok");
    assert_eq!(summary["samples"], 101);
    let csv = std::fs::read_to_string(out.join("log.csv")).unwrap();
    assert_eq!(csv.lines().count(), 102);
    // --set overrides before validation; same seed → same bytes
    let out2 = d.join("out2");
    let r = armctl_on("run", &f, &out2, &["--no-plots", "--set", "seed=2"]);
    assert!(r.status.success());
    assert_eq!(std::fs::read(out2.join("log.csv")).unwrap(), csv.as_bytes());
    assert!(!out2.join("joints.png").exists());
}

#[test]
fn bad_scenarios_fail_with_file_line_column() {
    let d = tmp("bad");
    let f = write(
        &d,
        "typo.toml",
        &SCENARIO.replace("period_s = 0.005", "period_s = 0.005\nperiod = 1"),
    );
    let r = armctl_on("run", &f, &d.join("o"), &[]);
    assert_eq!(r.status.code(), Some(3), "invalid input");
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("typo.toml:12:1") && err.contains("period"), "{err}");
    // semantic error names the key
    let f = write(&d, "neg.toml", &SCENARIO.replace("1e-4", "-1e-4"));
    let r = armctl_on("run", &f, &d.join("o"), &[]);
    assert_eq!(r.status.code(), Some(3), "invalid input");
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("plant.sensors") && err.contains("noise σ"), "{err}");
    // usage errors exit 2
    let r = armctl().args(["run", f.to_str().unwrap()]).output().unwrap();
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn diverged_run_keeps_partial_log_and_fails() {
    let d = tmp("div");
    let text = SCENARIO
        .replace("kp = [400, 400, 400, 30, 30, 30]", "kp = 1e7")
        .replace("kv = [40, 40, 40, 3, 3, 3]", "kv = 1e6")
        .replace("[plant.drive]\nmotors = \"puma560\"\n", "");
    let f = write(&d, "div.toml", &text);
    let out = d.join("out");
    let r = armctl_on("run", &f, &out, &["--no-plots"]);
    assert_eq!(r.status.code(), Some(4), "simulation failure");
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("diverged") && err.contains("joint"), "{err}");
    let rows = std::fs::read_to_string(out.join("log.csv"))
        .unwrap()
        .lines()
        .count();
    assert!(rows > 1 && rows < 102, "{rows} lines");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "diverged");
}

#[test]
fn sweep_runs_a_grid_into_one_table() {
    let d = tmp("sweep");
    write(&d, "pd.toml", SCENARIO);
    let sweep = write(
        &d,
        "sweep.toml",
        "base = \"pd.toml\"\n[grid]\n\"plant.payload_kg\" = [0.0, 1.0]\n\"controller.period_s\" = [0.005, 0.01]\n[[cases]]\nname = \"slow\"\nset = { \"controller.period_s\" = 0.02 }\n",
    );
    let out = d.join("out");
    let r = armctl_on("sweep", &sweep, &out, &[]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let table = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 4 + 1, "{table}");
    assert!(table.contains("plant.payload_kg=1.0"), "{table}");
    let all: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(all.as_array().unwrap().len(), 5);
    // a sweep with an invalid case still writes the table and exits 3
    let bad = write(
        &d,
        "bad.toml",
        "base = \"pd.toml\"\n[[cases]]\nname = \"neg\"\nset = { \"controller.period_s\" = -1.0 }\n",
    );
    // (the same output directory again: --force replaces the earlier outputs)
    let r = armctl_on("sweep", &bad, &out, &[]);
    assert_eq!(r.status.code(), Some(2), "existing output directory refused");
    let r = armctl_on("sweep", &bad, &out, &["--force"]);
    assert_eq!(r.status.code(), Some(3), "invalid input");
    assert!(std::fs::read_to_string(out.join("summary.csv"))
        .unwrap()
        .contains("invalid"));
}
