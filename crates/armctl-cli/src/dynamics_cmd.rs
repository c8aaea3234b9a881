//! `armctl dynamics --model M [--tip LINK] --states FILE [--output FILE] [--regressor]`: evaluates the
//! kinematics and dynamics of a model on states read from a JSON Lines file
//! and writes one JSON line per state, in the format of the reference
//! fixtures (`crates/armctl-dynamics/tests/fixtures/README.md`), so the output
//! can be compared with Pinocchio's or the Robotics Toolbox's line by line.
//!
//! The line format and its evaluation are in [`crate::states`]; this module
//! owns the options, the files and the error messages with file and line.

use std::path::PathBuf;

use armctl_dynamics::{robots, Model, ModelError};

use crate::io::{self, Output, STDIO};
use crate::states::{evaluate_with, header_line, parse_state};
use crate::CliError;

/// The model options shared by `inspect` and `dynamics`.
#[derive(Debug, clap::Args)]
pub struct ModelArgs {
    /// Robot model: a built-in name (puma560, stanford, li_han_3dof,
    /// planar_2r, ur5, panda) or a URDF file; `-` reads the URDF from standard input.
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
    coriolis_times_qd, forward_dynamics, and with --regressor torque_regressor, dynamic_parameters \
    (see the crate README).\n\nExamples:\n  \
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
    /// Also write `torque_regressor` (Y(q, q̇, q̈), n × 10n row-major, Pinocchio's
    /// parameter order) and `dynamic_parameters` (the model's π, so τ = Y π).
    #[arg(long)]
    regressor: bool,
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
        let at =
            |what: crate::states::StateError| CliError::input(format!("{states_name}:{line_no}: {what}"));
        let Some(state) = parse_state(line, &model).map_err(at)? else {
            continue;
        };
        line_buf.clear();
        evaluate_with(&model, &mut data, tip, &state, args.regressor, &mut line_buf).map_err(at)?;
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
