//! The built-in robots against independent sources: the PUMA 560 against
//! Corke's Robotics Toolbox (`tests/fixtures/puma560_rtb.jsonl`, every
//! output), the Stanford arm against RTB (`stanford_rtb.jsonl`) and
//! hand-computed poses, the Li–Han arm against hand-computed poses,
//! masses and the Li–Han singular configuration, `by_name`/`by_name_or_path`,
//! and the embedded UR5/Panda against the URDF files.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use armctl_dynamics::robots::{self, BUILT_IN};
use armctl_dynamics::{
    crba, forward_kinematics, frame_jacobian, frame_pose, DhConvention, Model, ModelError, ReferenceFrame,
};
use nalgebra::{Matrix3, Vector3};

/// Max abs error scaled by the magnitude of the reference (at least 1).
fn scaled_err(ours: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(ours.len(), reference.len(), "length");
    let scale = reference.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    ours.iter()
        .zip(reference)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

fn tip_position(model: &Model, q: &[f64]) -> Vector3<f64> {
    let mut d = model.data();
    forward_kinematics(model, &mut d, q).unwrap();
    frame_pose(model, &d, model.tip()).unwrap().translation.vector
}

/// Singular values of the 3×n position Jacobian of the tip, ascending.
fn position_singular_values(model: &Model, q: &[f64]) -> Vec<f64> {
    let mut d = model.data();
    let j = frame_jacobian(model, &mut d, q, model.tip(), ReferenceFrame::WorldAligned).unwrap();
    let mut s: Vec<f64> = j
        .fixed_rows::<3>(0)
        .into_owned()
        .singular_values()
        .iter()
        .copied()
        .collect();
    s.sort_by(f64::total_cmp);
    s
}

fn total_mass(model: &Model) -> f64 {
    model.joints().iter().map(|j| j.inertia.mass).sum()
}

#[test]
fn puma560_matches_robotics_toolbox() {
    matches_rtb_fixture(&robots::puma560(), "puma560_rtb.jsonl");
}

#[test]
fn stanford_matches_robotics_toolbox() {
    // Exercises the prismatic joint and the corrected Stanford parameters.
    matches_rtb_fixture(&robots::stanford(), "stanford_rtb.jsonl");
}

/// Every output of an RTB fixture (`tests/fixtures/*_rtb.jsonl`) to 1e-9 scaled.
fn matches_rtb_fixture(model: &Model, fixture: &str) {
    let e = common::fixture_errors(model, fixture, scaled_err);
    assert_eq!(model.tip(), e.header_tip, "default tip is the link-6 frame");
    let (count, worst) = (e.count, e.worst);
    assert_eq!(count, 16, "fixture states");
    eprintln!("{fixture}: worst scaled errors vs RTB {worst:?}");
    for (key, w) in common::FIXTURE_KEYS.iter().zip(worst) {
        assert!(w <= 1e-9, "{fixture} {key}: scaled error {w:e} vs RTB");
    }
}

#[test]
fn puma560_zero_pose_and_mass() {
    let model = robots::puma560();
    assert_eq!(model.nv(), 6);
    assert!((total_mass(&model) - 23.45).abs() < 1e-12);
    // q = 0 ('L' shape): the wrist centre sits a₂ + a₃ along x, the shoulder
    // offset d₃ along −y (α₁ = +π/2 maps z₁ to −y₀), and the pedestal plus
    // d₄ up; links 4–6 add nothing (d₅ = d₆ = 0).
    let mut d = model.data();
    forward_kinematics(&model, &mut d, &[0.0; 6]).unwrap();
    let pose = frame_pose(&model, &d, model.tip()).unwrap();
    let expected = Vector3::new(0.4318 + 0.0203, -0.15005, 26.45 * 0.0254 + 0.4318);
    assert!(
        (pose.translation.vector - expected).norm() < 1e-12,
        "{}",
        pose.translation.vector
    );
    // Drive data: joint 1's armature Jm G² = 200e-6 · 62.6111².
    let drives = robots::puma560_drives();
    assert!((drives[0].reflected_inertia() - 200e-6 * 62.6111f64.powi(2)).abs() < 1e-12);
    assert!(drives.iter().all(|dd| dd.rotor_inertia > 0.0 && dd.viscous > 0.0));
    // RTB stores Coulomb friction as [Tc+, Tc−] with Tc− negative.
    assert!(drives.iter().all(|dd| dd.coulomb.0 > 0.0 && dd.coulomb.1 < 0.0));
}

#[test]
fn puma560_link1_inertia_split_changes_no_output() {
    // RTB's link 1 is diag(0, 0.35, 0); armctl splits it as diag(0.175, 0.35,
    // 0.175). Only Iyy (the joint-1 axis) can reach a joint: check M with
    // another split, diag(0.3, 0.35, 0.05), is the same.
    let mut other = robots::puma560_dh();
    other[0].inertia.inertia_com = Matrix3::from_diagonal(&Vector3::new(0.3, 0.35, 0.05));
    let other = Model::from_dh("puma_other_split", &other, DhConvention::Standard).unwrap();
    let model = robots::puma560();
    let (mut d1, mut d2) = (model.data(), other.data());
    for q in [
        [0.1, -0.7, 1.3, 0.4, -1.1, 2.0],
        [2.0, 0.3, -2.5, -1.0, 0.7, -0.2],
    ] {
        let a = crba(&model, &mut d1, &q).unwrap().clone();
        let b = crba(&other, &mut d2, &q).unwrap();
        assert!((a - b).abs().max() < 1e-14);
    }
}

#[test]
fn stanford_zero_pose_mass_and_limits() {
    let model = robots::stanford();
    assert_eq!(model.nv(), 6);
    assert!((total_mass(&model) - (9.29 + 5.01 + 4.25 + 1.08 + 0.63 + 0.51)).abs() < 1e-12);
    // Hand-computed: frame 1 = Tz(0.412) Rx(−π/2); frame 2 adds 0.154 along
    // z₁ = +y₀ and Rx(+π/2) (axes back to the world's); frame 3 = Rz(−π/2),
    // d₃ up and a₃ = 0.0203 along x₃ = −y₀; the wrist adds no offset. So the
    // wrist centre is (0, 0.154 − 0.0203, 0.412 + d₃), axes Rz(−π/2).
    for d3 in [0.3048, 0.8, 1.27] {
        let q = [0.0, 0.0, d3, 0.0, 0.0, 0.0];
        let mut d = model.data();
        forward_kinematics(&model, &mut d, &q).unwrap();
        let pose = frame_pose(&model, &d, model.tip()).unwrap();
        let p = pose.translation.vector;
        assert!(
            (p - Vector3::new(0.0, 0.154 - 0.0203, 0.412 + d3)).norm() < 1e-12,
            "{p}"
        );
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let expected = Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert!((r - expected).abs().max() < 1e-12, "{r}");
    }
    let j3 = &model.joints()[2];
    assert!(j3.joint_type == armctl_dynamics::JointType::prismatic_z());
    assert!((j3.limits.lower - 12.0 * 0.0254).abs() < 1e-15);
    assert!((j3.limits.upper - 50.0 * 0.0254).abs() < 1e-15);
    // The prismatic joint moves the wrist along z₂ = +z₀ at q = 0: the
    // Jacobian column 3 is [0, 0, 1; 0, 0, 0].
    let mut d = model.data();
    let j = frame_jacobian(
        &model,
        &mut d,
        &[0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
        model.tip(),
        ReferenceFrame::WorldAligned,
    )
    .unwrap();
    let col: Vec<f64> = (0..6).map(|r| j[(r, 2)]).collect();
    assert!(
        scaled_err(&col, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]) < 1e-12,
        "{col:?}"
    );
}

#[test]
fn stanford_centres_of_mass_lie_within_the_arm() {
    // The corrected COMs (RTB's links 2, 3, 5, 6 divided by ten) are all
    // within 0.7 m of their link frames; RTB's were up to 6.4 m away.
    for link in robots::stanford_dh() {
        let r = link.inertia.com.norm();
        assert!(r < 0.7, "{}: COM {r} m from its frame", link.name);
    }
}

#[test]
fn li_han_geometry_mass_and_singular_origin() {
    let model = robots::li_han_3dof();
    assert_eq!(model.nv(), 3);
    assert!((total_mass(&model) - (17.4 + 4.8 + 1.25)).abs() < 1e-12);
    let l = 0.4318;
    // q = 0: upper arm along x, forearm up.
    assert!((tip_position(&model, &[0.0; 3]) - Vector3::new(l, 0.0, l)).norm() < 1e-12);
    // q₃ = −π/2: stretched along x, reach 2l.
    assert!((tip_position(&model, &[0.0, 0.0, -FRAC_PI_2]) - Vector3::new(2.0 * l, 0.0, 0.0)).norm() < 1e-12);
    // q₃ = +π/2: folded back, hand at the base origin for any q₁, q₂. The
    // origin lies on both the joint-1 and the joint-2 axis, so neither moves
    // the hand: the position Jacobian has rank 1 there (only the elbow does).
    for (q1, q2) in [(0.0, 0.0), (0.3, 0.5), (-2.0, 2.5)] {
        let q = [q1, q2, FRAC_PI_2];
        assert!(tip_position(&model, &q).norm() < 1e-12);
        let s = position_singular_values(&model, &q);
        assert!(s[0] < 1e-12 && s[1] < 1e-12, "rank 1 at the origin: {s:?}");
        assert!(
            (s[2] - l).abs() < 1e-12,
            "the elbow moves the hand at rate l: {s:?}"
        );
    }
    // q = (q₁, π/4, 0): hand on the base axis above the shoulder, at height
    // √2·l. Joint 1 cannot move it (the shoulder singularity the paper's
    // triangle meets): rank 2, one singular value zero.
    for q1 in [0.0, 1.0, -2.5] {
        let q = [q1, std::f64::consts::FRAC_PI_4, 0.0];
        let p = tip_position(&model, &q);
        assert!(
            (p - Vector3::new(0.0, 0.0, 2.0f64.sqrt() * l)).norm() < 1e-12,
            "{p}"
        );
        let s = position_singular_values(&model, &q);
        assert!(s[0] < 1e-12, "one singular value zero on the axis: {s:?}");
        assert!(s[1] > 0.1, "rank 2 on the axis: {s:?}");
    }
    // Away from the singular set the position Jacobian has full rank.
    assert!(position_singular_values(&model, &[0.4, 0.6, -1.0])[0] > 0.05);
}

#[test]
fn li_han_hand_is_the_puma_wrist_centre_without_offsets() {
    // Independent of the rewritten third DH row: the PUMA table with the
    // pedestal, a₃ and d₃ removed, whose link-4 frame origin is the wrist
    // centre, must put it where the Li–Han hand is.
    let mut table = robots::puma560_dh();
    table[0].d = 0.0;
    table[2].a = 0.0;
    table[2].d = 0.0;
    table.truncate(4);
    let puma = Model::from_dh("puma_no_offsets", &table, DhConvention::Standard).unwrap();
    let li_han = robots::li_han_3dof();
    for q in [
        [0.0, 0.0, 0.0],
        [0.7, -0.4, 1.9],
        [-2.5, 2.0, -0.3],
        [PI, 1.0, FRAC_PI_2],
    ] {
        let q4 = [q[0], q[1], q[2], 0.0];
        let a = tip_position(&li_han, &q);
        let b = tip_position(&puma, &q4);
        assert!((a - b).norm() < 1e-12, "q = {q:?}: {a} vs {b}");
    }
}

#[test]
fn li_han_forearm_carries_the_wrist_mass_at_its_end() {
    let table = robots::li_han_3dof_dh();
    let link3 = &table[2].inertia;
    assert!((link3.mass - (4.8 + robots::LI_HAN_WRIST_MASS)).abs() < 1e-12);
    // COM along the forearm (x₃ points at the hand, the origin): the forearm's
    // own COM is 0.070 m from the elbow, the lumped 1.25 kg is at the hand.
    let l = robots::LI_HAN_LINK_LENGTH;
    let x_from_elbow = link3.com.x + l;
    let expected = (4.8 * 0.070 + robots::LI_HAN_WRIST_MASS * l) / (4.8 + 1.25);
    assert!((x_from_elbow - expected).abs() < 1e-12);
}

#[test]
fn every_builtin_by_name_and_unknown_names_are_typed_errors() {
    for name in BUILT_IN {
        let model = robots::by_name_or_path(name).unwrap();
        assert!(model.nv() >= 2, "{name}");
    }
    let err = robots::by_name_or_path("puma561").unwrap_err();
    let text = err.to_string();
    for name in BUILT_IN {
        assert!(text.contains(name), "error lists the built-ins: {text}");
    }
    assert!(matches!(err, ModelError::Invalid { .. }));
    // A path that does not exist is a file error naming it.
    let err = robots::by_name_or_path("no/such/robot.urdf").unwrap_err();
    assert!(err.to_string().contains("no/such/robot.urdf"), "{err}");
    // A URDF path loads.
    let ur5 = robots::by_name_or_path(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ur5.urdf")).unwrap();
    assert_eq!(ur5.nv(), 6);
}

#[test]
fn by_name_covers_every_builtin_and_rejects_others() {
    assert!(BUILT_IN.contains(&"ur5") && BUILT_IN.contains(&"panda"));
    for name in BUILT_IN {
        let model = robots::by_name(name).unwrap();
        assert_eq!(model, robots::by_name_or_path(name).unwrap(), "{name}");
    }
    assert_eq!(robots::by_name("puma560").unwrap(), robots::puma560());
    assert_eq!(robots::by_name("stanford").unwrap(), robots::stanford());
    assert_eq!(robots::by_name("li_han_3dof").unwrap(), robots::li_han_3dof());
    assert_eq!(robots::by_name("ur5").unwrap(), robots::ur5());
    assert_eq!(robots::by_name("panda").unwrap(), robots::panda());
    // A path is not a name.
    let err = robots::by_name("urdf/ur5.urdf").unwrap_err();
    assert!(matches!(err, ModelError::Invalid { .. }), "{err:?}");
}

/// The embedded URDFs are the bundled files: same model as loading the
/// file (the embedded ones have their documented tips).
#[test]
fn embedded_ur5_and_panda_equal_the_file_loaded_models() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let ur5 = Model::from_urdf_file(format!("{dir}/urdf/ur5.urdf")).unwrap();
    assert_eq!(ur5.frames()[ur5.tip()].name, "tool0", "the file's default tip");
    assert_eq!(robots::ur5(), ur5);
    let panda = Model::from_urdf_file(format!("{dir}/urdf/panda.urdf"))
        .unwrap()
        .with_tip("panda_hand")
        .unwrap();
    assert_eq!(robots::panda(), panda);
    assert_eq!(robots::ur5().nv(), 6);
    assert_eq!(robots::panda().nv(), 9);
    // And the text itself is the file's.
    assert_eq!(
        robots::UR5_URDF,
        std::fs::read_to_string(format!("{dir}/urdf/ur5.urdf")).unwrap()
    );
    assert_eq!(
        robots::PANDA_URDF,
        std::fs::read_to_string(format!("{dir}/urdf/panda.urdf")).unwrap()
    );
}

#[test]
fn planar_2r_rejects_bad_parameters() {
    assert!(robots::try_planar_2r(0.0, 1.0, 1.0, 1.0).is_err());
    assert!(robots::try_planar_2r(1.0, f64::NAN, 1.0, 1.0).is_err());
    assert!(robots::try_planar_2r(1.0, 1.0, -1.0, 1.0).is_err());
    assert!(robots::try_planar_2r(1.0, 1.0, 1.0, f64::INFINITY).is_err());
}
