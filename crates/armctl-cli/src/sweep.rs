//! `armctl sweep FILE... --out DIR`: runs scenarios, or sweep files (a base
//! scenario with a grid or list of overrides, `docs/scenarios.md`), in
//! parallel and writes one table, `DIR/summary.csv`, plus every run's
//! summary in `DIR/summary.json`. Exit status 3 if a run's scenario is
//! invalid, 4 if a run failed while running (`docs/cli.md`).

use crate::io::Messages;
use crate::outdir::OutDir;
use crate::CliError;
use armctl_scenario::{error_chain, sweep, Builder, ProgressBar};
use std::path::PathBuf;

/// Arguments of `armctl sweep`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    armctl sweep examples/sweep_period.toml --out out/period\n  \
    armctl sweep a.toml b.toml c.toml --out out/abc")]
pub struct SweepArgs {
    /// Scenario or sweep files (TOML, docs/scenarios.md).
    #[arg(value_name = "FILE", required = true)]
    files: Vec<PathBuf>,
    /// Directory for summary.csv and summary.json.
    #[arg(short, long, value_name = "DIR")]
    out: PathBuf,
    /// Use an existing output directory: remove the files an earlier armctl
    /// run wrote there (listed in DIR/.armctl-outputs) and nothing else.
    #[arg(long)]
    force: bool,
}

/// Runs the subcommand.
pub fn main(args: SweepArgs, msg: Messages) -> Result<(), CliError> {
    let SweepArgs { files, out, force } = args;
    for f in &files {
        crate::run::check_readable(f)?;
    }
    let out = OutDir::prepare(&out, force)?;
    let jobs = sweep::jobs_from_files(&files).map_err(|e| CliError::input(error_chain(&e)))?;
    if jobs.is_empty() {
        return Err(CliError::input("the sweep has no runs"));
    }
    let bar = ProgressBar::new("sweep", jobs.len(), msg.progress());
    let rows = sweep::run_jobs(&Builder::new(), &jobs, Some(&bar));
    bar.close();
    let mut table = out.create("summary.csv")?;
    table.write_str(&sweep::table_csv(&rows))?;
    out.commit("summary.csv", table)?;
    let summaries: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| match &r.result {
            Ok(s) => serde_json::to_value(s).unwrap_or(serde_json::Value::Null),
            Err(e) => serde_json::json!({"name": r.job.label, "status": "invalid", "error": error_chain(e)}),
        })
        .collect();
    let text = serde_json::to_string_pretty(&summaries).map_err(|e| CliError::io("summary.json", e))?;
    let mut js = out.create("summary.json")?;
    js.write_str(&text)?;
    js.write_str("\n")?;
    out.commit("summary.json", js)?;
    let invalid = rows.iter().filter(|r| r.result.is_err()).count();
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| r.result.as_ref().map_or(true, |s| s.error.is_some()))
        .map(|r| r.job.label.as_str())
        .collect();
    msg.result(format_args!(
        "{} runs, {} failed; wrote {}",
        rows.len(),
        failed.len(),
        out.path().join("summary.csv").display()
    ))?;
    if failed.is_empty() {
        return Ok(());
    }
    let what = format!(
        "{} of {} runs failed: {}",
        failed.len(),
        rows.len(),
        failed.join("; ")
    );
    Err(if invalid > 0 {
        CliError::input(what)
    } else {
        CliError::simulation(what)
    })
}
