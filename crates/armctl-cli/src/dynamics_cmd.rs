//! `armctl dynamics --model M [--tip LINK] --states FILE [--regressor]`: evaluates the
//! kinematics and dynamics of a model on states read from a JSON Lines file
//! and writes one JSON line per state, in the format of the reference
//! fixtures (`crates/armctl-dynamics/tests/fixtures/README.md`), so the output
//! can be compared with Pinocchio's or the Robotics Toolbox's line by line.
//!
//! Input: one JSON object per line with `q` (required) and `qd`, `qdd`,
//! `tau` (each defaults to zeros); other keys are ignored, blank lines and a
//! header line (an object with `joint_names` and no `q`) are skipped, so a
//! fixture file can be fed back in unchanged.
//!
//! Output: a first line `{"joint_names": [...]}`, then per state the inputs
//! and `tip_pose` (4×4 row-major), `jacobian` (6×n row-major, rows [v; ω],
//! world-aligned axes at the tip origin), `mass_matrix` (n×n row-major),
//! `inverse_dynamics` (from `qdd`), `gravity`, `coriolis_times_qd` and
//! `forward_dynamics` (from `tau`). With `--regressor`, also
//! `torque_regressor` (Y(q, q̇, q̈), n × 10·n row-major, body columns in
//! Pinocchio's parameter order, as `computeJointTorqueRegressor`) and
//! `dynamic_parameters` (the model's π, so τ = Y π).

use std::fmt::Write as _;
use std::io::{BufWriter, Write};

use armctl_dynamics::{self as dynamics, robots, Data, FrameId, Model, ReferenceFrame};
use serde_json::Value;

use crate::error::Args;
use crate::CliError;

/// The four state vectors of one input line.
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

/// Runs the subcommand.
pub fn main(args: &[String]) -> Result<(), CliError> {
    // `--regressor` is the one value-less option: taken out before the shared parser.
    let regressor = args.iter().any(|a| a == "--regressor");
    let args: Vec<String> = args.iter().filter(|a| *a != "--regressor").cloned().collect();
    let args = Args::parse(&args, &["model", "tip", "states"])?;
    if let Some(extra) = args.positional.first() {
        return Err(CliError::usage(format!("unexpected argument `{extra}`")));
    }
    let model = load_model(args.require("model")?, args.get("tip"))?;
    let states_path = args.require("states")?;
    let text = std::fs::read_to_string(states_path)
        .map_err(|e| CliError::failed(format!("{states_path}: cannot read: {e}")))?;

    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let io_err = |e: std::io::Error| CliError::failed(format!("cannot write output: {e}"));
    out.write_all(header_line(&model).as_bytes()).map_err(io_err)?;

    let mut data = model.data();
    let tip = model.tip();
    let mut line_buf = String::new();
    for (index, line) in text.lines().enumerate() {
        let line_no = index + 1;
        let at = |what: String| CliError::failed(format!("{states_path}:{line_no}: {what}"));
        let Some(state) = parse_state(line, &model).map_err(at)? else {
            continue;
        };
        line_buf.clear();
        evaluate(&model, &mut data, tip, &state, regressor, &mut line_buf).map_err(at)?;
        out.write_all(line_buf.as_bytes()).map_err(io_err)?;
    }
    out.flush().map_err(io_err)
}

/// A built-in or URDF model, with the requested tip.
pub(crate) fn load_model(spec: &str, tip: Option<&str>) -> Result<Model, CliError> {
    let model = robots::by_name_or_path(spec).map_err(|e| CliError::failed(format!("{e}")))?;
    match tip {
        Some(name) => model
            .with_tip(name)
            .map_err(|e| CliError::failed(format!("--tip: {e}"))),
        None => Ok(model),
    }
}

fn header_line(model: &Model) -> String {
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
fn parse_state(line: &str, model: &Model) -> Result<Option<State>, String> {
    if line.trim().is_empty() {
        return Ok(None);
    }
    let value: Value = serde_json::from_str(line).map_err(|e| {
        // serde_json says "at line 1 column N" of this one-line document:
        // keep only the column, the file line is prefixed by the caller.
        let mut msg = e.to_string();
        if let Some(i) = msg.rfind(" at line ") {
            msg.truncate(i);
        }
        format!("not valid JSON (column {}): {msg}", e.column())
    })?;
    let Value::Object(obj) = value else {
        return Err("expected a JSON object with key `q`".to_string());
    };
    if !obj.contains_key("q") {
        if obj.contains_key("joint_names") {
            return Ok(None);
        }
        return Err("missing key `q`".to_string());
    }
    let n = model.nv();
    let vector = |key: &str| -> Result<Vec<f64>, String> {
        match obj.get(key) {
            None if key != "q" => Ok(vec![0.0; n]),
            None => Err(format!("missing key `{key}`")),
            Some(Value::Array(items)) => {
                if items.len() != n {
                    return Err(format!(
                        "`{key}` has length {}, expected {n} (model `{}` has {n} joints)",
                        items.len(),
                        model.name()
                    ));
                }
                items
                    .iter()
                    .enumerate()
                    .map(|(i, v)| match v.as_f64() {
                        Some(x) if x.is_finite() => Ok(x),
                        _ => Err(format!(
                            "`{key}`[{i}] (joint `{}`) is not a finite number: {v}",
                            model.joints()[i].name
                        )),
                    })
                    .collect()
            }
            Some(other) => Err(format!("`{key}` must be an array of numbers, got {other}")),
        }
    };
    Ok(Some(State {
        q: vector("q")?,
        qd: vector("qd")?,
        qdd: vector("qdd")?,
        tau: vector("tau")?,
    }))
}

/// Evaluates every output for one state and appends its JSON line to `out`.
fn evaluate(
    model: &Model,
    data: &mut Data,
    tip: FrameId,
    s: &State,
    regressor: bool,
    out: &mut String,
) -> Result<(), String> {
    let n = model.nv();
    let err = |e: dynamics::DynamicsError| format!("{e}");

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
                return Err(format!(
                    "`{key}`[{i}] evaluated to {x}: the state is too large to evaluate in floating point"
                ));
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

    #[test]
    fn parse_state_reports_length_and_non_numbers() {
        let model = robots::try_planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
        assert!(parse_state("", &model).unwrap().is_none());
        assert!(parse_state(r#"{"joint_names": ["a"]}"#, &model)
            .unwrap()
            .is_none());
        let e = parse_state(r#"{"q": [1, 2, 3]}"#, &model).err().unwrap();
        assert!(e.contains("`q` has length 3, expected 2"), "{e}");
        let e = parse_state(r#"{"q": [1, "x"]}"#, &model).err().unwrap();
        assert!(e.contains("`q`[1]"), "{e}");
        let e = parse_state(r#"{"q": [1, 2], "qd": 3}"#, &model).err().unwrap();
        assert!(e.contains("`qd` must be an array"), "{e}");
        let s = parse_state(r#"{"q": [1, 2], "extra": true}"#, &model)
            .unwrap()
            .unwrap();
        assert_eq!(s.q, vec![1.0, 2.0]);
        assert_eq!(s.tau, vec![0.0, 0.0]);
    }
}
