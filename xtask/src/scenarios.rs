//! Running the scenario files of `xtask/scenarios/` through the public
//! scenario API (`armctl_scenario::{load_with_overrides, run}`) and writing
//! their logs. Series and figures of a log are `armctl_scenario::figures`.

use crate::model::{Ctx, Outcome, RunFailure};
use armctl_scenario as scenario;
use armctl_sim::Log;
use std::path::PathBuf;

pub use armctl_scenario::Override;

/// `key = x`.
pub fn float(key: &str, x: f64) -> Override {
    (key.to_string(), toml::Value::Float(x))
}
/// `key = "s"`.
pub fn string(key: &str, s: &str) -> Override {
    (key.to_string(), toml::Value::String(s.to_string()))
}
/// `key = [x, ...]`.
pub fn floats(key: &str, xs: &[f64]) -> Override {
    (
        key.to_string(),
        toml::Value::Array(xs.iter().map(|x| toml::Value::Float(*x)).collect()),
    )
}
/// `key = i`.
pub fn integer(key: &str, i: i64) -> Override {
    (key.to_string(), toml::Value::Integer(i))
}

/// The path of scenario `name` (`kg_line_siso.toml`), or a run failure
/// naming it when it is missing.
pub fn path(ctx: &Ctx, name: &str) -> Result<PathBuf, RunFailure> {
    let p = ctx.scenario_dir.join(name);
    if p.is_file() {
        Ok(p)
    } else {
        Err(RunFailure(format!("scenario file {} is missing", p.display())))
    }
}

/// A finished (or diverged) scenario run.
#[derive(Debug, Clone)]
pub struct Run {
    /// Scenario file name.
    pub file: String,
    /// The overrides applied, as `key = value` text.
    pub overrides: Vec<String>,
    /// The log (partial if the run failed).
    pub log: Log,
    /// The simulator's summary (status, error, windows).
    pub summary: scenario::Summary,
}

impl Run {
    /// True if the run went to the end.
    pub fn ok(&self) -> bool {
        self.summary.error.is_none()
    }
    /// The error of a failed run, with where it happened.
    pub fn error(&self) -> Option<&str> {
        self.summary.error.as_deref()
    }
    /// `file (key = value, ...)` for setup descriptions.
    pub fn describe(&self) -> String {
        if self.overrides.is_empty() {
            format!("`xtask/scenarios/{}`", self.file)
        } else {
            format!(
                "`xtask/scenarios/{}` with {}",
                self.file,
                self.overrides.join(", ")
            )
        }
    }
}

/// Loads `file` with `overrides`, runs it, and returns the log and summary.
/// Missing or invalid files and build errors are run failures; a run that
/// diverges is returned (its summary carries the error).
pub fn run(ctx: &Ctx, file: &str, overrides: &[Override]) -> Result<Run, RunFailure> {
    let p = path(ctx, file)?;
    // Without overrides the plain loader reports errors as `file:line:column`.
    let loaded = if overrides.is_empty() {
        scenario::load(&p)
    } else {
        scenario::load_with_overrides(&p, overrides)
    }
    .map_err(|e| RunFailure(scenario::error_chain(&e)))?;
    let out = scenario::run(&loaded)
        .map_err(|e| RunFailure(format!("{}: {}", p.display(), scenario::error_chain(&e))))?;
    Ok(Run {
        file: file.to_string(),
        overrides: overrides.iter().map(|(k, v)| format!("`{k} = {v}`")).collect(),
        log: out.log,
        summary: out.summary,
    })
}

/// `key = { k = v, … }`: replaces the whole table at `key` (e.g. a
/// `[reference]` of another kind, whose keys the file's would not fit).
pub fn table(key: &str, entries: Vec<Override>) -> Override {
    (key.to_string(), toml::Value::Table(entries.into_iter().collect()))
}

/// `key = b`.
pub fn boolean(key: &str, b: bool) -> Override {
    (key.to_string(), toml::Value::Boolean(b))
}

/// Records what `run` found beyond its metrics: the simulator's warnings
/// (references, and the simulated state, outside the joint limits) and
/// where a failed run stopped, as notes; and the largest joint-limit
/// excursion of the simulated state into `joint_limit_violation` (the
/// maximum over the experiment's runs, `max_joint_limit_violation` in
/// `summary.json`). Every experiment calls it for every run it makes.
pub fn observe(out: &mut Outcome, run: &Run) {
    for w in &run.summary.warnings {
        out.note(format!("Simulator warning ({}): {w}", run.file));
    }
    if let Some(e) = run.error() {
        out.note(format!(
            "Run {} stopped at t = {:.3} s after {} samples: {e}",
            run.describe(),
            run.summary.simulated_s,
            run.summary.samples
        ));
    }
    let v = run.summary.max_joint_limit_violation;
    out.joint_limit_violation = Some(out.joint_limit_violation.map_or(v, |w| w.max(v)));
}

/// For the runs of a supplementary sweep: only a run that stopped is noted
/// (its joint-limit excursions do not enter `max_joint_limit_violation`,
/// which describes the experiment's judged runs; an unstable sweep point
/// can spin a joint through many turns).
pub fn observe_sweep(out: &mut Outcome, run: &Run) {
    if let Some(e) = run.error() {
        out.note(format!(
            "Sweep run {} stopped at t = {:.3} s: {e}",
            run.describe(),
            run.summary.simulated_s
        ));
    }
}

/// Writes `log` as `logs/<name>.csv` and records it in the outcome.
pub fn write_log(ctx: &Ctx, outcome: &mut Outcome, name: &str, log: &Log) -> Result<(), RunFailure> {
    let rel = format!("logs/{name}.csv");
    let path = ctx.out_dir.join(&rel);
    let file = std::fs::File::create(&path).map_err(|e| RunFailure(format!("{}: {e}", path.display())))?;
    log.write_csv(std::io::BufWriter::new(file))
        .map_err(|e| RunFailure(format!("{}: {e}", path.display())))?;
    outcome.logs.push(rel);
    Ok(())
}
