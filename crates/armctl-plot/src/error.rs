//! The crate's error type: what was wrong, and where (panel, series, index, path).

use std::fmt;
use std::path::PathBuf;

/// Which coordinate of a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Abscissa.
    X,
    /// Ordinate.
    Y,
}

/// Why a figure could not be drawn or written. Panels are numbered from 0,
/// top to bottom; series are named.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlotError {
    /// The figure has no panels.
    NoPanels,
    /// A panel has no series.
    EmptyPanel {
        /// Panel index.
        panel: usize,
    },
    /// A series has no points.
    EmptySeries {
        /// Panel index.
        panel: usize,
        /// Series name.
        series: String,
    },
    /// `x` and `y` differ in length.
    LengthMismatch {
        /// Panel index.
        panel: usize,
        /// Series name.
        series: String,
        /// Length of `x`.
        x_len: usize,
        /// Length of `y`.
        y_len: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Panel index.
        panel: usize,
        /// Series name.
        series: String,
        /// Which coordinate.
        axis: Axis,
        /// Point index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A y value ≤ 0 on a logarithmic axis.
    NonPositiveOnLogAxis {
        /// Panel index.
        panel: usize,
        /// Series name.
        series: String,
        /// Point index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Width or height outside 64..=16384 pixels.
    InvalidSize {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// `save_png` was given a path without the `.png` extension.
    WrongExtension {
        /// The path given.
        path: PathBuf,
        /// The extension required.
        expected: &'static str,
    },
    /// Writing the file failed.
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The embedded font could not be registered (a corrupt build).
    Font,
    /// The drawing backend failed.
    Render {
        /// The backend's message.
        message: String,
    },
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlotError::NoPanels => f.write_str("figure has no panels"),
            PlotError::EmptyPanel { panel } => write!(f, "panel {panel} has no series"),
            PlotError::EmptySeries { panel, series } => {
                write!(f, "panel {panel}, series `{series}`: no points")
            }
            PlotError::LengthMismatch {
                panel,
                series,
                x_len,
                y_len,
            } => write!(
                f,
                "panel {panel}, series `{series}`: x has {x_len} points but y has {y_len}"
            ),
            PlotError::NonFinite {
                panel,
                series,
                axis,
                index,
                value,
            } => write!(
                f,
                "panel {panel}, series `{series}`: {axis:?}[{index}] = {value} is not finite"
            ),
            PlotError::NonPositiveOnLogAxis {
                panel,
                series,
                index,
                value,
            } => write!(
                f,
                "panel {panel}, series `{series}`: y[{index}] = {value} is not positive, but the y axis is logarithmic"
            ),
            PlotError::InvalidSize { width, height } => {
                write!(f, "figure size {width}x{height} px is outside 64..=16384")
            }
            PlotError::WrongExtension { path, expected } => {
                write!(f, "{}: expected a `.{expected}` file name", path.display())
            }
            PlotError::Io { path, message } => write!(f, "{}: {message}", path.display()),
            PlotError::Font => f.write_str("the embedded font could not be loaded"),
            PlotError::Render { message } => write!(f, "drawing failed: {message}"),
        }
    }
}

impl std::error::Error for PlotError {}
