//! `[robot]` and the true arm: the named model (built-in or URDF), its tip,
//! and the plant's perturbations the controller does not know about
//! (payload, mass scale).

use crate::error::{at, Problem, ScenarioError};
use crate::schema::{PlantSpec, RobotSpec};
use crate::Loaded;
use armctl_dynamics::units::pounds;
use armctl_dynamics::{robots, Model};
use nalgebra::Vector3;

/// The robot named in `[robot]`: a built-in (embedded in `armctl-dynamics`,
/// ur5 and panda included, so an installed binary needs no source tree) or
/// a URDF path relative to the scenario file.
pub(crate) fn model(loaded: &Loaded) -> Result<Model, ScenarioError> {
    model_of(&loaded.scenario.robot, &loaded.base_dir)
}

/// The robot of a `[robot]` table, URDF paths relative to `base_dir`.
pub(crate) fn model_of(spec: &RobotSpec, base_dir: &std::path::Path) -> Result<Model, ScenarioError> {
    let name = spec.model.as_str();
    let model = if robots::BUILT_IN.contains(&name) {
        robots::by_name(name)
    } else {
        let path = base_dir.join(name);
        if !path.is_file() && !name.ends_with(".urdf") && !name.contains('/') {
            return Err(ScenarioError::invalid(
                "robot.model",
                Problem::UnknownRobot {
                    name: name.to_string(),
                    builtin: robots::BUILT_IN.to_vec(),
                },
            ));
        }
        Model::from_urdf_file(&path)
    }
    .map_err(at("robot.model"))?;
    match &spec.tip {
        Some(tip) => model.with_tip(tip).map_err(at("robot.tip")),
        None => Ok(model),
    }
}

/// The plant's arm: `nominal` with the payload and mass scale of `[plant]`.
pub(crate) fn true_model(nominal: &Model, p: &PlantSpec) -> Result<Model, ScenarioError> {
    let payload = match (p.payload_kg, p.payload_lb) {
        (Some(_), Some(_)) => {
            return Err(ScenarioError::invalid(
                "plant.payload_kg",
                Problem::Conflicts { with: "payload_lb" },
            ))
        }
        (Some(kg), None) => kg,
        (None, Some(lb)) => pounds(lb),
        (None, None) => 0.0,
    };
    let mut m = nominal.clone();
    if p.mass_scale != 1.0 {
        m = m.scale_masses(p.mass_scale).map_err(at("plant.mass_scale"))?;
    }
    // a zero payload leaves the model as it is (bit for bit)
    if payload != 0.0 {
        m = m
            .with_payload(payload, Vector3::from(p.payload_offset_m))
            .map_err(at("plant.payload"))?;
    }
    Ok(m)
}
