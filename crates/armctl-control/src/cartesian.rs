//! Task-space kinematics shared by the Cartesian controllers: the tip
//! Jacobian, the pose error ΔX = X − X_d (position, and orientation on
//! SO(3)), and Jᵀ·f products, all into preallocated storage.

use crate::interface::{ControlError, Measurement, Reference, ReferenceKind};
use crate::util;
use armctl_dynamics::{self as dynamics, Data, FrameId, Model, ReferenceFrame};
use armctl_trajectory::{orientation_error, CartesianSample};
use nalgebra::{UnitQuaternion, Vector3, Vector6};

/// Which task coordinates a Cartesian controller regulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskSpace {
    /// Tip position only: ΔX ∈ ℝ³, J the 3×n linear rows.
    Position,
    /// Position and orientation: ΔX = [Δp; φ] ∈ ℝ⁶, J the full 6×n
    /// geometric Jacobian (world-aligned, rows [v; ω]).
    Pose,
}

impl TaskSpace {
    /// Task dimension m (3 or 6).
    pub fn dim(self) -> usize {
        match self {
            TaskSpace::Position => 3,
            TaskSpace::Pose => 6,
        }
    }
}

/// The controller-side kinematic model: model, scratch and tip frame.
#[derive(Debug, Clone)]
pub(crate) struct TaskKinematics {
    pub model: Model,
    pub data: Data,
    pub tip: FrameId,
    pub space: TaskSpace,
    /// ΔX = X − X_d (first `space.dim()` entries used).
    pub error: Vector6<f64>,
    /// Current tip position / orientation.
    pub position: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
}

impl TaskKinematics {
    pub fn new(model: Model, tip: Option<FrameId>, space: TaskSpace) -> Result<Self, ControlError> {
        let tip = util::resolve_tip(&model, tip)?;
        let data = model.data();
        Ok(TaskKinematics {
            model,
            data,
            tip,
            space,
            error: Vector6::zeros(),
            position: Vector3::zeros(),
            orientation: UnitQuaternion::identity(),
        })
    }

    /// The Cartesian part of a reference, with orientation when needed.
    pub fn target<'r>(&self, t: f64, reference: &'r Reference) -> Result<&'r CartesianSample, ControlError> {
        let target = reference
            .cartesian
            .as_ref()
            .ok_or(ControlError::MissingReference {
                needed: ReferenceKind::Cartesian,
            })?;
        if self.space == TaskSpace::Pose && target.orientation.is_none() {
            return Err(ControlError::MissingOrientation { t });
        }
        Ok(target)
    }

    /// Jacobian into `data.jacobian`, tip pose, and ΔX = X − X_d.
    pub fn update(&mut self, m: &Measurement, target: &CartesianSample) -> Result<(), ControlError> {
        let q = m.q.as_slice();
        dynamics::frame_jacobian(
            &self.model,
            &mut self.data,
            q,
            self.tip,
            ReferenceFrame::WorldAligned,
        )
        .map_err(util::model_error(m.t))?;
        let pose = dynamics::frame_pose(&self.model, &self.data, self.tip).map_err(util::model_error(m.t))?;
        self.position = pose.translation.vector;
        self.orientation = pose.rotation;
        let dp = self.position - target.position;
        self.error.fixed_rows_mut::<3>(0).copy_from(&dp);
        match (self.space, target.orientation.as_ref()) {
            (TaskSpace::Pose, Some(qd)) => {
                let phi = orientation_error(&self.orientation, qd);
                self.error.fixed_rows_mut::<3>(3).copy_from(&phi);
            }
            _ => self.error.fixed_rows_mut::<3>(3).fill(0.0),
        }
        Ok(())
    }

    /// Task velocity J q̇ (first `dim` entries) from the last `update`.
    pub fn task_velocity(&self, qd: &[f64]) -> Vector6<f64> {
        let mut v = Vector6::zeros();
        let j = &self.data.jacobian;
        for r in 0..self.space.dim() {
            let mut s = 0.0;
            for (c, &qdc) in qd.iter().enumerate() {
                s += j[(r, c)] * qdc;
            }
            v[r] = s;
        }
        v
    }

    /// `out += scale · Jᵀ f` over the first `dim` rows of J.
    pub fn add_jt_times(&self, f: &Vector6<f64>, scale: f64, out: &mut [f64]) {
        let j = &self.data.jacobian;
        for (c, o) in out.iter_mut().enumerate() {
            let mut s = 0.0;
            for r in 0..self.space.dim() {
                s += j[(r, c)] * f[r];
            }
            *o += scale * s;
        }
    }
}
