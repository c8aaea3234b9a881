//! `armctl sweep FILE... --out DIR`: runs scenarios, or sweep files (a base
//! scenario with a grid or list of overrides, `docs/scenarios.md`), in
//! parallel and writes one table, `DIR/summary.csv`, plus every run's
//! summary in `DIR/summary.json`. Exit status 1 if any run failed.

use crate::CliError;
use armctl_scenario::sweep;
use std::path::PathBuf;

const USAGE: &str = "armctl sweep FILE.toml... --out DIR";

/// Runs the subcommand.
pub fn main(args: &[String]) -> Result<(), CliError> {
    let mut files = Vec::new();
    let mut out = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(crate::run::out_dir(&mut it)?),
            s if s.starts_with("--") => return Err(crate::run::unknown_option(s, USAGE)),
            s => files.push(PathBuf::from(s)),
        }
    }
    let out = out.ok_or_else(|| CliError::usage(format!("missing `--out DIR` ({USAGE})")))?;
    if files.is_empty() {
        return Err(CliError::usage(format!("no scenario or sweep file ({USAGE})")));
    }
    let jobs = sweep::jobs_from_files(&files).map_err(|e| CliError::chain(&e))?;
    if jobs.is_empty() {
        return Err(CliError::failed("the sweep has no runs"));
    }
    let bar = armctl_scenario::ProgressBar::new("sweep", jobs.len(), true);
    let rows = sweep::run_jobs(&armctl_scenario::Builder::new(), &jobs, Some(&bar));
    bar.close();
    std::fs::create_dir_all(&out).map_err(|e| CliError::failed(format!("{}: {e}", out.display())))?;
    let table = out.join("summary.csv");
    std::fs::write(&table, sweep::table_csv(&rows))
        .map_err(|e| CliError::failed(format!("{}: {e}", table.display())))?;
    let summaries: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| match &r.result {
            Ok(s) => serde_json::to_value(s).unwrap_or(serde_json::Value::Null),
            Err(e) => serde_json::json!({
                "name": r.job.label,
                "status": "invalid",
                "error": armctl_scenario::error_chain(e),
            }),
        })
        .collect();
    let js = out.join("summary.json");
    std::fs::write(
        &js,
        serde_json::to_string_pretty(&summaries).map_err(CliError::failed)? + "\n",
    )
    .map_err(|e| CliError::failed(format!("{}: {e}", js.display())))?;
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| r.result.as_ref().map_or(true, |s| s.error.is_some()))
        .map(|r| r.job.label.as_str())
        .collect();
    println!(
        "{} runs, {} failed; wrote {}",
        rows.len(),
        failed.len(),
        table.display()
    );
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{} of {} runs failed: {}",
            failed.len(),
            rows.len(),
            failed.join("; ")
        )))
    }
}
