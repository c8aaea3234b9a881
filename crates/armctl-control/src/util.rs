//! Shared checks and small allocation-free dense kernels used by every
//! controller (gain validation, measurement checks, an in-place Cholesky).

use crate::interface::{ControlError, Measurement, Reference, ReferenceKind};
use armctl_dynamics::{DynamicsError, FrameId, Model};
use armctl_trajectory::JointSample;
use nalgebra::DMatrix;

/// A gain that must be finite and ≥ 0.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<f64, ControlError> {
    if !value.is_finite() || value < 0.0 {
        return Err(ControlError::InvalidParameter {
            name: name.to_string(),
            reason: format!("must be finite and non-negative, got {value}"),
        });
    }
    Ok(value)
}

/// A gain that must be finite and > 0.
pub(crate) fn positive(name: &str, value: f64) -> Result<f64, ControlError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(ControlError::InvalidParameter {
            name: name.to_string(),
            reason: format!("must be finite and positive, got {value}"),
        });
    }
    Ok(value)
}

/// Per-joint gains: length `n`, each finite and ≥ 0.
pub(crate) fn joint_gains(name: &str, values: &[f64], n: usize) -> Result<Vec<f64>, ControlError> {
    if values.len() != n {
        return Err(ControlError::DimensionMismatch {
            what: name.to_string(),
            expected: n,
            got: values.len(),
        });
    }
    for (i, &v) in values.iter().enumerate() {
        non_negative(&format!("{name}[{i}]"), v)?;
    }
    Ok(values.to_vec())
}

/// The sample period: finite and > 0.
pub(crate) fn period(value: f64) -> Result<f64, ControlError> {
    positive("period", value)
}

/// Two models that must have the same number of joints.
pub(crate) fn same_dof(what: &str, expected: usize, model: &Model) -> Result<(), ControlError> {
    if model.nv() != expected {
        return Err(ControlError::DimensionMismatch {
            what: what.to_string(),
            expected,
            got: model.nv(),
        });
    }
    Ok(())
}

/// Resolves the tip frame of a Cartesian controller: the given id, or the
/// model's default tip; a model without frames is an error.
pub(crate) fn resolve_tip(model: &Model, tip: Option<FrameId>) -> Result<FrameId, ControlError> {
    let frames = model.frames().len();
    if frames == 0 {
        return Err(ControlError::MissingTipFrame { frame: None });
    }
    let id = tip.unwrap_or_else(|| model.tip());
    if id >= frames {
        return Err(ControlError::MissingTipFrame { frame: Some(id) });
    }
    Ok(id)
}

/// Lengths and finiteness of a measurement.
pub(crate) fn check_measurement(m: &Measurement, n: usize) -> Result<(), ControlError> {
    if m.q.len() != n {
        return Err(ControlError::DimensionMismatch {
            what: "measurement.q".to_string(),
            expected: n,
            got: m.q.len(),
        });
    }
    if m.qd.len() != n {
        return Err(ControlError::DimensionMismatch {
            what: "measurement.qd".to_string(),
            expected: n,
            got: m.qd.len(),
        });
    }
    for j in 0..n {
        if !m.q[j].is_finite() || !m.qd[j].is_finite() {
            return Err(ControlError::NonFiniteMeasurement { t: m.t, joint: j });
        }
    }
    Ok(())
}

/// Length of the command buffer.
pub(crate) fn check_command(command: &[f64], n: usize) -> Result<(), ControlError> {
    if command.len() != n {
        return Err(ControlError::DimensionMismatch {
            what: "command".to_string(),
            expected: n,
            got: command.len(),
        });
    }
    Ok(())
}

/// Runs a controller's step and, if it fails, zeroes `command`: whatever
/// the law had written (a NaN from a NaN target, half a command before a
/// model error) never reaches a caller that applies the buffer anyway.
#[inline]
pub(crate) fn zeroed_on_error(
    command: &mut [f64],
    step: impl FnOnce(&mut [f64]) -> Result<(), ControlError>,
) -> Result<(), ControlError> {
    let result = step(command);
    if result.is_err() {
        command.fill(0.0);
    }
    result
}

/// The joint part of `reference`, each vector of length `n`.
pub(crate) fn joint_reference(reference: &Reference, n: usize) -> Result<&JointSample, ControlError> {
    let s = reference.joint.as_ref().ok_or(ControlError::MissingReference {
        needed: ReferenceKind::Joint,
    })?;
    check_joint_sample(s, n)?;
    Ok(s)
}

/// Every entry finite, else a typed error naming the first bad joint.
pub(crate) fn check_finite_command(t: f64, command: &[f64]) -> Result<(), ControlError> {
    match command.iter().position(|v| !v.is_finite()) {
        Some(joint) => Err(ControlError::NonFiniteCommand { t, joint }),
        None => Ok(()),
    }
}

/// Wraps a dynamics error, kept as the source, with the sample time.
pub(crate) fn model_error(t: f64) -> impl Fn(DynamicsError) -> ControlError {
    move |source| ControlError::Model { t, source }
}

/// In-place lower Cholesky factor of the leading `n×n` block of `a`
/// (upper triangle left untouched). Returns false when the block is not
/// numerically positive definite: a pivot at or below `8 n ε` times its
/// diagonal entry is rounding noise (a rank-deficient matrix factored in
/// floating point leaves pivots of that size of either sign, so testing
/// `≤ 0` alone would accept or reject an exactly singular J M⁻¹ Jᵀ
/// depending on the last bit of the kinematics). Allocation-free.
pub(crate) fn cholesky_in_place(a: &mut DMatrix<f64>, n: usize) -> bool {
    let noise = 8.0 * n as f64 * f64::EPSILON;
    for j in 0..n {
        let diag = a[(j, j)];
        let mut d = diag;
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.is_nan() || d <= noise * diag.abs() || d.is_infinite() {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place with the factor from [`cholesky_in_place`].
pub(crate) fn cholesky_solve(l: &DMatrix<f64>, n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// A joint sample's q, q̇ and q̈ have length `n`.
pub(crate) fn check_joint_sample(s: &JointSample, n: usize) -> Result<(), ControlError> {
    for (what, len) in [
        ("reference.q", s.q.len()),
        ("reference.qd", s.qd.len()),
        ("reference.qdd", s.qdd.len()),
    ] {
        if len != n {
            return Err(ControlError::DimensionMismatch {
                what: what.to_string(),
                expected: n,
                got: len,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_a_spd_system() {
        let a = DMatrix::from_row_slice(3, 3, &[4.0, 2.0, 0.4, 2.0, 5.0, 1.0, 0.4, 1.0, 3.0]);
        let mut l = a.clone();
        assert!(cholesky_in_place(&mut l, 3));
        let x_true = [1.0, -2.0, 0.5];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a[(i, j)] * x_true[j]).sum();
        }
        cholesky_solve(&l, 3, &mut b);
        for i in 0..3 {
            assert!((b[i] - x_true[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn cholesky_rejects_indefinite() {
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(!cholesky_in_place(&mut a, 2));
    }
}
