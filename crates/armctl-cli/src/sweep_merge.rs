//! `armctl sweep-merge DIR... --out DIR`: joins the `summary.csv` tables of
//! the shards of one sweep (`armctl sweep --shard I/N`) into one, sorted by
//! grid index. The shards must have the same columns and no run twice; the
//! result is byte for byte the table of the same sweep run unsharded.

use std::path::PathBuf;

use crate::outdir::OutDir;
use crate::CliError;

/// Arguments of `armctl sweep-merge`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Example:\n  armctl sweep-merge out/shard-* --out out/all")]
pub struct SweepMergeArgs {
    /// The shards' output directories (each holding a summary.csv).
    #[arg(value_name = "SHARD_DIR", required = true)]
    shards: Vec<PathBuf>,
    /// Directory for the merged summary.csv.
    #[arg(short, long, value_name = "DIR")]
    out: PathBuf,
    /// Use an existing output directory (removes only armctl's earlier files).
    #[arg(long)]
    force: bool,
}

/// Runs the subcommand.
pub fn main(args: SweepMergeArgs) -> Result<(), CliError> {
    let mut tables = Vec::new();
    for d in &args.shards {
        let p = d.join("summary.csv");
        let text = std::fs::read_to_string(&p)
            .map_err(|e| CliError::io(p.display(), format!("cannot read: {e}")))?;
        tables.push((p.display().to_string(), text));
    }
    let merged = armctl_scenario::sweep::table::merge(&tables).map_err(|e| CliError::input(e.to_string()))?;
    let out = OutDir::prepare(&args.out, args.force)?;
    let mut t = out.create("summary.csv")?;
    t.write_str(&merged)?;
    out.commit("summary.csv", t)
}
