//! Parameter perturbations of the true arm (model mismatch the controller
//! does not know about): every body's mass and rotational inertia scaled.

use armctl_dynamics::{Inertia, Model, ModelBuilder};

/// A copy of `model` with every body's mass and inertia (about its centre of
/// mass) multiplied by `scale`; kinematics, frames and tip unchanged.
pub fn scale_masses(model: &Model, scale: f64) -> Result<Model, String> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(format!("scale must be finite and > 0, got {scale}"));
    }
    let mut b = ModelBuilder::new(model.name()).gravity(model.gravity());
    let joints = model.joints();
    let mut added = 0usize;
    for f in model.frames() {
        match f.parent {
            Some(i) if i == added && i < joints.len() => {
                // the first frame of body i is the body itself (see ModelBuilder::add_joint)
                let j = &joints[i];
                let inertia = Inertia {
                    mass: j.inertia.mass * scale,
                    com: j.inertia.com,
                    inertia_com: j.inertia.inertia_com * scale,
                };
                b.add_joint(
                    &j.name,
                    j.parent,
                    j.joint_type,
                    j.placement,
                    j.limits,
                    &f.name,
                    inertia,
                )
                .map_err(|e| e.to_string())?;
                added += 1;
            }
            parent => {
                b.add_fixed_frame(&f.name, parent, f.placement, Inertia::zero())
                    .map_err(|e| e.to_string())?;
            }
        }
    }
    if added != joints.len() {
        return Err("could not map every joint to its body frame".into());
    }
    let tip = &model.frames()[model.tip()].name;
    b.build().and_then(|m| m.with_tip(tip)).map_err(|e| e.to_string())
}
