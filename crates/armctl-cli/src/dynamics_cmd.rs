//! `armctl dynamics --model M [--tip LINK] --states FILE [--output FILE]`: evaluates the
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
//! `forward_dynamics` (from `tau`).

use std::fmt::Write as _;
use std::path::PathBuf;

use armctl_dynamics::{self as dynamics, robots, Data, FrameId, Model, ModelError, ReferenceFrame};
use serde_json::Value;

use crate::io::{self, Output, STDIO};
use crate::CliError;

/// The model options shared by `inspect` and `dynamics`.
#[derive(Debug, clap::Args)]
pub struct ModelArgs {
    /// Robot model: a built-in name (puma560, stanford, li_han_3dof,
    /// planar_2r) or a URDF file; `-` reads the URDF from standard input.
    #[arg(short, long, value_name = "MODEL")]
    pub model: String,
    /// The frame (URDF link) whose pose and Jacobian are reported [default: the model's tip].
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
}

/// Arguments of `armctl dynamics`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Input lines: {\"q\": [...], \"qd\": [...], \"qdd\": [...], \"tau\": [...]} \
    (only q required); output keys: tip_pose, jacobian, mass_matrix, inverse_dynamics, gravity, \
    coriolis_times_qd, forward_dynamics (see the crate README).\n\nExamples:\n  \
    armctl dynamics --model puma560 --states states.jsonl\n  \
    echo '{\"q\": [0, 0.5]}' | armctl dynamics --model planar_2r --states -"
)]
pub struct DynamicsArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// JSON Lines file of states, one per line; `-` reads standard input.
    #[arg(short, long, value_name = "FILE")]
    states: PathBuf,
    /// Where to write the results; `-` is standard output. A file appears only once complete.
    #[arg(short, long, value_name = "FILE", default_value = STDIO)]
    output: PathBuf,
}

/// The four state vectors of one input line.
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

/// Runs the subcommand.
pub fn main(args: DynamicsArgs) -> Result<(), CliError> {
    if args.model.model == STDIO && args.states.as_os_str() == STDIO {
        return Err(CliError::usage(
            "--model - and --states - both read standard input: give one of them as a file",
        ));
    }
    let model = load_model(&args.model)?;
    let states_name = io::input_name(&args.states);
    let text = io::read_text(&args.states)?;

    let mut out = Output::create(&args.output)?;
    out.write_str(&header_line(&model))?;

    let mut data = model.data();
    let tip = model.tip();
    let mut line_buf = String::new();
    for (index, line) in text.lines().enumerate() {
        let line_no = index + 1;
        let at = |what: String| CliError::input(format!("{states_name}:{line_no}: {what}"));
        let Some(state) = parse_state(line, &model).map_err(at)? else {
            continue;
        };
        line_buf.clear();
        evaluate(&model, &mut data, tip, &state, &mut line_buf).map_err(at)?;
        out.write_str(&line_buf)?;
    }
    out.finish()
}

/// A built-in or URDF model (`-`: URDF from standard input), with the requested tip.
pub(crate) fn load_model(args: &ModelArgs) -> Result<Model, CliError> {
    let model = if args.model == STDIO {
        let text = io::read_text(std::path::Path::new(STDIO))?;
        Model::from_urdf_str(&text).map_err(|e| CliError::input(format!("<stdin>: {e}")))?
    } else {
        robots::by_name_or_path(&args.model).map_err(|e| match e {
            ModelError::Io { .. } => CliError::Io(e.to_string()),
            _ => CliError::input(e),
        })?
    };
    match &args.tip {
        Some(name) => model
            .with_tip(name)
            .map_err(|e| CliError::input(format!("--tip: {e}"))),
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
fn evaluate(model: &Model, data: &mut Data, tip: FrameId, s: &State, out: &mut String) -> Result<(), String> {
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

    let fields: [(&str, &[f64]); 11] = [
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
