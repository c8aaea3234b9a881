//! Armature (reflected rotor inertia, `Model::with_armature`): agreement with
//! Pinocchio 4.1's `model.armature` on the UR5 and Panda
//! (`tests/fixtures/*_armature.jsonl`, made offline by
//! `make_armature_pinocchio.py`), the CRBA/RNEA/ABA/energy identities with
//! armature on every test robot, and the typed errors of `with_armature` and
//! `scale_masses`.

mod common;

use armctl_dynamics::{
    aba, coriolis_times_qd, crba, gravity, kinetic_energy, rnea, InertiaError, Model, ModelError,
};
use nalgebra::{DMatrix, DVector};

const TOL: f64 = 1e-9;

fn armature_fixture(model: &Model, fixture: &str) -> usize {
    let text =
        std::fs::read_to_string(format!("{}/tests/fixtures/{fixture}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut lines = text.lines();
    let header: serde_json::Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    let names: Vec<&str> = header["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert_eq!(model.joint_names().collect::<Vec<_>>(), names, "joint order");
    let armature = common::fixture_vec(&header, "armature");
    let model = model.with_armature(&armature).unwrap();
    assert_eq!(model.armature(), armature.as_slice());
    let n = model.nv();
    let mut d = model.data();
    let mut worst = [0.0f64; 6];
    let mut count = 0;
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let s: serde_json::Value = serde_json::from_str(line).unwrap();
        let v = |key: &str| common::fixture_vec(&s, key);
        let (q, qd, qdd, tau) = (v("q"), v("qd"), v("qdd"), v("tau"));
        let m = crba(&model, &mut d, &q).unwrap();
        let m_row_major: Vec<f64> = (0..n * n).map(|k| m[(k / n, k % n)]).collect();
        let errs = [
            common::scaled_err(&m_row_major, &v("mass_matrix")),
            common::scaled_err(
                rnea(&model, &mut d, &q, &qd, &qdd).unwrap().as_slice(),
                &v("inverse_dynamics"),
            ),
            common::scaled_err(
                aba(&model, &mut d, &q, &qd, &tau).unwrap().as_slice(),
                &v("forward_dynamics"),
            ),
            common::scaled_err(gravity(&model, &mut d, &q).unwrap().as_slice(), &v("gravity")),
            common::scaled_err(
                coriolis_times_qd(&model, &mut d, &q, &qd).unwrap().as_slice(),
                &v("coriolis_times_qd"),
            ),
            common::scaled_err(
                &[kinetic_energy(&model, &mut d, &q, &qd).unwrap()],
                &[s["kinetic_energy"].as_f64().unwrap()],
            ),
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
        count += 1;
    }
    eprintln!("{fixture}: worst scaled errors (M, rnea, aba, g, Cq̇, T) {worst:?}");
    for (name, w) in [
        "mass_matrix",
        "rnea",
        "aba",
        "gravity",
        "coriolis",
        "kinetic_energy",
    ]
    .iter()
    .zip(worst)
    {
        assert!(w <= TOL, "{fixture}: {name} scaled error {w:e} > {TOL:e}");
    }
    count
}

#[test]
fn ur5_with_armature_matches_pinocchio() {
    assert!(armature_fixture(&common::ur5(), "ur5_armature.jsonl") >= 10);
}

#[test]
fn panda_with_armature_matches_pinocchio() {
    assert!(armature_fixture(&common::panda(), "panda_armature.jsonl") >= 10);
}

fn state(n: usize, seed: u64) -> [Vec<f64>; 3] {
    let mut x = seed;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    [
        (0..n).map(|_| 3.0 * next()).collect(),
        (0..n).map(|_| 2.0 * next()).collect(),
        (0..n).map(|_| 3.0 * next()).collect(),
    ]
}

/// M = CRBA includes the armature on its diagonal, RNEA is M q̈ + C q̇ + g
/// with that M, ABA inverts RNEA, T = ½ q̇ᵀ M q̇, and g, C q̇ are unchanged.
#[test]
fn identities_hold_with_armature_on_every_robot() {
    for rigid in common::robots() {
        let n = rigid.nv();
        let armature: Vec<f64> = (0..n).map(|i| 0.05 + 0.1 * i as f64).collect();
        let model = rigid.with_armature(&armature).unwrap();
        let (mut d, mut d0) = (model.data(), rigid.data());
        for seed in 1..6u64 {
            let [q, qd, qdd] = state(n, seed * 7919);
            let m = crba(&model, &mut d, &q).unwrap().clone();
            let m0 = crba(&rigid, &mut d0, &q).unwrap().clone();
            let diff = &m - &m0;
            let expected = DMatrix::from_diagonal(&DVector::from_vec(armature.clone()));
            assert!((diff - expected).amax() < 1e-12, "{}: M − M_rigid", model.name());

            let tau = rnea(&model, &mut d, &q, &qd, &qdd).unwrap().clone();
            let bias = rnea(&model, &mut d, &q, &qd, &vec![0.0; n]).unwrap().clone();
            let mq = &m * DVector::from_column_slice(&qdd);
            let scale = tau.amax().max(1.0);
            assert!(
                (&tau - &bias - mq).amax() < 1e-10 * scale,
                "{}: RNEA = Mq̈ + b",
                model.name()
            );

            let qdd_back = aba(&model, &mut d, &q, &qd, tau.as_slice()).unwrap();
            let err = (qdd_back - DVector::from_column_slice(&qdd)).amax();
            assert!(err < 1e-9, "{}: ABA∘RNEA error {err:e}", model.name());

            let t = kinetic_energy(&model, &mut d, &q, &qd).unwrap();
            let v = DVector::from_column_slice(&qd);
            let t_m = 0.5 * v.dot(&(&m * &v));
            assert!(
                (t - t_m).abs() < 1e-12 * t_m.abs().max(1.0),
                "{}: T",
                model.name()
            );

            let g = gravity(&model, &mut d, &q).unwrap().clone();
            let g0 = gravity(&rigid, &mut d0, &q).unwrap();
            assert_eq!(&g, g0, "{}: g does not depend on the armature", model.name());
            let c = coriolis_times_qd(&model, &mut d, &q, &qd).unwrap().clone();
            let c0 = coriolis_times_qd(&rigid, &mut d0, &q, &qd).unwrap();
            assert_eq!(&c, c0, "{}: C q̇ does not depend on the armature", model.name());
        }
    }
}

#[test]
fn default_armature_is_zero_and_bad_armature_is_a_typed_error_naming_the_joint() {
    let model = common::ur5();
    assert_eq!(model.armature(), &[0.0; 6]);
    match model.with_armature(&[0.1; 5]).unwrap_err() {
        ModelError::ParameterLength {
            parameter,
            expected,
            got,
        } => assert_eq!((parameter, expected, got), ("armature", 6, 5)),
        other => panic!("{other:?}"),
    }
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let mut a = [0.1; 6];
        a[2] = bad;
        let err = model.with_armature(&a).unwrap_err();
        match &err {
            ModelError::InvalidParameter { joint, .. } => {
                assert_eq!(joint.as_deref(), Some("elbow_joint"));
            }
            other => panic!("{other:?}"),
        }
        assert!(err.to_string().contains("elbow_joint"), "{err}");
    }
    // Zero is allowed (no rotor) and leaves the model as it was.
    assert_eq!(model.with_armature(&[0.0; 6]).unwrap(), model);
}

#[test]
fn scale_masses_scales_the_dynamics_and_rejects_bad_factors() {
    for model in common::robots() {
        let n = model.nv();
        let heavy = model.scale_masses(2.5).unwrap();
        assert_eq!(heavy.tip(), model.tip());
        assert_eq!(heavy.frames(), model.frames());
        assert!((heavy.total_mass() - 2.5 * model.total_mass()).abs() < 1e-12 * model.total_mass());
        let (mut d, mut dh) = (model.data(), heavy.data());
        let [q, qd, qdd] = state(n, 42);
        // Every dynamic quantity is linear in the mass distribution.
        let tau = rnea(&model, &mut d, &q, &qd, &qdd).unwrap().clone();
        let tau_h = rnea(&heavy, &mut dh, &q, &qd, &qdd).unwrap();
        assert!(
            (tau_h - 2.5 * &tau).amax() < 1e-12 * tau.amax().max(1.0),
            "{}",
            model.name()
        );
        let m = crba(&model, &mut d, &q).unwrap().clone();
        let m_h = crba(&heavy, &mut dh, &q).unwrap();
        assert!(
            (m_h - 2.5 * &m).amax() < 1e-12 * m.amax().max(1.0),
            "{}",
            model.name()
        );
    }
    // The armature is a drive property: scaling the links keeps it.
    let with = common::ur5().with_armature(&[0.3; 6]).unwrap();
    assert_eq!(with.scale_masses(2.0).unwrap().armature(), &[0.3; 6]);

    let model = common::ur5();
    assert_eq!(model.scale_masses(1.0).unwrap(), model);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        match model.scale_masses(bad).unwrap_err() {
            ModelError::InvalidParameter { joint: None, .. } => {}
            other => panic!("{bad}: {other:?}"),
        }
    }
    // A factor that makes a link implausibly heavy names the link, with the
    // inertia problem as the error's source.
    let err = model.scale_masses(1e7).unwrap_err();
    match &err {
        ModelError::InvalidInertia { at, source } => {
            assert_eq!(at.element, "link");
            assert!(
                matches!(source.as_ref(), InertiaError::ImplausibleMass { .. }),
                "{source:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    let source = std::error::Error::source(&err).expect("a source");
    assert!(source.to_string().contains("implausible"), "{source}");
}

/// Every built-in robot scales, including the planar 2R, whose point-mass
/// links carry a rotational inertia about the COM that is only rounding
/// noise (≈ 1e-16 after the canonical frames' round trip): the inertia
/// check judges it against the body's scale (m |c|² included), not against
/// the noise itself.
#[test]
fn scale_masses_accepts_every_built_in_robot() {
    for name in armctl_dynamics::robots::BUILT_IN {
        let model = armctl_dynamics::robots::by_name(name).unwrap();
        for factor in [0.5, 1.5, 2.5] {
            let scaled = model
                .scale_masses(factor)
                .unwrap_or_else(|e| panic!("{name} × {factor}: {e}"));
            let (mut d, mut ds) = (model.data(), scaled.data());
            let [q, _, _] = state(model.nv(), 7);
            let m = crba(&model, &mut d, &q).unwrap().clone();
            let m_s = crba(&scaled, &mut ds, &q).unwrap();
            assert!(
                (m_s - factor * &m).amax() < 1e-12 * m.amax().max(1.0),
                "{name} × {factor}"
            );
        }
    }
}
