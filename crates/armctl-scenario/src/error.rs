//! The crate's error type. Every error names where it is: the file, line
//! and column of a syntax or schema error, the dotted key of an invalid
//! setting, the lower crate's error (dynamics, trajectory, control, sim)
//! kept as [`std::error::Error::source`] so a caller can walk the chain
//! down to the lowest cause ([`error_chain`] renders it on one line).

use std::error::Error;
use std::fmt;
use std::path::PathBuf;

/// Why a scenario could not be read, built or swept.
#[derive(Debug)]
#[non_exhaustive]
pub enum ScenarioError {
    /// A file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The text is not valid TOML or does not fit the schema (a typo, a
    /// wrong type, a missing key).
    Syntax {
        /// The file (or `<string>`).
        origin: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based column, when known.
        column: Option<usize>,
        /// What the TOML reader reported.
        source: SyntaxCause,
    },
    /// A setting is out of range or inconsistent with another one.
    Invalid {
        /// The dotted key, e.g. `plant.dt_s` or `controller.joint_damping[2]`.
        key: String,
        /// What is wrong with it.
        problem: Problem,
    },
    /// The robot model rejected a setting (URDF, tip frame, payload).
    Model {
        /// The dotted key.
        key: String,
        /// The dynamics crate's error.
        source: Box<armctl_dynamics::ModelError>,
    },
    /// A path, profile or IK conversion rejected a setting.
    Trajectory {
        /// The dotted key.
        key: String,
        /// The trajectory crate's error.
        source: armctl_trajectory::TrajectoryError,
    },
    /// An excitation (Fourier series) reference rejected a setting.
    Excitation {
        /// The dotted key.
        key: String,
        /// The trajectory crate's error.
        source: armctl_trajectory::ExcitationError,
    },
    /// An inverse-kinematics solve (the start configuration) failed.
    Ik {
        /// The dotted key.
        key: String,
        /// The IK error (with the closest configuration and its residual).
        source: Box<armctl_trajectory::IkError>,
    },
    /// A controller, adapter or motor rejected its settings.
    Control {
        /// The dotted key.
        key: String,
        /// The control crate's error.
        source: armctl_control::ControlError,
    },
    /// The plant or the runner rejected a setting.
    Sim {
        /// The dotted key.
        key: String,
        /// The simulator's error.
        source: armctl_sim::SimError,
    },
    /// `kind` names no built-in controller and none registered.
    UnknownController {
        /// The kind asked for.
        kind: String,
        /// The built-in kinds.
        builtin: Vec<&'static str>,
        /// The kinds registered on the builder.
        registered: Vec<String>,
    },
    /// A user controller (registered on the builder) could not be built.
    Custom {
        /// The registered kind.
        kind: String,
        /// The factory's error.
        source: Box<dyn Error + Send + Sync + 'static>,
    },
    /// A controller kind cannot be registered.
    Registration {
        /// The kind.
        kind: String,
        /// Why not.
        reason: RegistrationProblem,
    },
    /// A dotted-key override or a sweep file is malformed.
    Override {
        /// The file or command line the override came from.
        origin: String,
        /// What is wrong.
        problem: OverrideProblem,
    },
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScenarioError::Read { path, .. } => write!(f, "{}: cannot read", path.display()),
            ScenarioError::Syntax {
                origin, line, column, ..
            } => write!(f, "{origin}{}", position(*line, *column)),
            ScenarioError::Invalid { key, problem } => write!(f, "invalid setting `{key}`: {problem}"),
            ScenarioError::Model { key, .. }
            | ScenarioError::Trajectory { key, .. }
            | ScenarioError::Excitation { key, .. }
            | ScenarioError::Ik { key, .. }
            | ScenarioError::Control { key, .. }
            | ScenarioError::Sim { key, .. } => write!(f, "invalid setting `{key}`"),
            ScenarioError::UnknownController {
                kind,
                builtin,
                registered,
            } => write!(
                f,
                "unknown controller kind `{kind}` (built-in: {}; registered: {})",
                list(builtin),
                list(registered)
            ),
            ScenarioError::Custom { kind, .. } => write!(f, "controller kind `{kind}`"),
            ScenarioError::Registration { kind, reason } => {
                write!(f, "cannot register controller kind `{kind}`: {reason}")
            }
            ScenarioError::Override { origin, problem } => write!(f, "{origin}: {problem}"),
        }
    }
}

impl Error for ScenarioError {
    /// The lower cause itself (never a wrapper), so it can be downcast.
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        match self {
            ScenarioError::Read { source, .. } => Some(source),
            ScenarioError::Syntax { source, .. } => Some(source),
            ScenarioError::Model { source, .. } => Some(&**source),
            ScenarioError::Trajectory { source, .. } => Some(source),
            ScenarioError::Excitation { source, .. } => Some(source),
            ScenarioError::Ik { source, .. } => Some(&**source),
            ScenarioError::Control { source, .. } => Some(source),
            ScenarioError::Sim { source, .. } => Some(source),
            ScenarioError::Custom { source, .. } => Some(&**source),
            ScenarioError::Invalid { .. }
            | ScenarioError::UnknownController { .. }
            | ScenarioError::Registration { .. }
            | ScenarioError::Override { .. } => None,
        }
    }
}

fn position(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}

fn list<S: AsRef<str>>(v: &[S]) -> String {
    if v.is_empty() {
        "none".to_string()
    } else {
        v.iter().map(AsRef::as_ref).collect::<Vec<_>>().join(", ")
    }
}

/// The TOML reader's error, displayed as its one-line message (the
/// position is in [`ScenarioError::Syntax`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SyntaxCause(pub Box<toml::de::Error>);

impl fmt::Display for SyntaxCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.0.message().trim())
    }
}

impl Error for SyntaxCause {}

/// A lower crate's error, turned into the [`ScenarioError`] variant that
/// names the setting it rejected.
pub(crate) trait Rejection {
    fn at(self, key: String) -> ScenarioError;
}

macro_rules! rejection {
    ($($ty:ty => $variant:ident($wrap:expr)),* $(,)?) => {
        $(impl Rejection for $ty {
            fn at(self, key: String) -> ScenarioError {
                ScenarioError::$variant { key, source: $wrap(self) }
            }
        })*
    };
}

fn same<T>(x: T) -> T {
    x
}

rejection! {
    armctl_dynamics::ModelError => Model(Box::new),
    armctl_trajectory::TrajectoryError => Trajectory(same),
    armctl_trajectory::ExcitationError => Excitation(same),
    armctl_trajectory::IkError => Ik(Box::new),
    armctl_control::ControlError => Control(same),
    armctl_sim::SimError => Sim(same),
}

impl ScenarioError {
    /// An invalid setting.
    pub(crate) fn invalid(key: impl Into<String>, problem: Problem) -> Self {
        ScenarioError::Invalid {
            key: key.into(),
            problem,
        }
    }
    /// A lower crate's error for the settings at `key`.
    pub(crate) fn rejected(key: impl Into<String>, source: impl Rejection) -> Self {
        source.at(key.into())
    }
}

/// Shorthand: a closure mapping a lower error to its variant at `key`.
pub(crate) fn at<E: Rejection>(key: &str) -> impl Fn(E) -> ScenarioError + '_ {
    move |e| e.at(key.to_string())
}

/// What is wrong with a setting.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// NaN or infinite.
    NotFinite(f64),
    /// Must be finite and > 0.
    NotPositive(f64),
    /// Must be finite and ≥ 0.
    Negative(f64),
    /// Must lie in a range (given in words).
    OutOfRange {
        /// The value.
        value: f64,
        /// The admissible range.
        expected: &'static str,
    },
    /// A list has the wrong number of entries.
    WrongLength {
        /// Entries needed (the robot's joints, or 3 for a point).
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// Two settings exclude each other.
    Conflicts {
        /// The other key.
        with: &'static str,
    },
    /// Needed here.
    Required {
        /// Why (what needs it).
        by: String,
    },
    /// Given where it has no effect.
    NotApplicable {
        /// What it does not apply to.
        to: String,
    },
    /// A robot name that is neither built in nor a URDF file.
    UnknownRobot {
        /// The name.
        name: String,
        /// The built-in names.
        builtin: Vec<&'static str>,
    },
    /// A motor preset for another number of joints.
    PresetSize {
        /// Motors in the preset.
        motors: usize,
        /// Joints of the robot.
        joints: usize,
    },
    /// A controller needs a hand path but the reference is a joint path.
    NeedsHandPath {
        /// The controller's name.
        controller: String,
    },
    /// The reference has no duration and the run none either.
    NoDuration,
    /// A time window with t0 > t1 or a non-finite end.
    BadWindow,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::NotFinite(v) => write!(f, "must be finite, got {v}"),
            Problem::NotPositive(v) => write!(f, "must be finite and > 0, got {v}"),
            Problem::Negative(v) => write!(f, "must be finite and ≥ 0, got {v}"),
            Problem::OutOfRange { value, expected } => write!(f, "must be {expected}, got {value}"),
            Problem::WrongLength { expected, got } => {
                write!(f, "has {got} entries, {expected} needed (one per joint)")
            }
            Problem::Conflicts { with } => write!(f, "give it or `{with}`, not both"),
            Problem::Required { by } => write!(f, "required by {by}"),
            Problem::NotApplicable { to } => write!(f, "does not apply to {to}"),
            Problem::UnknownRobot { name, builtin } => write!(
                f,
                "unknown robot `{name}` (built-ins: {}; or a URDF path)",
                builtin.join(", ")
            ),
            Problem::PresetSize { motors, joints } => {
                write!(f, "the preset has {motors} motors, the robot has {joints} joints")
            }
            Problem::NeedsHandPath { controller } => {
                write!(f, "is a joint path; controller `{controller}` needs a hand path")
            }
            Problem::NoDuration => {
                f.write_str("required: the reference has no duration (a set-point); give `sim.duration_s`")
            }
            Problem::BadWindow => f.write_str("needs finite t0 ≤ t1"),
        }
    }
}

/// Why a controller kind cannot be registered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum RegistrationProblem {
    /// A built-in controller has that kind.
    BuiltIn,
    /// Another factory was registered under that kind.
    AlreadyRegistered,
    /// Not a snake_case name (lower-case letters, digits, `_`).
    BadName,
}

impl fmt::Display for RegistrationProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RegistrationProblem::BuiltIn => "a built-in controller has that kind",
            RegistrationProblem::AlreadyRegistered => "already registered",
            RegistrationProblem::BadName => "a kind is lower-case letters, digits and `_`",
        })
    }
}

/// What is wrong with an override or a sweep file.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum OverrideProblem {
    /// Not `key=value`.
    NotKeyValue(String),
    /// The key is empty or walks through a value that is not a table.
    NotATable {
        /// The override's key.
        key: String,
        /// The part of it that is not a table.
        part: String,
    },
    /// `grid` or `cases` without a `base` scenario.
    NoBase,
    /// A grid key without values.
    EmptyGrid(String),
}

impl fmt::Display for OverrideProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OverrideProblem::NotKeyValue(s) => write!(f, "override `{s}` is not `key=value`"),
            OverrideProblem::NotATable { key, part } => {
                write!(f, "override `{key}`: `{part}` is not a table")
            }
            OverrideProblem::NoBase => f.write_str("`grid` and `cases` need a `base` scenario"),
            OverrideProblem::EmptyGrid(k) => write!(f, "grid key `{k}` has no values"),
        }
    }
}

/// `error: cause: lower cause: …` on one line, walking
/// [`std::error::Error::source`] down to the lowest cause.
pub fn error_chain(e: &(dyn Error + 'static)) -> String {
    let mut out = e.to_string();
    let mut cur = e.source();
    while let Some(s) = cur {
        let text = s.to_string();
        if !text.is_empty() {
            out.push_str(": ");
            out.push_str(&text);
        }
        cur = s.source();
    }
    out
}
