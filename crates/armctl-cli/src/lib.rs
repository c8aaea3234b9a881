//! The `armctl` command-line tool as a library: the binary (`src/main.rs`)
//! only calls [`main`]. The command line is declared with clap (derive) here
//! and in each subcommand's module (`inspect`, `dynamics_cmd`, `run`,
//! `identify`, `sweep`, `completions`: one module per subcommand, each with its `Args`
//! and a `main` returning `Result<(), CliError>`); only [`main`] turns errors
//! into a message on stderr and an exit status (`docs/cli.md`).
//!
//! The public items are what the fuzz targets (`crates/armctl-fuzz`) and
//! other tools need: the JSON Lines state reader of `armctl dynamics`
//! ([`states`]) and the exit statuses ([`error`]).

mod completions;
mod dynamics_cmd;
pub mod error;
mod identify;
mod inspect;
mod io;
mod outdir;
mod plot;
mod run;
pub mod states;
mod sweep;
mod sweep_merge;

pub use error::CliError;

use clap::{CommandFactory, Parser, Subcommand};

/// Model, identify and control robot manipulators.
///
/// MODEL arguments are a built-in robot name (puma560, stanford,
/// li_han_3dof, planar_2r, ur5, panda) or a URDF file. Exit status: 0 success, 2 usage
/// error, 3 invalid input, 4 simulation failure, 5 I/O error.
#[derive(Debug, Parser)]
#[command(name = "armctl", version, propagate_version = true, max_term_width = 100)]
struct Cli {
    /// No progress bar and no result line; warnings and errors are still printed.
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
enum Command {
    /// Print a model: joints, limits, bodies, masses, tip, gravity, warnings.
    Inspect(inspect::InspectArgs),
    /// Evaluate kinematics and dynamics on states read as JSON Lines.
    Dynamics(dynamics_cmd::DynamicsArgs),
    /// Run one scenario and write its log, summary and figures.
    Run(run::RunArgs),
    /// Identify a simulated arm's inertial parameters from an identification scenario.
    Identify(identify::IdentifyArgs),
    /// Run many scenarios, or a sweep file's grid, and tabulate the results.
    Sweep(sweep::SweepArgs),
    /// Join the summary tables of a sharded sweep (`sweep --shard I/N`).
    SweepMerge(sweep_merge::SweepMergeArgs),
    /// Draw columns of a log.csv or summary.csv to PNG or SVG.
    Plot(plot::PlotArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(completions::CompletionsArgs),
}

fn dispatch(cli: Cli) -> Result<(), CliError> {
    let msg = io::Messages { quiet: cli.quiet };
    match cli.command {
        Command::Inspect(a) => inspect::main(a),
        Command::Dynamics(a) => dynamics_cmd::main(a),
        Command::Run(a) => run::main(a, msg),
        Command::Identify(a) => identify::main(a, msg),
        Command::Sweep(a) => sweep::main(a, msg),
        Command::SweepMerge(a) => sweep_merge::main(a),
        Command::Plot(a) => plot::main(a),
        Command::Completions(a) => completions::main(a, &mut Cli::command()),
    }
}

/// Adds the suggestion clap misses for a swapped pair of letters (`rnu` →
/// `run`): its Jaro similarity test only catches near-prefixes.
fn suggest_transposed_subcommand(e: &mut clap::Error) {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if e.kind() != ErrorKind::InvalidSubcommand || e.get(ContextKind::SuggestedSubcommand).is_some() {
        return;
    }
    let Some(ContextValue::String(typed)) = e.get(ContextKind::InvalidSubcommand) else {
        return;
    };
    let typed = typed.clone();
    let cmd = Cli::command();
    let near: Vec<String> = cmd
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .filter(|name| one_edit_or_swap(&typed, name))
        .collect();
    if !near.is_empty() {
        e.insert(ContextKind::SuggestedSubcommand, ContextValue::Strings(near));
    }
}

/// Whether `a` becomes `b` by one insertion, deletion, substitution or swap
/// of two adjacent characters (optimal string alignment distance ≤ 1).
fn one_edit_or_swap(a: &str, b: &str) -> bool {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    if a == b || a.len().abs_diff(b.len()) > 1 {
        return false;
    }
    let p = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let (ra, rb) = (&a[p..], &b[p..]);
    match ra.len().cmp(&rb.len()) {
        std::cmp::Ordering::Equal => {
            ra[1..] == rb[1..] || (ra.len() >= 2 && ra[0] == rb[1] && ra[1] == rb[0] && ra[2..] == rb[2..])
        }
        std::cmp::Ordering::Less => ra == &rb[1..],
        std::cmp::Ordering::Greater => &ra[1..] == rb,
    }
}

/// Parses the process's arguments, runs the subcommand and returns the exit
/// status; errors are printed to stderr first (one line, `armctl: error: …`).
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // `--help`, `--version` (exit 0) and usage errors (exit 2), printed by
        // clap; a closed pipe while printing help is ignored.
        Err(mut e) => {
            suggest_transposed_subcommand(&mut e);
            let _ = e.print();
            return e.exit_code();
        }
    };
    match dispatch(cli) {
        Ok(()) => error::EXIT_OK,
        Err(err) => {
            if !matches!(err, CliError::StdoutClosed) {
                use std::io::Write as _;
                let _ = writeln!(std::io::stderr().lock(), "armctl: error: {err}");
            }
            err.exit_code()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_edit_or_swap_finds_typos() {
        assert!(one_edit_or_swap("rnu", "run"));
        assert!(one_edit_or_swap("rn", "run"));
        assert!(one_edit_or_swap("runs", "run"));
        assert!(one_edit_or_swap("ron", "run"));
        assert!(!one_edit_or_swap("run", "run"));
        assert!(!one_edit_or_swap("nur", "run"));
        assert!(!one_edit_or_swap("sweep", "run"));
    }

    #[test]
    fn help_lists_every_built_in_robot() {
        let mut cmd = Cli::command();
        let about = cmd.render_long_help().to_string();
        let model_help = cmd
            .find_subcommand_mut("inspect")
            .unwrap()
            .render_long_help()
            .to_string();
        for name in armctl_dynamics::robots::BUILT_IN {
            assert!(about.contains(name), "{name} in armctl --help");
            assert!(model_help.contains(name), "{name} in armctl inspect --help");
        }
    }

    #[test]
    fn command_line_definition_is_consistent() {
        Cli::command().debug_assert();
    }
}
