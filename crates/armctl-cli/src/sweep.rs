//! `armctl sweep FILE... --out DIR`: runs scenarios, or sweep files (a base
//! scenario with a grid or list of overrides, `docs/scenarios.md`), in
//! parallel and writes one table, `DIR/summary.csv`, plus every run's
//! summary in `DIR/summary.json`. Exit status 3 if a run's scenario is
//! invalid, 4 if a run failed while running (`docs/cli.md`).

use crate::io::Messages;
use crate::CliError;
use armctl_scenario::sweep;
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
}

/// Runs the subcommand.
pub fn main(args: SweepArgs, msg: Messages) -> Result<(), CliError> {
    let SweepArgs { files, out } = args;
    for f in &files {
        crate::run::check_readable(f)?;
    }
    let jobs = sweep::jobs_from_files(&files).map_err(CliError::input)?;
    if jobs.is_empty() {
        return Err(CliError::input("the sweep has no runs"));
    }
    let bar = std::sync::Mutex::new(crate::run::ProgressBar::new("sweep", msg.progress()));
    let rows = sweep::run_jobs(&jobs, &|done, total| {
        if let Ok(mut b) = bar.lock() {
            b.draw(done, total);
        }
    });
    std::fs::create_dir_all(&out).map_err(|e| CliError::io(out.display(), e))?;
    let table = out.join("summary.csv");
    std::fs::write(&table, sweep::table_csv(&rows)).map_err(|e| CliError::io(table.display(), e))?;
    let summaries: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| match &r.result {
            Ok(s) => serde_json::to_value(s).unwrap_or(serde_json::Value::Null),
            Err(e) => serde_json::json!({"name": r.job.label, "status": "invalid", "error": e}),
        })
        .collect();
    let js = out.join("summary.json");
    let text = serde_json::to_string_pretty(&summaries).map_err(|e| CliError::io(js.display(), e))?;
    std::fs::write(&js, text + "\n").map_err(|e| CliError::io(js.display(), e))?;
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
        table.display()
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
