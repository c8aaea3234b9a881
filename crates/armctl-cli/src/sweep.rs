//! `armctl sweep` (being built).

use crate::CliError;

/// Runs the subcommand.
pub fn main(_args: &[String]) -> Result<(), CliError> {
    Err(CliError::failed("`sweep` is not built yet"))
}
