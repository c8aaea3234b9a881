//! `armctl run SCENARIO.toml --out DIR [--set key=value]... [--no-plots]`:
//! runs one scenario and writes `log.csv`, `summary.json` and figures
//! (PNG + SVG): joint tracking, hand path, errors, commands, estimated
//! parameters. The log is written to disk as the run goes (memory does not
//! grow with the run: `armctl_scenario::run_streamed`); `--log-every N`
//! keeps every N-th sample. A progress bar goes to stderr for long runs
//! when stderr is a terminal. A run that diverges still writes its partial
//! log and summary, then fails (exit 4, `docs/cli.md`).

use crate::io::Messages;
use crate::outdir::OutDir;
use crate::CliError;
use armctl_scenario::{
    self as scenario, error_chain, parse_override, ProgressBar, RunProgress, StreamOptions,
};
use armctl_sim::Log;
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};

/// Arguments of `armctl run`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    armctl run examples/pd_gravity_puma.toml --out out/pd\n  \
    armctl run scenario.toml --out out/slow --set controller.period_s=0.01")]
pub struct RunArgs {
    /// The scenario file (TOML, docs/scenarios.md).
    #[arg(value_name = "SCENARIO")]
    scenario: PathBuf,
    /// Directory for log.csv, summary.json and the figures.
    #[arg(short, long, value_name = "DIR")]
    out: PathBuf,
    /// Override a scenario key before validation, e.g. `controller.period_s=0.01` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Write only log.csv and summary.json, no figures.
    #[arg(long)]
    no_plots: bool,
    /// Use an existing output directory: remove the files an earlier armctl
    /// run wrote there (listed in DIR/.armctl-outputs) and nothing else.
    #[arg(long)]
    force: bool,
    /// Keep every N-th controller sample in log.csv (from t = 0, plus the
    /// last); the summary's metrics still use every sample. Same as
    /// `--set log.every=N`.
    #[arg(long, value_name = "N")]
    log_every: Option<NonZeroUsize>,
    /// Refuse, before it starts, a run whose log.csv would be larger than this (MiB).
    #[arg(long, value_name = "MIB", default_value_t = DEFAULT_MAX_LOG_MIB)]
    max_log_mib: u64,
}

/// Default of `--max-log-mib`: 1 GiB of CSV.
pub const DEFAULT_MAX_LOG_MIB: u64 = 1024;

/// `--log-every N` as the override `log.every = N`.
pub(crate) fn log_every_override(n: Option<NonZeroUsize>) -> Option<(String, toml::Value)> {
    n.map(|n| {
        let v = i64::try_from(n.get()).unwrap_or(i64::MAX);
        ("log.every".to_string(), toml::Value::Integer(v))
    })
}

/// Refuses, before the run, a log.csv larger than `max_mib` (estimated by
/// [`scenario::csv_size`]), naming its size and the smallest `--log-every`
/// that fits. Memory is not the limit: the log streams to disk.
pub(crate) fn check_log_size(built: &scenario::Built, max_mib: u64) -> Result<(), String> {
    let (rows, bytes) = scenario::csv_size(built);
    let limit = u128::from(max_mib) << 20;
    if bytes <= limit {
        return Ok(());
    }
    let columns = built.runner.log_columns().len();
    let per_row = (bytes / rows.max(1) as u128).max(1);
    let fit = limit / per_row; // rows that fit
    let samples = built.runner.samples() as u128;
    // every N: at most (samples − 1)/N + 2 rows
    let hint = if fit >= 3 {
        format!(
            "keep every N-th sample with --log-every N (or `[log] every = N`; N ≥ {} fits), ",
            (samples.saturating_sub(1)).div_ceil(fit - 2).max(2)
        )
    } else {
        "keep fewer samples with --log-every N (or `[log] every = N`), ".to_string()
    };
    let mib = bytes as f64 / f64::from(1u32 << 20);
    let size = if mib >= 1024.0 {
        format!("{:.1} GiB", mib / 1024.0)
    } else {
        format!("{mib:.1} MiB")
    };
    Err(format!(
        "{}: log.csv would hold {rows} rows × {columns} columns, about {size} (limit {max_mib} MiB); \
         shorten `sim.duration_s`, {hint}or raise the limit with --max-log-mib",
        built.name,
    ))
}

/// Checks that `path` can be opened for reading: an unreadable scenario is an
/// I/O error (exit 5), not invalid input.
pub(crate) fn check_readable(path: &Path) -> Result<(), CliError> {
    std::fs::File::open(path)
        .map(drop)
        .map_err(|e| CliError::io(path.display(), format!("cannot read: {e}")))
}

/// The `--set KEY=VALUE` options (of `run` and `sweep`) as overrides.
pub(crate) fn parse_sets(sets: &[String]) -> Result<Vec<(String, toml::Value)>, CliError> {
    sets.iter()
        .map(|s| parse_override(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::usage(format!("--set: {}", error_chain(&e))))
}

/// Runs the subcommand.
pub fn main(p: RunArgs, msg: Messages) -> Result<(), CliError> {
    check_readable(&p.scenario)?;
    let out = OutDir::prepare(&p.out, p.force)?;
    let mut overrides = parse_sets(&p.sets)?;
    overrides.extend(log_every_override(p.log_every));
    let loaded = scenario::load_with_overrides(&p.scenario, &overrides)
        .map_err(|e| CliError::input(error_chain(&e)))?;
    let mut built = scenario::build(&loaded).map_err(|e| CliError::input(error_chain(&e)))?;
    for w in &built.warnings {
        msg.warning(w);
    }
    check_log_size(&built, p.max_log_mib).map_err(CliError::input)?;
    let long = built.runner.samples() >= 500;
    let bar = ProgressBar::new(&built.name, built.runner.samples(), long && msg.progress());
    let outcome = stream_log(&out, "log.csv", &mut built, &mut RunProgress(&bar));
    bar.close();
    let outcome = outcome?;
    write_outputs(&out, &outcome.log, &outcome.summary, !p.no_plots)?;
    let s = &outcome.summary;
    msg.result(format_args!(
        "{}: {} ({} samples, {:.3} s): RMS hand error {:.3e} m, max {:.3e} m; saturated {:.1}% of samples; wrote {}",
        s.name,
        s.status,
        s.samples,
        s.simulated_s,
        s.all.rms_hand_error_m,
        s.all.max_hand_error_m,
        100.0 * s.all.saturated_fraction,
        p.out.display()
    ))?;
    match &s.error {
        Some(e) => Err(CliError::simulation(format!(
            "{}: {e} (partial log written to {})",
            s.name,
            p.out.display()
        ))),
        None => Ok(()),
    }
}

/// Runs `built` with its log streamed to `dir/name` (temporary name, then
/// renamed); the outcome's log is the decimated copy kept for figures.
pub(crate) fn stream_log<O: armctl_sim::Observer>(
    dir: &OutDir,
    name: &str,
    built: &mut scenario::Built,
    observer: &mut O,
) -> Result<scenario::Outcome, CliError> {
    let mut csv = dir.create(name)?;
    let streamed = scenario::run_streamed(built, &mut csv, StreamOptions::default(), observer)
        .map_err(|e| CliError::io(dir.path().join(name).display(), e))?;
    dir.commit(name, csv)?;
    Ok(streamed.outcome)
}

/// Writes `summary.json` and (optionally) the figures of `log` into `dir`,
/// each under a temporary name first.
pub fn write_outputs(
    dir: &OutDir,
    log: &Log,
    summary: &scenario::Summary,
    plots: bool,
) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(summary).map_err(|e| CliError::io("summary.json", e))?;
    let mut js = dir.create("summary.json")?;
    js.write_str(&text)?;
    js.write_str("\n")?;
    dir.commit("summary.json", js)?;
    if plots && log.len() >= 2 {
        for (name, fig) in scenario::figures::standard(log) {
            dir.write_with(&format!("{name}.png"), |tmp| fig.save_png(tmp))?;
            dir.write_with(&format!("{name}.svg"), |tmp| fig.save_svg(tmp))?;
        }
    }
    Ok(())
}
