//! `armctl identify SCENARIO.toml --out DIR [--force] [--no-plots]`:
//! simulated rigid-body identification (`armctl_scenario::identify`).
//! Writes `REPORT.md`, `identification.json`, the figures (PNG + SVG) and
//! `identified.urdf`. Exit status as for `run`: 3 for a scenario that
//! cannot be used, 4 when a simulated run or the estimation fails on the
//! data, 5 for I/O (`docs/cli.md`).

use crate::io::Messages;
use crate::outdir::OutDir;
use crate::run::check_readable;
use crate::CliError;
use armctl_scenario::identify::{self, IdentifyError, Stage};
use armctl_scenario::{error_chain, ProgressBar};
use std::path::PathBuf;

/// Arguments of `armctl identify`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Example:\n  \
    armctl identify xtask/scenarios/identify_puma560.toml --out out/id")]
pub struct IdentifyArgs {
    /// The identification scenario (TOML, docs/identification.md).
    #[arg(value_name = "SCENARIO")]
    scenario: PathBuf,
    /// Directory for REPORT.md, identification.json, the figures and identified.urdf.
    #[arg(short, long, value_name = "DIR")]
    out: PathBuf,
    /// Write no figures.
    #[arg(long)]
    no_plots: bool,
    /// Use an existing output directory: remove the files an earlier armctl
    /// run wrote there (listed in DIR/.armctl-outputs) and nothing else.
    #[arg(long)]
    force: bool,
}

/// Runs the subcommand.
pub fn main(p: IdentifyArgs, msg: Messages) -> Result<(), CliError> {
    check_readable(&p.scenario)?;
    let out = OutDir::prepare(&p.out, p.force)?;
    let loaded = identify::load_identification(&p.scenario).map_err(|e| CliError::input(error_chain(&e)))?;
    let name = loaded.spec.name.clone().unwrap_or_default();
    let mut bar: Option<(Stage, ProgressBar)> = None;
    let mut progress = |stage: Stage, k: usize, total: usize| {
        if bar.as_ref().is_none_or(|(s, _)| *s != stage) {
            if let Some((_, b)) = bar.take() {
                b.close();
            }
            let label = format!("{name} ({})", stage.name());
            bar = Some((
                stage,
                ProgressBar::new(&label, total, total >= 500 && msg.progress()),
            ));
        }
        if let Some((_, b)) = &bar {
            b.set_done(k + 1);
        }
    };
    let result = identify::identify(&loaded, &mut progress);
    if let Some((_, b)) = bar.take() {
        b.close();
    }
    let id = result.map_err(|e| match &e {
        IdentifyError::Scenario(_) => CliError::input(error_chain(&e)),
        _ => CliError::simulation(format!("{name}: {}", error_chain(&e))),
    })?;
    for w in &id.warnings {
        msg.warning(w);
    }
    let mut figures = Vec::new();
    if !p.no_plots {
        for (stem, caption, fig) in id.figures() {
            out.write_with(&format!("{stem}.png"), |tmp| fig.save_png(tmp))?;
            out.write_with(&format!("{stem}.svg"), |tmp| fig.save_svg(tmp))?;
            figures.push((format!("{stem}.png"), caption));
        }
    }
    let json =
        serde_json::to_string_pretty(&id.summary()).map_err(|e| CliError::io("identification.json", e))?;
    write_text(&out, "identification.json", &format!("{json}\n"))?;
    if let Some(urdf) = id.urdf() {
        write_text(&out, "identified.urdf", &urdf)?;
    }
    write_text(&out, "REPORT.md", &id.report_markdown(&figures))?;
    let ratio = id.validation_ratio();
    msg.result(format_args!(
        "{}: {} base parameters, {}/{} within 3σ; excitation condition {:.1}; validation torque RMS {:.2}× the noise floor (worst joint); wrote {}",
        id.name,
        id.base.rank(),
        id.within_3_sigma(),
        id.rows.len(),
        id.excitation.condition,
        ratio.iter().copied().fold(0.0, f64::max),
        p.out.display()
    ))
}

fn write_text(out: &OutDir, name: &str, text: &str) -> Result<(), CliError> {
    let mut f = out.create(name)?;
    f.write_str(text)?;
    out.commit(name, f)
}
