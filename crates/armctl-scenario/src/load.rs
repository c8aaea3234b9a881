//! Reading scenario files: TOML text to a typed [`Scenario`] with every
//! error at its `file:line:column`; dotted-key overrides (`--set`, sweeps).

use crate::error::{OverrideProblem, ScenarioError, SyntaxCause};
use crate::schema::{ControllerSpec, DriveSpec, ReferenceSpec, Scenario};
use crate::tagged::{self, TableShape};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A dotted-key override of a scenario value (`controller.period_s`, 0.01).
pub type Override = (String, toml::Value);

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

/// Line and column (1-based) of byte `offset` in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A TOML error at its position in `text` (if it has one).
pub(crate) fn syntax(origin: &str, text: Option<&str>, e: toml::de::Error) -> ScenarioError {
    let (line, column) = match (text, e.span()) {
        (Some(text), Some(span)) => {
            let (l, c) = line_col(text, span.start);
            (Some(l), Some(c))
        }
        _ => (None, None),
    };
    ScenarioError::Syntax {
        origin: origin.to_string(),
        line,
        column,
        source: SyntaxCause(Box::new(e)),
    }
}

/// The `kind`-tagged tables of the schema.
fn shapes() -> [TableShape; 3] {
    [
        TableShape::of::<ControllerSpec>(&["controller"]),
        TableShape::of::<ReferenceSpec>(&["reference"]),
        TableShape::of::<DriveSpec>(&["plant", "drive"]),
    ]
}

/// Parses scenario text with every value's position kept.
fn parse(text: &str) -> Result<Scenario, toml::de::Error> {
    let mut doc = toml::de::DeTable::parse(text)?;
    tagged::restructure(&mut doc, &shapes());
    Scenario::deserialize(toml::de::Deserializer::from(doc))
}

/// Parses scenario text; `origin` names it in errors (`file:line:col`).
pub fn load_str(text: &str, origin: &str, base_dir: &Path) -> Result<Loaded, ScenarioError> {
    let scenario = parse(text).map_err(|e| syntax(origin, Some(text), e))?;
    Ok(Loaded {
        scenario,
        origin: origin.to_string(),
        base_dir: base_dir.to_path_buf(),
    })
}

pub(crate) fn read(path: &Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
        path: path.to_path_buf(),
        source,
    })
}

fn named(mut loaded: Loaded, path: &Path) -> Loaded {
    if loaded.scenario.name.is_none() {
        loaded.scenario.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    loaded
}

/// Reads and parses a scenario file (name: the file stem unless given).
pub fn load(path: impl AsRef<Path>) -> Result<Loaded, ScenarioError> {
    let path = path.as_ref();
    let text = read(path)?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Ok(named(load_str(&text, &path.display().to_string(), &base)?, path))
}

/// Reads a scenario file and applies `overrides` (dotted key → TOML value,
/// e.g. `controller.period_s = 0.01`, or a whole table) before validation:
/// the sweep mechanism. An error the file has without the overrides is
/// reported at its line and column; one the overrides cause names the file
/// `(with overrides)`.
pub fn load_with_overrides(path: impl AsRef<Path>, overrides: &[Override]) -> Result<Loaded, ScenarioError> {
    let path = path.as_ref();
    if overrides.is_empty() {
        return load(path);
    }
    let origin = path.display().to_string();
    let text = read(path)?;
    let mut table: toml::Table = toml::from_str(&text).map_err(|e| syntax(&origin, Some(&text), e))?;
    for (key, value) in overrides {
        set_dotted(&mut table, key, value.clone()).map_err(|problem| ScenarioError::Override {
            origin: origin.clone(),
            problem,
        })?;
    }
    let scenario = Scenario::deserialize(toml::Value::Table(table)).map_err(|e| match parse(&text) {
        Err(fe) if fe.message().trim() == e.message().trim() => syntax(&origin, Some(&text), fe),
        _ => syntax(&format!("{origin} (with overrides)"), None, e),
    })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Ok(named(
        Loaded {
            scenario,
            origin,
            base_dir: base,
        },
        path,
    ))
}

/// Sets `a.b.c = value` in a TOML table, creating tables on the way.
pub fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), OverrideProblem> {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = match parts.pop() {
        Some(l) if !l.is_empty() => l,
        _ => {
            return Err(OverrideProblem::NotATable {
                key: key.to_string(),
                part: String::new(),
            })
        }
    };
    let mut cur = table;
    for p in parts {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = entry.as_table_mut().ok_or_else(|| OverrideProblem::NotATable {
            key: key.to_string(),
            part: p.to_string(),
        })?;
    }
    cur.insert(last.to_string(), value);
    Ok(())
}

/// Parses `key=value` (the value in TOML syntax; a bare word is a string).
pub fn parse_override(s: &str) -> Result<Override, ScenarioError> {
    let (k, v) = s.split_once('=').ok_or_else(|| ScenarioError::Override {
        origin: "--set".to_string(),
        problem: OverrideProblem::NotKeyValue(s.to_string()),
    })?;
    let v = v.trim();
    let value = match toml::from_str::<toml::Table>(&format!("x = {v}")) {
        Ok(mut t) => t
            .remove("x")
            .unwrap_or_else(|| toml::Value::String(v.to_string())),
        Err(_) => toml::Value::String(v.to_string()),
    };
    Ok((k.trim().to_string(), value))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::error_chain;
    use crate::schema::{BuiltinController, ControllerLaw, PathSpec};

    const MINIMAL: &str = r#"
[robot]
model = "puma560"
[controller]
kind = "joint_pd"
period_s = 0.01
kp = 100.0
kv = 20.0
[reference]
kind = "joint_setpoint"
q_target = [0, 0, 0, 0, 0, 0]
"#;

    fn err(text: &str) -> String {
        error_chain(&load_str(text, "bad.toml", Path::new(".")).unwrap_err())
    }

    #[test]
    fn minimal_parses_into_typed_settings() {
        let l = load_str(MINIMAL, "min.toml", Path::new(".")).unwrap();
        let c = &l.scenario.controller;
        assert_eq!(c.kind, "joint_pd");
        assert_eq!(c.period_s, 0.01);
        assert!(matches!(
            &c.law,
            ControllerLaw::Builtin(BuiltinController::JointPd(_))
        ));
        assert!(matches!(
            l.scenario.reference.path,
            PathSpec::JointSetpoint { .. }
        ));
    }

    #[test]
    fn unknown_key_in_a_tagged_table_names_its_line_and_column() {
        let e = err(&MINIMAL.replace("kv = 20.0", "kv = 20.0\nki = 1.0"));
        assert!(e.starts_with("bad.toml:9:1: unknown field `ki`"), "{e}");
        let e = err(&MINIMAL.replace("period_s = 0.01", "period_s = 0.01\nperiod_ms = 10"));
        assert!(e.starts_with("bad.toml:7:1:") && e.contains("period_ms"), "{e}");
    }

    #[test]
    fn wrong_type_names_line_and_column() {
        let e = err(&MINIMAL.replace("period_s = 0.01", "period_s = \"fast\""));
        assert!(e.starts_with("bad.toml:6:12:"), "{e}");
        let e = err(&MINIMAL.replace("kp = 100.0", "kp = \"stiff\""));
        assert!(e.starts_with("bad.toml:7:6:"), "{e}");
    }

    #[test]
    fn unknown_kinds_of_closed_tables_are_errors_at_the_kind() {
        let e = err(&MINIMAL.replace("kind = \"joint_setpoint\"", "kind = \"spiral\""));
        assert!(e.contains("unknown variant `spiral`"), "{e}");
        assert!(e.starts_with("bad.toml:10:8:"), "{e}");
    }

    #[test]
    fn unknown_controller_kind_is_kept_for_the_registry() {
        let l = load_str(
            &MINIMAL.replace("kind = \"joint_pd\"", "kind = \"my_pd\""),
            "t.toml",
            Path::new("."),
        )
        .unwrap();
        let ControllerLaw::Custom(c) = &l.scenario.controller.law else {
            panic!("{:?}", l.scenario.controller.law);
        };
        assert_eq!(c.kind, "my_pd");
        assert_eq!(c.settings.get("kp"), Some(&toml::Value::Float(100.0)));
        assert!(!c.settings.contains_key("period_s"));
    }

    #[test]
    fn overrides_apply_and_keep_the_same_types() {
        let mut t: toml::Table = toml::from_str(MINIMAL).unwrap();
        set_dotted(&mut t, "controller.period_s", toml::Value::Float(0.02)).unwrap();
        set_dotted(&mut t, "plant.payload_lb", toml::Value::Float(2.0)).unwrap();
        let s = Scenario::deserialize(toml::Value::Table(t)).unwrap();
        assert_eq!(s.controller.period_s, 0.02);
        assert_eq!(s.plant.payload_lb, Some(2.0));
        // the precise and the buffered paths read the same scenario
        let direct = load_str(MINIMAL, "m", Path::new(".")).unwrap().scenario;
        let t: toml::Table = toml::from_str(MINIMAL).unwrap();
        assert_eq!(Scenario::deserialize(toml::Value::Table(t)).unwrap(), direct);
    }

    #[test]
    fn override_parsing() {
        assert_eq!(
            parse_override("plant.payload_lb=2").unwrap(),
            ("plant.payload_lb".into(), toml::Value::Integer(2))
        );
        assert_eq!(
            parse_override("controller.stc.preset = paper_literal").unwrap().1,
            toml::Value::String("paper_literal".into())
        );
        assert!(parse_override("no_equals").is_err());
        let mut t = toml::Table::new();
        t.insert("a".into(), toml::Value::Integer(1));
        assert!(set_dotted(&mut t, "a.b", toml::Value::Integer(2)).is_err());
    }
}
