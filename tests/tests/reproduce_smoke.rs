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
    ] {
        assert!(ids.contains(required), "{required} missing");
    }

    for e in experiments {
        let id = e["id"].as_str().unwrap();
        let paper = e["paper"].as_str().unwrap();
        assert!(paper == "koivo-guo" || paper == "li-han", "{id}: paper {paper}");
        assert!(!e["claim"].as_str().unwrap().is_empty(), "{id}: no claim");
        let kind = e["kind"].as_str().expect("kind is a string");
        assert!(
            ["claim", "baseline", "extra"].contains(&kind),
            "{id}: kind {kind}"
        );
        // `pass` is a boolean for claims and null otherwise; every entry
        // says whether its criterion was met.
        let met = e["criterion_met"].as_bool().expect("criterion_met is a bool");
        match kind {
            "claim" => assert_eq!(e["pass"].as_bool(), Some(met), "{id}: pass"),
            _ => assert!(e["pass"].is_null(), "{id}: pass of a {kind} must be null"),
        }
        if !met {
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
                // a list, or a table (rows of lists)
                serde_json::Value::Array(a) => a
                    .iter()
                    .flat_map(|x| match x {
                        serde_json::Value::Array(row) => {
                            row.iter().map(|y| y.as_f64().unwrap_or(f64::NAN)).collect()
                        }
                        other => vec![other.as_f64().unwrap_or(f64::NAN)],
                    })
                    .collect(),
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
    let len = |id: &str, name: &str| -> usize {
        metric(id, name)
            .as_array()
            .unwrap_or_else(|| panic!("{id}: {name} is not a list"))
            .len()
    };
    for name in [
        "rms_error_per_repeat_rad",
        "startup_rms_error_per_repeat_rad",
        "startup_rms_error_reset_per_repeat_rad",
    ] {
        assert_eq!(len("koivo_guo_repeat", name), 5, "{name}");
    }
    assert!(metric("koivo_guo_repeat", "startup_window_s").is_number());
    // the twin is the same run until its first reset: pass 1 is identical,
    // the later passes start from θ̂(0) and differ
    let startup = |name: &str| -> Vec<f64> {
        metric("koivo_guo_repeat", name)
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (kept, reset) = (
        startup("startup_rms_error_per_repeat_rad"),
        startup("startup_rms_error_reset_per_repeat_rad"),
    );
    assert_eq!(kept[0], reset[0]);
    assert!(
        kept[1..].iter().zip(&reset[1..]).all(|(a, b)| a != b),
        "{kept:?} {reset:?}"
    );
    // one row per payload, one column per joint
    let table = metric("koivo_guo_payload", "rms_error_per_payload_per_joint_rad");
    let rows = table.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    assert!(rows.iter().all(|r| r.as_array().unwrap().len() == 6));
    for id in [
        "li_han_3dof_curve",
        "li_han_puma_curve17",
        "li_han_puma_curve17_fast",
    ] {
        let n = len(id, "damping_scales");
        assert!(n >= 3, "{id}: damping_scales");
        assert_eq!(len(id, "max_hand_error_m_per_damping_scale"), n, "{id}");
    }
    assert_eq!(len("li_han_3dof_lines", "min_distance_to_origin_m_per_line"), 3);
    assert_eq!(
        len("li_han_3dof_lines", "distances_m"),
        len("li_han_3dof_lines", "max_hand_error_m_per_distance")
    );
    // every entry that simulated says how far the simulated state left the limits
    for e in experiments
        .iter()
        .filter(|e| !e["metrics"].as_object().unwrap().is_empty())
    {
        let v = &e["metrics"]["max_joint_limit_violation"];
        assert!(
            v.as_f64().is_some_and(|x| x >= 0.0),
            "{}: max_joint_limit_violation {v}",
            e["id"]
        );
    }
    assert_eq!(
        metric("koivo_guo_payload", "max_error_per_payload_rad")
            .as_array()
            .unwrap()
            .len(),
        5
    );
    assert_eq!(len("koivo_guo_period_sweep", "periods_s"), 5);
    assert_eq!(len("koivo_guo_period_sweep", "max_error_per_period_rad"), 5);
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
    assert!(metric("li_han_puma_curve17", "rotor_inertia_max_hand_error_m").is_number());

    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    for id in &ids {
        assert!(
            report.contains(&format!("## `{id}`")),
            "REPORT.md lacks a section for {id}"
        );
    }
    assert!(report.contains("Quick mode"));
    // The headline counts claims only.
    let claims = experiments.iter().filter(|e| e["kind"] == "claim").count();
    let met = experiments.iter().filter(|e| e["pass"] == true).count();
    assert!(
        report.contains(&format!("**{met} of {claims} claims reproduced.**")),
        "REPORT.md headline"
    );
    let _ = std::fs::remove_dir_all(&out);
}
