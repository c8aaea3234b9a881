//! The `armctl` command-line tool. Each subcommand lives in its own module
//! and returns `Result<(), CliError>`; only this file turns errors into a
//! message on stderr and a non-zero exit status.

mod dynamics_cmd;
mod error;
mod inspect;
mod run;
mod sweep;

pub use error::CliError;

const USAGE: &str = "\
armctl — model, identify and control robot manipulators

USAGE:
    armctl inspect --model M
    armctl dynamics --model M [--tip LINK] --states FILE [--regressor]
    armctl run SCENARIO.toml --out DIR
    armctl sweep SCENARIO.toml... --out DIR
    armctl help

M is a URDF path or a built-in robot name.";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("inspect") => inspect::main(&args[1..]),
        Some("dynamics") => dynamics_cmd::main(&args[1..]),
        Some("run") => run::main(&args[1..]),
        Some("sweep") => sweep::main(&args[1..]),
        Some("help") | Some("--help") | Some("-h") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(CliError::usage(format!("unknown command `{other}`"))),
        None => Err(CliError::usage("no command given".to_string())),
    };
    if let Err(err) = result {
        eprintln!("armctl: error: {err}");
        if matches!(err, CliError::Usage(_)) {
            eprintln!("\n{USAGE}");
        }
        std::process::exit(err.exit_code());
    }
}
