//! Agreement with Pinocchio 4.1.0 on every output of the fixtures in
//! `tests/fixtures/` (UR5 tip `tool0`, Panda tip `panda_hand`).

mod common;

use armctl_dynamics::{
    aba, coriolis_times_qd, crba, forward_kinematics, frame_jacobian, frame_pose, gravity, rnea, Model,
    ReferenceFrame,
};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn vecf(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("missing {key}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn check(model: Model, fixture: &str) {
    let text =
        std::fs::read_to_string(format!("{}/tests/fixtures/{fixture}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut lines = text.lines();
    let header: Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    let names: Vec<&str> = header["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    let ours: Vec<&str> = model.joint_names().collect();
    assert_eq!(ours, names, "joint order");
    let tip = model.frame_id(header["tip"].as_str().unwrap()).unwrap();
    assert_eq!(model.tip(), tip);
    let n = model.nv();
    let mut d = model.data();
    let mut count = 0;
    let mut worst = [0.0f64; 7];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let s: Value = serde_json::from_str(line).unwrap();
        let (q, qd, qdd, tau) = (vecf(&s, "q"), vecf(&s, "qd"), vecf(&s, "qdd"), vecf(&s, "tau"));

        forward_kinematics(&model, &mut d, &q).unwrap();
        let pose = frame_pose(&model, &d, tip).unwrap().to_homogeneous();
        let pose_rm: Vec<f64> = (0..16).map(|k| pose[(k / 4, k % 4)]).collect();
        worst[0] = worst[0].max(common::scaled_err(&pose_rm, &vecf(&s, "tip_pose")));

        let j = frame_jacobian(&model, &mut d, &q, tip, ReferenceFrame::WorldAligned).unwrap();
        let j_rm: Vec<f64> = (0..6 * n).map(|k| j[(k / n, k % n)]).collect();
        worst[1] = worst[1].max(common::scaled_err(&j_rm, &vecf(&s, "jacobian")));

        let m = crba(&model, &mut d, &q).unwrap();
        let m_rm: Vec<f64> = (0..n * n).map(|k| m[(k / n, k % n)]).collect();
        worst[2] = worst[2].max(common::scaled_err(&m_rm, &vecf(&s, "mass_matrix")));

        let t = rnea(&model, &mut d, &q, &qd, &qdd).unwrap();
        worst[3] = worst[3].max(common::scaled_err(t.as_slice(), &vecf(&s, "inverse_dynamics")));

        let g = gravity(&model, &mut d, &q).unwrap();
        worst[4] = worst[4].max(common::scaled_err(g.as_slice(), &vecf(&s, "gravity")));

        let c = coriolis_times_qd(&model, &mut d, &q, &qd).unwrap();
        worst[5] = worst[5].max(common::scaled_err(c.as_slice(), &vecf(&s, "coriolis_times_qd")));

        let a = aba(&model, &mut d, &q, &qd, &tau).unwrap();
        worst[6] = worst[6].max(common::scaled_err(a.as_slice(), &vecf(&s, "forward_dynamics")));
        count += 1;
    }
    assert!(count >= 10, "fixture has {count} states");
    let names = [
        "tip_pose",
        "jacobian",
        "mass_matrix",
        "inverse_dynamics",
        "gravity",
        "coriolis_times_qd",
        "forward_dynamics",
    ];
    eprintln!("{fixture}: worst scaled errors {worst:?}");
    for (name, w) in names.iter().zip(worst) {
        assert!(w <= TOL, "{fixture}: {name} scaled error {w:e} > {TOL:e}");
    }
}

#[test]
fn ur5_matches_pinocchio() {
    check(common::ur5(), "ur5.jsonl");
}

#[test]
fn panda_matches_pinocchio() {
    check(common::panda(), "panda.jsonl");
}
