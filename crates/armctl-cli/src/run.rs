//! `armctl run SCENARIO.toml --out DIR [--set key=value]... [--no-plots]`:
//! runs one scenario and writes `log.csv`, `summary.json` and figures
//! (PNG + SVG): joint tracking, hand path, errors, commands, estimated
//! parameters. A progress bar goes to stderr for long runs. A run that
//! diverges still writes its partial log and summary, then fails (exit 1).

use crate::CliError;
use armctl_plot::{Figure, Panel, Series};
use armctl_scenario::{self as scenario, sweep::parse_override};
use armctl_sim::log::{Layout, Log};
use armctl_sim::runner::Observer;
use std::io::Write;
use std::path::{Path, PathBuf};

const USAGE: &str = "armctl run SCENARIO.toml --out DIR [--set key=value]... [--no-plots]";

/// A one-line progress bar on stderr, redrawn at most 50 times.
pub struct ProgressBar {
    label: String,
    last: usize,
    enabled: bool,
}

impl ProgressBar {
    /// A bar labelled `label`; silent if `enabled` is false.
    pub fn new(label: &str, enabled: bool) -> Self {
        ProgressBar {
            label: label.to_string(),
            last: usize::MAX,
            enabled,
        }
    }
    /// Draws `done / total`.
    pub fn draw(&mut self, done: usize, total: usize) {
        if !self.enabled || total == 0 {
            return;
        }
        let width = 40;
        let filled = (done * width) / total;
        let step = (done * 50) / total;
        if step == self.last && done != total {
            return;
        }
        self.last = step;
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r{} [{}{}] {:3}%",
            self.label,
            "#".repeat(filled),
            ".".repeat(width - filled),
            done * 100 / total
        );
        if done == total {
            let _ = writeln!(err);
        }
        let _ = err.flush();
    }
}

impl Observer for ProgressBar {
    fn on_sample(&mut self, k: usize, total: usize, _row: &[f64]) {
        self.draw(k + 1, total);
    }
}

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
        .map_err(CliError::failed)?;
    let loaded = scenario::load_with_overrides(&p.scenario, &overrides).map_err(CliError::failed)?;
    let mut built = scenario::build(&loaded).map_err(CliError::failed)?;
    for w in &built.warnings {
        eprintln!("armctl: warning: {w}");
    }
    let long = built.runner.samples() >= 500;
    let mut bar = ProgressBar::new(&built.name, long);
    let outcome = scenario::run_built(&mut built, &mut bar);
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
        for (name, fig) in figures(log) {
            fig.save_png(dir.join(format!("{name}.png")))
                .map_err(CliError::failed)?;
            fig.save_svg(dir.join(format!("{name}.svg")))
                .map_err(CliError::failed)?;
        }
    }
    Ok(())
}

fn unit(log: &Log, i: usize) -> &'static str {
    if log.prismatic[i] {
        "m"
    } else {
        "rad"
    }
}

/// The standard figures of a run log.
pub fn figures(log: &Log) -> Vec<(String, Figure)> {
    let l = log.layout;
    let t = log.times();
    let col = |c: usize| log.column(c);
    let mut out = Vec::new();
    let title = format!("{} — ", log.controller);

    let mut joints = Figure::new(format!("{title}joint tracking"), "time (s)");
    for i in 0..l.n {
        joints = joints.panel(
            Panel::new(format!("q{} ({})", i + 1, unit(log, i)))
                .title(format!("joint {} `{}`", i + 1, log.joint_names[i]))
                .series(Series::new("actual", t.clone(), col(l.q() + i)))
                .series(Series::new("reference", t.clone(), col(l.qref() + i)).dashed()),
        );
    }
    out.push(("joints".to_string(), joints.size(900, 220 * l.n as u32)));

    let mut errors = Figure::new(format!("{title}tracking errors"), "time (s)");
    for i in 0..l.n {
        let e: Vec<f64> = log.rows().map(|r| r[l.q() + i] - r[l.qref() + i]).collect();
        errors = errors.panel(
            Panel::new(format!("e{} ({})", i + 1, unit(log, i))).series(Series::new(
                format!("q{} − ref", i + 1),
                t.clone(),
                e,
            )),
        );
    }
    let hand: Vec<f64> = log
        .rows()
        .map(|r| {
            (0..3)
                .map(|c| (r[l.tip() + c] - r[l.tipref() + c]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    errors = errors.panel(Panel::new("hand error (m)").series(Series::new("‖p − p_ref‖", t.clone(), hand)));
    out.push(("errors".to_string(), errors.size(900, 200 * (l.n as u32 + 1))));

    let mut cart = Figure::new(format!("{title}hand path"), "time (s)");
    for (c, axis) in ["x", "y", "z"].iter().enumerate() {
        cart = cart.panel(
            Panel::new(format!("{axis} (m)"))
                .series(Series::new("actual", t.clone(), col(l.tip() + c)))
                .series(Series::new("reference", t.clone(), col(l.tipref() + c)).dashed()),
        );
    }
    out.push(("cartesian".to_string(), cart.size(900, 700)));
    let plan = Figure::new(format!("{title}hand path, top view"), "x (m)").panel(
        Panel::new("y (m)")
            .series(Series::new("actual", col(l.tip()), col(l.tip() + 1)))
            .series(Series::new("reference", col(l.tipref()), col(l.tipref() + 1)).dashed()),
    );
    out.push(("cartesian_xy".to_string(), plan.size(700, 600)));

    let mut cmd = Figure::new(format!("{title}commands"), "time (s)");
    for i in 0..l.n {
        cmd = cmd.panel(
            Panel::new(format!("u{}", i + 1))
                .series(Series::new("computed", t.clone(), col(l.u() + i)).dashed())
                .series(Series::new("applied", t.clone(), col(l.ua() + i))),
        );
    }
    out.push(("commands".to_string(), cmd.size(900, 200 * l.n as u32)));

    let names = log.parameter_names();
    if !names.is_empty() {
        // group parameters by their prefix before the first '.' (e.g. `joint0`)
        let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
        for (k, name) in names.iter().enumerate() {
            let g = name.split('.').next().unwrap_or(name).to_string();
            match groups.iter_mut().find(|(n, _)| *n == g) {
                Some((_, v)) => v.push(k),
                None => groups.push((g, vec![k])),
            }
        }
        let mut fig = Figure::new(format!("{title}estimated parameters"), "time (s)");
        for (g, ks) in &groups {
            let mut panel = Panel::new(g.clone());
            for &k in ks {
                panel = panel.series(Series::new(names[k].to_string(), t.clone(), col(l.params() + k)));
            }
            fig = fig.panel(panel);
        }
        out.push(("parameters".to_string(), fig.size(900, 200 * groups.len() as u32)));
    }
    let _ = Layout::T;
    out
}
