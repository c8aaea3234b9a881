//! `armctl completions SHELL`: prints a completion script generated from the
//! same clap definition as the parser, so it never lags behind the options.

use crate::CliError;

/// Arguments of `armctl completions`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    armctl completions bash > ~/.local/share/bash-completion/completions/armctl\n  \
    armctl completions zsh > \"${fpath[1]}/_armctl\"\n  \
    armctl completions fish > ~/.config/fish/completions/armctl.fish")]
pub struct CompletionsArgs {
    /// The shell to generate the script for.
    #[arg(value_enum)]
    shell: clap_complete::Shell,
}

/// Runs the subcommand.
pub fn main(args: CompletionsArgs, cmd: &mut clap::Command) -> Result<(), CliError> {
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, cmd, "armctl", &mut buf);
    crate::io::print(&String::from_utf8_lossy(&buf))
}
