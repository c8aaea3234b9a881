//! Running the scenario files of `xtask/scenarios/` through the simulator's
//! public scenario API (`armctl_scenario::{load_with_overrides, run}`),
//! writing their logs, and reading series out of a log for figures.

use crate::model::{Ctx, Outcome, RunFailure};
use armctl_scenario as scenario;
use armctl_sim::log::{Layout, Log};
use std::path::PathBuf;

/// A dotted-key override of a scenario value.
pub type Override = (String, toml::Value);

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
    .map_err(|e| RunFailure(e.to_string()))?;
    let out = scenario::run(&loaded).map_err(|e| RunFailure(format!("{}: {e}", p.display())))?;
    Ok(Run {
        file: file.to_string(),
        overrides: overrides.iter().map(|(k, v)| format!("`{k} = {v}`")).collect(),
        log: out.log,
        summary: out.summary,
    })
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

/// Time column.
pub fn times(log: &Log) -> Vec<f64> {
    log.column(Layout::T)
}

/// True and reference position of joint `j`.
pub fn joint(log: &Log, j: usize) -> (Vec<f64>, Vec<f64>) {
    let l = log.layout;
    (log.column(l.q() + j), log.column(l.qref() + j))
}

/// Applied (after saturation) command of joint `j`.
pub fn applied(log: &Log, j: usize) -> Vec<f64> {
    log.column(log.layout.ua() + j)
}

/// Hand position error ‖p − p_ref‖ per sample (m).
pub fn hand_error(log: &Log) -> Vec<f64> {
    let l = log.layout;
    log.rows()
        .map(|r| {
            (0..3)
                .map(|c| (r[l.tip() + c] - r[l.tipref() + c]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// Hand position component `c` (0 = x) and its reference.
pub fn hand(log: &Log, c: usize) -> (Vec<f64>, Vec<f64>) {
    let l = log.layout;
    (log.column(l.tip() + c), log.column(l.tipref() + c))
}

/// Unit of joint `j`'s position ("m" for prismatic, else "rad").
pub fn unit(log: &Log, j: usize) -> &'static str {
    if log.prismatic.get(j).copied().unwrap_or(false) {
        "m"
    } else {
        "rad"
    }
}

/// A kind of parameter and its named series.
pub type ParameterGroup = (String, Vec<(String, Vec<f64>)>);

/// Controller parameter series grouped by kind: names `joint{j}.{kind}`
/// (`kind` up to a `[`), one panel per kind, one series per parameter.
pub fn parameter_groups(log: &Log) -> Vec<ParameterGroup> {
    let base = log.layout.params();
    let mut groups: Vec<ParameterGroup> = Vec::new();
    for (i, name) in log.parameter_names().iter().enumerate() {
        let (who, kind) = name.split_once('.').unwrap_or(("", name));
        let kind_key = kind.split('[').next().unwrap_or(kind).to_string();
        let label = if who.is_empty() {
            name.to_string()
        } else {
            // joint0 → joint 1 (the report numbers joints from 1).
            let idx = who
                .trim_start_matches("joint")
                .parse::<usize>()
                .map_or(who.to_string(), |j| format!("joint {}", j + 1));
            // `a2[3]` (block MIMO: the entry multiplying joint 4's v(k−2)) → `, v4`.
            let rest = &kind[kind_key.len()..];
            match rest
                .trim_start_matches('[')
                .trim_end_matches(']')
                .parse::<usize>()
            {
                Ok(col) if !rest.is_empty() => format!("{idx}, v{}", col + 1),
                _ => format!("{idx}{rest}"),
            }
        };
        let series = log.column(base + i);
        match groups.iter_mut().find(|(k, _)| *k == kind_key) {
            Some((_, v)) => v.push((label, series)),
            None => groups.push((kind_key, vec![(label, series)])),
        }
    }
    groups
}
