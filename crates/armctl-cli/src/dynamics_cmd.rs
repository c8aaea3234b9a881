//! `armctl dynamics` (being built).

use crate::CliError;

/// Runs the subcommand.
pub fn main(_args: &[String]) -> Result<(), CliError> {
    Err(CliError::failed("`dynamics` is not built yet"))
}
