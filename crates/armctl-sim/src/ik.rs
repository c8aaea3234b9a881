//! Inverse kinematics for scenarios: hand paths become joint references
//! through `armctl_trajectory::convert::cartesian_to_joint` (the project's
//! IK), and a start configuration on a hand path comes from a small
//! Levenberg–Marquardt position solve with multi-start ([`position_ik`]).
//!
//! Runs once, before the simulation (it allocates).

use armctl_dynamics::{self as dynamics, Data, Model, ReferenceFrame};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

const LAMBDA: f64 = 1e-4;
const TOL: f64 = 1e-11;
const MAX_ITER: usize = 200;
const MAX_STEP: f64 = 0.3;

/// The default IK seed: mid-range of finite joint limits, else 0.
pub fn default_seed(model: &Model) -> Vec<f64> {
    model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            if lo.is_finite() && hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                0.0
            }
        })
        .collect()
}

fn task_error(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    target: &Vector3<f64>,
    orientation: Option<&UnitQuaternion<f64>>,
    e: &mut DVector<f64>,
) -> Result<(), String> {
    dynamics::forward_kinematics(model, data, q).map_err(|e| e.to_string())?;
    let pose = dynamics::frame_pose(model, data, model.tip()).map_err(|e| e.to_string())?;
    let dp = target - pose.translation.vector;
    e[0] = dp.x;
    e[1] = dp.y;
    e[2] = dp.z;
    if let Some(rd) = orientation {
        let w = (rd * pose.rotation.inverse()).scaled_axis();
        e[3] = w.x;
        e[4] = w.y;
        e[5] = w.z;
    }
    Ok(())
}

/// Jacobian rows used (3 for position, 6 for pose), world-aligned.
fn jacobian(model: &Model, data: &mut Data, q: &[f64], rows: usize) -> Result<DMatrix<f64>, String> {
    let j = dynamics::frame_jacobian(model, data, q, model.tip(), ReferenceFrame::WorldAligned)
        .map_err(|e| e.to_string())?;
    Ok(DMatrix::from_fn(rows, j.ncols(), |r, c| j[(r, c)]))
}

/// Damped pseudo-inverse solve `x = Jᵀ (J Jᵀ + λ² I)⁻¹ b`.
fn dls(j: &DMatrix<f64>, b: &DVector<f64>, lambda: f64) -> Result<DVector<f64>, String> {
    let mut a = j * j.transpose();
    for i in 0..a.nrows() {
        a[(i, i)] += lambda * lambda;
    }
    let y = a.cholesky().ok_or("singular Jacobian")?.solve(b);
    Ok(j.transpose() * y)
}

fn solve(
    model: &Model,
    data: &mut Data,
    target: &Vector3<f64>,
    orientation: Option<&UnitQuaternion<f64>>,
    seed: &[f64],
) -> Result<Vec<f64>, String> {
    // Levenberg–Marquardt on the DLS step: λ shrinks on success, grows on
    // failure, so wrist singularities (q₅ = 0) do not stall the solve.
    let rows = if orientation.is_some() { 6 } else { 3 };
    let mut q = seed.to_vec();
    let mut trial = q.clone();
    let mut e = DVector::zeros(rows);
    let mut e_trial = DVector::zeros(rows);
    task_error(model, data, &q, target, orientation, &mut e)?;
    let mut lambda = 1e-2;
    for _ in 0..MAX_ITER {
        if e.norm() < TOL {
            return Ok(q);
        }
        let j = jacobian(model, data, &q, rows)?;
        let dq = dls(&j, &e, lambda)?;
        let scale = (MAX_STEP / dq.amax()).min(1.0);
        for i in 0..q.len() {
            trial[i] = q[i] + scale * dq[i];
        }
        task_error(model, data, &trial, target, orientation, &mut e_trial)?;
        if e_trial.norm() < e.norm() {
            q.copy_from_slice(&trial);
            e.copy_from(&e_trial);
            lambda = (lambda / 3.0).max(LAMBDA);
        } else {
            lambda = (lambda * 4.0).min(10.0);
        }
    }
    task_error(model, data, &q, target, orientation, &mut e)?;
    if e.norm() < 1e-7 {
        Ok(q)
    } else {
        Err(format!(
            "no solution for the hand at ({:.4}, {:.4}, {:.4}) m (residual {:.3e}): out of reach?",
            target.x,
            target.y,
            target.z,
            e.norm()
        ))
    }
}

/// Position-only solve from `seed`, retried with the base joint turned
/// towards the target (and 90°, 180° from it) when the seed is in a local
/// minimum of the residual.
fn reach(model: &Model, data: &mut Data, target: &Vector3<f64>, seed: &[f64]) -> Result<Vec<f64>, String> {
    let first = solve(model, data, target, None, seed);
    if first.is_ok() || seed.is_empty() {
        return first;
    }
    let az = target.y.atan2(target.x);
    for turn in [
        0.0,
        std::f64::consts::PI,
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::FRAC_PI_2,
    ] {
        let mut s = seed.to_vec();
        s[0] = az + turn;
        if let Ok(q) = solve(model, data, target, None, &s) {
            return Ok(q);
        }
    }
    first
}

/// Joint positions putting the tip at `target` (position only), from `seed`.
pub fn position_ik(model: &Model, target: Vector3<f64>, seed: &[f64]) -> Result<Vec<f64>, String> {
    let mut data = model.data();
    let mut q = reach(model, &mut data, &target, seed)?;
    wrap_revolute(model, &mut q);
    Ok(q)
}

/// Wraps revolute angles into (−π, π] (same pose, the branch nearest zero).
fn wrap_revolute(model: &Model, q: &mut [f64]) {
    use std::f64::consts::{PI, TAU};
    for (i, j) in model.joints().iter().enumerate() {
        if matches!(j.joint_type, armctl_dynamics::JointType::Revolute { .. }) {
            q[i] -= TAU * ((q[i] + PI) / TAU).floor();
        }
    }
}
