//! Copies of a [`Model`] with changed physical parameters: a tip payload,
//! the drives' reflected rotor inertia (armature), every body's mass scaled.
//! Kinematics, frames, names and the tip never change here.

use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::inertia::Inertia;
use crate::model::{Model, NO_PARENT};
use crate::spatial::BodyInertia;

impl Model {
    /// Reflected rotor inertia per velocity coordinate (kg m² for revolute,
    /// kg for prismatic joints; zeros unless set by [`Model::with_armature`]).
    ///
    /// Pinocchio's `model.armature`: it adds to the diagonal of M(q) in
    /// [`crba`](crate::crba), to the joint-space articulated inertia
    /// D = SᵀIᴬS in [`aba`](crate::aba), `armature ⊙ q̈` to the torques of
    /// [`rnea`](crate::rnea) and `½ Σ armatureᵢ q̇ᵢ²` to the
    /// [`kinetic_energy`](crate::kinetic_energy). g(q), C(q, q̇) and the
    /// kinematics do not depend on it. For a geared drive it is `Jm·G²`
    /// (see [`DriveData::reflected_inertia`](crate::robots::DriveData::reflected_inertia)).
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }

    /// A copy with `armature` (one entry per velocity coordinate, SI, each
    /// finite and ≥ 0) as its reflected rotor inertia; see [`Model::armature`].
    ///
    /// Errors: [`ModelError::ParameterLength`] if `armature.len() != nv`,
    /// [`ModelError::InvalidParameter`] naming the joint of the first entry
    /// that is negative or not finite.
    pub fn with_armature(&self, armature: &[f64]) -> Result<Model, ModelError> {
        if armature.len() != self.nv() {
            return Err(ModelError::ParameterLength {
                parameter: "armature",
                expected: self.nv(),
                got: armature.len(),
            });
        }
        if let Some((joint, &value)) = self
            .joints
            .iter()
            .zip(armature)
            .find(|(_, a)| !(a.is_finite() && **a >= 0.0))
        {
            return Err(ModelError::InvalidParameter {
                parameter: "armature",
                joint: Some(joint.name.clone()),
                value,
                requirement: "finite and >= 0",
            });
        }
        let mut m = self.clone();
        m.armature.copy_from_slice(armature);
        Ok(m)
    }

    /// A copy with every body's mass and rotational inertia (about its centre
    /// of mass) multiplied by `factor` (> 0, finite): the "true arm heavier
    /// than the nominal model" perturbation. Centres of mass, kinematics,
    /// frames, tip and armature are unchanged; the base inertia is scaled too.
    ///
    /// Errors: [`ModelError::InvalidParameter`] for a factor that is not
    /// finite and positive; [`ModelError::InvalidInertia`] (naming the link)
    /// if a scaled body leaves the accepted range ([`MAX_MASS`](crate::MAX_MASS), ...).
    pub fn scale_masses(&self, factor: f64) -> Result<Model, ModelError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(ModelError::InvalidParameter {
                parameter: "mass scale factor",
                joint: None,
                value: factor,
                requirement: "finite and > 0",
            });
        }
        let mut m = self.clone();
        for (i, (joint, jm)) in m.joints.iter_mut().zip(&mut m.jm).enumerate() {
            let scaled = joint.inertia.scaled(factor);
            scaled
                .validate()
                .map_err(|e| ModelError::inertia("link", &self.body_names[i], e))?;
            joint.inertia = scaled;
            // (m, h = m c, I_O) are all linear in the mass distribution, so
            // scaling them directly avoids a round trip through the COM form.
            let b = &mut jm.inertia;
            *b = BodyInertia {
                m: b.m * factor,
                h: b.h * factor,
                i: b.i.scaled(factor),
            };
            let b = &mut jm.body;
            *b = BodyInertia {
                m: b.m * factor,
                h: b.h * factor,
                i: b.i.scaled(factor),
            };
        }
        m.base_inertia = m.base_inertia.scaled(factor);
        Ok(m)
    }

    /// Returns a copy with a point payload of `mass` at `offset` in the tip frame.
    pub fn with_payload(&self, mass: f64, offset: Vector3<f64>) -> Result<Model, ModelError> {
        if !mass.is_finite() || mass < 0.0 || !offset.iter().all(|x| x.is_finite()) {
            return Err(ModelError::invalid(
                "payload",
                "",
                format!("payload mass {mass} kg at {offset:?} must be finite and non-negative"),
            ));
        }
        let (body, place) = self.frame_se3[self.tip];
        if body == NO_PARENT {
            return Err(ModelError::invalid(
                "payload",
                &self.frames[self.tip].name,
                "the tip frame is fixed to the base; a payload there has no effect",
            ));
        }
        let mut m = self.clone();
        // `place` is in the body's internal frame, as is the kernel inertia.
        let c = place.transform_point(&offset);
        let add = BodyInertia::from_com(mass, &c, &Matrix3::zeros());
        m.jm[body].inertia.add_assign(&add);
        m.jm[body].sync_model_inertia();
        m.joints[body].inertia = Inertia::from_body(&m.jm[body].model_inertia());
        Ok(m)
    }
}
