//! Fuzzing the URDF loader with proptest-generated mutations of the valid
//! UR5 and Panda files (deleted/duplicated/altered attributes and lines,
//! garbage numbers, truncation). The loader must never panic; when it
//! accepts a mutant, the kernels must return finite numbers or a typed error.
//! Crash cases found are kept as named regression tests at the bottom.

use armctl_dynamics::{aba, crba, frame_jacobian, rnea, Model, ReferenceFrame};
use proptest::prelude::*;

const UR5: &str = include_str!("../urdf/ur5.urdf");
const PANDA: &str = include_str!("../urdf/panda.urdf");

const GARBAGE: &[&str] = &[
    "",
    "nan",
    "NaN",
    "-1",
    "-0.5",
    "0",
    "1e308",
    "-1e308",
    "inf",
    "-inf",
    "abc",
    "0 0",
    "1 2 3 4",
    "0 0 0",
    "nan nan nan",
    "1e-320",
    "--1",
    "0x10",
    "1,2,3",
    "\"",
    "&amp;",
    "<",
    "🙂",
    "revolute",
    "floating",
    "planar",
    "continuous",
    "prismatic",
    "fixed",
    "world",
    "base_link",
    "panda_link0",
    "tool0",
];

/// Byte ranges of every attribute value `="..."` in the text.
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let b = text.as_bytes();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b'=' && b[i + 1] == b'"' {
            if let Some(len) = text[i + 2..].find('"') {
                out.push((i + 2, i + 2 + len));
                i += 2 + len;
            }
        }
        i += 1;
    }
    out
}

#[derive(Debug, Clone)]
enum Mutation {
    ReplaceValue { which: usize, garbage: usize },
    DeleteAttribute { which: usize },
    DeleteLine { line: usize },
    DuplicateLine { line: usize },
    SwapLines { a: usize, b: usize },
    Truncate { at_permille: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0..GARBAGE.len()).prop_map(|(which, garbage)| Mutation::ReplaceValue { which, garbage }),
        2 => any::<usize>().prop_map(|which| Mutation::DeleteAttribute { which }),
        2 => any::<usize>().prop_map(|line| Mutation::DeleteLine { line }),
        2 => any::<usize>().prop_map(|line| Mutation::DuplicateLine { line }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines { a, b }),
        1 => (0..1000usize).prop_map(|at_permille| Mutation::Truncate { at_permille }),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let values = attribute_values(text);
    let lines: Vec<&str> = text.lines().collect();
    match *m {
        Mutation::ReplaceValue { which, garbage } => {
            let (s, e) = values[which % values.len()];
            format!("{}{}{}", &text[..s], GARBAGE[garbage], &text[e..])
        }
        Mutation::DeleteAttribute { which } => {
            let (s, e) = values[which % values.len()];
            // back up over `name=`
            let start = text[..s - 2].rfind(' ').unwrap_or(s - 2);
            format!("{}{}", &text[..start], &text[e + 1..])
        }
        Mutation::DeleteLine { line } => {
            let k = line % lines.len();
            lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        Mutation::DuplicateLine { line } => {
            let k = line % lines.len();
            let mut v = lines.clone();
            v.insert(k, lines[k]);
            v.join("\n")
        }
        Mutation::SwapLines { a, b } => {
            let mut v = lines.clone();
            let (a, b) = (a % v.len(), b % v.len());
            v.swap(a, b);
            v.join("\n")
        }
        Mutation::Truncate { at_permille } => {
            let mut at = text.len() * at_permille / 1000;
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            text[..at].to_string()
        }
    }
}

/// Loads and, on success, runs the kernels: finite results or typed errors.
fn exercise(text: &str) {
    let Ok(m) = Model::from_urdf_str(text) else {
        return;
    };
    let n = m.nv();
    let mut d = m.data();
    let q: Vec<f64> = (0..n).map(|i| 0.2 * i as f64 - 0.3).collect();
    let qd = vec![0.5; n];
    if let Ok(t) = rnea(&m, &mut d, &q, &qd, &qd) {
        assert!(t.iter().all(|x| x.is_finite()), "rnea not finite");
    }
    if let Ok(mm) = crba(&m, &mut d, &q) {
        assert!(mm.iter().all(|x| x.is_finite()), "crba not finite");
    }
    if let Ok(a) = aba(&m, &mut d, &q, &qd, &qd) {
        assert!(a.iter().all(|x| x.is_finite()), "aba not finite");
    }
    let tip = m.tip();
    let j = frame_jacobian(&m, &mut d, &q, tip, ReferenceFrame::WorldAligned).unwrap();
    assert!(j.iter().all(|x| x.is_finite()));
}

proptest! {
    // Fixed seed (determinism); set ARMCTL_FUZZ_SEED to explore other mutants.
    #![proptest_config(ProptestConfig {
        cases: 300,
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("ARMCTL_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x0A11_C7E5),
        ),
        ..ProptestConfig::default()
    })]

    #[test]
    fn ur5_mutants_never_panic(ms in prop::collection::vec(mutation(), 1..4)) {
        let mut text = UR5.to_string();
        for m in &ms {
            text = apply(&text, m);
        }
        exercise(&text);
    }

    #[test]
    fn panda_mutants_never_panic(ms in prop::collection::vec(mutation(), 1..4)) {
        let mut text = PANDA.to_string();
        for m in &ms {
            text = apply(&text, m);
        }
        exercise(&text);
    }
}

/// Found by the fuzzer: a finite but huge number (`1e308`) in an attribute
/// loaded and made RNEA overflow to inf. Now a typed loader error.
#[test]
fn regression_huge_finite_values_are_rejected() {
    for (from, to) in [
        ("<mass value=\"3.7\"/>", "<mass value=\"1e308\"/>"),
        ("xyz=\"0.0 0.13585 0.0\"", "xyz=\"0.0 1e308 0.0\""),
        ("xyz=\"0.0 0.0 0.28\"", "xyz=\"0.0 0.0 1e308\""),
        ("ixx=\"0.010267495893\"", "ixx=\"1e308\""),
    ] {
        assert!(UR5.contains(from), "{from}");
        let text = UR5.replacen(from, to, 1);
        let e = Model::from_urdf_str(&text).expect_err(to);
        assert!(e.to_string().contains("implausib"), "{e}");
        assert!(e.location().is_some_and(|l| l.line.is_some()), "{e:?}");
    }
}

/// Finite but absurd states overflow; the kernels say so instead of
/// returning inf.
#[test]
fn regression_overflowing_state_is_a_typed_error() {
    let m = Model::from_urdf_str(UR5).unwrap();
    let mut d = m.data();
    let q = [0.0; 6];
    let qd = [1e200; 6];
    assert!(matches!(
        rnea(&m, &mut d, &q, &qd, &q),
        Err(armctl_dynamics::DynamicsError::NonFiniteResult { kernel: "rnea" })
    ));
    assert!(aba(&m, &mut d, &q, &qd, &q).is_err());
}

#[test]
fn originals_load() {
    assert_eq!(Model::from_urdf_str(UR5).unwrap().nv(), 6);
    assert_eq!(Model::from_urdf_str(PANDA).unwrap().nv(), 9);
}
