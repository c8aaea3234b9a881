//! Shared helpers for the integration tests (included with `mod common;`).
#![allow(dead_code)]

use armctl_dynamics::Model;

/// UR5 with tip `tool0`.
pub fn ur5() -> Model {
    Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ur5.urdf"))
        .unwrap()
        .with_tip("tool0")
        .unwrap()
}

/// Panda with tip `panda_hand`.
pub fn panda() -> Model {
    Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/panda.urdf"))
        .unwrap()
        .with_tip("panda_hand")
        .unwrap()
}

/// Max abs difference scaled by max(1, |reference|).
/// Scaled max error.
pub fn scaled_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(want)
        .map(|(g, w)| (g - w).abs() / w.abs().max(1.0))
        .fold(0.0, f64::max)
}

/// A hand-built tree exercising the general-axis and prismatic paths:
/// a revolute about a skew axis, a prismatic along a skew axis, and two
/// branches (one x-, one y-revolute) off the second body.
pub fn general_tree() -> Model {
    use armctl_dynamics::{Inertia, JointLimits, JointType, ModelBuilder};
    use nalgebra::{Isometry3, Matrix3, Unit, Vector3};
    let body = |m: f64, c: [f64; 3]| Inertia {
        mass: m,
        com: Vector3::from(c),
        inertia_com: Matrix3::new(0.02, 0.001, -0.002, 0.001, 0.03, 0.0005, -0.002, 0.0005, 0.025),
    };
    let mut b = ModelBuilder::new("general_tree").gravity(Vector3::new(0.5, -1.0, -9.81));
    b.add_fixed_frame("base", None, Isometry3::identity(), Inertia::zero())
        .unwrap();
    let j0 = b
        .add_joint(
            "skew_revolute",
            None,
            JointType::Revolute {
                axis: Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)),
            },
            Isometry3::new(Vector3::new(0.0, 0.0, 0.3), Vector3::new(0.1, 0.2, -0.3)),
            JointLimits::unlimited(),
            "l0",
            body(2.0, [0.05, 0.0, 0.1]),
        )
        .unwrap();
    let j1 = b
        .add_joint(
            "skew_prismatic",
            Some(j0),
            JointType::Prismatic {
                axis: Unit::new_normalize(Vector3::new(-0.2, 0.9, 0.1)),
            },
            Isometry3::new(Vector3::new(0.2, 0.1, 0.0), Vector3::new(-0.4, 0.0, 0.7)),
            JointLimits::unlimited(),
            "l1",
            body(1.5, [0.0, 0.1, -0.05]),
        )
        .unwrap();
    let j2 = b
        .add_joint(
            "branch_a_x",
            Some(j1),
            JointType::Revolute {
                axis: Vector3::x_axis(),
            },
            Isometry3::new(Vector3::new(0.0, 0.25, 0.1), Vector3::new(0.0, 0.3, 0.0)),
            JointLimits::unlimited(),
            "la",
            body(1.0, [0.1, 0.0, 0.0]),
        )
        .unwrap();
    b.add_fixed_frame(
        "tip_a",
        Some(j2),
        Isometry3::translation(0.2, 0.0, 0.0),
        Inertia::point_mass(0.3, Vector3::new(0.05, 0.0, 0.0)),
    )
    .unwrap();
    b.add_joint(
        "branch_b_y",
        Some(j1),
        JointType::Revolute {
            axis: Vector3::y_axis(),
        },
        Isometry3::new(Vector3::new(0.1, -0.2, 0.0), Vector3::new(0.5, 0.0, -0.2)),
        JointLimits::unlimited(),
        "lb",
        body(0.8, [0.0, 0.0, 0.15]),
    )
    .unwrap();
    b.build().unwrap()
}

/// The robots the property tests run over.
pub fn robots() -> Vec<Model> {
    use armctl_dynamics::{robots, DhConvention};
    vec![
        ur5(),
        panda(),
        robots::puma560(),
        Model::from_dh("puma_mdh", &robots::puma560_dh(), DhConvention::Modified).unwrap(),
        general_tree(),
    ]
}
