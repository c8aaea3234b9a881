//! A missing or broken scenario file: the experiment is recorded as "could
//! not run" with an error naming the file (and line and column), the other
//! experiments still run, and the report says so in that experiment's section.

use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("xtask-bad-input-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn missing_and_broken_scenarios_are_reported_and_the_rest_runs() {
    let scenarios = temp("scenarios");
    let out = temp("out");
    // A good copy of the circle scenario, a broken line scenario (typo in a
    // key), and no MIMO scenario at all.
    let src = xtask::default_scenario_dir();
    std::fs::copy(
        src.join("kg_circle_siso.toml"),
        scenarios.join("kg_circle_siso.toml"),
    )
    .unwrap();
    let line_text = std::fs::read_to_string(src.join("kg_line_siso.toml")).unwrap();
    let broken = line_text.replace("period_s = 0.01", "period_ms = 10");
    assert_ne!(broken, line_text);
    std::fs::write(scenarios.join("kg_line_siso.toml"), broken).unwrap();

    let mut opts = xtask::Options::new();
    opts.out_dir = out.clone();
    opts.scenario_dir = scenarios.clone();
    opts.progress = false;
    opts.only = vec![
        "koivo_guo_line".into(),
        "koivo_guo_circle".into(),
        "koivo_guo_mimo_line".into(),
    ];
    let summary = xtask::reproduce(&opts).unwrap();
    let by_id = |id: &str| summary.experiments.iter().find(|e| e.id == id).unwrap();

    let line = by_id("koivo_guo_line");
    assert!(line.run_failed && line.pass == Some(false) && !line.criterion_met);
    let err = line.error.as_deref().unwrap();
    assert!(
        err.contains("kg_line_siso.toml") && err.contains("period_ms"),
        "{err}"
    );
    // `file:line:column: message` — the typo is on line 28 of the file.
    let after = err
        .split("kg_line_siso.toml:")
        .nth(1)
        .unwrap_or_else(|| panic!("no file:line in {err}"));
    let line_no: usize = after
        .split(':')
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("no line in {err}"));
    let expected_line = 1 + line_text.lines().position(|l| l.starts_with("period_s")).unwrap();
    assert_eq!(line_no, expected_line, "{err}");

    let mimo = by_id("koivo_guo_mimo_line");
    assert!(mimo.run_failed);
    assert!(
        mimo.error.as_deref().unwrap().contains("kg_line_mimo.toml"),
        "{:?}",
        mimo.error
    );

    let circle = by_id("koivo_guo_circle");
    assert!(!circle.run_failed, "{:?}", circle.error);
    assert!(circle.metrics.contains_key("max_error_per_joint"));

    assert_eq!(
        summary.run_failures(),
        vec!["koivo_guo_line", "koivo_guo_mimo_line"]
    );
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    let section = report.split("## `koivo_guo_line`").nth(1).unwrap();
    assert!(section.contains("DID NOT RUN") && section.contains("period_ms"));

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let e = &json["experiments"][0];
    assert_eq!(e["pass"], false);
    assert_eq!(e["kind"], "claim");
    assert!(e["error"].as_str().unwrap().contains("period_ms"));

    let _ = std::fs::remove_dir_all(scenarios);
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn unknown_experiment_is_an_error_before_anything_runs() {
    let mut opts = xtask::Options::new();
    opts.out_dir = temp("unknown");
    opts.only = vec!["no_such_experiment".into()];
    opts.progress = false;
    match xtask::reproduce(&opts) {
        Err(xtask::XtaskError::UnknownExperiment { id }) => assert_eq!(id, "no_such_experiment"),
        other => panic!("{other:?}"),
    }
}
