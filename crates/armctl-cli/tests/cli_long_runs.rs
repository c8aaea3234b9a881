//! Long runs and what a run warns about, run as a process: the log streams
//! to disk and `--log-every N` decimates it without changing the summary;
//! a log.csv above `--max-log-mib` is refused up front with the
//! `--log-every` that fits; `sweep --logs` writes one log per run; a hand
//! path out of the arm's reach and a joint reference beyond its limits are
//! warned about with times inside the run.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn armctl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armctl"))
        .args(args)
        .output()
        .expect("run armctl")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armctl-cli-long-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The times `t = … s` a warning names.
fn times_in(text: &str) -> Vec<f64> {
    text.split("t = ")
        .skip(1)
        .filter_map(|s| s.split(' ').next()?.parse().ok())
        .collect()
}

#[test]
fn log_every_decimates_the_log_not_the_summary() {
    let scenario = repo("examples/ur5_computed_torque.toml");
    let d = tmp("every");
    let run = |out: &str, extra: &[&str]| {
        let mut args = vec![
            "-q",
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out,
            "--no-plots",
        ];
        args.extend_from_slice(extra);
        armctl(&args)
    };
    let (all, every) = (d.join("all"), d.join("every"));
    let o = run(all.to_str().unwrap(), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run(every.to_str().unwrap(), &["--log-every", "10"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let full = std::fs::read_to_string(all.join("log.csv")).unwrap();
    let kept = std::fs::read_to_string(every.join("log.csv")).unwrap();
    let full: Vec<&str> = full.lines().collect();
    let kept: Vec<&str> = kept.lines().collect();
    // 1.5 s at 16 ms: 94 samples; rows 0, 10, …, 90 and the last (93)
    assert_eq!(full.len(), 1 + 94);
    assert_eq!(kept.len(), 1 + 11);
    assert_eq!(kept[0], full[0]);
    assert_eq!(kept[1], full[1]);
    assert_eq!(kept[10], full[1 + 90]);
    assert_eq!(kept[11], full[1 + 93]);
    // the summary is computed from every sample either way
    let (mut a, b) = (json(&all.join("summary.json")), json(&every.join("summary.json")));
    assert_eq!(b["log_every"], 10);
    assert_eq!(b["samples"], 94);
    a["log_every"] = 10.into();
    assert_eq!(a, b);
    // `--log-every 0` is a usage error
    let o = run(d.join("zero").to_str().unwrap(), &["--log-every", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_log_above_the_limit_is_refused_with_the_log_every_that_fits() {
    let scenario = repo("examples/ur5_computed_torque.toml");
    let d = tmp("limit");
    let run = |out: &str, extra: &[&str]| {
        let mut args = vec![
            "-q",
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out,
            "--no-plots",
            "--set",
            "sim.duration_s=20",
            "--max-log-mib=1",
        ];
        args.extend_from_slice(extra);
        armctl(&args)
    };
    let o = run(d.join("refused").to_str().unwrap(), &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("1251 rows") && err.contains("--log-every"), "{err}");
    assert!(!d.join("refused/log.csv").exists());
    let n = err
        .split("N ≥ ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or_else(|| panic!("no N in: {err}"));
    let out = d.join("fits");
    let o = run(out.to_str().unwrap(), &["--log-every", &n.to_string()]);
    assert_eq!(o.status.code(), Some(0), "N = {n}: {}", stderr(&o));
    let size = std::fs::metadata(out.join("log.csv")).unwrap().len();
    assert!(size <= 1 << 20, "{size} bytes with --log-every {n}");
    // and one less than the hint would not have fitted by the estimate
    if n > 2 {
        let o = run(
            d.join("tight").to_str().unwrap(),
            &["--log-every", &(n / 2).to_string()],
        );
        assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    }
}

#[test]
fn sweep_logs_writes_one_log_per_run() {
    let d = tmp("sweeplogs");
    let base = repo("examples/ur5_computed_torque.toml");
    let sweep = d.join("grid.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = {:?}\n[grid]\n\"controller.kp\" = [50.0, 100.0, 200.0]\n",
            base.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = d.join("out");
    let o = armctl(&[
        "-q",
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--logs",
        "--log-every",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for k in 0..3 {
        let log = std::fs::read_to_string(out.join(format!("logs/run-{k}.csv"))).unwrap();
        // 94 samples, every 5th and the last: 0, 5, …, 90, 93
        assert_eq!(log.lines().count(), 1 + 20, "run {k}");
        assert!(log.starts_with("t,q_0,"));
    }
    // without --logs: the table only
    let bare = d.join("bare");
    let o = armctl(&[
        "-q",
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        bare.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(bare.join("summary.csv").is_file() && !bare.join("logs").exists());
    // --log-every needs --logs
    let o = armctl(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        d.join("x").to_str().unwrap(),
        "--log-every",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_hand_path_out_of_reach_is_a_warning_with_its_time() {
    let d = tmp("reach");
    let scenario = d.join("far.toml");
    // the Li–Han arm (links of 0.5 m: reach 1 m from the shoulder) sent
    // towards a point 5 m away
    std::fs::write(
        &scenario,
        r#"
[robot]
model = "li_han_3dof"
[plant]
dt_s = 0.0025
[controller]
kind = "li_han"
period_s = 0.0025
gain = { constant = 300.0 }
joint_damping = [18.1, 21.4, 6.13]
[reference]
kind = "line"
from_m = [0.3, 0.2, 0.4]
to_m = [5.0, 0.0, 0.0]
duration_s = 2.0
[sim]
duration_s = 1.0
"#,
    )
    .unwrap();
    let o = armctl(&[
        "-q",
        "run",
        scenario.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
        "--no-plots",
    ]);
    let err = stderr(&o);
    assert!(
        err.contains("warning: the hand path leaves the arm's workspace"),
        "{err}"
    );
    assert!(err.contains("joint 0 `"), "{err}");
    let ts = times_in(&err);
    assert!(
        !ts.is_empty() && ts.iter().all(|&t| t <= 1.0),
        "times beyond the 1 s run: {err}"
    );
    let summary = json(&d.join("out/summary.json"));
    let warnings = summary["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w.as_str().unwrap().contains("workspace")));
    // a reachable path gets no such warning
    let near = d.join("near.toml");
    std::fs::write(
        &near,
        std::fs::read_to_string(&scenario)
            .unwrap()
            .replace("[5.0, 0.0, 0.0]", "[0.4, 0.1, 0.4]"),
    )
    .unwrap();
    let o = armctl(&[
        "-q",
        "run",
        near.to_str().unwrap(),
        "--out",
        d.join("near").to_str().unwrap(),
        "--no-plots",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("workspace"), "{}", stderr(&o));
}

#[test]
fn warnings_name_times_inside_the_run() {
    // a 5 s run of the PUMA's curve (17), whose IK reference leaves joint
    // limits later on (it warned "worst at t = 20 s" before)
    let scenario = repo("examples/puma560_pd_gravity.toml");
    let d = tmp("clipped");
    for duration in ["12.0", "5.0"] {
        let o = armctl(&[
            "-q",
            "run",
            scenario.to_str().unwrap(),
            "--out",
            d.join(duration).to_str().unwrap(),
            "--no-plots",
            "--set",
            &format!("sim.duration_s={duration}"),
        ]);
        let err = stderr(&o);
        let d: f64 = duration.parse().unwrap();
        assert!(
            times_in(&err).iter().all(|&t| t <= d),
            "a time beyond the {d} s run: {err}"
        );
        // joint 0 leaves its limits at t = 7.92 s: inside a 12 s run, not a 5 s one
        assert_eq!(
            err.contains("joint 0 `link1`: the joint reference leaves its limits"),
            d > 7.92,
            "{err}"
        );
    }
}
