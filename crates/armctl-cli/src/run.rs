//! `armctl run SCENARIO.toml --out DIR [--set key=value]... [--no-plots]`:
//! runs one scenario and writes `log.csv`, `summary.json` and figures
//! (PNG + SVG): joint tracking, hand path, errors, commands, estimated
//! parameters. A progress bar goes to stderr for long runs when stderr is
//! a terminal. A run that diverges still writes its partial log and summary,
//! then fails (exit 4, `docs/cli.md`).

use crate::io::Messages;
use crate::outdir::OutDir;
use crate::CliError;
use armctl_scenario::{self as scenario, error_chain, parse_override, ProgressBar, RunProgress};
use armctl_sim::log::{Layout, Log};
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
    /// Refuse a run whose log would need more memory than this (MiB).
    #[arg(long, value_name = "MIB", default_value_t = DEFAULT_MAX_LOG_MIB)]
    max_log_mib: u64,
}

/// Default of `--max-log-mib`: 1 GiB of log in memory.
pub const DEFAULT_MAX_LOG_MIB: u64 = 1024;

/// Refuses, before the run, a log larger than `max_mib`: the log holds every
/// sample in memory (8 bytes per column), so a 10⁶-second scenario would
/// otherwise abort on a failed allocation. States the size and the CSV's.
pub(crate) fn check_log_size(built: &scenario::Built, max_mib: u64) -> Result<(), CliError> {
    let rows = built.runner.samples() as u128;
    // Joint, tip, command and energy columns; the controller's estimated
    // parameters come on top (hence "at least").
    let columns = Layout {
        n: built.true_model.nv(),
        p: 0,
    }
    .width() as u128;
    let bytes = rows * columns * 8;
    if bytes > u128::from(max_mib) << 20 {
        return Err(CliError::input(format!(
            "{}: the log would hold {rows} samples × at least {columns} columns = at least {:.1} GiB in \
             memory (limit {max_mib} MiB) and about {:.1} GiB of CSV; shorten `sim.duration_s`, raise \
             `controller.period_s`, or raise the limit with --max-log-mib",
            built.name,
            bytes as f64 / f64::from(1u32 << 30),
            (rows * columns * 22) as f64 / f64::from(1u32 << 30)
        )));
    }
    Ok(())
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
    let overrides = parse_sets(&p.sets)?;
    let loaded = scenario::load_with_overrides(&p.scenario, &overrides)
        .map_err(|e| CliError::input(error_chain(&e)))?;
    let mut built = scenario::build(&loaded).map_err(|e| CliError::input(error_chain(&e)))?;
    for w in &built.warnings {
        msg.warning(w);
    }
    check_log_size(&built, p.max_log_mib)?;
    let long = built.runner.samples() >= 500;
    let bar = ProgressBar::new(&built.name, built.runner.samples(), long && msg.progress());
    let outcome = scenario::run_built(&mut built, &mut RunProgress(&bar));
    bar.close();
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

/// Writes `log.csv`, `summary.json` and (optionally) the figures into `dir`,
/// each under a temporary name first.
pub fn write_outputs(
    dir: &OutDir,
    log: &Log,
    summary: &scenario::Summary,
    plots: bool,
) -> Result<(), CliError> {
    let mut csv = dir.create("log.csv")?;
    log.write_csv(&mut csv)
        .map_err(|e| CliError::io(dir.path().join("log.csv").display(), e))?;
    dir.commit("log.csv", csv)?;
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
