//! Loading a serial chain from a Denavit–Hartenberg table, standard (distal,
//! RTB `DHRobot`) or modified (proximal, Craig, RTB `RevoluteMDH`).
//!
//! Standard DH: joint i moves frame i with `Rz(θ) Tz(d) Tx(a) Rx(α)` from
//! frame i−1. The body frame of joint i is frame i−1 turned by `Rz(θ)` (so
//! the joint axis is the body's z axis, the fast case); the DH link frame i
//! is a fixed frame on that body, and the link inertia (RTB convention:
//! about the centre of mass `r`, in link frame i axes) is merged from it.
//!
//! Modified DH: frame i = frame i−1 · `Rx(α) Tx(a) Rz(θ) Tz(d)`; the body
//! frame is link frame i itself.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::builder::ModelBuilder;
use crate::error::{Location, ModelError};
use crate::model::{Inertia, JointLimits, JointType, Model};

/// DH convention of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH, as in Corke's `DHRobot`/`RevoluteDH`.
    Standard,
    /// Modified (proximal, Craig) DH, as in Corke's `RevoluteMDH`.
    Modified,
}

/// One row of a DH table plus the link's rigid-body data.
#[derive(Debug, Clone, PartialEq)]
pub struct DhLink {
    /// Link (and joint) name.
    pub name: String,
    /// Revolute (θ is the variable) or prismatic (d is the variable).
    pub prismatic: bool,
    /// Link length a (m).
    pub a: f64,
    /// Link twist α (rad).
    pub alpha: f64,
    /// Link offset d (m); for a prismatic joint, added to the joint variable.
    pub d: f64,
    /// Joint angle offset θ₀ (rad); for a prismatic joint, the constant θ.
    pub theta_offset: f64,
    /// Joint limits.
    pub limits: JointLimits,
    /// Inertia in the link frame (DH frame i), as in RTB.
    pub inertia: Inertia,
}

fn rz(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), t),
    )
}
fn rx(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), t),
    )
}
fn tz(d: f64) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, d)
}
fn tx(a: f64) -> Isometry3<f64> {
    Isometry3::translation(a, 0.0, 0.0)
}

impl Model {
    /// Builds from a DH table; the tip frame is the last link frame.
    ///
    /// Frames: `base` (frame 0), and per row the link frame `name` (DH frame
    /// i); standard DH also adds the joint's body frame `name_joint`.
    pub fn from_dh(name: &str, links: &[DhLink], convention: DhConvention) -> Result<Model, ModelError> {
        if links.is_empty() {
            return Err(ModelError::Invalid {
                what: format!("DH table of '{name}' has no rows"),
            });
        }
        let mut b = ModelBuilder::new(name);
        b.add_fixed_frame("base", None, Isometry3::identity(), Inertia::zero())?;
        let mut parent = None;
        // Constant transform from the previous body frame to the next joint.
        let mut rest = Isometry3::identity();
        for (i, l) in links.iter().enumerate() {
            let row = |what: String| ModelError::InvalidElement {
                at: Location {
                    element: "dh row".into(),
                    name: format!("{} ({})", i + 1, l.name),
                    ..Location::default()
                },
                what,
            };
            if ![l.a, l.alpha, l.d, l.theta_offset].iter().all(|x| x.is_finite()) {
                return Err(row("a, alpha, d and theta_offset must be finite".into()));
            }
            let jname = if l.name.is_empty() {
                format!("joint{}", i + 1)
            } else {
                l.name.clone()
            };
            let lname = if l.name.is_empty() {
                format!("link{}", i + 1)
            } else {
                l.name.clone()
            };
            let jt = if l.prismatic {
                JointType::prismatic_z()
            } else {
                JointType::revolute_z()
            };
            let j = match convention {
                DhConvention::Standard => {
                    let placement = if l.prismatic {
                        rest * rz(l.theta_offset) * tz(l.d)
                    } else {
                        rest * rz(l.theta_offset)
                    };
                    let j = b.add_joint(
                        &jname,
                        parent,
                        jt,
                        placement,
                        l.limits,
                        &format!("{lname}_joint"),
                        Inertia::zero(),
                    )?;
                    let to_link = if l.prismatic {
                        tx(l.a) * rx(l.alpha)
                    } else {
                        tz(l.d) * tx(l.a) * rx(l.alpha)
                    };
                    b.add_fixed_frame(&lname, Some(j), to_link, l.inertia)?;
                    rest = to_link;
                    j
                }
                DhConvention::Modified => {
                    let placement = rest * rx(l.alpha) * tx(l.a) * rz(l.theta_offset) * tz(l.d);
                    b.add_joint(&jname, parent, jt, placement, l.limits, &lname, l.inertia)?
                }
            };
            parent = Some(j);
        }
        b.build()
    }
}
