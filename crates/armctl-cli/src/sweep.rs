//! `armctl sweep FILE... --out DIR`: runs scenarios, or sweep files (a base
//! scenario with a grid or list of overrides, `docs/scenarios.md`), in
//! parallel. Each run's row is appended to `DIR/summary.csv` as soon as it
//! finishes (tidy: `crate::table`), so an interrupted sweep loses nothing and
//! `--resume` runs only what is missing; at the end the table is rewritten
//! sorted by grid index. `--shard I/N` runs a deterministic slice of the grid
//! (`armctl sweep-merge` joins the shards' tables); `--seed S` gives run `k`
//! the seed `armctl_scenario::sweep::table::run_seed(S, k)`, the same in any shard. Failed runs are
//! reported on stderr with their reason as they finish. `--logs` writes each
//! run's log to `DIR/logs/run-K.csv` (K its grid index), streamed as for
//! `armctl run`; without it no log is kept at all, so a sweep's memory does
//! not grow with its runs' length. Exit status 3 if a run's scenario is
//! invalid, 4 if a run failed while running (`docs/cli.md`).

use std::io::Write as _;
use std::path::PathBuf;
use std::sync::Mutex;

use armctl_scenario::sweep::table::{self, Columns};
use armctl_scenario::sweep::{self, Job};
use armctl_scenario::{self as scenario, error_chain, Builder, ProgressBar, StreamOptions, Summary};
use armctl_sim::NoObserver;
use rayon::prelude::*;
use std::num::NonZeroUsize;

use crate::io::Messages;
use crate::outdir::OutDir;
use crate::CliError;

const TABLE: &str = "summary.csv";

/// Arguments of `armctl sweep`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    armctl sweep examples/koivo_guo_payload_sweep.toml --out out/payload --jobs 2\n  \
    armctl sweep a.toml b.toml --out out/ab --set controller.period_s=0.01\n  \
    armctl sweep grid.toml --out out/shard3 --shard 3/8 --seed 42   # then: armctl sweep-merge out/shard* --out out/all")]
pub struct SweepArgs {
    /// Scenario or sweep files (TOML, docs/scenarios.md).
    #[arg(value_name = "FILE", required = true)]
    files: Vec<PathBuf>,
    /// Directory for summary.csv and summary.json.
    #[arg(short, long, value_name = "DIR")]
    out: PathBuf,
    /// Use an existing output directory: remove the files an earlier armctl
    /// run wrote there (listed in DIR/.armctl-outputs) and nothing else.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Continue an interrupted sweep in DIR: runs already in DIR/summary.csv are skipped.
    #[arg(long)]
    resume: bool,
    /// Override a key in every run, as for `armctl run` (repeatable; wins over the sweep file).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Runs at a time [default: one per CPU core].
    #[arg(short, long, value_name = "N")]
    jobs: Option<std::num::NonZeroUsize>,
    /// Run only shard I of N (1-based; runs are dealt round-robin by grid index).
    #[arg(long, value_name = "I/N", value_parser = table::parse_shard)]
    shard: Option<(usize, usize)>,
    /// Seed of the sweep: run k gets its own seed derived from S and k.
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Also write each run's log, DIR/logs/run-K.csv (K: the run's index).
    #[arg(long)]
    logs: bool,
    /// With --logs: keep every N-th controller sample in each log (as `armctl run --log-every`).
    #[arg(long, value_name = "N", requires = "logs")]
    log_every: Option<NonZeroUsize>,
    /// With --logs: a run whose log would be larger than this (MiB) is refused (its row says why).
    #[arg(long, value_name = "MIB", default_value_t = crate::run::DEFAULT_MAX_LOG_MIB)]
    max_log_mib: u64,
}

/// Where and how `--logs` writes the runs' logs.
#[derive(Clone, Copy)]
struct Logs<'a> {
    dir: Option<&'a OutDir>,
    every: Option<NonZeroUsize>,
    max_mib: u64,
}

/// Runs the subcommand.
pub fn main(args: SweepArgs, msg: Messages) -> Result<(), CliError> {
    for f in &args.files {
        crate::run::check_readable(f)?;
    }
    let out = if args.resume {
        OutDir::resume(&args.out)?
    } else {
        OutDir::prepare(&args.out, args.force)?
    };
    let sets = crate::run::parse_sets(&args.sets)?;
    let mut jobs = sweep::jobs_from_files(&args.files).map_err(|e| CliError::input(error_chain(&e)))?;
    if jobs.is_empty() {
        return Err(CliError::input("the sweep has no runs"));
    }
    for (k, job) in jobs.iter_mut().enumerate() {
        job.overrides.extend(sets.iter().cloned());
        if let Some(s) = args.seed {
            let seed = table::run_seed(s, k);
            job.overrides
                .push(("seed".to_string(), toml::Value::Integer(seed as i64)));
        }
    }
    let joints: Vec<usize> = jobs.iter().map(joint_count).collect();
    let columns = Columns::of(&jobs, &joints);
    let header = columns.header();

    let table_path = out.path().join(TABLE);
    let done = if args.resume && table_path.is_file() {
        finished_runs(&table_path, &header)?
    } else {
        let mut t = out.create(TABLE)?;
        t.write_str(&header)?;
        out.commit(TABLE, t)?;
        Vec::new()
    };
    let todo: Vec<usize> = (0..jobs.len())
        .filter(|&k| args.shard.is_none_or(|s| table::in_shard(k, s)))
        .filter(|k| !done.contains(k))
        .collect();

    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&table_path)
        .map_err(|e| CliError::io(table_path.display(), e))?;
    let sink = Mutex::new(file);
    let bar = ProgressBar::new("sweep", todo.len(), msg.progress());
    let builder = Builder::new();
    let logs = Logs {
        dir: args.logs.then_some(&out),
        every: args.log_every,
        max_mib: args.max_log_mib,
    };
    let run_one = |k: usize| -> (usize, Result<Summary, String>) {
        let job = &jobs[k];
        bar.start(&job.label);
        let result = run_job(&builder, job, k, logs);
        let row = columns.row(k, job, result.as_ref().map_err(String::as_str));
        if let Ok(mut f) = sink.lock() {
            // A row that cannot be appended is reported; the sweep goes on.
            if let Err(e) = f.write_all(row.as_bytes()).and_then(|()| f.flush()) {
                msg.warning(format!("{}: cannot append run {k}: {e}", table_path.display()));
            }
        }
        bar.finish(&job.label, matches!(&result, Ok(s) if s.error.is_none()));
        match &result {
            Err(e) => msg.warning(format!("run {k} `{}` is invalid: {e}", job.label)),
            Ok(s) => {
                if let Some(e) = &s.error {
                    msg.warning(format!("run {k} `{}` {}: {e}", job.label, s.status));
                }
            }
        }
        (k, result)
    };
    let results: Vec<(usize, Result<Summary, String>)> = match args.jobs {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.get())
            .build()
            .map_err(|e| CliError::io("thread pool", e))?
            .install(|| todo.par_iter().map(|&k| run_one(k)).collect()),
        None => todo.par_iter().map(|&k| run_one(k)).collect(),
    };
    drop(sink);
    bar.close();

    // The table, sorted by grid index (rows of earlier, resumed runs included).
    let text = std::fs::read_to_string(&table_path).map_err(|e| CliError::io(table_path.display(), e))?;
    let sorted = table::merge(&[(table_path.display().to_string(), text)])
        .map_err(|e| CliError::input(e.to_string()))?;
    let mut t = out.create(TABLE)?;
    t.write_str(&sorted)?;
    out.commit(TABLE, t)?;

    let summaries: Vec<serde_json::Value> = results
        .iter()
        .map(|(k, r)| match r {
            Ok(s) => {
                let mut v = serde_json::to_value(s).unwrap_or(serde_json::Value::Null);
                if let Some(o) = v.as_object_mut() {
                    o.insert("index".into(), (*k).into());
                }
                v
            }
            Err(e) => {
                serde_json::json!({"index": k, "name": jobs[*k].label, "status": "invalid", "error": e})
            }
        })
        .collect();
    let text = serde_json::to_string_pretty(&summaries).map_err(|e| CliError::io("summary.json", e))?;
    let mut js = out.create("summary.json")?;
    js.write_str(&text)?;
    js.write_str("\n")?;
    out.commit("summary.json", js)?;

    let invalid = results.iter().filter(|(_, r)| r.is_err()).count();
    let failed: Vec<String> = results
        .iter()
        .filter(|(_, r)| r.as_ref().map_or(true, |s| s.error.is_some()))
        .map(|(k, _)| format!("{k} `{}`", jobs[*k].label))
        .collect();
    msg.result(format_args!(
        "{} runs ({} skipped as already done), {} failed; wrote {}",
        results.len(),
        done.len(),
        failed.len(),
        table_path.display()
    ))?;
    if failed.is_empty() {
        return Ok(());
    }
    let what = format!(
        "{} of {} runs failed: {}",
        failed.len(),
        results.len(),
        failed.join("; ")
    );
    Err(if invalid > 0 {
        CliError::input(what)
    } else {
        CliError::simulation(what)
    })
}

/// One run `k`: the scenario with the job's overrides, summary named by its
/// label; its log streamed to `logs/run-K.csv` with `--logs`, else not kept.
fn run_job(builder: &Builder, job: &Job, k: usize, logs: Logs<'_>) -> Result<Summary, String> {
    let loaded = scenario::load_with_overrides(&job.path, &job.overrides).map_err(|e| error_chain(&e))?;
    let mut built = builder.build(&loaded).map_err(|e| error_chain(&e))?;
    if let Some(n) = logs.every {
        built.log_every = n;
        built.runner.set_log_every(n);
    }
    let outcome = match logs.dir {
        Some(dir) => {
            crate::run::check_log_size(&built, logs.max_mib)?;
            crate::run::stream_log(dir, &log_name(k), &mut built, &mut NoObserver)
                .map_err(|e| e.to_string())?
        }
        None => {
            // no log: only the summary, accumulated as the run goes
            let keep = StreamOptions {
                keep_rows: NonZeroUsize::MIN,
            };
            scenario::run_streamed(&mut built, std::io::sink(), keep, &mut NoObserver)
                .map_err(|e| e.to_string())?
                .outcome
        }
    };
    let mut s = outcome.summary;
    s.name = job.label.clone();
    Ok(s)
}

/// The log of run `k` under `--logs`.
fn log_name(k: usize) -> String {
    format!("logs/run-{k}.csv")
}

/// The joint count of a job's robot (0 when its scenario does not load:
/// that run's row is `invalid` anyway).
fn joint_count(job: &Job) -> usize {
    scenario::load_with_overrides(&job.path, &job.overrides)
        .and_then(|l| scenario::robot_model(&l))
        .map_or(0, |m| m.nv())
}

/// The grid indices already in the table of an interrupted sweep, which must
/// have the same columns.
fn finished_runs(path: &std::path::Path, header: &str) -> Result<Vec<usize>, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::io(path.display(), e))?;
    if !text.starts_with(header) {
        return Err(CliError::usage(format!(
            "--resume: {} has other columns than this sweep: not the same sweep",
            path.display()
        )));
    }
    // a row cut short by the interruption has no newline: it is run again
    let complete = &text[..text.rfind('\n').map_or(0, |i| i + 1)];
    if complete.len() < text.len() {
        std::fs::write(path, complete).map_err(|e| CliError::io(path.display(), e))?;
    }
    Ok(complete.lines().skip(1).filter_map(table::row_index).collect())
}
