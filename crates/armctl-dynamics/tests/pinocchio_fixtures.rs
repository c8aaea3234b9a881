//! Agreement with Pinocchio 4.1.0 on every output of the fixtures in
//! `tests/fixtures/` (UR5 tip `tool0`, Panda tip `panda_hand`).

mod common;

use armctl_dynamics::Model;

const TOL: f64 = 1e-9;

fn check(model: Model, fixture: &str) {
    let e = common::fixture_errors(&model, fixture, common::scaled_err);
    assert_eq!(model.tip(), e.header_tip);
    let (count, worst) = (e.count, e.worst);
    assert!(count >= 10, "fixture has {count} states");
    eprintln!("{fixture}: worst scaled errors {worst:?}");
    for (name, w) in common::FIXTURE_KEYS.iter().zip(worst) {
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
