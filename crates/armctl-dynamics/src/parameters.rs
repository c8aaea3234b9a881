//! The inertial parameter vector π of a model (10 per moving body, the
//! regressor's column order) and the way back: a model with a given π.

use nalgebra::{DVector, Vector3};

use crate::error::ModelError;
use crate::model::{Inertia, Model, NO_PARENT};
use crate::regressor::PARAMETERS_PER_BODY;
use crate::spatial::{BodyInertia, Sym3};

/// Short names of a body's ten parameters, in order (suffixed with the
/// 1-based joint index by [`Model::dynamic_parameter_names`]).
pub const BODY_PARAMETER_NAMES: [&str; PARAMETERS_PER_BODY] =
    ["m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz"];

impl Inertia {
    /// The ten parameters `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz,
    /// I_yz, I_zz]` with the rotational inertia about the frame origin
    /// (parallel-axis theorem), Pinocchio's `toDynamicParameters` order.
    pub fn to_dynamic_parameters(&self) -> [f64; PARAMETERS_PER_BODY] {
        body_to_parameters(&self.to_body())
    }

    /// The inverse of [`Inertia::to_dynamic_parameters`]. Does not check
    /// physical consistency (see [`Inertia::validate`]); with m = 0 the centre
    /// of mass is set to the origin and the first moment is dropped.
    pub fn from_dynamic_parameters(p: &[f64; PARAMETERS_PER_BODY]) -> Inertia {
        Inertia::from_body(&parameters_to_body(p))
    }
}

pub(crate) fn body_to_parameters(b: &BodyInertia) -> [f64; PARAMETERS_PER_BODY] {
    let i = &b.i;
    [
        b.m,
        b.h.x,
        b.h.y,
        b.h.z,
        i.at(0, 0),
        i.at(0, 1),
        i.at(1, 1),
        i.at(0, 2),
        i.at(1, 2),
        i.at(2, 2),
    ]
}

pub(crate) fn parameters_to_body(p: &[f64; PARAMETERS_PER_BODY]) -> BodyInertia {
    BodyInertia {
        m: p[0],
        h: Vector3::new(p[1], p[2], p[3]),
        // Sym3 storage: xx, yy, zz, xy, xz, yz.
        i: Sym3([p[4], p[6], p[9], p[5], p[7], p[8]]),
    }
}

impl Model {
    /// The inertial parameter vector π (length 10·n): per moving body, in
    /// joint order, `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz,
    /// I_zz]` about the body (joint) frame's origin in its axes, fixed
    /// children merged in. τ = Y π with Y from [`crate::torque_regressor`].
    pub fn dynamic_parameters(&self) -> DVector<f64> {
        let mut pi = DVector::zeros(PARAMETERS_PER_BODY * self.nv());
        for (k, jm) in self.jm.iter().enumerate() {
            pi.rows_mut(PARAMETERS_PER_BODY * k, PARAMETERS_PER_BODY)
                .copy_from_slice(&body_to_parameters(&jm.model_inertia()));
        }
        pi
    }

    /// Names of the entries of [`Model::dynamic_parameters`]: `m1, mx1, my1,
    /// mz1, Ixx1, …, Izz1, m2, …` (1-based joint index; `mx` is m·c_x).
    pub fn dynamic_parameter_names(&self) -> Vec<String> {
        (1..=self.nv())
            .flat_map(|j| BODY_PARAMETER_NAMES.iter().map(move |p| format!("{p}{j}")))
            .collect()
    }

    /// A copy of the model whose bodies carry the inertial parameters `pi`
    /// (the layout of [`Model::dynamic_parameters`]); kinematics, frames,
    /// limits and tip unchanged.
    ///
    /// Every body must be physically consistent, as for a loaded model
    /// ([`Inertia::validate`]: mass ≥ 0, rotational inertia about the centre
    /// of mass positive semi-definite with its principal moments obeying the
    /// triangle inequality, i.e. a positive semi-definite pseudo-inertia), a
    /// massless body has no first moment, and no movable joint may carry a
    /// massless subtree. Errors: [`ModelError::ParameterLength`],
    /// [`ModelError::InvalidParameter`] (naming the parameter and joint),
    /// [`ModelError::InvalidInertia`] (naming the link, with the
    /// [`InertiaError`](crate::InertiaError) as its source),
    /// [`ModelError::MasslessSubtree`]. The armature is kept.
    pub fn with_dynamic_parameters(&self, pi: &[f64]) -> Result<Model, ModelError> {
        let n = self.nv();
        if pi.len() != PARAMETERS_PER_BODY * n {
            return Err(ModelError::ParameterLength {
                parameter: "dynamic parameters (10 per body)",
                expected: PARAMETERS_PER_BODY * n,
                got: pi.len(),
            });
        }
        let mut model = self.clone();
        for k in 0..n {
            let name = &self.body_names[k];
            let p: &[f64; PARAMETERS_PER_BODY] = pi[PARAMETERS_PER_BODY * k..PARAMETERS_PER_BODY * (k + 1)]
                .try_into()
                .expect("slice of length 10");
            let joint = Some(self.joints[k].name.clone());
            if let Some(c) = p.iter().position(|x| !x.is_finite()) {
                return Err(ModelError::InvalidParameter {
                    parameter: BODY_PARAMETER_NAMES[c],
                    joint,
                    value: p[c],
                    requirement: "finite",
                });
            }
            let body = parameters_to_body(p);
            if body.m <= 0.0 {
                if let Some(c) = (1..4).find(|c| p[*c] != 0.0) {
                    return Err(ModelError::InvalidParameter {
                        parameter: BODY_PARAMETER_NAMES[c],
                        joint,
                        value: p[c],
                        requirement: "zero for a massless body (a first moment needs mass)",
                    });
                }
            }
            let inertia = Inertia::from_body(&body);
            inertia
                .validate()
                .map_err(|e| ModelError::inertia("link", name, e))?;
            model.joints[k].inertia = inertia;
            // π is in the model (link) frame; the kernels keep the body
            // inertia in the joint's internal frame (joint.rs).
            model.jm[k].set_model_inertia(&body);
        }
        let mut content: Vec<f64> = model
            .jm
            .iter()
            .map(|j| j.inertia.m + j.inertia.i.trace())
            .collect();
        for k in (0..n).rev() {
            let p = model.jm[k].parent;
            if p != NO_PARENT {
                content[p] += content[k];
            }
        }
        if let Some(k) = content.iter().position(|c| *c <= 0.0) {
            return Err(ModelError::MasslessSubtree {
                at: crate::error::Location {
                    element: "joint".into(),
                    name: model.joints[k].name.clone(),
                    ..Default::default()
                },
            });
        }
        Ok(model)
    }
}
