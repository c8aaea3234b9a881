//! Fuzz targets for armctl's parsers. Each target takes arbitrary bytes,
//! feeds them to a parser and checks the contract that parser promises:
//! never a panic, and whatever is accepted behaves (finite numbers or a typed
//! error downstream, output that reads back). A violated contract panics,
//! which the fuzzer records as a crash.
//!
//! The same functions run in three places:
//! - under AFL++ (`cargo xtask fuzz`, binaries in `src/bin/`, built with the
//!   `afl` feature by `cargo afl build`);
//! - in the ordinary test run (`tests/replay.rs`), over the committed corpus
//!   (`corpus/TARGET/`) and every crash ever found (`regressions/TARGET/`), so
//!   a fixed bug stays fixed without the fuzzer installed;
//! - by hand: [`run`] with a target name.

use std::sync::OnceLock;

use armctl_cli::states::{evaluate, header_line, parse_state};
use armctl_control::Controller;
use armctl_dynamics::{
    aba, coriolis_times_qd, crba, frame_jacobian, gravity, kinetic_energy, potential_energy, rnea, robots,
    Model, ReferenceFrame,
};

/// The targets, by the name `cargo xtask fuzz --target` and the corpus
/// folders use.
pub const TARGETS: &[&str] = &["urdf", "states", "scenario"];

/// Runs target `name` on `data`; `false` if there is no such target.
pub fn run(name: &str, data: &[u8]) -> bool {
    match name {
        "urdf" => urdf(data),
        "states" => states(data),
        "scenario" => scenario(data),
        _ => return false,
    }
    true
}

/// The URDF loader ([`Model::from_urdf_str`]). Contract: it returns a model
/// or a typed error, never panics; on an accepted model, every frame can be
/// made the tip, and the kernels (FK, Jacobian, RNEA, gravity, C q̇, CRBA,
/// ABA, energies) at two states return finite numbers or a typed error.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(model) = Model::from_urdf_str(text) else {
        return;
    };
    assert_eq!(model.nv(), model.joints().len(), "nv = number of joints");
    for frame in model.frames() {
        let name = frame.name.clone();
        let with = model.clone().with_tip(&name);
        assert!(
            with.is_ok(),
            "frame `{name}` listed but not usable as tip: {with:?}"
        );
    }
    let n = model.nv();
    let mut d = model.data();
    let zero = vec![0.0; n];
    let q: Vec<f64> = (0..n).map(|i| 0.7 * i as f64 - 1.1).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.3 * i as f64).collect();
    let finite = |what: &str, xs: &mut dyn Iterator<Item = f64>| {
        let bad: Vec<f64> = xs.filter(|x| !x.is_finite()).collect();
        assert!(
            bad.is_empty(),
            "{what}: non-finite result {bad:?} from an accepted model"
        );
    };
    for (q, qd) in [(&zero, &zero), (&q, &qd)] {
        if let Ok(j) = frame_jacobian(&model, &mut d, q, model.tip(), ReferenceFrame::WorldAligned) {
            finite("jacobian", &mut j.iter().copied());
        }
        if let Ok(t) = rnea(&model, &mut d, q, qd, qd) {
            finite("rnea", &mut t.iter().copied());
        }
        if let Ok(g) = gravity(&model, &mut d, q) {
            finite("gravity", &mut g.iter().copied());
        }
        if let Ok(c) = coriolis_times_qd(&model, &mut d, q, qd) {
            finite("coriolis_times_qd", &mut c.iter().copied());
        }
        if let Ok(m) = crba(&model, &mut d, q) {
            finite("crba", &mut m.iter().copied());
        }
        if let Ok(a) = aba(&model, &mut d, q, qd, qd) {
            finite("aba", &mut a.iter().copied());
        }
        if let Ok(e) = kinetic_energy(&model, &mut d, q, qd) {
            finite("kinetic_energy", &mut std::iter::once(e));
        }
        if let Ok(e) = potential_energy(&model, &mut d, q) {
            finite("potential_energy", &mut std::iter::once(e));
        }
    }
}

/// The models the `states` target reads lines for: a 2-joint and a 6-joint
/// arm, so both short and long vectors are meaningful.
fn state_models() -> &'static [Model] {
    static MODELS: OnceLock<Vec<Model>> = OnceLock::new();
    MODELS.get_or_init(|| {
        ["planar_2r", "puma560"]
            .iter()
            .map(|name| robots::by_name_or_path(name).expect("built-in robot"))
            .collect()
    })
}

/// The `armctl dynamics` JSON Lines reader ([`parse_state`], [`evaluate`]).
/// Contract, per line and model: no panic; an accepted state has vectors of
/// the model's length with finite entries; its output line is a JSON object
/// with the eleven documented keys whose `q` reads back bit for bit; a
/// refused line has a non-empty message.
pub fn states(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for model in state_models() {
        let header: serde_json::Value = serde_json::from_str(&header_line(model)).expect("header is JSON");
        assert_eq!(header["joint_names"].as_array().map(Vec::len), Some(model.nv()));
        let mut d = model.data();
        let mut line = String::new();
        for input in text.lines() {
            let state = match parse_state(input, model) {
                Ok(Some(s)) => s,
                Ok(None) => continue,
                Err(e) => {
                    assert!(!e.to_string().is_empty());
                    continue;
                }
            };
            for v in [&state.q, &state.qd, &state.qdd, &state.tau] {
                assert_eq!(v.len(), model.nv());
                assert!(
                    v.iter().all(|x| x.is_finite()),
                    "accepted a non-finite entry: {v:?}"
                );
            }
            line.clear();
            match evaluate(model, &mut d, model.tip(), &state, &mut line) {
                Ok(()) => check_output_line(&line, &state.q),
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
    }
}

const OUTPUT_KEYS: [&str; 11] = [
    "q",
    "qd",
    "qdd",
    "tau",
    "tip_pose",
    "jacobian",
    "mass_matrix",
    "inverse_dynamics",
    "gravity",
    "coriolis_times_qd",
    "forward_dynamics",
];

fn check_output_line(line: &str, q: &[f64]) {
    assert!(
        line.ends_with('\n') && !line[..line.len() - 1].contains('\n'),
        "one line"
    );
    let v: serde_json::Value = match serde_json::from_str(line) {
        Ok(v) => v,
        Err(e) => panic!("output is not JSON ({e}): {line}"),
    };
    let obj = v.as_object().expect("output is an object");
    for key in OUTPUT_KEYS {
        let arr = obj
            .get(key)
            .and_then(|a| a.as_array())
            .unwrap_or_else(|| panic!("missing `{key}`"));
        assert!(
            arr.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)),
            "`{key}` not finite numbers"
        );
    }
    let echoed: Vec<f64> = obj["q"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|x| x.as_f64())
        .collect();
    let same = echoed.len() == q.len() && echoed.iter().zip(q).all(|(a, b)| a.to_bits() == b.to_bits());
    assert!(same, "q does not read back bit for bit: {q:?} -> {echoed:?}");
}

/// Scenario settings past which a build would take long (a fine IK
/// conversion of a long hand path), not go wrong: the fuzzer skips them so
/// an execution stays short. (Such a build is slow, not broken; its cost
/// grows with duration / period like the run's.)
const MAX_BUILD_SAMPLES: f64 = 20_000.0;

/// The scenario parser and builder ([`armctl_scenario::load_str`],
/// [`armctl_scenario::build`]). Contract: a typed error with a non-empty
/// message, or a scenario that builds or is refused with one; never a
/// panic. A scenario that loads names its robot; one that builds has a
/// runner whose sample count and log columns agree with its settings, and
/// its warnings name no time beyond the run. Robots are the built-ins only
/// (a fuzzed file path would read the machine's files).
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let loaded = match armctl_scenario::load_str(text, "fuzz.toml", std::path::Path::new(".")) {
        Ok(l) => l,
        Err(e) => {
            assert!(
                !armctl_scenario::error_chain(&e).is_empty(),
                "an error without a message"
            );
            return;
        }
    };
    let sc = &loaded.scenario;
    if !robots::BUILT_IN.contains(&sc.robot.model.as_str()) {
        return;
    }
    let period = sc.controller.period_s;
    // NaN counts as long / too short: such settings are the builder's to refuse, at no cost
    let long = |d: Option<f64>| d.is_some_and(|d| (d / period).is_nan() || d / period > MAX_BUILD_SAMPLES);
    if period.is_nan() || period < 1e-4 || long(sc.sim.duration_s) {
        return;
    }
    match armctl_scenario::build(&loaded) {
        Err(e) => assert!(
            !armctl_scenario::error_chain(&e).is_empty(),
            "an error without a message"
        ),
        Ok(built) => {
            let runner = &built.runner;
            let duration = runner.config().duration;
            assert!(duration.is_finite() && duration >= 0.0, "duration {duration}");
            let expected = (duration / runner.controller.info().period() + 1e-9).floor() + 1.0;
            assert_eq!(runner.samples() as f64, expected, "samples of a {duration} s run");
            assert_eq!(
                runner.log_columns().len(),
                16 + 9 * built.true_model.nv() + runner.controller.parameter_names().len()
            );
            for w in &built.warnings {
                for t in w
                    .split("t = ")
                    .skip(1)
                    .filter_map(|s| s.split(' ').next()?.parse::<f64>().ok())
                {
                    assert!(
                        t <= duration + 1e-3,
                        "warning time {t} beyond the {duration} s run: {w}"
                    );
                }
            }
        }
    }
}
