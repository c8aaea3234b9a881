//! [`ModelBuilder`]: assembles a tree joint by joint, merges fixed frames'
//! inertia into their parent bodies, validates, and freezes into a [`Model`].

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::canonical::canonicalise;
use crate::error::{Location, ModelError};
use crate::model::{
    Frame, FrameId, Inertia, Joint, JointIndex, JointLimits, JointModel, JointType, Model, NO_PARENT,
};
use crate::spatial::{mat3_mul, BodyInertia, Se3};

/// Builds a [`Model`] joint by joint (used by the URDF and DH loaders and
/// by users constructing robots in code).
///
/// Joints must be added parents first; the kernels expect depth-first order
/// (children after their parent), which the URDF loader produces.
#[derive(Debug, Clone, Default)]
pub struct ModelBuilder {
    name: String,
    gravity: Vector3<f64>,
    joints: Vec<Joint>,
    body_names: Vec<String>,
    frames: Vec<Frame>,
    /// Inertias merged into each body (body-frame), including the body's own.
    body_inertia: Vec<BodyInertia>,
    base_inertia: BodyInertia,
    warnings: Vec<String>,
}

impl ModelBuilder {
    /// An empty model with gravity (0, 0, −9.81) m/s².
    pub fn new(name: &str) -> Self {
        ModelBuilder {
            name: name.to_string(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            ..ModelBuilder::default()
        }
    }
    /// Sets gravity in the world frame.
    pub fn gravity(mut self, g: Vector3<f64>) -> Self {
        self.gravity = g;
        self
    }
    /// Records a non-fatal finding, reported by [`Model::warnings`].
    pub fn warn(&mut self, message: impl Into<String>) {
        self.warnings.push(message.into());
    }

    fn name_taken(&self, name: &str) -> bool {
        self.frames.iter().any(|f| f.name == name)
    }

    fn check_parent(&self, element: &str, name: &str, parent: Option<JointIndex>) -> Result<(), ModelError> {
        if let Some(p) = parent {
            if p >= self.joints.len() {
                return Err(ModelError::topology(
                    element,
                    name,
                    format!("parent joint index {p} does not exist (add parents first)"),
                ));
            }
        }
        Ok(())
    }

    /// Adds a movable joint moving a new body named `body_name` (a frame of
    /// that name is created at the joint frame). `placement` is the joint
    /// frame in the parent body's frame at q = 0; `inertia` is in the body frame.
    #[allow(clippy::too_many_arguments)]
    pub fn add_joint(
        &mut self,
        name: &str,
        parent: Option<JointIndex>,
        joint_type: JointType,
        placement: Isometry3<f64>,
        limits: JointLimits,
        body_name: &str,
        inertia: Inertia,
    ) -> Result<JointIndex, ModelError> {
        self.check_parent("joint", name, parent)?;
        if self.joints.iter().any(|j| j.name == name) {
            return Err(ModelError::topology("joint", name, "duplicate joint name"));
        }
        if self.name_taken(body_name) {
            return Err(ModelError::topology("link", body_name, "duplicate link name"));
        }
        let axis = joint_type.axis();
        if !axis.iter().all(|x| x.is_finite()) || (axis.norm() - 1.0).abs() > 1e-9 {
            return Err(ModelError::invalid(
                "joint",
                name,
                "axis is not a finite unit vector",
            ));
        }
        check_placement("joint", name, &placement)?;
        if limits.lower.is_nan() || limits.upper.is_nan() || limits.lower > limits.upper {
            return Err(ModelError::invalid(
                "joint",
                name,
                format!("limits lower {} > upper {}", limits.lower, limits.upper),
            ));
        }
        inertia
            .validate()
            .map_err(|e| ModelError::inertia("link", body_name, e))?;
        let index = self.joints.len();
        self.joints.push(Joint {
            name: name.to_string(),
            joint_type,
            parent,
            placement,
            limits,
            inertia,
        });
        self.body_names.push(body_name.to_string());
        self.body_inertia.push(inertia.to_body());
        self.frames.push(Frame {
            name: body_name.to_string(),
            parent: Some(index),
            placement: Isometry3::identity(),
        });
        Ok(index)
    }

    /// A frame fixed to `parent` body; its `inertia` is merged into that body.
    /// `placement` is the frame's pose in the body frame; `inertia` is in the
    /// new frame.
    pub fn add_fixed_frame(
        &mut self,
        name: &str,
        parent: Option<JointIndex>,
        placement: Isometry3<f64>,
        inertia: Inertia,
    ) -> Result<FrameId, ModelError> {
        self.check_parent("link", name, parent)?;
        if self.name_taken(name) {
            return Err(ModelError::topology("link", name, "duplicate link name"));
        }
        check_placement("link", name, &placement)?;
        inertia
            .validate()
            .map_err(|e| ModelError::inertia("link", name, e))?;
        let x = Se3::from_isometry(&placement);
        let bi = inertia.to_body().transform_to_parent(&x);
        match parent {
            Some(p) => self.body_inertia[p].add_assign(&bi),
            None => self.base_inertia.add_assign(&bi),
        }
        self.frames.push(Frame {
            name: name.to_string(),
            parent,
            placement,
        });
        Ok(self.frames.len() - 1)
    }

    /// Validates (masses, inertias, a massless movable subtree, ...) and freezes.
    pub fn build(self) -> Result<Model, ModelError> {
        let n = self.joints.len();
        for (i, j) in self.joints.iter().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return Err(ModelError::topology(
                        "joint",
                        &j.name,
                        "joints must be added after their parent",
                    ));
                }
            }
        }
        // Massless-subtree check: accumulate composite mass + inertia trace.
        let mut content: Vec<f64> = self.body_inertia.iter().map(|b| b.m + b.i.trace()).collect();
        for i in (0..n).rev() {
            if let Some(p) = self.joints[i].parent {
                content[p] += content[i];
            }
        }
        for (i, c) in content.iter().enumerate() {
            if *c <= 0.0 {
                return Err(ModelError::MasslessSubtree {
                    at: Location {
                        element: "joint".into(),
                        name: self.joints[i].name.clone(),
                        ..Location::default()
                    },
                });
            }
        }
        // Canonical joints (see canonical.rs): each body's internal frame,
        // then its inertia and attached frames re-expressed in it.
        let mut jm: Vec<JointModel> = Vec::with_capacity(n);
        for (j, bi) in self.joints.iter().zip(&self.body_inertia) {
            let parent = j.parent.unwrap_or(NO_PARENT);
            let parent_q = match j.parent {
                Some(p) => jm[p].frame_rot.map_or(Matrix3::identity(), |f| f.q),
                None => Matrix3::identity(),
            };
            let c = canonicalise(
                &parent_q,
                j.placement.rotation.to_rotation_matrix().matrix(),
                &j.placement.translation.vector,
                &j.joint_type,
            );
            let mut joint = c.massless_joint(parent, j.joint_type.is_prismatic());
            joint.set_model_inertia(bi);
            jm.push(joint);
        }
        let mut joints = self.joints;
        for (j, bi) in joints.iter_mut().zip(&self.body_inertia) {
            j.inertia = Inertia::from_body(bi);
        }
        let frame_se3 = self
            .frames
            .iter()
            .map(|f| {
                let x = Se3::from_isometry(&f.placement);
                match f.parent {
                    None => (NO_PARENT, x),
                    Some(b) => match &jm[b].frame_rot {
                        None => (b, x),
                        Some(q) => (
                            b,
                            Se3 {
                                r: mat3_mul(&q.q.transpose(), &x.r),
                                p: q.q.tr_mul(&x.p),
                            },
                        ),
                    },
                }
            })
            .collect();
        let is_chain = jm.iter().enumerate().all(|(i, j)| {
            if i == 0 {
                j.parent == NO_PARENT
            } else {
                j.parent == i - 1
            }
        });
        let ancestor = |a: usize, b: usize| {
            let mut k = b;
            while k != NO_PARENT {
                if k == a {
                    return true;
                }
                k = jm[k].parent;
            }
            false
        };
        let mut branch_pairs = Vec::new();
        for i in 0..n {
            for j in 0..i {
                if !ancestor(j, i) {
                    branch_pairs.push((i, j));
                }
            }
        }
        let descendants = (0..n)
            .map(|j| (j + 1..n).filter(|&i| ancestor(j, i)).collect())
            .collect();
        let link_joints = joints
            .iter()
            .zip(&jm)
            .map(|(j, k)| crate::regressor_pass::LinkJoint::new(j, k.parent))
            .collect();
        let mut model = Model {
            armature: vec![0.0; n],
            link_joints,
            branch_pairs,
            descendants,
            name: self.name,
            gravity: self.gravity,
            joints,
            frames: self.frames,
            body_names: self.body_names,
            jm,
            frame_se3,
            tip: 0,
            warnings: self.warnings,
            base_inertia: Inertia::from_body(&self.base_inertia),
            is_chain,
        };
        if model.frames.is_empty() {
            return Err(ModelError::Invalid {
                what: format!("model '{}' has no links", model.name),
            });
        }
        // Default tip: deepest body (in movable joints), last frame among ties.
        let mut best = (0usize, 0usize);
        for (id, (body, _)) in model.frame_se3.iter().enumerate() {
            let d = if *body == NO_PARENT { 0 } else { model.depth(*body) };
            if d >= best.0 {
                best = (d, id);
            }
        }
        model.tip = best.1;
        Ok(model)
    }
}

fn check_placement(element: &str, name: &str, p: &Isometry3<f64>) -> Result<(), ModelError> {
    let ok =
        p.translation.vector.iter().all(|x| x.is_finite()) && p.rotation.coords.iter().all(|x| x.is_finite());
    if !ok {
        return Err(ModelError::invalid(element, name, "origin is not finite"));
    }
    if p.translation.vector.amax() > crate::inertia::MAX_LENGTH {
        return Err(ModelError::invalid(
            element,
            name,
            format!(
                "origin {:?} m is implausibly far (limit {:e} m)",
                p.translation.vector.as_slice(),
                crate::inertia::MAX_LENGTH
            ),
        ));
    }
    Ok(())
}
