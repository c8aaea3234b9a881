//! `armctl inspect` (being built).

use crate::CliError;

/// Runs the subcommand.
pub fn main(_args: &[String]) -> Result<(), CliError> {
    Err(CliError::failed("`inspect` is not built yet"))
}
