//! Parameter perturbations of the true arm (model mismatch the controller
//! does not know about). Superseded by `armctl_dynamics::Model::scale_masses`
//! (typed error); this forwarder stays only until the scenario crate
//! extraction removes the module.

use armctl_dynamics::Model;

/// A copy of `model` with every body's mass and inertia (about its centre of
/// mass) multiplied by `scale`; kinematics, frames and tip unchanged.
#[deprecated(note = "use `armctl_dynamics::Model::scale_masses` (typed `ModelError`)")]
pub fn scale_masses(model: &Model, scale: f64) -> Result<Model, String> {
    model.scale_masses(scale).map_err(|e| e.to_string())
}
