//! The JSON Lines state format of `armctl dynamics`: reading one input line
//! into a [`State`] ([`parse_state`]), evaluating every kinematic and dynamic
//! quantity on it and writing the output line ([`evaluate`]). Errors are
//! typed ([`StateError`]) and name the key and joint; the caller adds the
//! file and line.
//!
//! Input: one JSON object per line with `q` (required) and `qd`, `qdd`,
//! `tau` (each defaults to zeros); other keys are ignored, blank lines and a
//! header line (an object with `joint_names` and no `q`) are skipped, so a
//! fixture file can be fed back in unchanged.
//!
//! Output: a first line `{"joint_names": [...]}` ([`header_line`]), then per
//! state the inputs and `tip_pose` (4×4 row-major), `jacobian` (6×n
//! row-major, rows [v; ω], world-aligned axes at the tip origin),
//! `mass_matrix` (n×n row-major), `inverse_dynamics` (from `qdd`), `gravity`,
//! `coriolis_times_qd` and `forward_dynamics` (from `tau`).

use std::fmt::{self, Write as _};

use armctl_dynamics::{self as dynamics, Data, DynamicsError, FrameId, Model, ReferenceFrame};
use serde_json::Value;

/// The four state vectors of one input line, each of length `nv`.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities (default zeros).
    pub qd: Vec<f64>,
    /// Joint accelerations for inverse dynamics (default zeros).
    pub qdd: Vec<f64>,
    /// Joint torques/forces for forward dynamics (default zeros).
    pub tau: Vec<f64>,
}

/// Why a line cannot be used.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum StateError {
    /// The line is not valid JSON.
    Json {
        /// 1-based column of the error in the line.
        column: usize,
        /// The parser's message, without its own (always 1) line number.
        message: String,
    },
    /// The line is JSON but not an object.
    NotObject,
    /// The object has no `q`.
    MissingQ,
    /// A key that must hold an array of numbers holds something else.
    NotArray {
        /// The key.
        key: String,
        /// What it holds, as JSON.
        got: String,
    },
    /// A vector with the wrong number of entries.
    Length {
        /// The key.
        key: String,
        /// Its length.
        got: usize,
        /// The model's number of joints.
        expected: usize,
        /// The model's name.
        model: String,
    },
    /// An entry that is not a finite number.
    NotFinite {
        /// The key.
        key: String,
        /// The entry's index (joint index, from 0).
        index: usize,
        /// The joint's name.
        joint: String,
        /// The entry, as JSON.
        got: String,
    },
    /// A kernel refused the state.
    Dynamics(DynamicsError),
    /// A result overflowed: the state is too large for floating point.
    NotFiniteResult {
        /// The output key.
        key: &'static str,
        /// The entry's index.
        index: usize,
        /// The value (±inf or NaN).
        value: f64,
    },
}

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StateError::Json { column, message } => write!(f, "not valid JSON (column {column}): {message}"),
            StateError::NotObject => f.write_str("expected a JSON object with key `q`"),
            StateError::MissingQ => f.write_str("missing key `q`"),
            StateError::NotArray { key, got } => write!(f, "`{key}` must be an array of numbers, got {got}"),
            StateError::Length {
                key,
                got,
                expected,
                model,
            } => write!(
                f,
                "`{key}` has length {got}, expected {expected} (model `{model}` has {expected} joints)"
            ),
            StateError::NotFinite {
                key,
                index,
                joint,
                got,
            } => {
                write!(
                    f,
                    "`{key}`[{index}] (joint `{joint}`) is not a finite number: {got}"
                )
            }
            StateError::Dynamics(e) => write!(f, "{e}"),
            StateError::NotFiniteResult { key, index, value } => write!(
                f,
                "`{key}`[{index}] evaluated to {value}: the state is too large to evaluate in floating point"
            ),
        }
    }
}

impl std::error::Error for StateError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StateError::Dynamics(e) => Some(e),
            _ => None,
        }
    }
}

/// The first output line, `{"joint_names": [...]}` and a newline.
pub fn header_line(model: &Model) -> String {
    let names: Vec<Value> = model
        .joints()
        .iter()
        .map(|j| Value::String(j.name.clone()))
        .collect();
    let mut s = serde_json::json!({ "joint_names": names }).to_string();
    s.push('\n');
    s
}

/// Parses one line; `Ok(None)` for a blank or header line.
pub fn parse_state(line: &str, model: &Model) -> Result<Option<State>, StateError> {
    if line.trim().is_empty() {
        return Ok(None);
    }
    let value: Value = serde_json::from_str(line).map_err(|e| {
        // serde_json says "at line 1 column N" of this one-line document:
        // keep only the column, the file line is prefixed by the caller.
        let mut message = e.to_string();
        if let Some(i) = message.rfind(" at line ") {
            message.truncate(i);
        }
        StateError::Json {
            column: e.column(),
            message,
        }
    })?;
    let Value::Object(obj) = value else {
        return Err(StateError::NotObject);
    };
    if !obj.contains_key("q") {
        if obj.contains_key("joint_names") {
            return Ok(None);
        }
        return Err(StateError::MissingQ);
    }
    let n = model.nv();
    let vector = |key: &str| -> Result<Vec<f64>, StateError> {
        match obj.get(key) {
            None if key != "q" => Ok(vec![0.0; n]),
            None => Err(StateError::MissingQ),
            Some(Value::Array(items)) => {
                if items.len() != n {
                    return Err(StateError::Length {
                        key: key.to_string(),
                        got: items.len(),
                        expected: n,
                        model: model.name().to_string(),
                    });
                }
                items
                    .iter()
                    .enumerate()
                    .map(|(i, v)| match v.as_f64() {
                        Some(x) if x.is_finite() => Ok(x),
                        _ => Err(StateError::NotFinite {
                            key: key.to_string(),
                            index: i,
                            joint: model.joints()[i].name.clone(),
                            got: v.to_string(),
                        }),
                    })
                    .collect()
            }
            Some(other) => Err(StateError::NotArray {
                key: key.to_string(),
                got: other.to_string(),
            }),
        }
    };
    Ok(Some(State {
        q: vector("q")?,
        qd: vector("qd")?,
        qdd: vector("qdd")?,
        tau: vector("tau")?,
    }))
}

/// Evaluates every output for one state at frame `tip` and appends its JSON
/// line (with a trailing newline) to `out`. On error `out` may hold part of
/// the line: the caller discards it.
pub fn evaluate(
    model: &Model,
    data: &mut Data,
    tip: FrameId,
    s: &State,
    out: &mut String,
) -> Result<(), StateError> {
    evaluate_with(model, data, tip, s, false, out)
}

/// [`evaluate`], and with `regressor` also `torque_regressor` (Y(q, q̇, q̈),
/// n × 10n row-major, body columns in Pinocchio's parameter order, as
/// `computeJointTorqueRegressor`) and `dynamic_parameters` (the model's π,
/// so `inverse_dynamics` = Y π).
pub fn evaluate_with(
    model: &Model,
    data: &mut Data,
    tip: FrameId,
    s: &State,
    regressor: bool,
    out: &mut String,
) -> Result<(), StateError> {
    let n = model.nv();
    let err = StateError::Dynamics;

    let jac = dynamics::frame_jacobian(model, data, &s.q, tip, ReferenceFrame::WorldAligned).map_err(err)?;
    let jacobian: Vec<f64> = (0..6)
        .flat_map(|r| (0..n).map(move |c| (r, c)))
        .map(|(r, c)| jac[(r, c)])
        .collect();
    let pose = dynamics::frame_pose(model, data, tip)
        .map_err(err)?
        .to_homogeneous();
    let tip_pose: Vec<f64> = (0..4)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .map(|(r, c)| pose[(r, c)])
        .collect();
    let m = dynamics::crba(model, data, &s.q).map_err(err)?;
    let mass_matrix: Vec<f64> = (0..n)
        .flat_map(|r| (0..n).map(move |c| (r, c)))
        .map(|(r, c)| m[(r, c)])
        .collect();
    let inverse_dynamics = dynamics::rnea(model, data, &s.q, &s.qd, &s.qdd)
        .map_err(err)?
        .as_slice()
        .to_vec();
    let gravity = dynamics::gravity(model, data, &s.q)
        .map_err(err)?
        .as_slice()
        .to_vec();
    let coriolis = dynamics::coriolis_times_qd(model, data, &s.q, &s.qd)
        .map_err(err)?
        .as_slice()
        .to_vec();
    let forward = dynamics::aba(model, data, &s.q, &s.qd, &s.tau)
        .map_err(err)?
        .as_slice()
        .to_vec();

    let (torque_regressor, dynamic_parameters) = if regressor {
        let y = dynamics::torque_regressor(model, data, &s.q, &s.qd, &s.qdd).map_err(err)?;
        let rows: Vec<f64> = (0..y.nrows())
            .flat_map(|r| (0..y.ncols()).map(move |c| (r, c)))
            .map(|(r, c)| y[(r, c)])
            .collect();
        (rows, model.dynamic_parameters().as_slice().to_vec())
    } else {
        (Vec::new(), Vec::new())
    };
    let mut fields: Vec<(&str, &[f64])> = vec![
        ("q", &s.q),
        ("qd", &s.qd),
        ("qdd", &s.qdd),
        ("tau", &s.tau),
        ("tip_pose", &tip_pose),
        ("jacobian", &jacobian),
        ("mass_matrix", &mass_matrix),
        ("inverse_dynamics", &inverse_dynamics),
        ("gravity", &gravity),
        ("coriolis_times_qd", &coriolis),
        ("forward_dynamics", &forward),
    ];
    if regressor {
        fields.push(("torque_regressor", &torque_regressor));
        fields.push(("dynamic_parameters", &dynamic_parameters));
    }
    out.push('{');
    for (k, (key, values)) in fields.iter().enumerate() {
        if k > 0 {
            out.push_str(", ");
        }
        let _ = write!(out, "\"{key}\": [");
        for (i, x) in values.iter().enumerate() {
            if !x.is_finite() {
                return Err(StateError::NotFiniteResult {
                    key,
                    index: i,
                    value: *x,
                });
            }
            if i > 0 {
                out.push_str(", ");
            }
            // `{:?}` prints the shortest round-trip form, with an exponent when
            // needed: always a valid JSON number for finite values.
            let _ = write!(out, "{x:?}");
        }
        out.push(']');
    }
    out.push_str("}\n");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use armctl_dynamics::robots;

    #[test]
    fn parse_state_reports_length_and_non_numbers() {
        let model = robots::try_planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
        assert!(parse_state("", &model).unwrap().is_none());
        assert!(parse_state(r#"{"joint_names": ["a"]}"#, &model)
            .unwrap()
            .is_none());
        let e = parse_state(r#"{"q": [1, 2, 3]}"#, &model)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("`q` has length 3, expected 2"), "{e}");
        let e = parse_state(r#"{"q": [1, "x"]}"#, &model)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("`q`[1]"), "{e}");
        let e = parse_state(r#"{"q": [1, 2], "qd": 3}"#, &model)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("`qd` must be an array"), "{e}");
        let s = parse_state(r#"{"q": [1, 2], "extra": true}"#, &model)
            .unwrap()
            .unwrap();
        assert_eq!(s.q, vec![1.0, 2.0]);
        assert_eq!(s.tau, vec![0.0, 0.0]);
    }
}
