//! `Model::to_urdf` round trips through the loader on every robot (same
//! joints, frames, parameters and dynamics, no loader warnings), and
//! Pinocchio 4.1 loads the written files to the same dynamics (fixtures
//! made offline from files written by this code).

mod common;

use armctl_dynamics::{coriolis_times_qd, crba, rnea, robots, Model, URDF_UNLIMITED};

fn all_robots() -> Vec<Model> {
    let mut v = common::robots();
    for name in robots::BUILT_IN {
        v.push(robots::by_name(name).unwrap());
    }
    v
}

fn states(n: usize, count: usize) -> Vec<[Vec<f64>; 3]> {
    (0..count)
        .map(|k| {
            let f = |s: f64| {
                (0..n)
                    .map(|j| (s * (j + 1) as f64 + k as f64).sin())
                    .collect::<Vec<_>>()
            };
            [f(0.7), f(1.3), f(2.1)]
        })
        .collect()
}

#[test]
fn written_urdf_loads_back_to_the_same_model() {
    for model in all_robots() {
        let text = model.to_urdf();
        let back = Model::from_urdf_str(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", model.name()));
        assert!(
            back.warnings().is_empty(),
            "{}: {:?}",
            model.name(),
            back.warnings()
        );
        assert_eq!(back.name(), model.name());
        assert_eq!(
            back.joint_names().collect::<Vec<_>>(),
            model.joint_names().collect::<Vec<_>>()
        );
        assert_eq!(back.body_names(), model.body_names());
        for f in model.frames() {
            back.frame_id(&f.name)
                .unwrap_or_else(|_| panic!("{}: frame {}", model.name(), f.name));
        }
        for (a, b) in model.joints().iter().zip(back.joints()) {
            assert_eq!(a.parent, b.parent, "{}", a.name);
            assert_eq!(a.joint_type.is_prismatic(), b.joint_type.is_prismatic());
            assert!((a.joint_type.axis().into_inner() - b.joint_type.axis().into_inner()).amax() < 1e-15);
            let d = a.placement.inverse() * b.placement;
            let (dp, da) = (d.translation.vector.amax(), d.rotation.angle());
            assert!(dp < 1e-15 && da < 1e-14, "{}: {dp:e} m, {da:e} rad", a.name);
            // Unchanged, or infinite written as URDF_UNLIMITED.
            let same = |x: f64, y: f64| x == y || (x.is_infinite() && y == URDF_UNLIMITED);
            assert!(same(a.limits.effort, b.limits.effort), "{}", a.name);
            assert!(same(a.limits.velocity, b.limits.velocity), "{}", a.name);
            if a.limits.lower.is_finite() {
                assert_eq!((a.limits.lower, a.limits.upper), (b.limits.lower, b.limits.upper));
            }
        }
        let (p, q) = (model.dynamic_parameters(), back.dynamic_parameters());
        assert!((&p - &q).amax() <= 1e-12 * p.amax(), "{}", model.name());
        let (mut d1, mut d2) = (model.data(), back.data());
        // URDF has no gravity: the reloaded model has the default, so
        // compare the gravity-free terms and, where gravity is the default, RNEA.
        let default_gravity = model.gravity() == nalgebra::Vector3::new(0.0, 0.0, -9.81);
        for [q, qd, qdd] in states(model.nv(), 8) {
            let c1 = coriolis_times_qd(&model, &mut d1, &q, &qd).unwrap().clone();
            let c2 = coriolis_times_qd(&back, &mut d2, &q, &qd).unwrap();
            assert!(
                (&c1 - c2).amax() <= 1e-12 * c1.amax().max(1.0),
                "{}",
                model.name()
            );
            if default_gravity {
                let t1 = rnea(&model, &mut d1, &q, &qd, &qdd).unwrap().clone();
                let t2 = rnea(&back, &mut d2, &q, &qd, &qdd).unwrap();
                assert!(
                    (&t1 - t2).amax() <= 1e-12 * t1.amax().max(1.0),
                    "{}",
                    model.name()
                );
            }
            let m1 = crba(&model, &mut d1, &q).unwrap().clone();
            let m2 = crba(&back, &mut d2, &q).unwrap();
            assert!((&m1 - m2).amax() <= 1e-12 * m1.amax(), "{}", model.name());
        }
        // A second round trip changes nothing but the frames' order.
        let again = Model::from_urdf_str(&back.to_urdf()).unwrap();
        assert_eq!(
            again.dynamic_parameters(),
            back.dynamic_parameters(),
            "{}",
            model.name()
        );
        assert_eq!(again.frames().len(), back.frames().len());
    }
}

#[test]
fn write_urdf_reports_io_errors() {
    let e = robots::puma560()
        .write_urdf("/nonexistent-dir/x.urdf")
        .unwrap_err();
    assert!(e.to_string().contains("/nonexistent-dir/x.urdf"), "{e}");
}

/// The committed `tests/fixtures/written_*.urdf` are what `to_urdf` writes
/// today, and Pinocchio's dynamics on them (`written_pinocchio.jsonl`,
/// made offline by `make_written_pinocchio.py`) equal armctl's on the
/// original models.
#[test]
fn pinocchio_loads_the_written_urdf_to_the_same_dynamics() {
    use serde_json::Value;
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures");
    let models = [
        ("puma560", robots::puma560()),
        ("identified_ur5", identified_ur5()),
    ];
    for (name, model) in &models {
        if std::env::var_os("ARMCTL_WRITE_URDF_FIXTURES").is_some() {
            model.write_urdf(format!("{dir}/written_{name}.urdf")).unwrap();
        }
        let committed = std::fs::read_to_string(format!("{dir}/written_{name}.urdf")).unwrap();
        assert_eq!(
            committed,
            model.to_urdf(),
            "written_{name}.urdf is stale: rewrite it (see the fixtures README)"
        );
    }
    let text = std::fs::read_to_string(format!("{dir}/written_pinocchio.jsonl")).unwrap();
    let mut count = 0;
    let mut worst = 0.0f64;
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: Value = serde_json::from_str(line).unwrap();
        let name = v["robot"].as_str().unwrap();
        let model = &models.iter().find(|(n, _)| *n == name).unwrap().1;
        let get = |k: &str| common::fixture_vec(&v, k);
        let mut d = model.data();
        let tau = rnea(model, &mut d, &get("q"), &get("qd"), &get("qdd"))
            .unwrap()
            .clone();
        worst = worst.max(common::scaled_err(tau.as_slice(), &get("inverse_dynamics")));
        let m = crba(model, &mut d, &get("q")).unwrap();
        let n = model.nv();
        let flat: Vec<f64> = (0..n * n).map(|k| m[(k / n, k % n)]).collect();
        worst = worst.max(common::scaled_err(&flat, &get("mass_matrix")));
        count += 1;
    }
    eprintln!("Pinocchio on written URDFs: {count} states, worst scaled error {worst:e}");
    assert!(count >= 16 && worst <= 1e-9, "{worst:e}");
}

/// The UR5 with every body's inertial parameters changed (as an
/// identification would): masses ×1.1, centres of mass shifted, products
/// of inertia added — still physically consistent.
pub fn identified_ur5() -> Model {
    let base = robots::ur5();
    let mut pi = base.dynamic_parameters();
    for k in 0..base.nv() {
        let b = 10 * k;
        let m = pi[b];
        for j in 1..4 {
            pi[b + j] = 1.1 * pi[b + j] + 0.01 * m * (j as f64 - 2.0);
        }
        pi[b] = 1.1 * m;
        pi[b + 4] += 0.02;
        pi[b + 6] += 0.02;
        pi[b + 9] += 0.02;
        pi[b + 5] += 0.001;
        pi[b + 8] -= 0.0005;
    }
    base.with_dynamic_parameters(pi.as_slice()).unwrap()
}
