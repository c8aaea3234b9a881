//! Locating and loading the scenario files of `xtask/scenarios/`.

use crate::model::{Ctx, RunFailure};
use std::path::PathBuf;

/// The path of scenario `name` (`koivo_guo_line.toml`), or a run failure
/// naming it when it is missing.
pub fn path(ctx: &Ctx, name: &str) -> Result<PathBuf, RunFailure> {
    let p = ctx.scenario_dir.join(name);
    if p.is_file() {
        Ok(p)
    } else {
        Err(RunFailure(format!("scenario file {} is missing", p.display())))
    }
}
