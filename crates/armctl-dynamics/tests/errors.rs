//! Every bad input gets a typed error naming the element (file, line, link or
//! joint) or the argument (name, index, joint) — never a panic or a NaN.

mod common;

use armctl_dynamics::{
    aba, crba, forward_kinematics, frame_jacobian, frame_pose, gravity, rnea, rnea_with_wrench, DhConvention,
    DhLink, DynamicsError, Inertia, JointLimits, Model, ModelError, ReferenceFrame,
};
use nalgebra::{Vector3, Vector6};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

/// A two-joint chain; `link2` and `j2` are the parts the tests mutate.
fn urdf(link2_inertial: &str, j2_type: &str, j2_axis: &str, extra: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="test">
  <link name="base"/>
  <link name="link1">
    {INERTIAL}
  </link>
  <link name="link2">
    {link2_inertial}
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="{j2_type}">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="{j2_axis}"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
{extra}
</robot>
"#
    )
}

fn err_of(text: &str) -> ModelError {
    Model::from_urdf_str(text).expect_err("expected an error")
}

fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).unwrap()].matches('\n').count() + 1
}

#[test]
fn valid_template_loads_and_warns_about_missing_inertial() {
    let text = urdf(INERTIAL, "revolute", "0 1 0", "");
    let m = Model::from_urdf_str(&text).unwrap();
    assert_eq!(m.nv(), 2);
    assert_eq!(m.frames()[m.tip()].name, "link2");
    // `base` has no <inertial>.
    assert_eq!(m.warnings().len(), 1, "{:?}", m.warnings());
    assert!(m.warnings()[0].contains("'base'"));
}

#[test]
fn missing_limit_is_unlimited_with_a_warning() {
    let text = urdf(INERTIAL, "revolute", "0 1 0", "").replacen(
        r#"<limit lower="-3" upper="3" effort="10" velocity="2"/>"#,
        "",
        1,
    );
    let m = Model::from_urdf_str(&text).unwrap();
    assert_eq!(m.joints()[0].limits, JointLimits::unlimited());
    assert_eq!(m.joints()[1].limits.upper, 3.0);
    assert!(
        m.warnings().iter().any(|w| w.contains("'j1' has no <limit>")),
        "{:?}",
        m.warnings()
    );
    // A continuous joint needs no limit and gets no warning.
    let text = text.replacen(r#"type="revolute""#, r#"type="continuous""#, 1);
    let m = Model::from_urdf_str(&text).unwrap();
    assert!(!m.warnings().iter().any(|w| w.contains("<limit>")));
}

#[test]
fn negative_mass_names_link_and_line() {
    let bad = INERTIAL.replace("value=\"1.0\"", "value=\"-2.0\"");
    let text = urdf(&bad, "revolute", "0 1 0", "");
    let e = err_of(&text);
    let at = e.location().unwrap();
    assert_eq!((at.element.as_str(), at.name.as_str()), ("link", "link2"));
    assert_eq!(at.line, Some(line_of(&text, "<link name=\"link2\"")));
    let msg = e.to_string();
    assert!(
        msg.contains("negative mass") && msg.contains("link 'link2'"),
        "{msg}"
    );
}

#[test]
fn inertia_not_positive_definite() {
    let bad = INERTIAL.replace("iyy=\"0.01\"", "iyy=\"-0.01\"");
    let e = err_of(&urdf(&bad, "revolute", "0 1 0", ""));
    match &e {
        ModelError::InvalidInertia { at, source } => {
            assert_eq!((at.element.as_str(), at.name.as_str()), ("link", "link2"));
            assert!(matches!(
                source.as_ref(),
                armctl_dynamics::InertiaError::NotPositive { .. }
            ));
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("positive-definite"), "{e}");
    // The inertia problem is the error's source (for error-chain reporting).
    let source = std::error::Error::source(&e).expect("source");
    assert!(source.to_string().contains("positive-definite"), "{source}");
}

#[test]
fn inertia_violates_triangle_inequality() {
    let bad = INERTIAL.replace("izz=\"0.01\"", "izz=\"0.05\"");
    let e = err_of(&urdf(&bad, "revolute", "0 1 0", ""));
    assert!(e.to_string().contains("triangle"), "{e}");
}

#[test]
fn unsupported_joint_types() {
    for t in ["floating", "planar"] {
        let e = err_of(&urdf(INERTIAL, t, "0 1 0", ""));
        match &e {
            ModelError::UnsupportedJoint { at, joint_type } => {
                assert_eq!(at.name, "j2");
                assert_eq!(joint_type, t);
                assert!(at.line.is_some());
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("unsupported"));
    }
    // An unknown type string is a parse error, not a panic.
    let e = err_of(&urdf(INERTIAL, "helical", "0 1 0", ""));
    assert!(matches!(e, ModelError::Parse { .. }), "{e:?}");
}

#[test]
fn zero_length_axis() {
    let e = err_of(&urdf(INERTIAL, "revolute", "0 0 0", ""));
    let at = e.location().unwrap();
    assert_eq!(at.name, "j2");
    assert!(e.to_string().contains("zero length"));
}

#[test]
fn loops_and_several_roots() {
    let cycle = r#"<joint name="j3" type="fixed"><parent link="link2"/><child link="link1"/></joint>"#;
    let e = err_of(&urdf(INERTIAL, "revolute", "0 1 0", cycle));
    assert!(matches!(e, ModelError::Topology { .. }), "{e:?}");
    assert!(e.to_string().contains("j3"));
    let orphan = r#"<link name="floating_part"/>"#;
    let e = err_of(&urdf(INERTIAL, "revolute", "0 1 0", orphan));
    assert!(e.to_string().contains("several root links"), "{e}");
    let unknown = r#"<joint name="j3" type="fixed"><parent link="nowhere"/><child link="base"/></joint>"#;
    let e = err_of(&urdf(INERTIAL, "revolute", "0 1 0", unknown));
    assert!(e.to_string().contains("'nowhere' does not exist"), "{e}");
}

#[test]
fn massless_movable_subtree() {
    let e = err_of(&urdf("", "revolute", "0 1 0", ""));
    match &e {
        ModelError::MasslessSubtree { at } => assert_eq!(at.name, "j2"),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("singular"));
}

#[test]
fn unknown_tip_link() {
    let m = common::ur5();
    let e = m.with_tip("no_such_link").unwrap_err();
    assert!(matches!(e, ModelError::UnknownFrame { .. }));
    assert!(e.to_string().contains("no_such_link"));
}

#[test]
fn parse_and_io_errors() {
    let e = err_of("<robot name='x'><link name='a'>");
    assert!(matches!(e, ModelError::Parse { .. }));
    let e = Model::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(matches!(e, ModelError::Io { .. }));
    assert!(e.to_string().contains("/nonexistent/robot.urdf"));
}

#[test]
fn errors_from_a_file_name_the_file() {
    let dir = std::env::temp_dir().join(format!("armctl-dyn-err-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.urdf");
    let bad = INERTIAL.replace("value=\"1.0\"", "value=\"-2.0\"");
    let text = urdf(&bad, "revolute", "0 1 0", "");
    std::fs::write(&path, &text).unwrap();
    let e = Model::from_urdf_file(&path).unwrap_err();
    let msg = e.to_string();
    let line = line_of(&text, "<link name=\"link2\"");
    assert!(
        msg.starts_with(&format!("{}:{line}: link 'link2'", path.display())),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dh_errors() {
    assert!(Model::from_dh("empty", &[], DhConvention::Standard).is_err());
    let row = DhLink {
        name: "l1".into(),
        prismatic: false,
        a: f64::NAN,
        alpha: 0.0,
        d: 0.0,
        theta_offset: 0.0,
        limits: JointLimits::unlimited(),
        inertia: Inertia::point_mass(1.0, Vector3::new(0.1, 0.0, 0.0)),
    };
    let e = Model::from_dh("bad", std::slice::from_ref(&row), DhConvention::Standard).unwrap_err();
    assert!(e.to_string().contains("dh row"), "{e}");
    let massless = DhLink {
        a: 0.3,
        inertia: Inertia::zero(),
        ..row
    };
    let e = Model::from_dh("bad", &[massless], DhConvention::Modified).unwrap_err();
    assert!(matches!(e, ModelError::MasslessSubtree { .. }));
}

#[test]
fn state_errors_name_argument_index_and_joint() {
    let m = common::ur5();
    let mut d = m.data();
    let ok = [0.1; 6];
    let short = [0.1; 5];
    let e = rnea(&m, &mut d, &short, &ok, &ok).unwrap_err();
    assert_eq!(
        e,
        DynamicsError::DimensionMismatch {
            argument: "q",
            expected: 6,
            got: 5
        }
    );
    assert!(matches!(
        rnea(&m, &mut d, &ok, &short, &ok),
        Err(DynamicsError::DimensionMismatch { argument: "qd", .. })
    ));
    assert!(matches!(
        rnea(&m, &mut d, &ok, &ok, &short),
        Err(DynamicsError::DimensionMismatch { argument: "qdd", .. })
    ));
    assert!(matches!(
        aba(&m, &mut d, &ok, &ok, &short),
        Err(DynamicsError::DimensionMismatch { argument: "tau", .. })
    ));
    let mut bad = ok;
    bad[2] = f64::NAN;
    let e = crba(&m, &mut d, &bad).unwrap_err();
    assert_eq!(
        e,
        DynamicsError::NonFinite {
            argument: "q",
            index: 2,
            joint: "elbow_joint".into()
        }
    );
    assert!(e.to_string().contains("elbow_joint"));
    bad[2] = f64::INFINITY;
    assert!(matches!(
        aba(&m, &mut d, &ok, &bad, &ok),
        Err(DynamicsError::NonFinite {
            argument: "qd",
            index: 2,
            ..
        })
    ));
    assert!(matches!(
        gravity(&m, &mut d, &bad),
        Err(DynamicsError::NonFinite { .. })
    ));
    assert!(matches!(
        frame_jacobian(&m, &mut d, &ok, 999, ReferenceFrame::Local),
        Err(DynamicsError::UnknownFrame { id: 999 })
    ));
    forward_kinematics(&m, &mut d, &ok).unwrap();
    assert!(frame_pose(&m, &d, 999).is_err());
    let w = Vector6::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        rnea_with_wrench(&m, &mut d, &ok, &ok, &ok, m.tip(), &w),
        Err(DynamicsError::NonFiniteWrench { index: 1 })
    ));
    // A workspace of another model is refused, not indexed out of bounds.
    let p = common::panda();
    let mut dp = p.data();
    assert!(matches!(
        rnea(&m, &mut dp, &ok, &ok, &ok),
        Err(DynamicsError::DimensionMismatch { argument: "data", .. })
    ));
}

#[test]
fn payload_changes_gravity_and_rejects_bad_mass() {
    let m = common::ur5();
    let heavy = m.with_payload(2.0, Vector3::new(0.0, 0.0, 0.05)).unwrap();
    let q = [0.1, -0.8, 0.6, 0.2, 0.3, 0.0];
    let g0 = gravity(&m, &mut m.data(), &q).unwrap().clone();
    let g1 = gravity(&heavy, &mut heavy.data(), &q).unwrap().clone();
    assert!((g1[1] - g0[1]).abs() > 1.0);
    assert!((heavy.moving_mass() - m.moving_mass() - 2.0).abs() < 1e-12);
    // CRBA (world-frame inertias) and RNEA (body inertias) see the same payload.
    let mut d = heavy.data();
    let mm = crba(&heavy, &mut d, &q).unwrap().clone();
    let g = gravity(&heavy, &mut d, &q).unwrap().clone();
    for k in 0..6 {
        let mut e = [0.0; 6];
        e[k] = 1.0;
        let col = rnea(&heavy, &mut d, &q, &[0.0; 6], &e).unwrap() - &g;
        assert!((col - mm.column(k)).abs().max() < 1e-12);
    }
    assert!(m.with_payload(-1.0, Vector3::zeros()).is_err());
    assert!(m.with_payload(f64::NAN, Vector3::zeros()).is_err());
}
