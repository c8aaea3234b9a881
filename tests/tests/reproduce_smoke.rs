//! A reduced `cargo xtask reproduce` (`--quick`: long runs cut to 3 s)
//! through the xtask library: every experiment of the registry runs, and
//! `summary.json` is complete (every id, paper, claim, pass) with every
//! metric finite; the report and the figures it names exist.

use std::collections::BTreeSet;

#[test]
fn quick_reproduce_writes_a_complete_finite_summary() {
    let out = std::env::temp_dir().join(format!("armctl-reproduce-smoke-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut opts = xtask::Options::new();
    opts.quick = true;
    opts.out_dir = out.clone();
    opts.progress = false;
    let summary = xtask::reproduce(&opts).expect("reproduce runs");
    assert!(
        summary.run_failures().is_empty(),
        "could not run: {:?}",
        summary.run_failures()
    );

    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let experiments = json["experiments"].as_array().expect("experiments list");
    let ids: BTreeSet<&str> = experiments.iter().map(|e| e["id"].as_str().unwrap()).collect();
    let expected: BTreeSet<&str> = xtask::experiment_ids().into_iter().collect();
    assert_eq!(
        ids, expected,
        "summary.json has exactly the registry's experiments"
    );
    for required in [
        "koivo_guo_line",
        "koivo_guo_circle",
        "koivo_guo_line_literal",
        "koivo_guo_repeat",
        "koivo_guo_payload",
        "koivo_guo_mimo_line",
        "koivo_guo_mimo_circle",
        "koivo_guo_period_sweep",
        "li_han_3dof_curve",
        "li_han_3dof_speed_sweep",
        "li_han_3dof_lines",
        "li_han_3dof_triangle",
        "li_han_3dof_moving_target",
        "li_han_puma_curve17",
        "li_han_puma_curve17_fast",
        "li_han_puma_curve17_constant_gain",
        "li_han_puma_curve17_fast_constant_gain",
        "koivo_guo_line_joint_pd_ik",
        "koivo_guo_line_computed_torque",
        "li_han_puma_curve17_joint_pd_ik",
        "li_han_puma_curve17_computed_torque",
        "slotine_li_puma560",
    ] {
        assert!(ids.contains(required), "{required} missing");
    }

    for e in experiments {
        let id = e["id"].as_str().unwrap();
        let paper = e["paper"].as_str().unwrap();
        match e["kind"].as_str().unwrap() {
            "paper" => assert!(paper == "koivo-guo" || paper == "li-han", "{id}: paper {paper}"),
            "extra" => assert_eq!(paper, "armctl", "{id}"),
            other => panic!("{id}: kind {other}"),
        }
        assert!(!e["claim"].as_str().unwrap().is_empty(), "{id}: no claim");
        let pass = e["pass"].as_bool().expect("pass is a bool");
        if !pass {
            assert!(
                e["error"].as_str().is_some_and(|s| !s.is_empty()),
                "{id}: failed without an error"
            );
        }
        let metrics = e["metrics"].as_object().unwrap();
        let has_run = !e["run_failed"].as_bool().unwrap();
        assert!(has_run, "{id} did not run: {}", e["error"]);
        for (name, v) in metrics {
            let values: Vec<f64> = match v {
                serde_json::Value::Array(a) => a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect(),
                other => vec![other.as_f64().unwrap_or(f64::NAN)],
            };
            assert!(!values.is_empty(), "{id}: {name} is empty");
            assert!(
                values.iter().all(|x| x.is_finite()),
                "{id}: {name} = {v} is not finite"
            );
        }
        for f in e["figures"].as_array().unwrap() {
            let png = out.join(f.as_str().unwrap());
            let bytes = std::fs::read(&png).unwrap_or_else(|_| panic!("{id}: {} missing", png.display()));
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", png.display());
            assert!(
                png.with_extension("svg").is_file(),
                "{id}: SVG of {}",
                png.display()
            );
        }
        for l in e["logs"].as_array().unwrap() {
            assert!(out.join(l.as_str().unwrap()).is_file(), "{id}: log {l}");
        }
    }

    // Experiments that must have numbers (the issue names them).
    let metric = |id: &str, name: &str| -> serde_json::Value {
        experiments.iter().find(|e| e["id"] == id).unwrap()["metrics"][name].clone()
    };
    assert_eq!(
        metric("koivo_guo_line", "max_error_per_joint")
            .as_array()
            .unwrap()
            .len(),
        6
    );
    assert_eq!(
        metric("koivo_guo_repeat", "rms_error_per_repeat_rad")
            .as_array()
            .unwrap()
            .len(),
        5
    );
    assert_eq!(
        metric("koivo_guo_payload", "max_error_per_payload_rad")
            .as_array()
            .unwrap()
            .len(),
        5
    );
    assert_eq!(
        metric("koivo_guo_period_sweep", "max_error_per_period_rad")
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert!(
        metric("li_han_3dof_speed_sweep", "speeds_m_per_s")
            .as_array()
            .unwrap()
            .len()
            >= 3
    );
    assert_eq!(
        metric("li_han_3dof_lines", "max_hand_error_m_per_line")
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert_eq!(
        metric("li_han_3dof_triangle", "min_singular_value_per_segment")
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert!(metric("li_han_3dof_moving_target", "time_to_within_1cm_s").is_number());
    assert!(metric("li_han_puma_curve17", "settling_time_s").as_f64().unwrap() <= 2.0);

    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    for id in &ids {
        assert!(
            report.contains(&format!("## `{id}`")),
            "REPORT.md lacks a section for {id}"
        );
    }
    assert!(report.contains("Quick mode"));
    let _ = std::fs::remove_dir_all(&out);
}
