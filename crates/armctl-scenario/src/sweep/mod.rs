//! Sweeps: many scenario runs in parallel (rayon), one summary table.
//!
//! A sweep file varies one base scenario (`docs/scenarios.md`, "Sweeps"):
//!
//! ```toml
//! base = "koivo_guo_line_siso.toml"     # relative to this file
//! [grid]                                # every combination
//! "plant.payload_lb" = [0, 1, 2, 3, 4]
//! "controller.period_s" = [0.005, 0.01]
//! [[cases]]                             # and/or explicit cases
//! name = "literal"
//! set = { "controller.stc.preset" = "paper_literal" }
//! ```
//!
//! or lists files: `scenarios = ["a.toml", "b.toml"]`. Any other TOML file
//! given to a sweep is a single scenario.

use crate::error::{OverrideProblem, ScenarioError};
use crate::load::syntax;
use crate::{load_with_overrides, Builder, Override, Summary};
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub mod table;

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Row label (scenario name plus overrides).
    pub label: String,
    /// Scenario file.
    pub path: PathBuf,
    /// Dotted-key overrides applied before validation.
    pub overrides: Vec<Override>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    #[serde(default)]
    base: Option<String>,
    #[serde(default)]
    grid: Option<BTreeMap<String, Vec<toml::Value>>>,
    #[serde(default)]
    cases: Option<Vec<Case>>,
    #[serde(default)]
    scenarios: Option<Vec<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    #[serde(default)]
    set: BTreeMap<String, toml::Value>,
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn label(base: &str, ov: &[Override]) -> String {
    if ov.is_empty() {
        return base.to_string();
    }
    let parts: Vec<String> = ov.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!("{base} [{}]", parts.join(", "))
}

/// The jobs for the files given to a sweep (scenarios or sweep files).
pub fn jobs_from_files(files: &[PathBuf]) -> Result<Vec<Job>, ScenarioError> {
    let mut jobs = Vec::new();
    for f in files {
        let origin = f.display().to_string();
        let text = std::fs::read_to_string(f).map_err(|source| ScenarioError::Read {
            path: f.clone(),
            source,
        })?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| syntax(&origin, Some(&text), e))?;
        let is_sweep = ["base", "grid", "cases", "scenarios"]
            .iter()
            .any(|k| table.contains_key(*k));
        if !is_sweep {
            jobs.push(Job {
                label: stem(f),
                path: f.clone(),
                overrides: Vec::new(),
            });
            continue;
        }
        let spec: SweepFile = toml::from_str(&text).map_err(|e| syntax(&origin, Some(&text), e))?;
        let dir = f.parent().map(Path::to_path_buf).unwrap_or_default();
        for s in spec.scenarios.iter().flatten() {
            let p = dir.join(s);
            jobs.push(Job {
                label: stem(&p),
                path: p,
                overrides: Vec::new(),
            });
        }
        if spec.grid.is_some() || spec.cases.is_some() {
            let base = spec.base.as_ref().ok_or_else(|| ScenarioError::Override {
                origin: origin.clone(),
                problem: OverrideProblem::NoBase,
            })?;
            let path = dir.join(base);
            let name = stem(&path);
            let mut combos: Vec<Vec<Override>> = vec![Vec::new()];
            for (k, values) in spec.grid.iter().flatten() {
                if values.is_empty() {
                    return Err(ScenarioError::Override {
                        origin: origin.clone(),
                        problem: OverrideProblem::EmptyGrid(k.clone()),
                    });
                }
                combos = combos
                    .into_iter()
                    .flat_map(|c| {
                        values.iter().map(move |v| {
                            let mut c = c.clone();
                            c.push((k.clone(), v.clone()));
                            c
                        })
                    })
                    .collect();
            }
            if spec.grid.is_some() {
                for c in combos {
                    jobs.push(Job {
                        label: label(&name, &c),
                        path: path.clone(),
                        overrides: c,
                    });
                }
            }
            for case in spec.cases.iter().flatten() {
                let ov: Vec<Override> = case.set.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
                jobs.push(Job {
                    label: format!("{name} {}", case.name),
                    path: path.clone(),
                    overrides: ov,
                });
            }
        } else if spec.base.is_some() {
            let p = dir.join(spec.base.as_ref().expect("checked"));
            jobs.push(Job {
                label: stem(&p),
                path: p,
                overrides: Vec::new(),
            });
        }
    }
    Ok(jobs)
}

/// Result of one job.
#[derive(Debug)]
pub struct SweepRow {
    /// The job.
    pub job: Job,
    /// Its summary, or why it could not be loaded or built.
    pub result: Result<Summary, ScenarioError>,
}

/// Runs the jobs in parallel with `builder`'s controllers; `progress`
/// (when given) counts them as they finish.
pub fn run_jobs(builder: &Builder, jobs: &[Job], progress: Option<&crate::ProgressBar>) -> Vec<SweepRow> {
    jobs.par_iter()
        .map(|job| {
            if let Some(p) = progress {
                p.start(&job.label);
            }
            let result = load_with_overrides(&job.path, &job.overrides)
                .and_then(|l| builder.run(&l))
                .map(|o| {
                    let mut s = o.summary;
                    s.name = job.label.clone();
                    s
                });
            if let Some(p) = progress {
                p.finish(&job.label, matches!(&result, Ok(s) if s.error.is_none()));
            }
            SweepRow {
                job: job.clone(),
                result,
            }
        })
        .collect()
}

/// The tidy summary table of finished jobs ([`table`]): one column per
/// overridden key and per metric, per-joint metrics as `name[j]` columns,
/// rows in `rows`' order indexed from 0.
pub fn table_csv(rows: &[SweepRow]) -> String {
    let jobs: Vec<Job> = rows.iter().map(|r| r.job.clone()).collect();
    let joints: Vec<usize> = rows
        .iter()
        .map(|r| r.result.as_ref().map_or(0, |s| s.all.max_error_per_joint.len()))
        .collect();
    let columns = table::Columns::of(&jobs, &joints);
    let mut out = columns.header();
    for (k, r) in rows.iter().enumerate() {
        let error = r.result.as_ref().err().map(|e| crate::error_chain(e));
        let result = match &r.result {
            Ok(s) => Ok(s),
            Err(_) => Err(error.as_deref().unwrap_or_default()),
        };
        out.push_str(&columns.row(k, &r.job, result));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_csv_is_tidy_and_keeps_invalid_runs() {
        let job = Job {
            label: "x".into(),
            path: PathBuf::from("no-such-scenario.toml"),
            overrides: vec![("plant.payload_lb".into(), toml::Value::Float(2.0))],
        };
        let result = load_with_overrides(&job.path, &job.overrides)
            .and_then(|l| Builder::new().run(&l))
            .map(|o| o.summary);
        let text = table_csv(&[SweepRow { job, result }]);
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(
            &header[..5],
            ["index", "name", "plant.payload_lb", "status", "error"]
        );
        let row: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(&row[..4], ["0", "x", "2.0", "invalid"]);
        assert!(row[4].contains("no-such-scenario.toml"), "{}", row[4]);
        assert_eq!(row.len(), header.len());
    }
}
