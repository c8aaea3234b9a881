//! The [`Plant`] trait (what the runner drives) and [`RigidBodyPlant`]: any
//! `armctl-dynamics` model behind per-joint drives, integrated with a chosen
//! method, measured through noisy, optionally quantised sensors.

use crate::drive::{JointDrive, DEFAULT_COULOMB_SMOOTHING};
use crate::error::{invalid, PlantError, SimError};
use crate::integrator::{integrate, Integrator, IntegratorWorkspace, SecondOrderSystem, StepFailure};
use crate::stops::JointStops;
use armctl_control::{Actuation, Measurement};
use armctl_dynamics::{self as dyn_, Data, JointType, Model};
use armctl_rng::Rng;
use nalgebra::Isometry3;

/// A continuous-time plant stepped by the runner under a held input: its
/// state, one step, and what the sensors see. A plant of one's own
/// implements five methods (`time`, `q`, `qd`, `set_state`, `step`); the
/// rest have defaults (joints from `q().len()`, torque input without limit,
/// perfect sensors). What a log shows beyond the state (tip pose, energy,
/// joint names, …) comes from [`PlantIntrospection`].
pub trait Plant {
    /// Simulated time (s).
    fn time(&self) -> f64;
    /// True joint positions.
    fn q(&self) -> &[f64];
    /// True joint velocities.
    fn qd(&self) -> &[f64];
    /// Sets the state and time (resets integrator memory).
    fn set_state(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<(), SimError>;
    /// Advances by `dt` (finite, > 0) holding `input` (already saturated,
    /// one entry per joint) constant. A wrong length or step length is
    /// refused before anything changes.
    fn step(&mut self, input: &[f64], dt: f64) -> Result<(), PlantError>;
    /// Number of joints (inputs, positions, velocities). Default: `q().len()`.
    fn dof(&self) -> usize {
        self.q().len()
    }
    /// What the input means. Default: joint torques.
    fn input_kind(&self) -> Actuation {
        Actuation::Torque
    }
    /// Symmetric input limit of `joint` (N m, N or V; infinite = none).
    /// Default: none.
    fn input_limit(&self, _joint: usize) -> f64 {
        f64::INFINITY
    }
    /// Measured state into `out` (sized for [`Plant::dof`] joints; else
    /// refused, `out` untouched). Default: perfect sensors (the true state).
    fn measure(&mut self, out: &mut Measurement) -> Result<(), PlantError> {
        let n = self.dof();
        check_length("measurement.q", out.q.len(), n)?;
        check_length("measurement.qd", out.qd.len(), n)?;
        out.t = self.time();
        out.q.as_mut_slice().copy_from_slice(self.q());
        out.qd.as_mut_slice().copy_from_slice(self.qd());
        Ok(())
    }
    /// Snaps the plant clock to `t` (the runner calls it at every sample
    /// instant so summed step lengths do not drift). Default: nothing.
    fn sync_time(&mut self, _t: f64) {}
}

/// What a plant can tell about itself beyond its state: joint names and
/// types, tip pose, energy, the torques its drives deliver, effort
/// counters. The runner and its log read these; every method has a
/// default (no name, revolute, unknown pose and energy), so
/// `impl PlantIntrospection for MyPlant {}` is enough to run a plant of
/// one's own — its log then has NaN in the tip and energy columns.
pub trait PlantIntrospection: Plant {
    /// Name of `joint` (for logs and errors). Default: none (logs then
    /// say `joint <i>`, errors the index alone).
    fn joint_name(&self, _joint: usize) -> Option<&str> {
        None
    }
    /// True if `joint` is prismatic (errors in m, else rad). Default: false.
    fn is_prismatic(&self, _joint: usize) -> bool {
        false
    }
    /// Tip pose of the true state. Default: unknown.
    fn tip_pose(&mut self) -> Option<Isometry3<f64>> {
        None
    }
    /// Tip pose at any configuration (same kinematics as the plant); a `q`
    /// of the wrong length or with a non-finite entry is refused.
    /// Default: unknown (`Ok(None)`).
    fn tip_pose_at(&mut self, _q: &[f64]) -> Result<Option<Isometry3<f64>>, PlantError> {
        Ok(None)
    }
    /// Total mechanical energy (J). Default: unknown.
    fn energy(&mut self) -> Option<f64> {
        None
    }
    /// Joint torques the drives produce for `input` at the current state
    /// into `out` (both one entry per joint; else refused, `out`
    /// untouched). Default: the input itself for a torque plant, NaN
    /// (unknown) otherwise.
    fn joint_torques(&self, input: &[f64], out: &mut [f64]) -> Result<(), PlantError> {
        let n = self.dof();
        check_length("input", input.len(), n)?;
        check_length("out", out.len(), n)?;
        match self.input_kind() {
            Actuation::Torque => out.copy_from_slice(input),
            Actuation::Voltage => out.fill(f64::NAN),
        }
        Ok(())
    }
    /// Right-hand-side evaluations so far (for overhead measurements).
    /// Default: 0 (not counted).
    fn evaluations(&self) -> u64 {
        0
    }
}

/// Sensor model: Gaussian noise per joint and optional encoder quantisation.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorModel {
    /// Position noise σ per joint (rad or m).
    pub position_sigma: Vec<f64>,
    /// Velocity noise σ per joint (rad/s or m/s).
    pub velocity_sigma: Vec<f64>,
    /// Position quantum per joint (rad or m; 0 = none): measured q is rounded to it.
    pub position_quantum: Vec<f64>,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl SensorModel {
    /// Perfect sensors for `n` joints.
    pub fn perfect(n: usize) -> Self {
        SensorModel {
            position_sigma: vec![0.0; n],
            velocity_sigma: vec![0.0; n],
            position_quantum: vec![0.0; n],
            seed: 0,
        }
    }
    /// Koivo–Guo Example 1 noise: σ = 0.005 rad on revolute joints and
    /// 0.05 in on prismatic ones, on positions and velocities (per second).
    pub fn koivo_guo(model: &Model, seed: u64) -> Self {
        let sig: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| match j.joint_type {
                JointType::Revolute { .. } => 0.005,
                JointType::Prismatic { .. } => armctl_dynamics::units::inches(0.05),
            })
            .collect();
        SensorModel {
            position_sigma: sig.clone(),
            velocity_sigma: sig,
            position_quantum: vec![0.0; model.nv()],
            seed,
        }
    }
}

/// The rigid-body equations with drives, as a second-order system under a
/// held input. The drives' reflected rotor inertia is in `model`'s armature,
/// so one ABA pass gives q̈ = (M + diag(armature))⁻¹ (τ − C q̇ − g).
#[derive(Debug, Clone)]
struct DrivenArm {
    model: Model,
    data: Data,
    drives: Vec<JointDrive>,
    input: Vec<f64>,
    tau: Vec<f64>,
    coulomb_eps: f64,
    /// Joint stops (None = off, the default) and the limits they act at.
    stops: Option<JointStops>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl SecondOrderSystem for DrivenArm {
    fn dim(&self) -> usize {
        self.drives.len()
    }
    fn acceleration(&mut self, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<(), StepFailure> {
        let n = self.drives.len();
        for i in 0..n {
            self.tau[i] = self.drives[i].joint_torque(self.input[i], v[i], self.coulomb_eps);
        }
        // Only when on: without stops τ is exactly the drives' (bit-identical runs).
        if let Some(s) = &self.stops {
            for i in 0..n {
                self.tau[i] += s.torque(q[i], v[i], self.lower[i], self.upper[i]);
            }
        }
        let qdd = dyn_::aba(&self.model, &mut self.data, q, v, &self.tau).map_err(StepFailure::Dynamics)?;
        a.copy_from_slice(qdd.as_slice());
        Ok(())
    }
}

/// Any `armctl-dynamics` model behind per-joint drives.
#[derive(Debug, Clone)]
pub struct RigidBodyPlant {
    arm: DrivenArm,
    kind: Actuation,
    integrator: Integrator,
    ws: IntegratorWorkspace,
    q: Vec<f64>,
    qd: Vec<f64>,
    t: f64,
    sensors: SensorModel,
    rng: Rng,
    fk_data: Data,
    names: Vec<String>,
    prismatic: Vec<bool>,
}

impl RigidBodyPlant {
    /// A plant over `model` (the TRUE arm: payload and perturbations already
    /// applied) with one drive per joint, all of input kind `kind`. Each
    /// drive's reflected rotor inertia is added to the model's armature
    /// (what [`RigidBodyPlant::model`] returns).
    pub fn new(
        model: Model,
        drives: Vec<JointDrive>,
        kind: Actuation,
        integrator: Integrator,
        sensors: SensorModel,
    ) -> Result<Self, SimError> {
        let n = model.nv();
        if drives.len() != n {
            return Err(SimError::DimensionMismatch {
                what: "drives".into(),
                expected: n,
                got: drives.len(),
            });
        }
        for (what, len) in [
            ("sensors.position_sigma", sensors.position_sigma.len()),
            ("sensors.velocity_sigma", sensors.velocity_sigma.len()),
            ("sensors.position_quantum", sensors.position_quantum.len()),
        ] {
            if len != n {
                return Err(SimError::DimensionMismatch {
                    what: what.into(),
                    expected: n,
                    got: len,
                });
            }
        }
        let names: Vec<String> = model.joints().iter().map(|j| j.name.clone()).collect();
        for (i, d) in drives.iter().enumerate() {
            let ok = d.input_gain.is_finite()
                && d.damping.is_finite()
                && d.damping >= 0.0
                && d.armature.is_finite()
                && d.armature >= 0.0
                && d.coulomb.0 >= 0.0
                && d.coulomb.1 >= 0.0
                && d.limit > 0.0
                && !d.limit.is_nan();
            if !ok {
                return Err(invalid(
                    format!("drive of joint {i} `{}`", names[i]),
                    format!("{d:?} is not physical"),
                ));
            }
            if let Some(m) = &d.motor {
                m.validate(i).map_err(|source| SimError::Motor {
                    joint: i,
                    joint_name: names[i].clone(),
                    source,
                })?;
            }
            if kind == Actuation::Voltage && d.motor.is_none() {
                return Err(invalid(
                    format!("drive of joint {i} `{}`", names[i]),
                    "a voltage-driven plant needs a DC motor on every joint",
                ));
            }
            let s = [
                sensors.position_sigma[i],
                sensors.velocity_sigma[i],
                sensors.position_quantum[i],
            ];
            if s.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(invalid(
                    format!("sensors of joint {i} `{}`", names[i]),
                    "noise σ and quantum must be finite and ≥ 0",
                ));
            }
        }
        validate_integrator(&integrator)?;
        let prismatic = model
            .joints()
            .iter()
            .map(|j| matches!(j.joint_type, JointType::Prismatic { .. }))
            .collect();
        let armature: Vec<f64> = model
            .armature()
            .iter()
            .zip(&drives)
            .map(|(a, d)| a + d.armature)
            .collect();
        let model = model
            .with_armature(&armature)
            .map_err(|e| SimError::Model(Box::new(e)))?;
        let arm = DrivenArm {
            data: model.data(),
            drives,
            input: vec![0.0; n],
            tau: vec![0.0; n],
            coulomb_eps: DEFAULT_COULOMB_SMOOTHING,
            stops: None,
            lower: model.joints().iter().map(|j| j.limits.lower).collect(),
            upper: model.joints().iter().map(|j| j.limits.upper).collect(),
            model,
        };
        Ok(RigidBodyPlant {
            fk_data: arm.model.data(),
            rng: Rng::seed_from_u64(sensors.seed),
            sensors,
            ws: IntegratorWorkspace::new(n),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            t: 0.0,
            kind,
            integrator,
            arm,
            names,
            prismatic,
        })
    }

    /// Ideal unlimited torque sources, RK4, perfect sensors: the free arm.
    pub fn torque_driven(model: Model) -> Result<Self, SimError> {
        let n = model.nv();
        let drives = vec![JointDrive::torque(f64::INFINITY); n];
        Self::new(
            model,
            drives,
            Actuation::Torque,
            Integrator::Rk4,
            SensorModel::perfect(n),
        )
    }

    /// Sets the velocity scale of the smoothed Coulomb sign (rad/s or m/s, > 0).
    pub fn with_coulomb_smoothing(mut self, eps: f64) -> Result<Self, SimError> {
        if !(eps.is_finite() && eps > 0.0) {
            return Err(invalid(
                "coulomb_smoothing",
                format!("must be finite and > 0, got {eps}"),
            ));
        }
        self.arm.coulomb_eps = eps;
        Ok(self)
    }
    /// Turns on joint stops ([`JointStops`]) at the model's joint limits;
    /// settings are checked (typed error). Off by default. Choose k so that
    /// √(k/I)·dt stays well below the integrator's stability bound (about 1
    /// for RK4 is comfortable), I the smallest inertia seen by a joint.
    pub fn with_joint_stops(mut self, stops: JointStops) -> Result<Self, SimError> {
        stops.validate()?;
        self.arm.stops = Some(stops);
        self.ws.invalidate();
        Ok(self)
    }
    /// The joint stops, if on.
    pub fn joint_stops(&self) -> Option<JointStops> {
        self.arm.stops
    }
    /// The true model, the drives' reflected rotor inertia included in its
    /// [`Model::armature`].
    pub fn model(&self) -> &Model {
        &self.arm.model
    }
    /// The per-joint drives.
    pub fn drives(&self) -> &[JointDrive] {
        &self.arm.drives
    }
    /// The integration method.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }
}

pub(crate) fn validate_integrator(integrator: &Integrator) -> Result<(), SimError> {
    if let Integrator::DormandPrince { rtol, atol, h_min } = *integrator {
        for (name, v) in [("rtol", rtol), ("atol", atol), ("h_min", h_min)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(
                    format!("integrator.{name}"),
                    format!("must be finite and > 0, got {v}"),
                ));
            }
        }
    }
    Ok(())
}

impl Plant for RigidBodyPlant {
    fn dof(&self) -> usize {
        self.q.len()
    }
    fn input_kind(&self) -> Actuation {
        self.kind
    }
    fn input_limit(&self, joint: usize) -> f64 {
        self.arm.drives[joint].limit
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn q(&self) -> &[f64] {
        &self.q
    }
    fn qd(&self) -> &[f64] {
        &self.qd
    }
    fn set_state(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<(), SimError> {
        let n = self.q.len();
        for (what, len) in [("q", q.len()), ("qd", qd.len())] {
            if len != n {
                return Err(SimError::DimensionMismatch {
                    what: format!("initial {what}"),
                    expected: n,
                    got: len,
                });
            }
        }
        if let Some(i) = q.iter().chain(qd).position(|x| !x.is_finite()) {
            return Err(invalid("initial state", format!("entry {i} is not finite")));
        }
        self.q.copy_from_slice(q);
        self.qd.copy_from_slice(qd);
        self.t = t;
        self.ws.invalidate();
        Ok(())
    }
    fn step(&mut self, input: &[f64], dt: f64) -> Result<(), PlantError> {
        check_length("input", input.len(), self.q.len())?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlantError::InvalidStep { dt });
        }
        self.arm.input.copy_from_slice(input);
        integrate(
            self.integrator,
            &mut self.arm,
            &mut self.ws,
            &mut self.q,
            &mut self.qd,
            dt,
        )
        .map_err(PlantError::Integration)?;
        self.t += dt;
        Ok(())
    }
    /// Sensor noise and quantisation applied ([`SensorModel`]).
    fn measure(&mut self, out: &mut Measurement) -> Result<(), PlantError> {
        let n = self.q.len();
        check_length("measurement.q", out.q.len(), n)?;
        check_length("measurement.qd", out.qd.len(), n)?;
        out.t = self.t;
        for i in 0..self.q.len() {
            let mut q = self.q[i] + self.rng.normal(self.sensors.position_sigma[i]);
            let quantum = self.sensors.position_quantum[i];
            if quantum > 0.0 {
                q = (q / quantum).round() * quantum;
            }
            out.q[i] = q;
            out.qd[i] = self.qd[i] + self.rng.normal(self.sensors.velocity_sigma[i]);
        }
        Ok(())
    }
    fn sync_time(&mut self, t: f64) {
        self.t = t;
    }
}

impl PlantIntrospection for RigidBodyPlant {
    fn joint_name(&self, joint: usize) -> Option<&str> {
        self.names.get(joint).map(String::as_str)
    }
    fn is_prismatic(&self, joint: usize) -> bool {
        self.prismatic[joint]
    }
    fn tip_pose(&mut self) -> Option<Isometry3<f64>> {
        let m = &self.arm.model;
        dyn_::forward_kinematics(m, &mut self.fk_data, &self.q).ok()?;
        dyn_::frame_pose(m, &self.fk_data, m.tip()).ok()
    }
    fn tip_pose_at(&mut self, q: &[f64]) -> Result<Option<Isometry3<f64>>, PlantError> {
        check_length("q", q.len(), self.q.len())?;
        let m = &self.arm.model;
        dyn_::forward_kinematics(m, &mut self.fk_data, q).map_err(PlantError::Dynamics)?;
        dyn_::frame_pose(m, &self.fk_data, m.tip())
            .map(Some)
            .map_err(PlantError::Dynamics)
    }
    /// Rigid body and reflected rotors (the model's armature: counted once,
    /// in the kinetic energy), gravity, and the joint-stop springs when
    /// stops are on.
    fn energy(&mut self) -> Option<f64> {
        let m = &self.arm.model;
        let ke = dyn_::kinetic_energy(m, &mut self.fk_data, &self.q, &self.qd).ok()?;
        let pe = dyn_::potential_energy(m, &mut self.fk_data, &self.q).ok()?;
        let stop: f64 = match &self.arm.stops {
            Some(s) => (0..self.q.len())
                .map(|i| s.energy(self.q[i], self.arm.lower[i], self.arm.upper[i]))
                .sum(),
            None => 0.0,
        };
        Some(ke + pe + stop)
    }
    fn joint_torques(&self, input: &[f64], out: &mut [f64]) -> Result<(), PlantError> {
        let n = self.q.len();
        check_length("input", input.len(), n)?;
        check_length("out", out.len(), n)?;
        for i in 0..n {
            out[i] = self.arm.drives[i].joint_torque(input[i], self.qd[i], self.arm.coulomb_eps);
        }
        Ok(())
    }
    fn evaluations(&self) -> u64 {
        self.ws.evaluations
    }
}

fn check_length(what: &'static str, got: usize, expected: usize) -> Result<(), PlantError> {
    if got == expected {
        Ok(())
    } else {
        Err(PlantError::Length { what, expected, got })
    }
}
