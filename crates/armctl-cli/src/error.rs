//! The CLI's error: what went wrong, in one line, and the exit status it maps
//! to. The statuses are part of the interface (`docs/cli.md`, "Exit status"):
//! scripts can tell a typo in the command line from a bad input file, a
//! diverged simulation and a full disk.

use std::fmt;

/// Exit status of a run that succeeded.
pub const EXIT_OK: i32 = 0;
/// Exit status of a usage error: unknown subcommand or option, a missing or
/// malformed argument (clap's own status for these).
pub const EXIT_USAGE: i32 = 2;
/// Exit status of invalid input: a model, states file or scenario that cannot
/// be used (parse error, unknown key, value out of range, unknown robot).
pub const EXIT_INPUT: i32 = 3;
/// Exit status of a simulation that failed while running: it diverged, or a
/// controller or the dynamics returned an error at some step (the partial log
/// is written). For a sweep: at least one run failed.
pub const EXIT_SIMULATION: i32 = 4;
/// Exit status of an I/O error: a file that cannot be read, an output that
/// cannot be written (permissions, full disk, an output path that is a file).
pub const EXIT_IO: i32 = 5;

/// A failed command.
#[derive(Debug)]
pub enum CliError {
    /// Wrong arguments ([`EXIT_USAGE`]).
    Usage(String),
    /// Input that cannot be used ([`EXIT_INPUT`]).
    Input(String),
    /// A simulation that failed while running ([`EXIT_SIMULATION`]).
    Simulation(String),
    /// A file that cannot be read or written ([`EXIT_IO`]).
    Io(String),
    /// Standard output was closed by its reader (`armctl … | head -1`): not
    /// an error for the user, the program stops quietly with [`EXIT_OK`].
    StdoutClosed,
}

impl CliError {
    /// A usage error.
    pub fn usage(msg: impl fmt::Display) -> Self {
        CliError::Usage(msg.to_string())
    }
    /// Invalid input, with a message naming the file, line, key or joint.
    pub fn input(msg: impl fmt::Display) -> Self {
        CliError::Input(msg.to_string())
    }
    /// A simulation failure.
    pub fn simulation(msg: impl fmt::Display) -> Self {
        CliError::Simulation(msg.to_string())
    }
    /// An I/O error on `path` (or a stream name such as `<stdin>`).
    pub fn io(path: impl fmt::Display, err: impl fmt::Display) -> Self {
        CliError::Io(format!("{path}: {err}"))
    }
    /// A failed write to standard output: [`CliError::StdoutClosed`] when the
    /// reader went away, an I/O error otherwise.
    pub fn stdout(err: std::io::Error) -> Self {
        if err.kind() == std::io::ErrorKind::BrokenPipe {
            CliError::StdoutClosed
        } else {
            CliError::io("<stdout>", err)
        }
    }
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => EXIT_USAGE,
            CliError::Input(_) => EXIT_INPUT,
            CliError::Simulation(_) => EXIT_SIMULATION,
            CliError::Io(_) => EXIT_IO,
            CliError::StdoutClosed => EXIT_OK,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) | CliError::Input(m) | CliError::Simulation(m) | CliError::Io(m) => {
                f.write_str(m)
            }
            CliError::StdoutClosed => f.write_str("standard output closed"),
        }
    }
}
