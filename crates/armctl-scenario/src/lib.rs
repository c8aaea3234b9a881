//! Scenarios: a TOML file describing robot, plant, controller, reference and
//! run settings ([`schema`]), loaded with precise errors ([`load`]),
//! validated and built into runnable parts ([`build()`]), and run into a log
//! and a summary ([`run()`]); many of them in parallel ([`sweep`]).
//! `docs/scenarios.md` documents every key.

// Index loops over joints read like the settings they check.
#![allow(clippy::needless_range_loop)]

pub mod build;
pub mod run;
pub mod schema;
pub mod sweep;

pub use build::{build, Built, Part};
pub use run::{run, run_built, run_observed, Outcome, Summary, WindowMetrics};
pub use schema::Scenario;

/// An invalid setting, named by its key.
pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> SimError {
    SimError::InvalidSetting {
        what: what.into(),
        reason: reason.into(),
    }
}

use armctl_sim::SimError;
use std::path::{Path, PathBuf};

/// Line and column (1-based) of byte `offset` in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn toml_error(origin: &str, text: &str, e: &toml::de::Error) -> SimError {
    let msg = e.message().trim().to_string();
    match e.span() {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            SimError::Scenario(format!("{origin}:{line}:{col}: {msg}"))
        }
        None => SimError::Scenario(format!("{origin}: {msg}")),
    }
}

/// A parsed scenario and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    /// The scenario.
    pub scenario: Scenario,
    /// The file (or `<string>`), for error messages.
    pub origin: String,
    /// Directory relative paths are resolved against.
    pub base_dir: PathBuf,
}

/// Parses scenario text; `origin` names it in errors (`file:line:col: message`).
pub fn load_str(text: &str, origin: &str, base_dir: &Path) -> Result<Loaded, SimError> {
    let scenario: Scenario = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
    finish(scenario, origin, base_dir)
}

/// Reads and parses a scenario file.
pub fn load(path: impl AsRef<Path>) -> Result<Loaded, SimError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SimError::Scenario(format!("{}: cannot read: {e}", path.display())))?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut loaded = load_str(&text, &path.display().to_string(), &base)?;
    if loaded.scenario.name.is_none() {
        loaded.scenario.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok(loaded)
}

/// Reads a scenario file and applies `overrides` (dotted key → TOML value,
/// e.g. `controller.period_s = 0.01`) before validation: the sweep mechanism.
pub fn load_with_overrides(
    path: impl AsRef<Path>,
    overrides: &[(String, toml::Value)],
) -> Result<Loaded, SimError> {
    let path = path.as_ref();
    if overrides.is_empty() {
        return load(path);
    }
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SimError::Scenario(format!("{origin}: cannot read: {e}")))?;
    let mut table: toml::Table = toml::from_str(&text).map_err(|e| toml_error(&origin, &text, &e))?;
    for (key, value) in overrides {
        set_dotted(&mut table, key, value.clone())
            .map_err(|m| SimError::Scenario(format!("{origin}: override `{key}`: {m}")))?;
    }
    let scenario: Scenario = toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| {
            // the same error in the file itself has a line and column
            match toml::from_str::<Scenario>(&text) {
                Err(fe) if fe.message().trim() == e.message().trim() => toml_error(&origin, &text, &fe),
                _ => SimError::Scenario(format!("{origin} (with overrides): {}", e.message().trim())),
            }
        })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut loaded = finish(scenario, &origin, &base)?;
    if loaded.scenario.name.is_none() {
        loaded.scenario.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok(loaded)
}

/// Sets `a.b.c = value` in a TOML table, creating tables on the way.
pub fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().ok_or("empty key")?;
    let mut cur = table;
    for p in parts {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{p}` is not a table"))?;
    }
    cur.insert(last.to_string(), value);
    Ok(())
}

fn finish(scenario: Scenario, origin: &str, base_dir: &Path) -> Result<Loaded, SimError> {
    Ok(Loaded {
        scenario,
        origin: origin.to_string(),
        base_dir: base_dir.to_path_buf(),
    })
}

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[robot]
model = "puma560"
[controller]
kind = "joint_pd"
period_s = 0.01
[controller.pd]
kp = 100.0
kv = 20.0
[reference]
path = "joint_setpoint"
q_target = [0, 0, 0, 0, 0, 0]
"#;

    #[test]
    fn minimal_parses() {
        let l = load_str(MINIMAL, "min.toml", Path::new(".")).unwrap();
        assert_eq!(l.scenario.controller.kind, "joint_pd");
    }

    #[test]
    fn unknown_key_names_line_and_column() {
        let text = MINIMAL.replace("period_s = 0.01", "period_s = 0.01\nperiod_ms = 10");
        let err = load_str(&text, "bad.toml", Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("bad.toml:7:1:"), "{err}");
        assert!(err.contains("period_ms"), "{err}");
    }

    #[test]
    fn wrong_type_names_line_and_column() {
        let text = MINIMAL.replace("period_s = 0.01", "period_s = \"fast\"");
        let err = load_str(&text, "bad.toml", Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("bad.toml:6:12:"), "{err}");
    }

    #[test]
    fn overrides_apply() {
        let mut t: toml::Table = toml::from_str(MINIMAL).unwrap();
        set_dotted(&mut t, "controller.period_s", toml::Value::Float(0.02)).unwrap();
        set_dotted(&mut t, "plant.payload_lb", toml::Value::Float(2.0)).unwrap();
        let s: Scenario = toml::Value::Table(t).try_into().unwrap();
        assert_eq!(s.controller.period_s, 0.02);
        assert_eq!(s.plant.payload_lb, Some(2.0));
    }
}
