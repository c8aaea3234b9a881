//! Singularity monitoring: the singular values of the task Jacobian (3×n
//! position rows, or the full 6×n [v; ω] — mixed units, m/rad and rad/rad)
//! at a configuration and along a joint path, for reports such as the
//! Li–Han triangle (one singular value drops to zero on side 3).
//! These allocate (an SVD of an m×n copy); they are for reports, not for
//! the per-sample control path.

use crate::error::TrajectoryError;
use crate::sample::{JointSample, JointTrajectory};
use crate::sampling::SampleClock;
use armctl_dynamics::{frame_pose_jacobian, frame_position_jacobian, Data, FrameId, Model};
use nalgebra::DMatrix;

/// Which rows of the Jacobian count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskRows {
    /// The 3 linear-velocity rows (position tasks).
    Position,
    /// All 6 rows [v; ω].
    Pose,
}

/// Singular values (descending) of the task Jacobian of `frame` at `q`.
pub fn singular_values(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    rows: TaskRows,
) -> Result<Vec<f64>, TrajectoryError> {
    let wrap = |source| TrajectoryError::Dynamics { step: 0, source };
    let n = model.nv();
    let j = match rows {
        TaskRows::Position => {
            let (_, j) = frame_position_jacobian(model, data, q, frame).map_err(wrap)?;
            DMatrix::from_fn(3, n, |r, c| j[(r, c)])
        }
        TaskRows::Pose => {
            let (_, j) = frame_pose_jacobian(model, data, q, frame).map_err(wrap)?;
            DMatrix::from_fn(6, n, |r, c| j[(r, c)])
        }
    };
    let mut s: Vec<f64> = j.singular_values().iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    Ok(s)
}

/// Singular values sampled along a joint path.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularProfile {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// Singular values at each time, descending.
    pub values: Vec<Vec<f64>>,
}

impl SingularProfile {
    /// The smallest singular value over the path and when it occurs.
    pub fn minimum(&self) -> (f64, f64) {
        let mut best = (f64::INFINITY, 0.0);
        for (t, v) in self.times.iter().zip(&self.values) {
            if let Some(&m) = v.last() {
                if m < best.0 {
                    best = (m, *t);
                }
            }
        }
        best
    }
}

/// Singular values of the task Jacobian along `traj`, every `period` s.
pub fn singular_values_along(
    model: &Model,
    frame: FrameId,
    traj: &dyn JointTrajectory,
    period: f64,
    rows: TaskRows,
) -> Result<SingularProfile, TrajectoryError> {
    let clock = SampleClock::new(period, traj.duration())?;
    let mut data = model.data();
    let mut s = JointSample::zeros(traj.dof());
    let mut profile = SingularProfile {
        times: Vec::with_capacity(clock.len()),
        values: Vec::with_capacity(clock.len()),
    };
    for (k, t) in clock.times() {
        traj.sample_into(t, &mut s);
        let v = singular_values(model, &mut data, s.q.as_slice(), frame, rows).map_err(|e| match e {
            TrajectoryError::Dynamics { source, .. } => TrajectoryError::Dynamics { step: k, source },
            other => other,
        })?;
        profile.times.push(t);
        profile.values.push(v);
    }
    Ok(profile)
}
