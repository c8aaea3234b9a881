//! The joint-torque and Slotine–Li regressors: τ = Y π against RNEA on
//! every built-in and bundled robot, Y against finite differences of RNEA in
//! π, Y against Pinocchio's `computeJointTorqueRegressor` (fixtures made
//! offline), the Slotine–Li regressor against M q̈_r + C q̇_r + g, the
//! per-joint columns, and the parameter round trip and its errors.

mod common;

use armctl_dynamics::{
    coriolis_matrix, coriolis_transpose_regressor, coriolis_transpose_regressor_into, crba, gravity,
    kinetic_energy, momentum_regressor, momentum_regressor_into, rnea, robots, slotine_li_regressor,
    slotine_li_regressor_into, torque_regressor, torque_regressor_into, DynamicsError, JointTerms, Model,
    ModelError, PARAMETERS_PER_BODY,
};
use nalgebra::{DMatrix, DVector};

/// Every built-in robot, the bundled URDFs, a modified-DH chain and the
/// general-axis tree.
fn all_robots() -> Vec<Model> {
    let mut v = common::robots();
    for name in robots::BUILT_IN {
        v.push(robots::by_name_or_path(name).unwrap());
    }
    v
}

/// The project's seeded SplitMix64 stream, drawn as vectors.
struct Rng(armctl_rng::SplitMix64);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(armctl_rng::SplitMix64::new(seed))
    }
    fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.0.uniform_in(lo, hi)).collect()
    }
}

/// ‖a − b‖∞ / max(‖b‖∞, 1e-300).
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    d / b.iter().map(|x| x.abs()).fold(1e-300, f64::max)
}

#[test]
fn y_times_pi_is_rnea_on_every_robot() {
    let mut rng = Rng::new(13);
    for model in all_robots() {
        let n = model.nv();
        let pi = model.dynamic_parameters();
        assert_eq!(pi.len(), PARAMETERS_PER_BODY * n);
        let mut d = model.data();
        let mut worst = 0.0f64;
        for _ in 0..64 {
            let (q, qd, qdd) = (
                rng.vec(n, -3.0, 3.0),
                rng.vec(n, -2.0, 2.0),
                rng.vec(n, -4.0, 4.0),
            );
            let y = torque_regressor(&model, &mut d, &q, &qd, &qdd).unwrap().clone();
            let tau = rnea(&model, &mut d, &q, &qd, &qdd).unwrap();
            worst = worst.max(rel((&y * &pi).as_slice(), tau.as_slice()));
        }
        eprintln!("{}: worst ‖Yπ − τ‖/‖τ‖ = {worst:e}", model.name());
        assert!(worst <= 1e-12, "{}: {worst:e}", model.name());
    }
}

/// RNEA is linear in π: central differences are exact up to rounding.
#[test]
fn y_is_the_derivative_of_rnea_in_pi() {
    let mut rng = Rng::new(7);
    for model in all_robots() {
        let n = model.nv();
        // Move π well inside the physically consistent set (heavier bodies,
        // fatter inertias) so every one-parameter step stays a rigid body;
        // Y does not depend on π.
        let base = {
            let mut pi = model.dynamic_parameters();
            for k in 0..n {
                let b = PARAMETERS_PER_BODY * k;
                let m = pi[b];
                let c = [
                    pi[b + 1] / m.max(1e-12),
                    pi[b + 2] / m.max(1e-12),
                    pi[b + 3] / m.max(1e-12),
                ];
                let c = if m > 0.0 { c } else { [0.0; 3] };
                // add 1 kg at the centre of mass and 0.5 kg m² about it
                pi[b] += 1.0;
                for (j, cj) in c.iter().enumerate() {
                    pi[b + 1 + j] += cj;
                }
                let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
                let (xx, xy, yy, xz, yz, zz) = (
                    0.5 + cc - c[0] * c[0],
                    -c[0] * c[1],
                    0.5 + cc - c[1] * c[1],
                    -c[0] * c[2],
                    -c[1] * c[2],
                    0.5 + cc - c[2] * c[2],
                );
                for (j, x) in [xx, xy, yy, xz, yz, zz].into_iter().enumerate() {
                    pi[b + 4 + j] += x;
                }
            }
            pi
        };
        model.with_dynamic_parameters(base.as_slice()).unwrap();
        let (q, qd, qdd) = (
            rng.vec(n, -3.0, 3.0),
            rng.vec(n, -2.0, 2.0),
            rng.vec(n, -4.0, 4.0),
        );
        let mut d = model.data();
        let y = torque_regressor(&model, &mut d, &q, &qd, &qdd).unwrap().clone();
        let h = 1e-3;
        let mut worst = 0.0f64;
        for c in 0..base.len() {
            let tau_at = |delta: f64| {
                let mut p = base.clone();
                p[c] += delta;
                let m = model.with_dynamic_parameters(p.as_slice()).unwrap();
                let mut d = m.data();
                rnea(&m, &mut d, &q, &qd, &qdd).unwrap().clone()
            };
            let fd = (tau_at(h) - tau_at(-h)) / (2.0 * h);
            let col = y.column(c);
            let scale = y.amax().max(1.0);
            worst = worst.max((fd - col).amax() / scale);
        }
        eprintln!("{}: worst |Y − ∂τ/∂π| / max|Y| = {worst:e}", model.name());
        assert!(worst <= 1e-8, "{}: {worst:e}", model.name());
    }
}

fn check_pinocchio(model: Model, fixture: &str) {
    use serde_json::Value;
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
    assert_eq!(model.joint_names().collect::<Vec<_>>(), names, "joint order");
    let pi_ref = common::fixture_vec(&header, "dynamic_parameters");
    let pi = model.dynamic_parameters();
    let pi_err = common::scaled_err(pi.as_slice(), &pi_ref);
    assert!(
        pi_err <= 1e-12,
        "{fixture}: dynamic parameters differ by {pi_err:e}"
    );
    let n = model.nv();
    let mut d = model.data();
    let (mut worst, mut count) = (0.0f64, 0);
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let s: Value = serde_json::from_str(line).unwrap();
        let v = |key: &str| common::fixture_vec(&s, key);
        let y = torque_regressor(&model, &mut d, &v("q"), &v("qd"), &v("qdd")).unwrap();
        let ours: Vec<f64> = (0..n * PARAMETERS_PER_BODY * n)
            .map(|k| y[(k / (PARAMETERS_PER_BODY * n), k % (PARAMETERS_PER_BODY * n))])
            .collect();
        worst = worst.max(common::scaled_err(&ours, &v("torque_regressor")));
        count += 1;
    }
    eprintln!("{fixture}: {count} states, worst scaled error {worst:e}");
    assert!(count >= 10);
    assert!(worst <= 1e-9, "{fixture}: {worst:e}");
}

#[test]
fn ur5_regressor_matches_pinocchio() {
    check_pinocchio(common::ur5(), "regressor_ur5.jsonl");
}

#[test]
fn panda_regressor_matches_pinocchio() {
    check_pinocchio(common::panda(), "regressor_panda.jsonl");
}

#[test]
fn slotine_li_regressor_is_m_qddr_plus_c_qdr_plus_g() {
    let mut rng = Rng::new(11);
    for model in all_robots() {
        let n = model.nv();
        let pi = model.dynamic_parameters();
        let mut d = model.data();
        let mut worst = 0.0f64;
        for _ in 0..16 {
            let q = rng.vec(n, -3.0, 3.0);
            let qd = rng.vec(n, -2.0, 2.0);
            let qdr = rng.vec(n, -2.0, 2.0);
            let qddr = rng.vec(n, -4.0, 4.0);
            let y = slotine_li_regressor(&model, &mut d, &q, &qd, &qdr, &qddr)
                .unwrap()
                .clone();
            let m = crba(&model, &mut d, &q).unwrap().clone();
            let c = coriolis_matrix(&model, &mut d, &q, &qd).unwrap().clone();
            let g = gravity(&model, &mut d, &q).unwrap().clone();
            let want = m * DVector::from_column_slice(&qddr) + c * DVector::from_column_slice(&qdr) + g;
            worst = worst.max(rel((&y * &pi).as_slice(), want.as_slice()));
            // at q̇_r = q̇, q̈_r = q̈ it is the torque regressor
            let ys = slotine_li_regressor(&model, &mut d, &q, &qd, &qd, &qddr)
                .unwrap()
                .clone();
            let yt = torque_regressor(&model, &mut d, &q, &qd, &qddr).unwrap();
            assert!((ys - yt).amax() <= 1e-12 * yt.amax().max(1.0), "{}", model.name());
        }
        eprintln!(
            "{}: worst ‖Y_SL π − (M q̈r + C q̇r + g)‖/‖·‖ = {worst:e}",
            model.name()
        );
        assert!(worst <= 1e-11, "{}: {worst:e}", model.name());
    }
}

#[test]
fn joint_terms_are_diagonal_blocks_after_the_body_columns() {
    let model = common::ur5();
    let n = model.nv();
    let nb = PARAMETERS_PER_BODY * n;
    let mut d = model.data();
    let q = [0.1, -0.5, 0.8, 0.0, 0.3, -1.0];
    let qd = [0.3, 0.0, -0.4, 1.0, -2.0, 0.5];
    let qdd = [1.0, -2.0, 0.5, 0.0, 3.0, -1.0];
    let terms = JointTerms::ALL;
    assert_eq!(terms.columns(&model), nb + 3 * n);
    let names = terms.parameter_names(&model);
    assert_eq!(names.len(), nb + 3 * n);
    assert_eq!(
        &names[..10],
        ["m1", "mx1", "my1", "mz1", "Ixx1", "Ixy1", "Iyy1", "Ixz1", "Iyz1", "Izz1"]
    );
    assert_eq!(&names[nb..nb + 4], ["Ia1", "Fv1", "Fc1", "Ia2"]);
    // Rows 2..8 of a bigger stacked matrix.
    let mut big = DMatrix::from_element(2 * n + 2, terms.columns(&model), f64::NAN);
    torque_regressor_into(&model, &mut d, &q, &qd, &qdd, terms, big.rows_mut(2, n)).unwrap();
    let y = torque_regressor(&model, &mut d, &q, &qd, &qdd).unwrap().clone();
    assert_eq!(big.view((2, 0), (n, nb)), y);
    assert!(big.row(0).iter().all(|x| x.is_nan()));
    let mut rng = Rng::new(3);
    let extra = DVector::from_vec(rng.vec(3 * n, 0.0, 1.0));
    let tau_extra = big.view((2, nb), (n, 3 * n)) * &extra;
    for j in 0..n {
        let (ia, fv, fc) = (extra[3 * j], extra[3 * j + 1], extra[3 * j + 2]);
        let want = ia * qdd[j] + fv * qd[j] + fc * qd[j].signum() * f64::from(u8::from(qd[j] != 0.0));
        assert!((tau_extra[j] - want).abs() < 1e-14, "joint {j}");
    }
    // Only viscous: n extra columns; Slotine–Li uses q̇_r for it and sign(q̇) for Coulomb.
    let terms = JointTerms {
        viscous: true,
        coulomb: true,
        ..JointTerms::NONE
    };
    let qdr = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let mut out = DMatrix::zeros(n, terms.columns(&model));
    slotine_li_regressor_into(&model, &mut d, &q, &qd, &qdr, &qdd, terms, out.rows_mut(0, n)).unwrap();
    for j in 0..n {
        assert_eq!(out[(j, nb + 2 * j)], qdr[j]);
        assert_eq!(
            out[(j, nb + 2 * j + 1)],
            if qd[j] == 0.0 { 0.0 } else { qd[j].signum() }
        );
    }
    // Wrong shapes are typed errors.
    let mut small = DMatrix::zeros(n, nb);
    let e = torque_regressor_into(&model, &mut d, &q, &qd, &qdd, terms, small.rows_mut(0, n)).unwrap_err();
    assert!(
        matches!(
            e,
            DynamicsError::DimensionMismatch {
                argument: "out (columns)",
                ..
            }
        ),
        "{e}"
    );
    let mut tall = DMatrix::zeros(n + 1, nb);
    let e = torque_regressor_into(
        &model,
        &mut d,
        &q,
        &qd,
        &qdd,
        JointTerms::NONE,
        tall.rows_mut(0, n + 1),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            DynamicsError::DimensionMismatch {
                argument: "out (rows)",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn bad_states_are_typed_errors() {
    let model = common::ur5();
    let mut d = model.data();
    let z = [0.0; 6];
    let mut nan = z;
    nan[3] = f64::NAN;
    let e = torque_regressor(&model, &mut d, &z, &nan, &z).unwrap_err();
    assert!(
        matches!(
            e,
            DynamicsError::NonFinite {
                argument: "qd",
                index: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = slotine_li_regressor(&model, &mut d, &z, &z, &z[..5], &z).unwrap_err();
    assert!(
        matches!(
            e,
            DynamicsError::DimensionMismatch {
                argument: "qd_ref",
                ..
            }
        ),
        "{e}"
    );
    let huge = [1e200; 6];
    let e = torque_regressor(&model, &mut d, &z, &huge, &z).unwrap_err();
    assert!(matches!(e, DynamicsError::NonFiniteResult { .. }), "{e}");
    let mut other = robots::try_planar_2r(1.0, 1.0, 1.0, 1.0).unwrap().data();
    let e = torque_regressor(&model, &mut other, &z, &z, &z).unwrap_err();
    assert!(
        matches!(e, DynamicsError::DimensionMismatch { argument: "data", .. }),
        "{e}"
    );
}

#[test]
fn a_model_with_given_parameters_round_trips_and_checks_them() {
    for model in all_robots() {
        let pi = model.dynamic_parameters();
        let same = model.with_dynamic_parameters(pi.as_slice()).unwrap();
        let back = same.dynamic_parameters();
        assert!((&back - &pi).amax() <= 1e-12 * pi.amax(), "{}", model.name());
        let n = model.nv();
        let q: Vec<f64> = (0..n).map(|i| 0.4 * i as f64 - 1.0).collect();
        let (mut d1, mut d2) = (model.data(), same.data());
        let t1 = rnea(&model, &mut d1, &q, &q, &q).unwrap();
        let t2 = rnea(&same, &mut d2, &q, &q, &q).unwrap();
        assert!((t1 - t2).amax() <= 1e-12 * t1.amax().max(1.0), "{}", model.name());
    }
    // Doubling every parameter doubles τ.
    let model = common::ur5();
    let pi = model.dynamic_parameters();
    let heavy = model.with_dynamic_parameters((&pi * 2.0).as_slice()).unwrap();
    let q = [0.1, -0.5, 0.8, 0.0, 0.3, -1.0];
    let (mut d1, mut d2) = (model.data(), heavy.data());
    let t1 = rnea(&model, &mut d1, &q, &q, &q).unwrap().clone();
    let t2 = rnea(&heavy, &mut d2, &q, &q, &q).unwrap();
    assert!((t2 - 2.0 * t1).amax() < 1e-12);
    assert!((heavy.moving_mass() - 2.0 * model.moving_mass()).abs() < 1e-12);

    let body = &model.body_names()[2];
    let mut bad = pi.clone();
    bad[20 + 5] = 10.0; // I_xy of body 3: indefinite
    let e = model.with_dynamic_parameters(bad.as_slice()).unwrap_err();
    assert!(
        matches!(&e, ModelError::InvalidInertia { at, .. } if &at.name == body),
        "{e}"
    );
    assert!(
        std::error::Error::source(&e).is_some(),
        "the inertia error is the source"
    );
    let mut bad = pi.clone();
    bad[10] = f64::INFINITY;
    let e = model.with_dynamic_parameters(bad.as_slice()).unwrap_err();
    let joint2 = model.joints()[1].name.clone();
    assert!(
        matches!(&e, ModelError::InvalidParameter { parameter: "m", joint: Some(j), .. } if *j == joint2),
        "{e}"
    );
    let mut bad = pi.clone();
    bad[0] = 0.0; // massless body 1 with a first moment
    bad[2] = 0.1;
    let e = model.with_dynamic_parameters(bad.as_slice()).unwrap_err();
    assert!(
        matches!(&e, ModelError::InvalidParameter { parameter: "my", .. }),
        "{e}"
    );
    let e = model.with_dynamic_parameters(&pi.as_slice()[1..]).unwrap_err();
    assert!(
        matches!(
            e,
            ModelError::ParameterLength {
                expected: 60,
                got: 59,
                ..
            }
        ),
        "{e}"
    );
    // The armature is kept, and the armature column of the regressor is its convention.
    let arm = [0.5, 0.4, 0.3, 0.2, 0.1, 0.05];
    let with_arm = model.with_armature(&arm).unwrap();
    let kept = with_arm.with_dynamic_parameters(pi.as_slice()).unwrap();
    assert_eq!(kept.armature(), &arm);
    let mut d = with_arm.data();
    let qd = [0.3, -0.2, 0.1, 0.5, -0.4, 0.2];
    let terms = JointTerms {
        armature: true,
        ..JointTerms::NONE
    };
    let mut y = DMatrix::zeros(6, terms.columns(&with_arm));
    torque_regressor_into(&with_arm, &mut d, &q, &qd, &q, terms, y.rows_mut(0, 6)).unwrap();
    let mut theta = pi.as_slice().to_vec();
    theta.extend_from_slice(&arm);
    let tau = rnea(&with_arm, &mut d, &q, &qd, &q).unwrap().clone();
    let err = (&y * DVector::from_vec(theta) - &tau).amax();
    assert!(err <= 1e-12 * tau.amax(), "armature column: {err:e}");
    let mut zero = pi.clone();
    for x in zero.rows_mut(50, 10).iter_mut() {
        *x = 0.0;
    }
    let e = model.with_dynamic_parameters(zero.as_slice()).unwrap_err();
    assert!(matches!(e, ModelError::MasslessSubtree { .. }), "{e}");
}

/// M q̇ = Y_p π and Cᵀ q̇ = ∂T/∂q = Y_c π on every robot: against CRBA, the
/// transposed Christoffel Coriolis matrix, and central differences of the
/// kinetic energy in q (an independent route).
#[test]
fn momentum_and_coriolis_transpose_regressors() {
    let mut rng = Rng::new(17);
    for model in all_robots() {
        let n = model.nv();
        let pi = model.dynamic_parameters();
        let mut d = model.data();
        let (mut worst_p, mut worst_c, mut worst_fd) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..16 {
            let (q, qd) = (rng.vec(n, -3.0, 3.0), rng.vec(n, -2.0, 2.0));
            let v = DVector::from_column_slice(&qd);
            let yp = momentum_regressor(&model, &mut d, &q, &qd).unwrap().clone();
            let m = crba(&model, &mut d, &q).unwrap().clone();
            worst_p = worst_p.max(rel((&yp * &pi).as_slice(), (&m * &v).as_slice()));
            let yc = coriolis_transpose_regressor(&model, &mut d, &q, &qd)
                .unwrap()
                .clone();
            let c = coriolis_matrix(&model, &mut d, &q, &qd).unwrap().clone();
            let want = c.transpose() * &v;
            worst_c = worst_c.max(rel((&yc * &pi).as_slice(), want.as_slice()));
            let h = 1e-6;
            let fd: Vec<f64> = (0..n)
                .map(|i| {
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[i] += h;
                    qm[i] -= h;
                    let tp = kinetic_energy(&model, &mut d, &qp, &qd).unwrap();
                    let tm = kinetic_energy(&model, &mut d, &qm, &qd).unwrap();
                    (tp - tm) / (2.0 * h)
                })
                .collect();
            let scale = want.amax().max(1e-3);
            let err = (&yc * &pi)
                .iter()
                .zip(&fd)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            worst_fd = worst_fd.max(err / scale);
        }
        eprintln!(
            "{}: M q̇ {worst_p:e}, Cᵀq̇ {worst_c:e}, ∂T/∂q by differences {worst_fd:e}",
            model.name()
        );
        assert!(worst_p <= 1e-12 && worst_c <= 1e-11, "{}", model.name());
        assert!(worst_fd <= 1e-6, "{}: {worst_fd:e}", model.name());
    }
    // Armature: (M + diag a) q̇ with the armature column; no friction momentum.
    let model = common::ur5()
        .with_armature(&[0.5, 0.4, 0.3, 0.2, 0.1, 0.05])
        .unwrap();
    let mut d = model.data();
    let (q, qd) = ([0.1, -0.5, 0.8, 0.0, 0.3, -1.0], [0.3, -0.2, 0.1, 0.5, -0.4, 0.2]);
    let mut y = DMatrix::zeros(6, JointTerms::ALL.columns(&model));
    momentum_regressor_into(&model, &mut d, &q, &qd, JointTerms::ALL, y.rows_mut(0, 6)).unwrap();
    let mut theta = model.dynamic_parameters().as_slice().to_vec();
    for j in 0..6 {
        theta.extend_from_slice(&[model.armature()[j], 7.0, 9.0]);
    }
    let theta = DVector::from_vec(theta);
    let mut m = crba(&model, &mut d, &q).unwrap().clone(); // includes the armature
    let want = &m * DVector::from_column_slice(&qd);
    assert!((&y * &theta - &want).amax() <= 1e-12 * want.amax());
    coriolis_transpose_regressor_into(&model, &mut d, &q, &qd, JointTerms::ALL, y.rows_mut(0, 6)).unwrap();
    m = coriolis_matrix(&model, &mut d, &q, &qd).unwrap().transpose();
    let want = &m * DVector::from_column_slice(&qd);
    assert!((&y * &theta - &want).amax() <= 1e-12 * want.amax().max(1.0));
}
