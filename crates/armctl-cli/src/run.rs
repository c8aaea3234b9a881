//! `armctl run SCENARIO.toml --out DIR [--set key=value]... [--no-plots]`:
//! runs one scenario and writes `log.csv`, `summary.json` and figures
//! (PNG + SVG): joint tracking, hand path, errors, commands, estimated
//! parameters. A progress bar goes to stderr for long runs when stderr is
//! a terminal. A run that diverges still writes its partial log and summary,
//! then fails (exit 4, `docs/cli.md`).

use crate::io::Messages;
use crate::outdir::OutDir;
use crate::CliError;
use armctl_plot::{Figure, Panel, Series};
use armctl_scenario::{self as scenario, sweep::parse_override};
use armctl_sim::log::{Layout, Log};
use armctl_sim::runner::Observer;
use std::io::Write;
use std::path::{Path, PathBuf};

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

/// Runs the subcommand.
pub fn main(p: RunArgs, msg: Messages) -> Result<(), CliError> {
    check_readable(&p.scenario)?;
    let out = OutDir::prepare(&p.out, p.force)?;
    let overrides = p
        .sets
        .iter()
        .map(|s| parse_override(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::usage(format!("--set: {e}")))?;
    let loaded = scenario::load_with_overrides(&p.scenario, &overrides).map_err(CliError::input)?;
    let mut built = scenario::build(&loaded).map_err(CliError::input)?;
    for w in &built.warnings {
        msg.warning(w);
    }
    check_log_size(&built, p.max_log_mib)?;
    let long = built.runner.samples() >= 500;
    let mut bar = ProgressBar::new(&built.name, long && msg.progress());
    let outcome = scenario::run_built(&mut built, &mut bar);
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
        for (name, fig) in figures(log) {
            dir.write_with(&format!("{name}.png"), |tmp| fig.save_png(tmp))?;
            dir.write_with(&format!("{name}.svg"), |tmp| fig.save_svg(tmp))?;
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
