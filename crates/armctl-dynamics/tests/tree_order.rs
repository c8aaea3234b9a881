//! Joint order on a branching URDF is depth-first from the root with
//! children in file order (Pinocchio's order), not breadth-first; every link
//! is a frame; frame poses stay right whichever kernel ran kinematics last.

use armctl_dynamics::{
    crba, forward_kinematics, frame_jacobian, frame_pose, frame_position, Model, ReferenceFrame,
};

const INERTIAL: &str = r#"<inertial><origin xyz="0.05 0 0"/><mass value="1"/>
  <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn tree() -> String {
    let link = |n: &str| format!("<link name=\"{n}\">{INERTIAL}</link>\n");
    let joint = |n: &str, p: &str, c: &str, kind: &str| {
        format!(
            "<joint name=\"{n}\" type=\"{kind}\"><parent link=\"{p}\"/><child link=\"{c}\"/>\
             <origin xyz=\"0.1 0 0.2\" rpy=\"0.1 0.2 0.3\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n"
        )
    };
    let mut s = String::from("<robot name=\"tree\"><link name=\"root\"/>\n");
    for l in ["a1", "a2", "b1", "b2", "afix", "c1"] {
        s += &link(l);
    }
    // File order: root's children a1 then b1; a1's child a2; fixed afix under a1
    // carries c1. Depth-first: a1, a2, c1, b1, b2. Breadth-first would give
    // a1, b1, a2, c1, b2.
    s += &joint("ja1", "root", "a1", "revolute");
    s += &joint("jb1", "root", "b1", "revolute");
    s += &joint("ja2", "a1", "a2", "revolute");
    s += &joint("jb2", "b1", "b2", "continuous");
    s += &joint("jafix", "a1", "afix", "fixed");
    s += &joint("jc1", "afix", "c1", "prismatic");
    s + "</robot>"
}

#[test]
fn depth_first_children_in_file_order() {
    let m = Model::from_urdf_str(&tree()).unwrap();
    let names: Vec<&str> = m.joint_names().collect();
    assert_eq!(names, ["ja1", "ja2", "jc1", "jb1", "jb2"]);
    let parents: Vec<Option<usize>> = m.joints().iter().map(|j| j.parent).collect();
    assert_eq!(parents, [None, Some(0), Some(0), None, Some(3)]);
    // Every link is a frame; the merged one sits on body a1.
    for l in ["root", "a1", "a2", "b1", "b2", "afix", "c1"] {
        m.frame_id(l).unwrap();
    }
    assert_eq!(m.frames()[m.frame_id("afix").unwrap()].parent, Some(0));
    // afix's mass is merged into a1's body.
    assert!((m.joints()[0].inertia.mass - 2.0).abs() < 1e-12);
    assert!(!m.is_serial_chain());
    // Default tip: deepest body, last frame → b2 (depth 2, after c1 and a2).
    assert_eq!(m.frames()[m.tip()].name, "b2");
    // M has zeros between branches.
    let mut d = m.data();
    let q = [0.3, -0.2, 0.1, 0.5, -0.4];
    let mm = crba(&m, &mut d, &q).unwrap();
    for (i, j) in [(3, 0), (3, 1), (3, 2), (4, 0), (4, 1), (4, 2), (2, 1)] {
        assert_eq!(mm[(i, j)], 0.0);
        assert_eq!(mm[(j, i)], 0.0);
    }
}

#[test]
fn frame_pose_follows_the_last_kinematics_pass() {
    let m = Model::from_urdf_str(&tree()).unwrap();
    let mut d = m.data();
    let c1 = m.frame_id("c1").unwrap();
    let q1 = [0.3, -0.2, 0.1, 0.5, -0.4];
    let q2 = [-1.0, 0.7, 0.05, 2.0, 1.5];
    forward_kinematics(&m, &mut d, &q1).unwrap();
    let p1 = frame_pose(&m, &d, c1).unwrap();
    frame_jacobian(&m, &mut d, &q2, c1, ReferenceFrame::Local).unwrap();
    let p2 = frame_pose(&m, &d, c1).unwrap();
    assert!((p1.translation.vector - p2.translation.vector).norm() > 1e-3);
    forward_kinematics(&m, &mut d, &q2).unwrap();
    let p2b = frame_pose(&m, &d, c1).unwrap();
    assert!((p2.translation.vector - p2b.translation.vector).norm() < 1e-14);
    assert!(p2.rotation.angle_to(&p2b.rotation) < 1e-12);
    assert!((frame_position(&m, &d, c1).unwrap() - p2b.translation.vector).norm() < 1e-15);
}
