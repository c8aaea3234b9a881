//! Every reproduce scenario file parses with the scenario loader (the
//! `identify_*` files with the identification loader),
//! and every gain in it is the one the rules of `xtask/src/gains.rs` give
//! (so no number in the files is hand-tuned to a result).

use std::path::Path;

fn scenario_files() -> Vec<std::path::PathBuf> {
    let dir = xtask::default_scenario_dir();
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_scenario_parses() {
    let files = scenario_files();
    assert!(files.len() >= 15, "{} scenario files", files.len());
    for f in files {
        // identify_*.toml are identification scenarios (their own schema)
        let identify = f
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("identify_"));
        let result = if identify {
            armctl_scenario::identify::load_identification(&f).map(drop)
        } else {
            armctl_scenario::load(&f).map(drop)
        };
        if let Err(e) = result {
            panic!("{}: {}", f.display(), armctl_scenario::error_chain(&e));
        }
    }
}

fn lookup<'a>(table: &'a toml::Table, dotted: &str) -> Option<&'a toml::Value> {
    let mut parts = dotted.split('.');
    let mut cur = table.get(parts.next()?)?;
    for p in parts {
        cur = cur.as_table()?.get(p)?;
    }
    Some(cur)
}

fn numbers(v: &toml::Value) -> Vec<f64> {
    match v {
        toml::Value::Float(x) => vec![*x],
        toml::Value::Integer(i) => vec![*i as f64],
        toml::Value::Array(a) => a.iter().flat_map(numbers).collect(),
        other => panic!("not a number: {other:?}"),
    }
}

#[test]
fn gains_follow_the_stated_rules() {
    let dir = xtask::default_scenario_dir();
    for (file, key, expected) in xtask::gains::scenario_gains().unwrap() {
        let text = std::fs::read_to_string(Path::new(&dir).join(file)).unwrap();
        let table: toml::Table = toml::from_str(&text).unwrap();
        let got = numbers(lookup(&table, key).unwrap_or_else(|| panic!("{file}: no {key}")));
        assert_eq!(got.len(), expected.len(), "{file}: {key}");
        for (g, e) in got.iter().zip(&expected) {
            assert!(
                (g - e).abs() <= 1e-9 * e.abs().max(1.0),
                "{file}: {key}: file has {got:?}, rule gives {expected:?}"
            );
        }
    }
}

/// The Li–Han examples of the repository's `examples/` hold the K_d and
/// start configuration of the reproduce file they mirror (so a user copying
/// an example gets the rule's gains, not the first pass's).
#[test]
fn li_han_examples_mirror_the_reproduce_files() {
    let root = xtask::workspace_root();
    let dir = xtask::default_scenario_dir();
    let pairs = [
        ("li_han_3dof_curve.toml", "lh3_curve.toml"),
        ("li_han_3dof_curve_gain18.toml", "lh3_curve_gain18.toml"),
        ("li_han_3dof_triangle.toml", "lh3_triangle.toml"),
        ("li_han_3dof_line_singular.toml", "lh3_triangle.toml"), // line 3 starts at the triangle's corner
        ("li_han_3dof_moving_target.toml", "lh3_moving_target.toml"),
        ("li_han_puma_curve17.toml", "puma_curve17_rotor.toml"),
    ];
    let read = |p: std::path::PathBuf| -> toml::Table {
        toml::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
    };
    for (example, source) in pairs {
        let (e, s) = (read(root.join("examples").join(example)), read(dir.join(source)));
        for key in ["controller.joint_damping", "initial.q"] {
            let got = numbers(lookup(&e, key).unwrap_or_else(|| panic!("{example}: no {key}")));
            let want = numbers(lookup(&s, key).unwrap());
            assert_eq!(got, want, "{example}: {key} differs from {source}");
        }
    }
}

/// Every `initial.q` the files hold (by `xtask::gains::starts`) is inside
/// the joint limits and puts the hand at its path's start, checked here by
/// forward kinematics against the paper's paths.
#[test]
fn start_configurations_are_at_rest_on_the_path_inside_the_limits() {
    use armctl_dynamics::{forward_kinematics, frame_position, robots, Model};
    use armctl_trajectory::{paper, CartesianTrajectory};
    let check = |name: &str, model: &Model, q: &[f64], target: nalgebra::Vector3<f64>| {
        for (i, (x, j)) in q.iter().zip(model.joints()).enumerate() {
            assert!(
                *x >= j.limits.lower && *x <= j.limits.upper,
                "{name}: joint {} at {x} outside [{}, {}]",
                i + 1,
                j.limits.lower,
                j.limits.upper
            );
        }
        let mut d = model.data();
        forward_kinematics(model, &mut d, q).unwrap();
        let p = frame_position(model, &d, model.tip()).unwrap();
        assert!(
            (p - target).norm() < 1e-5,
            "{name}: hand {p:?}, path start {target:?}"
        );
    };
    let r6 = |q: &[f64]| -> Vec<f64> { q.iter().map(|x| xtask::gains::round6(*x)).collect() };
    let s = xtask::gains::starts().unwrap();
    let lh3 = robots::li_han_3dof();
    let puma = robots::puma560();
    let curve = paper::li_han_smooth_curve(0.2).unwrap().sample(0.0).position;
    check("3-DOF curve", &lh3, &r6(&s.curve), curve);
    check(
        "3-DOF triangle",
        &lh3,
        &r6(&s.triangle),
        nalgebra::Vector3::new(0.5, 0.0, 0.0),
    );
    for (i, l) in paper::li_han_lines().unwrap().iter().enumerate() {
        check(&format!("line {}", i + 1), &lh3, &r6(&s.lines[i]), l.start());
    }
    let c17 = paper::li_han_curve17_puma(None).unwrap().sample(0.0).position;
    check("PUMA curve (17)", &puma, &r6(&s.puma), c17);
    // the elbow-up branch on every line: the upper arm above the horizontal
    assert!(s.lines.iter().all(|q| q[1] > 0.5), "{:?}", s.lines);
}
