//! [`Data`]: the preallocated workspace every kernel writes into, and the
//! cheap input checks (length, finiteness) shared by the kernels.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, Matrix6xX, Quaternion, Vector6};

use crate::aba::ArtInertia;
use crate::error::DynamicsError;
use crate::joint::Xform;
use crate::model::Model;
use crate::spatial::{BodyInertia, Force, Motion, Se3};

/// Preallocated workspace; results of the last call live here.
///
/// Create with [`Model::data`]; one `Data` per thread. The public fields are
/// the results of the kernels; the private ones are per-body scratch stored
/// contiguously so the recursions walk memory in order.
#[derive(Debug, Clone)]
pub struct Data {
    /// World pose of every joint/body frame (after `forward_kinematics`).
    pub body_poses: Vec<Isometry3<f64>>,
    /// Output of `rnea` / `rnea_with_wrench`.
    pub tau: DVector<f64>,
    /// Output of `gravity`.
    pub gravity: DVector<f64>,
    /// Output of `coriolis_times_qd`.
    pub coriolis_times_qd: DVector<f64>,
    /// Joint-space inertia M(q), full symmetric.
    pub mass_matrix: DMatrix<f64>,
    /// Coriolis matrix C(q, q̇) from Christoffel symbols.
    pub coriolis: DMatrix<f64>,
    /// Output of `aba`.
    pub qdd: DVector<f64>,
    /// 6×n frame Jacobian, rows [v; ω].
    pub jacobian: Matrix6xX<f64>,
    /// J̇ q̇ (6-vector, [v; ω]) of the last `jacobian_dot_times_qd` call.
    pub jdot_qd: Vector6<f64>,
    /// 3×n position Jacobian of the last `frame_position_jacobian` call.
    pub position_jacobian: nalgebra::Matrix3xX<f64>,
    /// n × 10·n regressor of `torque_regressor` / `slotine_li_regressor`
    /// (body columns, Pinocchio's parameter order).
    pub torque_regressor: DMatrix<f64>,

    /// True if `forward_kinematics` ran last (poses live in `body_poses`),
    /// false if a matrix pass did (poses live in `o_m_i`).
    pub(crate) poses_in_quaternions: bool,
    /// parent ← body transform (internal frames, see `joint.rs`) of the last pass.
    pub(crate) x: Vec<Xform>,
    /// Rotation matrices of the general-axis revolute joints (unused for the others).
    pub(crate) xg: Vec<Matrix3<f64>>,
    /// World pose of each body's internal frame, last matrix kinematics pass.
    pub(crate) o_m_i: Vec<Se3>,
    /// World rotation of each body's internal frame, last `forward_kinematics`.
    pub(crate) o_q: Vec<Quaternion<f64>>,
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    pub(crate) f: Vec<Force>,
    pub(crate) ic: Vec<BodyInertia>,
    /// CRBA: column j of the composite-force block (`I_c S_j`), in the
    /// frame of the joint being processed.
    pub(crate) fc: Vec<Force>,
    // ABA scratch
    pub(crate) ia: Vec<ArtInertia>,
    pub(crate) pa: Vec<Force>,
    pub(crate) u: Vec<Force>,
    pub(crate) d_inv: Vec<f64>,
    pub(crate) uu: Vec<f64>,
    pub(crate) c: Vec<Motion>,
    // Coriolis-matrix scratch (world frame)
    pub(crate) v_world: Vec<Vector6<f64>>,
    pub(crate) s_world: Vec<Vector6<f64>>,
    pub(crate) sdot_world: Vec<Vector6<f64>>,
    pub(crate) i_world: Vec<Matrix6<f64>>,
    pub(crate) b_world: Vec<Matrix6<f64>>,
    // Regressor scratch (its own forward pass, see regressor.rs)
    pub(crate) regressor: crate::regressor_pass::RegressorScratch,
}

impl Data {
    /// A workspace sized for `model` (same as [`Model::data`]).
    pub fn new(model: &Model) -> Data {
        let n = model.nv();
        Data {
            body_poses: vec![Isometry3::identity(); n],
            tau: DVector::zeros(n),
            gravity: DVector::zeros(n),
            coriolis_times_qd: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            qdd: DVector::zeros(n),
            jacobian: Matrix6xX::zeros(n),
            jdot_qd: Vector6::zeros(),
            position_jacobian: nalgebra::Matrix3xX::zeros(n),
            torque_regressor: DMatrix::zeros(n, crate::regressor::PARAMETERS_PER_BODY * n),
            poses_in_quaternions: false,
            x: vec![Xform::default(); n],
            xg: vec![Matrix3::identity(); n],
            o_m_i: vec![Se3::IDENTITY; n],
            o_q: vec![Quaternion::identity(); n],
            v: vec![Motion::ZERO; n],
            a: vec![Motion::ZERO; n],
            f: vec![Force::ZERO; n],
            ic: vec![BodyInertia::ZERO; n],
            fc: vec![Force::ZERO; n],
            ia: vec![ArtInertia::default(); n],
            pa: vec![Force::ZERO; n],
            u: vec![Force::ZERO; n],
            d_inv: vec![0.0; n],
            uu: vec![0.0; n],
            c: vec![Motion::ZERO; n],
            v_world: vec![Vector6::zeros(); n],
            s_world: vec![Vector6::zeros(); n],
            sdot_world: vec![Vector6::zeros(); n],
            i_world: vec![Matrix6::zeros(); n],
            b_world: vec![Matrix6::zeros(); n],
            regressor: crate::regressor_pass::RegressorScratch::new(model),
        }
    }

    pub(crate) fn fits(&self, model: &Model) -> bool {
        self.x.len() == model.nv()
    }
}

/// Axes in which a frame Jacobian is expressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Origin at the frame, axes of the world (Pinocchio's LOCAL_WORLD_ALIGNED).
    WorldAligned,
    /// Origin and axes of the frame (Pinocchio's LOCAL).
    Local,
}

/// Checks length and finiteness of one state argument.
#[inline]
pub(crate) fn check_arg(model: &Model, argument: &'static str, x: &[f64]) -> Result<(), DynamicsError> {
    let n = model.nv();
    if x.len() != n {
        return Err(DynamicsError::DimensionMismatch {
            argument,
            expected: n,
            got: x.len(),
        });
    }
    // Summing is cheaper than n branches; only on failure find the culprit.
    let s: f64 = x.iter().map(|v| v * 0.0).sum();
    if s != 0.0 {
        let index = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
        return Err(DynamicsError::NonFinite {
            argument,
            index,
            joint: model.joints[index].name.clone(),
        });
    }
    Ok(())
}

/// Panics are not allowed: a `Data` from another model is reported as a
/// dimension mismatch on `data`.
#[inline]
pub(crate) fn check_data(model: &Model, data: &Data) -> Result<(), DynamicsError> {
    if data.fits(model) {
        Ok(())
    } else {
        Err(DynamicsError::DimensionMismatch {
            argument: "data",
            expected: model.nv(),
            got: data.x.len(),
        })
    }
}

/// Results must be finite: finite but absurd inputs (q̇ ~ 1e200) can still
/// overflow, and that is reported rather than handed on as inf/NaN.
#[inline]
pub(crate) fn check_result(kernel: &'static str, x: &[f64]) -> Result<(), DynamicsError> {
    let s: f64 = x.iter().map(|v| v * 0.0).sum();
    if s == 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::NonFiniteResult { kernel })
    }
}
