//! One simulated identification experiment: the excitation as a run
//! scenario (`[robot]`, `[plant]` with the noise as its sensors, the
//! `[tracking]` controller, a `joint_fourier` reference) built by the
//! crate's [`Builder`] and run by its `Runner` over the `RigidBodyPlant`,
//! then the log turned into the measured record: measured positions, the
//! drives' torques with the torque sensor's noise, and the simulator's
//! true states for the noise-free check.

use super::schema::IdentifySpec;
use super::IdentifyError;
use crate::error::ScenarioError;
use crate::schema::{
    InitialSpec, LogSpec, MetricsSpec, PathSpec, ReferenceShared, ReferenceSpec, Scenario, SensorPreset,
    SensorSpec, SimSpec,
};
use crate::{Builder, Loaded};
use armctl_dynamics::Model;
use armctl_rng::Rng;
use armctl_sim::{Observer, Plant};
use armctl_trajectory::FourierExcitation;
use armctl_trajectory::JointTrajectory;
use std::path::Path;

/// Which of the two experiments (for progress and errors).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// The run the parameters are estimated from.
    Identification,
    /// The run on a fresh trajectory the estimate is checked on.
    Validation,
}

impl Stage {
    /// `identification` or `validation`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Identification => "identification",
            Stage::Validation => "validation",
        }
    }
}

/// The drive terms of the simulated arm, joint side, as the regressor's
/// per-joint columns see them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DriveTerms {
    /// Reflected rotor inertia plus the model's own armature.
    pub armature: Vec<f64>,
    /// Viscous friction (back-EMF excluded: it is in the measured torque).
    pub viscous: Vec<f64>,
    /// Coulomb friction, the mean of the two directions.
    pub coulomb: Vec<f64>,
    /// Joints whose Coulomb friction differs by direction.
    pub asymmetric_coulomb: Vec<usize>,
}

/// A simulated, measured experiment, at the controller's samples.
#[derive(Debug, Clone)]
pub(crate) struct Record {
    /// Sample period (s).
    pub period: f64,
    /// Sample times.
    pub t: Vec<f64>,
    /// True positions and velocities.
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    /// Measured positions.
    pub q_meas: Vec<Vec<f64>>,
    /// Torque on the rigid body (after friction) at each sample, as logged.
    pub tau_body: Vec<Vec<f64>>,
    /// The drives' torque before friction (what a torque sensor at the
    /// motor, or the motor current, gives), noise-free and measured.
    pub tau_drive: Vec<Vec<f64>>,
    pub tau_meas: Vec<Vec<f64>>,
    /// The true arm (payload and mass scale applied).
    pub truth: Model,
    /// Its drive terms.
    pub drives: DriveTerms,
    /// Joint-limit excursions of the simulated arm (warnings).
    pub warnings: Vec<String>,
    /// The largest distance the simulated arm went beyond a joint limit (rad or m).
    pub limit_violation: f64,
}

/// Noise stream of the torque sensor (the plant's sensors use the scenario seed itself).
const TORQUE_STREAM: u64 = 0x7042_5155_45AA_0001;

/// Runs `trajectory` as a scenario and records it.
pub(crate) fn simulate(
    spec: &IdentifySpec,
    base_dir: &Path,
    trajectory: &FourierExcitation,
    seed: u64,
    torque_sigma: &[f64],
    stage: Stage,
    progress: &mut dyn FnMut(Stage, usize, usize),
) -> Result<Record, IdentifyError> {
    let scenario = as_scenario(spec, trajectory, seed)?;
    let loaded = Loaded {
        scenario,
        origin: format!(
            "{} ({})",
            spec.name.as_deref().unwrap_or("identify"),
            stage.name()
        ),
        base_dir: base_dir.to_path_buf(),
    };
    let mut built = Builder::new().build(&loaded)?;
    let period = spec.tracking.period_s;
    let mut observer = Progress { stage, progress };
    let log = built
        .runner
        .run_observed(&mut observer)
        .map_err(|f| IdentifyError::Simulation {
            stage,
            source: f.error,
        })?;
    let plant = &built.runner.plant;
    let n = plant.dof();
    let drives = plant.drives().to_vec();
    let back_emf: Vec<f64> = drives
        .iter()
        .map(|d| d.motor.map_or(0.0, |m| m.back_emf_damping()))
        .collect();
    let own_armature = built.true_model.armature().to_vec();
    let terms = DriveTerms {
        armature: (0..n).map(|j| own_armature[j] + drives[j].armature).collect(),
        viscous: (0..n).map(|j| drives[j].damping - back_emf[j]).collect(),
        coulomb: drives.iter().map(|d| 0.5 * (d.coulomb.0 + d.coulomb.1)).collect(),
        asymmetric_coulomb: (0..n)
            .filter(|&j| drives[j].coulomb.0 != drives[j].coulomb.1)
            .collect(),
    };
    let l = log.layout;
    let mut rng = Rng::seed_from_u64(seed ^ TORQUE_STREAM);
    let mut rec = Record {
        period,
        t: Vec::with_capacity(log.len()),
        q: Vec::with_capacity(log.len()),
        qd: Vec::with_capacity(log.len()),
        q_meas: Vec::with_capacity(log.len()),
        tau_body: Vec::with_capacity(log.len()),
        tau_drive: Vec::with_capacity(log.len()),
        tau_meas: Vec::with_capacity(log.len()),
        truth: built.true_model.clone(),
        drives: terms,
        warnings: built.warnings.clone(),
        limit_violation: built.runner.joint_limits().map_or(0.0, |m| m.max_violation()),
    };
    for row in log.rows() {
        let ua = &row[l.ua()..l.ua() + n];
        let qd = &row[l.qd()..l.qd() + n];
        let drive: Vec<f64> = (0..n)
            .map(|j| drives[j].input_gain * ua[j] - back_emf[j] * qd[j])
            .collect();
        rec.tau_meas
            .push((0..n).map(|j| drive[j] + rng.normal(torque_sigma[j])).collect());
        rec.tau_drive.push(drive);
        rec.t.push(row[0]);
        rec.q.push(row[l.q()..l.q() + n].to_vec());
        rec.qd.push(qd.to_vec());
        rec.q_meas.push(row[l.qm()..l.qm() + n].to_vec());
        rec.tau_body.push(row[l.tau()..l.tau() + n].to_vec());
    }
    if let Some(m) = built.runner.joint_limits() {
        for e in m.excursions() {
            rec.warnings.push(format!("{} run: {e}", stage.name()));
        }
    }
    Ok(rec)
}

/// The identification spec with `trajectory` as a run scenario.
fn as_scenario(
    spec: &IdentifySpec,
    trajectory: &FourierExcitation,
    seed: u64,
) -> Result<Scenario, ScenarioError> {
    if spec.plant.sensors != SensorSpec::default() {
        return Err(ScenarioError::invalid(
            "plant.sensors",
            crate::error::Problem::Conflicts { with: "noise" },
        ));
    }
    let noise = &spec.noise;
    let mut plant = spec.plant.clone();
    plant.sensors = SensorSpec {
        preset: SensorPreset::None,
        position_sigma_revolute_rad: Some(noise.position_sigma),
        position_sigma_prismatic_m: Some(noise.position_sigma),
        velocity_sigma_revolute_rad_s: Some(noise.velocity_sigma),
        velocity_sigma_prismatic_m_s: Some(noise.velocity_sigma),
        encoder_counts_per_rev: noise.encoder_counts_per_rev,
        ..SensorSpec::default()
    };
    Ok(Scenario {
        name: spec.name.clone(),
        description: spec.description.clone(),
        seed,
        robot: spec.robot.clone(),
        plant,
        initial: InitialSpec::default(),
        controller: spec.tracking.clone(),
        reference: ReferenceSpec {
            kind: "joint_fourier".into(),
            path: PathSpec::JointFourier {
                base_hz: trajectory.base_frequency(),
                q_centre: trajectory.centre().to_vec(),
                a: trajectory.a().to_vec(),
                b: trajectory.b().to_vec(),
                periods: trajectory.duration() * trajectory.base_frequency(),
            },
            shared: ReferenceShared::default(),
        },
        sim: SimSpec::default(),
        metrics: MetricsSpec::default(),
        log: LogSpec::default(),
    })
}

/// The runner's per-sample callback, forwarded to the caller's progress.
struct Progress<'a> {
    stage: Stage,
    progress: &'a mut dyn FnMut(Stage, usize, usize),
}

impl Observer for Progress<'_> {
    fn on_sample(&mut self, k: usize, total: usize, _row: &[f64]) {
        (self.progress)(self.stage, k, total);
    }
}
