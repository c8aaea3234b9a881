//! Writing a [`Model`] back to URDF (e.g. an identified model), in a form
//! armctl and Pinocchio load to the same kinematics and dynamics.
//!
//! Layout: the first base frame at the world origin is the root link (a
//! `world` link is added when there is none), carrying the base inertia;
//! the other base frames hang from it by fixed joints. Every moving body is a link named after the body, carrying
//! the body's whole inertia (fixed children merged, as the loader merged
//! them) as one `<inertial>` at its centre of mass (`rpy` 0, the full
//! tensor in body axes). Every other frame becomes a massless link on a
//! fixed joint (written with an explicit zero `<inertial>`, so reloading
//! warns about nothing). Joints keep name, type, axis, placement
//! (`xyz`, `rpy` = fixed-axis roll-pitch-yaw) and limits. Numbers are
//! written in Rust's shortest round-trip form, so values come back
//! bit-exactly; rotations come back to ~1e-16 through rpy.
//!
//! Conventions where URDF has no way to say "none": a revolute joint
//! without position limits is `continuous`; an unlimited prismatic range is
//! written as ±[`MAX_LENGTH`](crate::MAX_LENGTH); an infinite effort or
//! velocity limit as 1e9 (the loader reads those back as 1e9, not ∞). Visual
//! and collision geometry, `mimic` tags and gravity are not part of a
//! `Model`, so they are not written.

use std::fmt::Write as _;

use nalgebra::{Isometry3, Vector3};

use crate::error::ModelError;
use crate::inertia::Inertia;
use crate::model::{JointType, Model};

/// What an infinite effort or velocity limit is written as.
pub const URDF_UNLIMITED: f64 = 1e9;

impl Model {
    /// The model as a URDF document (see the module notes for the layout).
    pub fn to_urdf(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "<?xml version=\"1.0\"?>");
        let _ = writeln!(
            s,
            "<!-- written by armctl-dynamics {} from model '{}' -->",
            env!("CARGO_PKG_VERSION"),
            xml(&self.name)
        );
        let _ = writeln!(s, "<robot name=\"{}\">", xml(&self.name));
        // The root link is the world frame: the first base frame if it sits
        // at the world origin, else an added `world` link.
        let root_frame = (0..self.frames.len()).find(|&f| {
            let fr = &self.frames[f];
            fr.parent.is_none() && fr.placement == Isometry3::identity()
        });
        let root = match root_frame {
            Some(f) => self.frames[f].name.clone(),
            None => unique_name(self, "world"),
        };
        write_link(&mut s, &root, Some(&self.base_inertia));
        let body_frame = |k: usize| self.body_names[k].as_str();
        for (k, joint) in self.joints.iter().enumerate() {
            write_link(&mut s, body_frame(k), Some(&joint.inertia));
            let parent = joint.parent.map_or(root.as_str(), body_frame);
            let (kind, axis) = match joint.joint_type {
                JointType::Revolute { axis }
                    if joint.limits.lower.is_finite() || joint.limits.upper.is_finite() =>
                {
                    ("revolute", axis)
                }
                JointType::Revolute { axis } => ("continuous", axis),
                JointType::Prismatic { axis } => ("prismatic", axis),
            };
            let _ = writeln!(s, "  <joint name=\"{}\" type=\"{kind}\">", xml(&joint.name));
            write_origin(&mut s, &joint.placement);
            let _ = writeln!(s, "    <parent link=\"{}\"/>", xml(parent));
            let _ = writeln!(s, "    <child link=\"{}\"/>", xml(body_frame(k)));
            let _ = writeln!(
                s,
                "    <axis xyz=\"{} {} {}\"/>",
                Num(axis.x),
                Num(axis.y),
                Num(axis.z)
            );
            let l = &joint.limits;
            let finite = |x: f64| if x.is_finite() { x } else { URDF_UNLIMITED };
            let (effort, velocity) = (finite(l.effort), finite(l.velocity));
            if kind == "continuous" {
                if l.effort.is_finite() || l.velocity.is_finite() {
                    let _ = writeln!(
                        s,
                        "    <limit effort=\"{}\" velocity=\"{}\"/>",
                        Num(effort),
                        Num(velocity)
                    );
                }
            } else {
                let bound = |x: f64, sign: f64| {
                    if x.is_finite() {
                        x
                    } else {
                        sign * crate::inertia::MAX_LENGTH
                    }
                };
                let _ = writeln!(
                    s,
                    "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
                    Num(bound(l.lower, -1.0)),
                    Num(bound(l.upper, 1.0)),
                    Num(effort),
                    Num(velocity)
                );
            }
            let _ = writeln!(s, "  </joint>");
        }
        for (f, frame) in self.frames.iter().enumerate() {
            let is_body = frame.parent.is_some_and(|k| self.body_names[k] == frame.name);
            if is_body || root_frame == Some(f) {
                continue;
            }
            write_link(&mut s, &frame.name, None);
            let parent = frame.parent.map_or(root.as_str(), body_frame);
            let mut joint_name = format!("{}_fixed", frame.name);
            while self.joints.iter().any(|j| j.name == joint_name) {
                joint_name.push('_');
            }
            let _ = writeln!(s, "  <joint name=\"{}\" type=\"fixed\">", xml(&joint_name));
            write_origin(&mut s, &frame.placement);
            let _ = writeln!(s, "    <parent link=\"{}\"/>", xml(parent));
            let _ = writeln!(s, "    <child link=\"{}\"/>", xml(&frame.name));
            let _ = writeln!(s, "  </joint>");
        }
        let _ = writeln!(s, "</robot>");
        s
    }

    /// Writes [`Model::to_urdf`] to `path`.
    pub fn write_urdf(&self, path: impl AsRef<std::path::Path>) -> Result<(), ModelError> {
        let path = path.as_ref();
        std::fs::write(path, self.to_urdf()).map_err(|e| ModelError::Io {
            file: path.display().to_string(),
            message: e.to_string(),
        })
    }
}

/// A link name not used by any frame (for the added root).
fn unique_name(model: &Model, base: &str) -> String {
    let mut name = base.to_string();
    while model.frames.iter().any(|f| f.name == name) {
        name.push('_');
    }
    name
}

fn write_link(s: &mut String, name: &str, inertia: Option<&Inertia>) {
    let zero = Inertia::zero();
    let i = inertia.unwrap_or(&zero);
    let c = &i.com;
    let t = &i.inertia_com;
    let _ = writeln!(s, "  <link name=\"{}\">", xml(name));
    let _ = writeln!(s, "    <inertial>");
    let _ = writeln!(
        s,
        "      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
        Num(c.x),
        Num(c.y),
        Num(c.z)
    );
    let _ = writeln!(s, "      <mass value=\"{}\"/>", Num(i.mass));
    let _ = writeln!(
        s,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
        Num(t[(0, 0)]),
        Num(t[(0, 1)]),
        Num(t[(0, 2)]),
        Num(t[(1, 1)]),
        Num(t[(1, 2)]),
        Num(t[(2, 2)])
    );
    let _ = writeln!(s, "    </inertial>");
    let _ = writeln!(s, "  </link>");
}

fn write_origin(s: &mut String, pose: &Isometry3<f64>) {
    let p: Vector3<f64> = pose.translation.vector;
    let (r, pi, y) = rpy(pose.rotation.to_rotation_matrix().matrix());
    let _ = writeln!(
        s,
        "    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        Num(p.x),
        Num(p.y),
        Num(p.z),
        Num(r),
        Num(pi),
        Num(y)
    );
}

/// URDF roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)), accurate also
/// near pitch = ±π/2 (UR-style placements): pitch from atan2 (not asin),
/// yaw from the first column, and roll from what is left once yaw and
/// pitch are taken out, so the product is right even where roll and yaw
/// are individually ill-determined.
fn rpy(m: &nalgebra::Matrix3<f64>) -> (f64, f64, f64) {
    let pitch = (-m[(2, 0)]).atan2((m[(0, 0)] * m[(0, 0)] + m[(1, 0)] * m[(1, 0)]).sqrt());
    let yaw = if m[(1, 0)] == 0.0 && m[(0, 0)] == 0.0 {
        0.0
    } else {
        m[(1, 0)].atan2(m[(0, 0)])
    };
    let rest = nalgebra::Rotation3::from_euler_angles(0.0, pitch, yaw)
        .matrix()
        .transpose()
        * m;
    let roll = rest[(2, 1)].atan2(rest[(2, 2)]);
    (roll, pitch, yaw)
}

/// Shortest round-trip form, with −0 written as 0.
struct Num(f64);
impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0 == 0.0 {
            write!(f, "0")
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// Escapes the five XML special characters in attribute values.
fn xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}
