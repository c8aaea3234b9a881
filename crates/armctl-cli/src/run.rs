//! `armctl run SCENARIO.toml --out DIR [--set key=value]... [--no-plots]`:
//! runs one scenario and writes `log.csv`, `summary.json` and figures
//! (PNG + SVG): joint tracking, hand path, errors, commands, estimated
//! parameters. A progress bar goes to stderr for long runs. A run that
//! diverges still writes its partial log and summary, then fails (exit 1).

use crate::CliError;
use armctl_scenario::{self as scenario, parse_override, ProgressBar, RunProgress};
use armctl_sim::log::Log;
use std::path::{Path, PathBuf};

const USAGE: &str = "armctl run SCENARIO.toml --out DIR [--set key=value]... [--no-plots]";

/// The directory after `--out` (shared by `run` and `sweep`).
pub(crate) fn out_dir<'a>(it: &mut impl Iterator<Item = &'a String>) -> Result<PathBuf, CliError> {
    it.next()
        .map(PathBuf::from)
        .ok_or_else(|| CliError::usage("`--out` needs a directory".into()))
}

/// The usage error for an unknown `--option` (shared by `run` and `sweep`).
pub(crate) fn unknown_option(option: &str, usage: &str) -> CliError {
    CliError::usage(format!("unknown option `{option}` ({usage})"))
}

struct Parsed {
    scenario: PathBuf,
    out: PathBuf,
    sets: Vec<String>,
    plots: bool,
}

fn parse(args: &[String]) -> Result<Parsed, CliError> {
    let mut scenario = None;
    let mut out = None;
    let mut sets = Vec::new();
    let mut plots = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(out_dir(&mut it)?),
            "--set" => sets.push(
                it.next()
                    .ok_or_else(|| CliError::usage("`--set` needs key=value".into()))?
                    .clone(),
            ),
            "--no-plots" => plots = false,
            s if s.starts_with("--") => return Err(unknown_option(s, USAGE)),
            s if scenario.is_none() => scenario = Some(PathBuf::from(s)),
            s => return Err(CliError::usage(format!("unexpected argument `{s}` ({USAGE})"))),
        }
    }
    Ok(Parsed {
        scenario: scenario.ok_or_else(|| CliError::usage(format!("no scenario file ({USAGE})")))?,
        out: out.ok_or_else(|| CliError::usage(format!("missing `--out DIR` ({USAGE})")))?,
        sets,
        plots,
    })
}

/// Runs the subcommand.
pub fn main(args: &[String]) -> Result<(), CliError> {
    let p = parse(args)?;
    let overrides = p
        .sets
        .iter()
        .map(|s| parse_override(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::chain(&e))?;
    let loaded = scenario::load_with_overrides(&p.scenario, &overrides).map_err(|e| CliError::chain(&e))?;
    let mut built = scenario::build(&loaded).map_err(|e| CliError::chain(&e))?;
    for w in &built.warnings {
        eprintln!("armctl: warning: {w}");
    }
    let long = built.runner.samples() >= 500;
    let bar = ProgressBar::new(&built.name, built.runner.samples(), long);
    let outcome = scenario::run_built(&mut built, &mut RunProgress(&bar));
    bar.close();
    std::fs::create_dir_all(&p.out).map_err(|e| CliError::failed(format!("{}: {e}", p.out.display())))?;
    write_outputs(&p.out, &outcome.log, &outcome.summary, p.plots)?;
    let s = &outcome.summary;
    println!(
        "{}: {} ({} samples, {:.3} s): RMS hand error {:.3e} m, max {:.3e} m; saturated {:.1}% of samples; wrote {}",
        s.name,
        s.status,
        s.samples,
        s.simulated_s,
        s.all.rms_hand_error_m,
        s.all.max_hand_error_m,
        100.0 * s.all.saturated_fraction,
        p.out.display()
    );
    match &s.error {
        Some(e) => Err(CliError::failed(format!(
            "{}: {e} (partial log written to {})",
            s.name,
            p.out.display()
        ))),
        None => Ok(()),
    }
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::failed(format!("{}: {e}", path.display()))
}

/// Writes `log.csv`, `summary.json` and (optionally) the figures into `dir`.
pub fn write_outputs(
    dir: &Path,
    log: &Log,
    summary: &scenario::Summary,
    plots: bool,
) -> Result<(), CliError> {
    let csv = dir.join("log.csv");
    let f = std::fs::File::create(&csv).map_err(io_err(&csv))?;
    log.write_csv(std::io::BufWriter::new(f)).map_err(io_err(&csv))?;
    let js = dir.join("summary.json");
    let text = serde_json::to_string_pretty(summary).map_err(CliError::failed)?;
    std::fs::write(&js, text + "\n").map_err(io_err(&js))?;
    if plots && log.len() >= 2 {
        for (name, fig) in scenario::figures::standard(log) {
            fig.save_png(dir.join(format!("{name}.png")))
                .map_err(CliError::failed)?;
            fig.save_svg(dir.join(format!("{name}.svg")))
                .map_err(CliError::failed)?;
        }
    }
    Ok(())
}
