//! Typed errors of model building/loading ([`ModelError`]) and of kernel
//! evaluation ([`DynamicsError`]). Neither wraps a dependency's type.

use std::fmt;

use crate::inertia::InertiaError;
use crate::FrameId;

/// Where in a source (URDF file or string, DH table, builder call) an error sits.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    /// File path, if the model came from a file.
    pub file: Option<String>,
    /// 1-based line of the element, if it could be recovered from the text.
    pub line: Option<usize>,
    /// Element kind: `link`, `joint`, `inertial`, `axis`, `robot`, `dh row`, ...
    pub element: String,
    /// Name of the element (`name="..."`), or the row index for DH tables.
    pub name: String,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.file, self.line) {
            (Some(file), Some(line)) => write!(f, "{file}:{line}: ")?,
            (Some(file), None) => write!(f, "{file}: ")?,
            (None, Some(line)) => write!(f, "line {line}: ")?,
            (None, None) => {}
        }
        if self.name.is_empty() {
            write!(f, "{}", self.element)
        } else {
            write!(f, "{} '{}'", self.element, self.name)
        }
    }
}

/// Errors from building or loading a model. Opaque to dependency types.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ModelError {
    /// A generic invalid request (e.g. an unknown built-in robot name).
    Invalid {
        /// What is wrong.
        what: String,
    },
    /// A file could not be read.
    Io {
        /// The path.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// The URDF text is not well-formed or does not match the URDF schema.
    Parse {
        /// The path, if read from a file.
        file: Option<String>,
        /// The parser's message (text only).
        message: String,
    },
    /// An element has an invalid value (negative mass, bad inertia, zero axis, ...).
    InvalidElement {
        /// Which element.
        at: Location,
        /// What is wrong with it.
        what: String,
    },
    /// A joint type armctl does not model (floating, planar, spherical).
    UnsupportedJoint {
        /// Which joint.
        at: Location,
        /// The URDF type string.
        joint_type: String,
    },
    /// The links and joints do not form a single tree.
    Topology {
        /// The element where the problem was detected.
        at: Location,
        /// What is wrong (loop, several roots, unknown link, ...).
        what: String,
    },
    /// A movable joint whose whole subtree carries no mass or inertia: M(q) singular.
    MasslessSubtree {
        /// The joint.
        at: Location,
    },
    /// A link's (or builder call's) inertia is not physical; the cause is
    /// the [`InertiaError`] returned by `source()`.
    InvalidInertia {
        /// The link.
        at: Location,
        /// What is wrong with the inertia (boxed: keeps `ModelError` small).
        source: Box<InertiaError>,
    },
    /// A parameter of a model edit (`with_armature`, `scale_masses`) is out
    /// of range.
    InvalidParameter {
        /// Which parameter (`armature`, `mass scale factor`).
        parameter: &'static str,
        /// The joint the value belongs to, for per-joint parameters.
        joint: Option<String>,
        /// The value given.
        value: f64,
        /// What it must be (`finite and >= 0`, ...).
        requirement: &'static str,
    },
    /// A per-joint parameter slice has the wrong length.
    ParameterLength {
        /// Which parameter (`armature`).
        parameter: &'static str,
        /// The model's `nv`.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A frame (link) name that does not exist in the model.
    UnknownFrame {
        /// The requested name.
        name: String,
        /// The model.
        model: String,
    },
}

impl ModelError {
    /// The location of the error, if it has one.
    pub fn location(&self) -> Option<&Location> {
        match self {
            ModelError::InvalidElement { at, .. }
            | ModelError::UnsupportedJoint { at, .. }
            | ModelError::Topology { at, .. }
            | ModelError::InvalidInertia { at, .. }
            | ModelError::MasslessSubtree { at } => Some(at),
            _ => None,
        }
    }

    pub(crate) fn location_mut(&mut self) -> Option<&mut Location> {
        match self {
            ModelError::InvalidElement { at, .. }
            | ModelError::UnsupportedJoint { at, .. }
            | ModelError::Topology { at, .. }
            | ModelError::InvalidInertia { at, .. }
            | ModelError::MasslessSubtree { at } => Some(at),
            _ => None,
        }
    }

    pub(crate) fn inertia(element: &str, name: &str, source: InertiaError) -> ModelError {
        ModelError::InvalidInertia {
            at: Location {
                element: element.to_string(),
                name: name.to_string(),
                ..Location::default()
            },
            source: Box::new(source),
        }
    }

    pub(crate) fn invalid(element: &str, name: &str, what: impl Into<String>) -> ModelError {
        ModelError::InvalidElement {
            at: Location {
                element: element.to_string(),
                name: name.to_string(),
                ..Location::default()
            },
            what: what.into(),
        }
    }

    pub(crate) fn topology(element: &str, name: &str, what: impl Into<String>) -> ModelError {
        ModelError::Topology {
            at: Location {
                element: element.to_string(),
                name: name.to_string(),
                ..Location::default()
            },
            what: what.into(),
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Invalid { what } => write!(f, "{what}"),
            ModelError::Io { file, message } => write!(f, "{file}: cannot read: {message}"),
            ModelError::Parse { file, message } => match file {
                Some(file) => write!(f, "{file}: invalid URDF: {message}"),
                None => write!(f, "invalid URDF: {message}"),
            },
            ModelError::InvalidElement { at, what } => write!(f, "{at}: {what}"),
            ModelError::UnsupportedJoint { at, joint_type } => write!(
                f,
                "{at}: unsupported joint type '{joint_type}' (armctl models revolute, continuous, prismatic and fixed joints)"
            ),
            ModelError::Topology { at, what } => write!(f, "{at}: {what}"),
            ModelError::MasslessSubtree { at } => write!(
                f,
                "{at}: the joint moves no mass or inertia (its whole subtree is massless), so M(q) is singular"
            ),
            ModelError::InvalidInertia { at, source } => write!(f, "{at}: {source}"),
            ModelError::InvalidParameter {
                parameter,
                joint,
                value,
                requirement,
            } => match joint {
                Some(joint) => write!(
                    f,
                    "{parameter} of joint '{joint}' is {value}; it must be {requirement}"
                ),
                None => write!(f, "{parameter} is {value}; it must be {requirement}"),
            },
            ModelError::ParameterLength {
                parameter,
                expected,
                got,
            } => write!(
                f,
                "{parameter} has {got} entries, the model has {expected} velocity coordinates"
            ),
            ModelError::UnknownFrame { name, model } => {
                write!(f, "model '{model}' has no link/frame named '{name}'")
            }
        }
    }
}

impl std::error::Error for ModelError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ModelError::InvalidInertia { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
}

/// Errors from evaluating a kernel on a state.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A state vector has the wrong length.
    DimensionMismatch {
        /// Argument name (`q`, `qd`, `qdd`, `tau`).
        argument: &'static str,
        /// The model's `nv`.
        expected: usize,
        /// The slice length given.
        got: usize,
    },
    /// A state entry is NaN or infinite.
    NonFinite {
        /// Argument name.
        argument: &'static str,
        /// Index into the argument.
        index: usize,
        /// Name of the joint at that index.
        joint: String,
    },
    /// Frame id out of range.
    UnknownFrame {
        /// The id given.
        id: FrameId,
    },
    /// A joint's articulated inertia about its axis is not positive (ABA).
    Singular {
        /// The joint.
        joint: String,
    },
    /// Finite inputs produced a non-finite result (overflow, e.g. q̇ ~ 1e200).
    NonFiniteResult {
        /// The kernel.
        kernel: &'static str,
    },
    /// A non-finite external wrench component.
    NonFiniteWrench {
        /// Component index (0..6, `[f; n]`).
        index: usize,
    },
}

impl fmt::Display for DynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DynamicsError::DimensionMismatch {
                argument,
                expected,
                got,
            } => write!(
                f,
                "argument `{argument}` has length {got}, the model has {expected} joints"
            ),
            DynamicsError::NonFinite {
                argument,
                index,
                joint,
            } => write!(
                f,
                "argument `{argument}`[{index}] (joint '{joint}') is not finite"
            ),
            DynamicsError::Singular { joint } => write!(
                f,
                "joint '{joint}' has no articulated inertia about its axis: M(q) is singular"
            ),
            DynamicsError::NonFiniteResult { kernel } => write!(
                f,
                "`{kernel}` overflowed: finite inputs gave a non-finite result (inputs far outside any physical range)"
            ),
            DynamicsError::UnknownFrame { id } => write!(f, "frame id {id} is out of range"),
            DynamicsError::NonFiniteWrench { index } => {
                write!(f, "external wrench component {index} is not finite")
            }
        }
    }
}

impl std::error::Error for DynamicsError {}
