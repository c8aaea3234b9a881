//! A plant of one's own under an armctl controller: a planar 2R arm by ABA
//! and semi-implicit Euler, implementing the five required `Plant` methods
//! and, of `PlantIntrospection`, only the tip pose (energy, joint names and
//! torques keep their defaults). Computed torque drives it along a quintic.
//!
//! Run: `cargo run -p armctl-sim --example own_plant`

use armctl_control::ComputedTorque;
use armctl_dynamics::{aba, forward_kinematics, frame_pose, robots, Data, Model};
use armctl_sim::{Plant, PlantError, PlantIntrospection, RunConfig, Runner, SimError, TrajectoryReference};
use armctl_trajectory::QuinticJoint;
use nalgebra::{DVector, Isometry3};

/// The arm at rest at q = 0 (`tests/tests/any_controller_any_plant.rs`
/// runs every controller on it too).
pub struct MyArm {
    model: Model,
    data: Data,
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
}

impl MyArm {
    /// The rigid `model`, at rest at q = 0, t = 0.
    pub fn new(model: Model) -> Self {
        let n = model.nv();
        MyArm {
            data: model.data(),
            model,
            t: 0.0,
            q: vec![0.0; n],
            qd: vec![0.0; n],
        }
    }
}

impl Plant for MyArm {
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
        self.t = t;
        self.q.copy_from_slice(q);
        self.qd.copy_from_slice(qd);
        Ok(())
    }
    fn step(&mut self, input: &[f64], dt: f64) -> Result<(), PlantError> {
        let qdd = aba(&self.model, &mut self.data, &self.q, &self.qd, input).map_err(PlantError::Dynamics)?;
        for i in 0..self.q.len() {
            self.qd[i] += dt * qdd[i];
            self.q[i] += dt * self.qd[i];
        }
        self.t += dt;
        Ok(())
    }
}

impl PlantIntrospection for MyArm {
    fn tip_pose_at(&mut self, q: &[f64]) -> Result<Option<Isometry3<f64>>, PlantError> {
        forward_kinematics(&self.model, &mut self.data, q).map_err(PlantError::Dynamics)?;
        let pose = frame_pose(&self.model, &self.data, self.model.tip()).map_err(PlantError::Dynamics)?;
        Ok(Some(pose))
    }
    fn tip_pose(&mut self) -> Option<Isometry3<f64>> {
        forward_kinematics(&self.model, &mut self.data, &self.q).ok()?;
        frame_pose(&self.model, &self.data, self.model.tip()).ok()
    }
}

#[allow(dead_code)] // not called when the test suite includes this file
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::planar_2r(1.0, 1.0, 1.0, 1.0);
    let target = DVector::from_row_slice(&[0.8, -0.5]);
    let path = QuinticJoint::rest_to_rest(&DVector::zeros(2), &target, 1.0)?;
    let controller = ComputedTorque::new(model.clone(), 0.005, &[100.0; 2], &[20.0; 2])?;
    let arm = MyArm::new(model);
    let reference = TrajectoryReference::joint(path);
    let mut runner = Runner::new(arm, controller, reference, RunConfig::new(0.001, 1.5))?;
    let log = runner.run()?;
    let m = log.metrics();
    println!(
        "{} samples; max joint error {:.2e} rad, max hand error {:.2e} m; energy column (not given): {}",
        log.len(),
        m.max_error_per_joint.iter().copied().fold(0.0, f64::max),
        m.max_hand_error_m,
        log.row(log.len() - 1)[log.layout.energy()]
    );
    assert!(
        m.max_hand_error_m < 1e-2,
        "computed torque on its own model tracks"
    );
    Ok(())
}
