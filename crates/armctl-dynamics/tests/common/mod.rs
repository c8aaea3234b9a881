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

/// The outputs every fixture line (`tests/fixtures/*.jsonl`) carries, in the
/// order of [`FixtureErrors::worst`].
pub const FIXTURE_KEYS: [&str; 7] = [
    "tip_pose",
    "jacobian",
    "mass_matrix",
    "inverse_dynamics",
    "gravity",
    "coriolis_times_qd",
    "forward_dynamics",
];

/// The worst error of each output over a fixture's states.
pub struct FixtureErrors {
    /// The tip frame the fixture's header names.
    pub header_tip: armctl_dynamics::FrameId,
    /// States (non-empty lines after the header).
    pub count: usize,
    /// Worst error per [`FIXTURE_KEYS`] entry, by the caller's metric.
    pub worst: [f64; 7],
}

/// The numbers under `key` of one fixture line.
pub fn fixture_vec(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("fixture line lacks `{key}`"))
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// Reads `tests/fixtures/{fixture}` (a JSON header with `joint_names` and
/// `tip`, then one state per line), checks the joint order against `model`,
/// and evaluates every output at every state at the header's tip (world-
/// aligned Jacobian, matrices row-major), measuring each against the
/// fixture with `err(ours, reference)`.
pub fn fixture_errors(model: &Model, fixture: &str, err: fn(&[f64], &[f64]) -> f64) -> FixtureErrors {
    use armctl_dynamics::{
        aba, coriolis_times_qd, crba, forward_kinematics, frame_jacobian, frame_pose, gravity, rnea,
        ReferenceFrame,
    };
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
    let ours: Vec<&str> = model.joint_names().collect();
    assert_eq!(ours, names, "joint order");
    let tip = model.frame_id(header["tip"].as_str().unwrap()).unwrap();
    let row_major = |m: &dyn Fn(usize, usize) -> f64, rows: usize, cols: usize| -> Vec<f64> {
        (0..rows * cols).map(|k| m(k / cols, k % cols)).collect()
    };
    let n = model.nv();
    let mut d = model.data();
    let mut worst = [0.0f64; 7];
    let mut count = 0;
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let s: Value = serde_json::from_str(line).unwrap();
        let v = |key: &str| fixture_vec(&s, key);
        let (q, qd, qdd, tau) = (v("q"), v("qd"), v("qdd"), v("tau"));
        forward_kinematics(model, &mut d, &q).unwrap();
        let pose = frame_pose(model, &d, tip).unwrap().to_homogeneous();
        let outputs: [Vec<f64>; 7] = [
            row_major(&|r, c| pose[(r, c)], 4, 4),
            {
                let j = frame_jacobian(model, &mut d, &q, tip, ReferenceFrame::WorldAligned).unwrap();
                row_major(&|r, c| j[(r, c)], 6, n)
            },
            {
                let m = crba(model, &mut d, &q).unwrap();
                row_major(&|r, c| m[(r, c)], n, n)
            },
            rnea(model, &mut d, &q, &qd, &qdd).unwrap().as_slice().to_vec(),
            gravity(model, &mut d, &q).unwrap().as_slice().to_vec(),
            coriolis_times_qd(model, &mut d, &q, &qd)
                .unwrap()
                .as_slice()
                .to_vec(),
            aba(model, &mut d, &q, &qd, &tau).unwrap().as_slice().to_vec(),
        ];
        for (k, key) in FIXTURE_KEYS.iter().enumerate() {
            worst[k] = worst[k].max(err(&outputs[k], &v(key)));
        }
        count += 1;
    }
    FixtureErrors {
        header_tip: tip,
        count,
        worst,
    }
}
