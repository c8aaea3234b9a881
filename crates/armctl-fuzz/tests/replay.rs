//! Replays every committed fuzz input through its target, without the
//! fuzzer: the corpus (`corpus/TARGET/`, the inputs AFL++ found to reach new
//! code, minimised) and every crash ever found (`regressions/TARGET/`, kept
//! after the fix). A regression panics here exactly as it did under AFL++.

use std::path::{Path, PathBuf};

fn inputs(kind: &str, target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(kind).join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.file_name().is_none_or(|n| n != "README.md"))
        .collect();
    files.sort();
    files
}

fn replay(kind: &str, target: &str) -> usize {
    let files = inputs(kind, target);
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let name = f.display().to_string();
        let outcome = std::panic::catch_unwind(|| armctl_fuzz::run(target, &data));
        match outcome {
            Ok(known) => assert!(known, "unknown target {target}"),
            Err(_) => panic!("{name}: the {target} target fails on this input"),
        }
    }
    files.len()
}

#[test]
fn urdf_corpus_and_regressions() {
    assert!(replay("corpus", "urdf") >= 5, "the URDF corpus is committed");
    replay("regressions", "urdf");
}

#[test]
fn states_corpus_and_regressions() {
    assert!(replay("corpus", "states") >= 5, "the states corpus is committed");
    replay("regressions", "states");
}

#[test]
fn every_target_has_a_corpus_and_a_dictionary() {
    for t in armctl_fuzz::TARGETS {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        assert!(!inputs("corpus", t).is_empty(), "{t}: corpus");
        assert!(
            root.join("dict").join(format!("{t}.dict")).is_file(),
            "{t}: dictionary"
        );
        assert!(
            root.join("regressions").join(t).is_dir(),
            "{t}: regressions folder"
        );
    }
    assert!(!armctl_fuzz::run("no-such-target", b""));
}

/// The targets are not vacuous: a contract violation panics. A URDF that
/// loads must give finite kernels; the states target must accept the
/// fixture lines (so the bit-exact echo check runs).
#[test]
fn targets_exercise_their_parsers() {
    let ur5 = include_bytes!("../../armctl-dynamics/urdf/ur5.urdf");
    armctl_fuzz::urdf(ur5);
    let m = armctl_dynamics::Model::from_urdf_str(std::str::from_utf8(ur5).unwrap()).unwrap();
    assert_eq!(m.nv(), 6);
    let line = b"{\"q\": [0.1, -0.2], \"qd\": [1e-300, 3]}\n{\"q\": [0, 0, 0, 0, 0, 0]}\n";
    armctl_fuzz::states(line);
    let model = armctl_dynamics::robots::by_name_or_path("planar_2r").unwrap();
    let s = armctl_cli::states::parse_state("{\"q\": [0.1, -0.2]}", &model).unwrap();
    assert!(s.is_some());
}
