//! Simulated rigid-body identification end to end, the library behind
//! `armctl identify SCENARIO`: read an identification scenario
//! ([`schema::IdentifySpec`], every error at its `file:line:column`), find
//! the base parameters of the nominal model, optimise a Fourier excitation
//! for their condition number, simulate it closed loop through the crate's
//! `Runner` + `RigidBodyPlant` with the noise of `[noise]`, filter and
//! differentiate the measured positions, estimate by weighted least squares
//! (%σ) and by the physically consistent fit, then check the estimate on a
//! fresh validation trajectory. [`Identification`] holds the result and
//! renders `REPORT.md`, `identification.json`, the figures and the
//! identified URDF ([`report`]).
//!
//! Known to the estimator: the nominal model's kinematics, the measured
//! positions and torques, the noise σ_τ only for the report's noise floor.
//! The truth (the plant's model and drives) is used only to report errors.

mod pipeline;
pub mod report;
pub mod schema;
mod simulate;

pub use pipeline::{identify, BaseRow, Identification, ValidationResult};
pub use schema::IdentifySpec;
pub use simulate::Stage;

use crate::error::ScenarioError;
use crate::load::syntax;
use crate::schema::{ControllerSpec, DriveSpec};
use crate::tagged::{self, TableShape};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A parsed identification scenario and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedIdentification {
    /// The scenario.
    pub spec: IdentifySpec,
    /// The file (or `<string>`), for error messages.
    pub origin: String,
    /// Directory relative paths (a URDF) are resolved against.
    pub base_dir: PathBuf,
}

/// Why an identification failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyError {
    /// The scenario cannot be used (syntax, a setting out of range, a
    /// robot, controller or excitation that rejects its settings).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A simulated run failed (diverged, a controller error).
    #[error("the {} run failed", stage.name())]
    Simulation {
        /// Which run.
        stage: Stage,
        /// The simulator's error (time step and joint named).
        #[source]
        source: armctl_sim::SimError,
    },
    /// An estimation step failed on the data (rank, conditioning, sizes).
    #[error("{step}")]
    Estimation {
        /// What was being computed.
        step: &'static str,
        /// The estimator's error.
        #[source]
        source: armctl_estimation::identification::IdentificationError,
    },
}

/// The `kind`-tagged tables of the identification schema.
fn shapes() -> [TableShape; 2] {
    [
        TableShape::of::<ControllerSpec>(&["tracking"]),
        TableShape::of::<DriveSpec>(&["plant", "drive"]),
    ]
}

/// Parses identification scenario text; `origin` names it in errors.
pub fn load_identification_str(
    text: &str,
    origin: &str,
    base_dir: &Path,
) -> Result<LoadedIdentification, ScenarioError> {
    let parse = || -> Result<IdentifySpec, toml::de::Error> {
        let mut doc = toml::de::DeTable::parse(text)?;
        tagged::restructure(&mut doc, &shapes());
        IdentifySpec::deserialize(toml::de::Deserializer::from(doc))
    };
    let spec = parse().map_err(|e| syntax(origin, Some(text), e))?;
    Ok(LoadedIdentification {
        spec,
        origin: origin.to_string(),
        base_dir: base_dir.to_path_buf(),
    })
}

/// Reads and parses an identification scenario file (name: the file stem unless given).
pub fn load_identification(path: impl AsRef<Path>) -> Result<LoadedIdentification, ScenarioError> {
    let path = path.as_ref();
    let text = crate::load::read(path)?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut loaded = load_identification_str(&text, &path.display().to_string(), &base)?;
    if loaded.spec.name.is_none() {
        loaded.spec.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok(loaded)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[robot]
model = "planar_2r"

[tracking]
kind = "computed_torque"
period_s = 0.001
kp = 100.0
kv = 20.0
"#;

    #[test]
    fn minimal_file_takes_the_defaults() {
        let l = load_identification_str(MINIMAL, "m.toml", Path::new(".")).unwrap();
        assert_eq!(l.spec.excitation.harmonics, 5);
        assert_eq!(l.spec.filter.cutoff_hz, 10.0);
        assert!(l.spec.estimator.physical.enabled);
        assert_eq!(l.spec.tracking.kind, "computed_torque");
    }

    #[test]
    fn typos_are_reported_at_line_and_column() {
        let text = format!("{MINIMAL}\n[filter]\ncutof_hz = 5.0\n");
        let e = load_identification_str(&text, "m.toml", Path::new(".")).unwrap_err();
        let msg = crate::error_chain(&e);
        assert!(msg.starts_with("m.toml:12:1"), "{msg}");
        assert!(msg.contains("cutof_hz"), "{msg}");
        // inside the tagged [tracking] table too
        let text = MINIMAL.replace("kv = 20.0", "kv = 20.0\nkd = 1.0");
        let e = load_identification_str(&text, "m.toml", Path::new(".")).unwrap_err();
        let msg = crate::error_chain(&e);
        assert!(msg.starts_with("m.toml:10:1"), "{msg}");
        // an unknown top-level table
        let e = load_identification_str(
            &format!("{MINIMAL}\n[reference]\nkind = \"x\"\n"),
            "m.toml",
            Path::new("."),
        )
        .unwrap_err();
        assert!(
            crate::error_chain(&e).starts_with("m.toml:11:"),
            "{}",
            crate::error_chain(&e)
        );
    }
}
