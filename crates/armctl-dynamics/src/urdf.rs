//! URDF loading via `urdf-rs` (whose types never leave this module).
//!
//! Joint order is depth-first from the root link, children in file order
//! (Pinocchio's order). Fixed joints are merged: the child link becomes a
//! frame of the parent body and its inertia is added to that body. Links
//! without `<inertial>` are massless and reported in [`Model::warnings`].
//! Errors name the file, the element and, when it can be found in the text,
//! the line.

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::builder::ModelBuilder;
use crate::error::{Location, ModelError};
use crate::model::{Inertia, JointLimits, JointType, Model};

impl Model {
    /// Loads a URDF file.
    pub fn from_urdf_file(path: impl AsRef<std::path::Path>) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        load(&text, Some(&file))
    }

    /// Loads a URDF document from a string.
    pub fn from_urdf_str(urdf: &str) -> Result<Model, ModelError> {
        load(urdf, None)
    }
}

fn pose_to_isometry(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z
    // (R = Rz(yaw) Ry(pitch) Rx(roll)), which is nalgebra's from_euler_angles.
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// 1-based line of the start tag `<element ... name="name" ...>` in `text`.
pub(crate) fn find_line(text: &str, element: &str, name: &str) -> Option<usize> {
    let open = format!("<{element}");
    let dq = format!("name=\"{name}\"");
    let sq = format!("name='{name}'");
    let mut from = 0;
    while let Some(off) = text[from..].find(&open) {
        let start = from + off;
        let after = start + open.len();
        // The tag name must end here (`<link` is not `<linkage`).
        let next = text[after..].chars().next();
        let tag_end = text[after..].find('>').map(|e| after + e).unwrap_or(text.len());
        if matches!(next, Some(c) if c.is_whitespace() || c == '>' || c == '/') {
            let tag = &text[start..tag_end];
            if tag.contains(&dq) || tag.contains(&sq) {
                return Some(text[..start].matches('\n').count() + 1);
            }
        }
        from = after;
    }
    None
}

/// True if the `<link name="name">` element has an `<inertial>` child.
fn link_has_inertial(text: &str, name: &str) -> bool {
    element_has_child(text, "link", name, "<inertial")
}

/// True if the first `<element name="name">` in `text` contains `child`
/// (true when the element cannot be located: then nothing is reported).
fn element_has_child(text: &str, element: &str, name: &str, child: &str) -> bool {
    let Some(line) = find_line(text, element, name) else {
        return true;
    };
    let start = text
        .split_inclusive('\n')
        .take(line - 1)
        .map(str::len)
        .sum::<usize>();
    let rest = &text[start..];
    let open = format!("<{element}");
    let Some(tag_start) = rest.find(&open) else {
        return true;
    };
    let rest = &rest[tag_start..];
    let Some(tag_end) = rest.find('>') else {
        return true;
    };
    if rest[..tag_end].ends_with('/') {
        return false;
    }
    let close = format!("</{element}>");
    let body_end = rest.find(&close).unwrap_or(rest.len());
    rest[..body_end].contains(child)
}

fn link_inertia(l: &urdf_rs::Link) -> Result<Inertia, ModelError> {
    let i = &l.inertial;
    let bad = |what: String| ModelError::invalid("link", &l.name, what);
    if !finite3(&i.origin.xyz.0) || !finite3(&i.origin.rpy.0) {
        return Err(bad("<inertial><origin> is not finite".into()));
    }
    let m = i.mass.value;
    if !m.is_finite() {
        return Err(bad(format!("mass {m} is not finite")));
    }
    if m < 0.0 {
        return Err(bad(format!("negative mass {m} kg")));
    }
    let t = &i.inertia;
    let ic = Matrix3::new(
        t.ixx, t.ixy, t.ixz, //
        t.ixy, t.iyy, t.iyz, //
        t.ixz, t.iyz, t.izz,
    );
    let pose = pose_to_isometry(&i.origin);
    let r = pose.rotation.to_rotation_matrix();
    let inertia = Inertia {
        mass: m,
        com: pose.translation.vector,
        inertia_com: r.matrix() * ic * r.matrix().transpose(),
    };
    // Validate in the file's own axes (the rotation does not change validity).
    Inertia {
        inertia_com: ic,
        ..inertia
    }
    .validate()
    .map_err(|e| ModelError::inertia("link", &l.name, e))?;
    Ok(inertia)
}

fn load(text: &str, file: Option<&str>) -> Result<Model, ModelError> {
    build(text).map_err(|mut e| {
        if let ModelError::Parse { file: f, .. } = &mut e {
            *f = file.map(str::to_string);
        }
        if let Some(at) = e.location_mut() {
            at.file = file.map(str::to_string);
            if at.line.is_none() {
                let element = if at.element == "inertial" {
                    "link"
                } else {
                    &at.element
                };
                at.line = find_line(text, element, &at.name);
            }
        }
        e
    })
}

fn build(text: &str) -> Result<Model, ModelError> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| ModelError::Parse {
        file: None,
        message: e.to_string(),
    })?;
    let mut links: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if links.insert(l.name.as_str(), i).is_some() {
            return Err(ModelError::topology("link", &l.name, "duplicate link name"));
        }
    }
    if robot.links.is_empty() {
        return Err(ModelError::topology("robot", &robot.name, "no <link> elements"));
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    let mut joint_names: HashMap<&str, ()> = HashMap::new();
    for (ji, j) in robot.joints.iter().enumerate() {
        if joint_names.insert(j.name.as_str(), ()).is_some() {
            return Err(ModelError::topology("joint", &j.name, "duplicate joint name"));
        }
        match j.joint_type {
            urdf_rs::JointType::Floating | urdf_rs::JointType::Planar | urdf_rs::JointType::Spherical => {
                let joint_type = format!("{:?}", j.joint_type).to_lowercase();
                return Err(ModelError::UnsupportedJoint {
                    at: Location {
                        element: "joint".into(),
                        name: j.name.clone(),
                        ..Location::default()
                    },
                    joint_type,
                });
            }
            _ => {}
        }
        let Some(&p) = links.get(j.parent.link.as_str()) else {
            return Err(ModelError::topology(
                "joint",
                &j.name,
                format!("parent link '{}' does not exist", j.parent.link),
            ));
        };
        let Some(&c) = links.get(j.child.link.as_str()) else {
            return Err(ModelError::topology(
                "joint",
                &j.name,
                format!("child link '{}' does not exist", j.child.link),
            ));
        };
        if let Some(other) = parent_joint[c] {
            return Err(ModelError::topology(
                "joint",
                &j.name,
                format!(
                    "link '{}' already has parent joint '{}' (a loop or a link with two parents)",
                    j.child.link, robot.joints[other].name
                ),
            ));
        }
        parent_joint[c] = Some(ji);
        children[p].push(ji);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    if roots.len() != 1 {
        let names: Vec<&str> = roots.iter().map(|&i| robot.links[i].name.as_str()).collect();
        return Err(if roots.is_empty() {
            ModelError::topology("robot", &robot.name, "no root link: the joints form a loop")
        } else {
            ModelError::topology(
                "link",
                names[1],
                format!(
                    "several root links ({}): the model must be one tree",
                    names.join(", ")
                ),
            )
        });
    }
    let root = roots[0];
    let mut b = ModelBuilder::new(&robot.name);
    let mut visited = vec![false; robot.links.len()];
    // (link, body it belongs to, pose of the link in that body)
    // Pending joints: (joint, body of its parent link, pose of that link in the body).
    let mut stack: Vec<(usize, Option<usize>, Isometry3<f64>)> = Vec::new();
    let root_link = &robot.links[root];
    if !link_has_inertial(text, &root_link.name) {
        b.warn(format!(
            "link '{}' has no <inertial>: treated as massless",
            root_link.name
        ));
    }
    b.add_fixed_frame(
        &root_link.name,
        None,
        Isometry3::identity(),
        link_inertia(root_link)?,
    )?;
    visited[root] = true;
    // Children in file order: push in reverse so the first pops first (depth-first).
    for &ji in children[root].iter().rev() {
        stack.push((ji, None, Isometry3::identity()));
    }
    while let Some((ji, body, pose)) = stack.pop() {
        let j = &robot.joints[ji];
        let c = links[j.child.link.as_str()];
        let child = &robot.links[c];
        visited[c] = true;
        if !finite3(&j.origin.xyz.0) || !finite3(&j.origin.rpy.0) {
            return Err(ModelError::invalid("joint", &j.name, "<origin> is not finite"));
        }
        let placement = pose * pose_to_isometry(&j.origin);
        let inertia = link_inertia(child)?;
        if !link_has_inertial(text, &child.name) {
            b.warn(format!(
                "link '{}' has no <inertial>: treated as massless",
                child.name
            ));
        }
        let (child_body, child_pose) = match j.joint_type {
            urdf_rs::JointType::Fixed => {
                b.add_fixed_frame(&child.name, body, placement, inertia)?;
                (body, placement)
            }
            _ => {
                let a = Vector3::from(j.axis.xyz.0);
                if !finite3(&j.axis.xyz.0) || a.norm() < 1e-12 {
                    return Err(ModelError::invalid(
                        "joint",
                        &j.name,
                        format!("<axis xyz> {:?} has zero length or is not finite", j.axis.xyz.0),
                    ));
                }
                let axis = Unit::new_normalize(a);
                let bounded = if element_has_child(text, "joint", &j.name, "<limit") {
                    JointLimits {
                        lower: j.limit.lower,
                        upper: j.limit.upper,
                        velocity: j.limit.velocity,
                        effort: j.limit.effort,
                    }
                } else {
                    // urdf-rs would read 0..0 with zero effort and velocity.
                    if j.joint_type != urdf_rs::JointType::Continuous {
                        b.warn(format!("joint '{}' has no <limit>: treated as unlimited", j.name));
                    }
                    JointLimits::unlimited()
                };
                let (joint_type, limits) = match j.joint_type {
                    urdf_rs::JointType::Prismatic => (JointType::Prismatic { axis }, bounded),
                    urdf_rs::JointType::Revolute => (JointType::Revolute { axis }, bounded),
                    _ => (
                        JointType::Revolute { axis },
                        JointLimits {
                            lower: f64::NEG_INFINITY,
                            upper: f64::INFINITY,
                            ..bounded
                        },
                    ),
                };
                let idx = b.add_joint(&j.name, body, joint_type, placement, limits, &child.name, inertia)?;
                (Some(idx), Isometry3::identity())
            }
        };
        for &jc in children[c].iter().rev() {
            stack.push((jc, child_body, child_pose));
        }
    }
    if let Some(i) = visited.iter().position(|v| !v) {
        return Err(ModelError::topology(
            "link",
            &robot.links[i].name,
            "not connected to the root link (the joints form a loop)",
        ));
    }
    b.build()
}
