//! Every reproduce scenario file parses with the simulator's scenario loader,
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
        if let Err(e) = armctl_scenario::load(&f) {
            panic!("{}: {e}", f.display());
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
