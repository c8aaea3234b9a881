//! The planar 2R built-in against the textbook closed form (Spong, Hutchinson
//! & Vidyasagar, *Robot Modeling and Control*, §7.4.1, with the link masses
//! concentrated at the link ends: ℓc₁ = ℓ₁, ℓc₂ = ℓ₂, I₁ = I₂ = 0) over
//! random arms and states: M(q), C(q, q̇) (Christoffel symbols), C q̇, g(q),
//! RNEA, ABA, forward kinematics and the Jacobian.

use armctl_dynamics::robots;
use armctl_dynamics::{
    aba, coriolis_matrix, coriolis_times_qd, crba, forward_kinematics, frame_jacobian, frame_pose, gravity,
    rnea, ReferenceFrame,
};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

const G0: f64 = 9.81;

struct ClosedForm {
    m: Matrix2<f64>,
    c: Matrix2<f64>,
    g: Vector2<f64>,
    tip: Vector2<f64>,
    jv: Matrix2<f64>,
}

/// Spong's 2R with point masses at the link ends, gravity along −y.
fn closed_form(l1: f64, l2: f64, m1: f64, m2: f64, q: [f64; 2], qd: [f64; 2]) -> ClosedForm {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    let d11 = m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2);
    let d12 = m2 * (l2 * l2 + l1 * l2 * c2);
    let d22 = m2 * l2 * l2;
    // Christoffel symbols: c₁₂₁ = c₂₁₁ = c₂₂₁ = h, c₁₁₂ = −h, with
    // h = −m₂ ℓ₁ ℓ₂ sin q₂ (Spong (7.86)–(7.87)).
    let h = -m2 * l1 * l2 * s2;
    let c = Matrix2::new(h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0);
    let g = Vector2::new((m1 + m2) * G0 * l1 * c1 + m2 * G0 * l2 * c12, m2 * G0 * l2 * c12);
    let tip = Vector2::new(l1 * c1 + l2 * c12, l1 * s1 + l2 * s12);
    let jv = Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12);
    ClosedForm {
        m: Matrix2::new(d11, d12, d12, d22),
        c,
        g,
        tip,
        jv,
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-10 * scale.max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn planar_2r_matches_closed_form(
        l1 in 0.1f64..2.0, l2 in 0.1f64..2.0, m1 in 0.0f64..5.0, m2 in 0.1f64..5.0,
        q1 in -4.0f64..4.0, q2 in -4.0f64..4.0,
        qd1 in -3.0f64..3.0, qd2 in -3.0f64..3.0,
        qdd1 in -5.0f64..5.0, qdd2 in -5.0f64..5.0,
    ) {
        let model = robots::try_planar_2r(l1, l2, m1, m2).unwrap();
        let mut d = model.data();
        let (q, qd, qdd) = ([q1, q2], [qd1, qd2], [qdd1, qdd2]);
        let cf = closed_form(l1, l2, m1, m2, q, qd);
        let scale = cf.m.abs().max() + cf.g.abs().max();

        let m = crba(&model, &mut d, &q).unwrap().clone();
        for r in 0..2 { for c in 0..2 {
            prop_assert!(close(m[(r, c)], cf.m[(r, c)], scale), "M[{r},{c}] {} vs {}", m[(r, c)], cf.m[(r, c)]);
        }}
        let cm = coriolis_matrix(&model, &mut d, &q, &qd).unwrap().clone();
        for r in 0..2 { for c in 0..2 {
            prop_assert!(close(cm[(r, c)], cf.c[(r, c)], scale), "C[{r},{c}] {} vs {}", cm[(r, c)], cf.c[(r, c)]);
        }}
        let cqd_ref = cf.c * Vector2::from(qd);
        let cqd = coriolis_times_qd(&model, &mut d, &q, &qd).unwrap().clone();
        let g = gravity(&model, &mut d, &q).unwrap().clone();
        for i in 0..2 {
            prop_assert!(close(cqd[i], cqd_ref[i], scale), "Cq̇[{i}] {} vs {}", cqd[i], cqd_ref[i]);
            prop_assert!(close(g[i], cf.g[i], scale), "g[{i}] {} vs {}", g[i], cf.g[i]);
        }
        // RNEA = M q̈ + C q̇ + g, and ABA inverts it.
        let tau_ref = cf.m * Vector2::from(qdd) + cqd_ref + cf.g;
        let tau = rnea(&model, &mut d, &q, &qd, &qdd).unwrap().clone();
        for i in 0..2 {
            prop_assert!(close(tau[i], tau_ref[i], scale), "τ[{i}] {} vs {}", tau[i], tau_ref[i]);
        }
        let qdd_back = aba(&model, &mut d, &q, &qd, tau.as_slice()).unwrap().clone();
        let qdd_ref = cf.m.try_inverse().unwrap() * (tau_ref - cqd_ref - cf.g);
        for i in 0..2 {
            prop_assert!(close(qdd_back[i], qdd_ref[i], 1e3 * qdd_ref.abs().max()), "q̈[{i}] {} vs {}", qdd_back[i], qdd_ref[i]);
        }
        // Kinematics: the tip in the x–y plane and its planar Jacobian.
        forward_kinematics(&model, &mut d, &q).unwrap();
        let p = frame_pose(&model, &d, model.tip()).unwrap().translation.vector;
        prop_assert!((p.x - cf.tip.x).abs() < 1e-12 && (p.y - cf.tip.y).abs() < 1e-12 && p.z.abs() < 1e-12);
        let j = frame_jacobian(&model, &mut d, &q, model.tip(), ReferenceFrame::WorldAligned).unwrap();
        for r in 0..2 { for c in 0..2 {
            prop_assert!((j[(r, c)] - cf.jv[(r, c)]).abs() < 1e-12, "J[{r},{c}]");
        }}
        // ω rows: both joints turn about +z.
        for c in 0..2 {
            prop_assert!(j[(2, c)].abs() < 1e-12 && j[(3, c)].abs() < 1e-12 && j[(4, c)].abs() < 1e-12);
            prop_assert!((j[(5, c)] - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn planar_2r_default_tip_and_gravity() {
    let model = robots::planar_2r(1.0, 0.5, 2.0, 1.0);
    assert_eq!(model.frames()[model.tip()].name, "tip");
    assert_eq!(model.gravity(), nalgebra::Vector3::new(0.0, -9.81, 0.0));
    // Stretched horizontally, the shoulder holds both masses:
    // g₁ = (m₁ + m₂) g ℓ₁ + m₂ g ℓ₂.
    let mut d = model.data();
    let g = gravity(&model, &mut d, &[0.0, 0.0]).unwrap();
    assert!((g[0] - (3.0 * 9.81 * 1.0 + 9.81 * 0.5)).abs() < 1e-12);
    assert!((g[1] - 9.81 * 0.5).abs() < 1e-12);
}
