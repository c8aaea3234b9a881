//! Property tests over random states of several robots (UR5, Panda tree,
//! PUMA 560 standard DH, a modified-DH chain, a general-axis tree with a
//! prismatic joint): identities between the kernels and finite differences.

mod common;

use armctl_dynamics::{
    aba, coriolis_matrix, coriolis_times_qd, crba, forward_kinematics, frame_jacobian, frame_pose,
    frame_position_jacobian, gravity, jacobian_dot_times_qd, kinetic_energy, potential_energy, rnea,
    rnea_with_wrench, Model, ReferenceFrame,
};
use nalgebra::{DMatrix, DVector, Vector6};
use proptest::prelude::*;
use std::sync::OnceLock;

fn robots() -> &'static [Model] {
    static R: OnceLock<Vec<Model>> = OnceLock::new();
    R.get_or_init(common::robots)
}

fn dv(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}

/// Max abs error scaled by max(1, max |reference|).
fn err(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max().max(1.0)
}
fn errm(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max().max(1.0)
}

#[derive(Debug, Clone)]
struct State {
    robot: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

fn state() -> impl Strategy<Value = State> {
    (
        0..5usize,
        prop::collection::vec(-3.0..3.0f64, 9),
        prop::collection::vec(-2.0..2.0f64, 9),
        prop::collection::vec(-5.0..5.0f64, 9),
    )
        .prop_map(|(robot, q, qd, qdd)| {
            let n = robots()[robot].nv();
            State {
                robot,
                q: q[..n].to_vec(),
                qd: qd[..n].to_vec(),
                qdd: qdd[..n].to_vec(),
            }
        })
}

fn add(q: &[f64], dq: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(dq).map(|(a, b)| a + h * b).collect()
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0xD1_0A3C),
        ..ProptestConfig::default()
    })]

    #[test]
    fn mass_matrix_symmetric_positive_definite(s in state()) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let mm = crba(m, &mut d, &s.q).unwrap().clone();
        prop_assert!(errm(&mm, &mm.transpose()) == 0.0);
        prop_assert!(mm.clone().cholesky().is_some(), "M not PD for {}", m.name());
        // ½ q̇ᵀ M q̇ equals the kinetic energy summed over bodies.
        let t = kinetic_energy(m, &mut d, &s.q, &s.qd).unwrap();
        let qd = dv(&s.qd);
        let t2 = 0.5 * qd.dot(&(&mm * &qd));
        prop_assert!((t - t2).abs() <= 1e-11 * t2.abs().max(1.0));
    }

    #[test]
    fn aba_inverts_rnea(s in state()) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let tau = rnea(m, &mut d, &s.q, &s.qd, &s.qdd).unwrap().clone();
        let qdd = aba(m, &mut d, &s.q, &s.qd, tau.as_slice()).unwrap().clone();
        prop_assert!(err(&qdd, &dv(&s.qdd)) < 1e-8, "{}: {}", m.name(), err(&qdd, &dv(&s.qdd)));
    }

    #[test]
    fn rnea_is_m_qdd_plus_c_qd_plus_g(s in state()) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let tau = rnea(m, &mut d, &s.q, &s.qd, &s.qdd).unwrap().clone();
        let mm = crba(m, &mut d, &s.q).unwrap().clone();
        let g = gravity(m, &mut d, &s.q).unwrap().clone();
        let cqd = coriolis_times_qd(m, &mut d, &s.q, &s.qd).unwrap().clone();
        let c = coriolis_matrix(m, &mut d, &s.q, &s.qd).unwrap().clone();
        let qd = dv(&s.qd);
        let rhs = &mm * dv(&s.qdd) + &cqd + &g;
        prop_assert!(err(&tau, &rhs) < 1e-11, "{}", m.name());
        prop_assert!(err(&(&c * &qd), &cqd) < 1e-11, "{}: C q̇ {}", m.name(), err(&(&c * &qd), &cqd));
    }

    #[test]
    fn mdot_minus_2c_is_skew(s in state()) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let h = 1e-6;
        let mp = crba(m, &mut d, &add(&s.q, &s.qd, h)).unwrap().clone();
        let mn = crba(m, &mut d, &add(&s.q, &s.qd, -h)).unwrap().clone();
        let mdot = (mp - mn) / (2.0 * h);
        let c = coriolis_matrix(m, &mut d, &s.q, &s.qd).unwrap().clone();
        let n = &mdot - 2.0 * &c;
        let skew_err = (&n + n.transpose()).abs().max() / mdot.abs().max().max(1.0);
        prop_assert!(skew_err < 1e-7, "{}: {skew_err}", m.name());
        // Ṁ = C + Cᵀ as well.
        prop_assert!(errm(&(&c + c.transpose()), &mdot) < 1e-7);
    }

    #[test]
    fn jacobian_matches_finite_differenced_kinematics(s in state()) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let tip = m.tip();
        let j = frame_jacobian(m, &mut d, &s.q, tip, ReferenceFrame::WorldAligned).unwrap().clone();
        let pose = frame_pose(m, &d, tip).unwrap();
        let h = 1e-6;
        for k in 0..m.nv() {
            let mut e = vec![0.0; m.nv()];
            e[k] = 1.0;
            forward_kinematics(m, &mut d, &add(&s.q, &e, h)).unwrap();
            let pp = frame_pose(m, &d, tip).unwrap();
            forward_kinematics(m, &mut d, &add(&s.q, &e, -h)).unwrap();
            let pn = frame_pose(m, &d, tip).unwrap();
            let v = (pp.translation.vector - pn.translation.vector) / (2.0 * h);
            let w = (pp.rotation * pn.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                prop_assert!((j[(r, k)] - v[r]).abs() < 1e-7, "{} v col {k}", m.name());
                prop_assert!((j[(r + 3, k)] - w[r]).abs() < 1e-7, "{} w col {k}", m.name());
            }
        }
        // Local = world-aligned rotated into the frame's axes.
        let jl = frame_jacobian(m, &mut d, &s.q, tip, ReferenceFrame::Local).unwrap().clone();
        let rt = pose.rotation.to_rotation_matrix().matrix().transpose();
        for k in 0..m.nv() {
            let v = rt * j.fixed_view::<3, 1>(0, k);
            let w = rt * j.fixed_view::<3, 1>(3, k);
            prop_assert!((v - jl.fixed_view::<3, 1>(0, k)).abs().max() < 1e-12);
            prop_assert!((w - jl.fixed_view::<3, 1>(3, k)).abs().max() < 1e-12);
        }
        // Position Jacobian helper = top rows.
        let (p, jp) = frame_position_jacobian(m, &mut d, &s.q, tip).unwrap();
        prop_assert!((p - pose.translation.vector).abs().max() < 1e-15);
        prop_assert!((jp - j.fixed_rows::<3>(0)).abs().max() == 0.0);
    }

    #[test]
    fn jdot_qd_matches_finite_difference(s in state()) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let tip = m.tip();
        let h = 1e-6;
        let qd = dv(&s.qd);
        let jp = frame_jacobian(m, &mut d, &add(&s.q, &s.qd, h), tip, ReferenceFrame::WorldAligned).unwrap() * &qd;
        let jn = frame_jacobian(m, &mut d, &add(&s.q, &s.qd, -h), tip, ReferenceFrame::WorldAligned).unwrap() * &qd;
        let fd = (jp - jn) / (2.0 * h);
        let a = *jacobian_dot_times_qd(m, &mut d, &s.q, &s.qd, tip).unwrap();
        let e = (a - Vector6::from_column_slice(fd.as_slice())).abs().max();
        prop_assert!(e < 1e-6 * fd.abs().max().max(1.0), "{}: {e}", m.name());
    }

    #[test]
    fn energy_rate_is_power(s in state()) {
        // Along q(t) with q̈ = ABA(q, q̇, τ): d(T + V)/dt = q̇ᵀ τ.
        let m = &robots()[s.robot];
        let mut d = m.data();
        let tau = &s.qdd; // reuse the random vector as a torque
        let qdd = aba(m, &mut d, &s.q, &s.qd, tau).unwrap().clone();
        let h = 1e-5;
        let e = |d: &mut armctl_dynamics::Data, sign: f64| {
            let q = add(&s.q, &s.qd, sign * h);
            let qd = add(&s.qd, qdd.as_slice(), sign * h);
            kinetic_energy(m, d, &q, &qd).unwrap() + potential_energy(m, d, &q).unwrap()
        };
        let rate = (e(&mut d, 1.0) - e(&mut d, -1.0)) / (2.0 * h);
        let power: f64 = s.qd.iter().zip(tau).map(|(a, b)| a * b).sum();
        let scale = power.abs().max(qdd.abs().max()).max(1.0);
        prop_assert!((rate - power).abs() < 1e-5 * scale, "{}: rate {rate} power {power}", m.name());
    }

    #[test]
    fn gravity_is_gradient_of_potential(s in state()) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let g = gravity(m, &mut d, &s.q).unwrap().clone();
        let h = 1e-6;
        for k in 0..m.nv() {
            let mut e = vec![0.0; m.nv()];
            e[k] = 1.0;
            let vp = potential_energy(m, &mut d, &add(&s.q, &e, h)).unwrap();
            let vn = potential_energy(m, &mut d, &add(&s.q, &e, -h)).unwrap();
            prop_assert!(((vp - vn) / (2.0 * h) - g[k]).abs() < 1e-6 * g.abs().max().max(1.0));
        }
    }

    #[test]
    fn external_wrench_enters_through_jacobian_transpose(
        s in state(),
        w in prop::collection::vec(-20.0..20.0f64, 6),
    ) {
        let m = &robots()[s.robot];
        let mut d = m.data();
        let w = Vector6::from_column_slice(&w);
        let tip = m.tip();
        let tau0 = rnea(m, &mut d, &s.q, &s.qd, &s.qdd).unwrap().clone();
        let j = frame_jacobian(m, &mut d, &s.q, tip, ReferenceFrame::WorldAligned).unwrap().clone();
        let tw = rnea_with_wrench(m, &mut d, &s.q, &s.qd, &s.qdd, tip, &w).unwrap().clone();
        let expect = tau0 - j.transpose() * w;
        prop_assert!(err(&tw, &expect) < 1e-11, "{}", m.name());
    }
}

/// The public body poses of `forward_kinematics` (quaternion path, in each
/// body's model frame) and every frame's pose from the matrix path (after
/// `frame_jacobian`) agree with the model's own joint data composed by hand:
/// world ← parent · placement · joint(q).
#[test]
fn body_and_frame_poses_match_the_model_joint_by_joint() {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};
    for model in robots() {
        let mut d = model.data();
        let n = model.nv();
        for seed in 0..4 {
            let q: Vec<f64> = (0..n)
                .map(|i| ((i * 7 + seed * 3) % 11) as f64 * 0.5 - 2.5)
                .collect();
            let mut want: Vec<Isometry3<f64>> = Vec::with_capacity(n);
            for (i, j) in model.joints().iter().enumerate() {
                let motion = if j.joint_type.is_prismatic() {
                    Isometry3::from_parts(
                        Translation3::from(j.joint_type.axis().into_inner() * q[i]),
                        UnitQuaternion::identity(),
                    )
                } else {
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&j.joint_type.axis(), q[i]),
                    )
                };
                let parent = j.parent.map_or(Isometry3::identity(), |p| want[p]);
                want.push(parent * j.placement * motion);
            }
            forward_kinematics(model, &mut d, &q).unwrap();
            for (i, w) in want.iter().enumerate() {
                let got = d.body_poses[i];
                let e = (got.to_homogeneous() - w.to_homogeneous()).abs().max();
                assert!(e < 1e-12, "{} body {i}: {e:e}", model.name());
            }
            frame_jacobian(model, &mut d, &q, model.tip(), ReferenceFrame::WorldAligned).unwrap();
            for (id, f) in model.frames().iter().enumerate() {
                let body = f.parent.map_or(Isometry3::identity(), |b| want[b]);
                let e = (frame_pose(model, &d, id).unwrap().to_homogeneous()
                    - (body * f.placement).to_homogeneous())
                .abs()
                .max();
                assert!(e < 1e-12, "{} frame {}: {e:e}", model.name(), f.name);
            }
        }
    }
}
