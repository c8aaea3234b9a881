//! Line-plot figures (PNG and SVG) from plain data series.
//!
//! A [`Figure`] is a title, a shared x-axis label and one or more stacked
//! [`Panel`]s (subplots sharing the x range, e.g. "joint 3" above "joint 4").
//! Each panel holds [`Series`] (a name, `x`, `y`, a [`LineStyle`]) and draws
//! a legend; a panel may use a logarithmic y axis.
//!
//! Text is rendered with DejaVu Sans compiled into the crate
//! (`include_bytes!`, registered with plotters' `ab_glyph` backend), so PNG
//! output needs no system font packages.
//!
//! Every input is validated before drawing: empty figures, panels or
//! series, mismatched `x`/`y` lengths, NaN or infinite values and
//! non-positive values on a log axis give a [`PlotError`] that names the
//! panel, the series and the index. Nothing panics on bad data.
//!
//! ```no_run
//! use armctl_plot::{Figure, Panel, Series};
//! let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
//! let q: Vec<f64> = t.iter().map(|t| t.sin()).collect();
//! let q_ref: Vec<f64> = t.iter().map(|t| (t + 0.1).sin()).collect();
//! let fig = Figure::new("Joint 1", "time (s)").panel(
//!     Panel::new("q1 (rad)")
//!         .series(Series::new("actual", t.clone(), q))
//!         .series(Series::new("nominal", t, q_ref).dashed()),
//! );
//! fig.save_png("joint1.png")?;
//! fig.save_svg("joint1.svg")?;
//! # Ok::<(), armctl_plot::PlotError>(())
//! ```

mod decimate;
mod error;
mod render;

pub use error::{Axis, PlotError};

use std::path::Path;

/// How a series' line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// A continuous line.
    #[default]
    Solid,
    /// A dashed line (e.g. the nominal / reference trajectory).
    Dashed,
}

/// An RGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// The default colour cycle (matplotlib's `tab10`), used in series order
/// within a panel when a series has no explicit colour.
pub const PALETTE: [Rgb; 10] = [
    Rgb(31, 119, 180),
    Rgb(255, 127, 14),
    Rgb(44, 160, 44),
    Rgb(214, 39, 40),
    Rgb(148, 103, 189),
    Rgb(140, 86, 75),
    Rgb(227, 119, 194),
    Rgb(127, 127, 127),
    Rgb(188, 189, 34),
    Rgb(23, 190, 207),
];

/// One line: a name for the legend and the `(x[i], y[i])` points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry (an empty name leaves the series out of the legend).
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates; same length as `x`.
    pub y: Vec<f64>,
    /// Solid or dashed.
    pub style: LineStyle,
    /// Explicit colour; `None` takes the next colour of [`PALETTE`].
    pub color: Option<Rgb>,
}

impl Series {
    /// A solid series in the default colour cycle.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: LineStyle::Solid,
            color: None,
        }
    }
    /// Draw dashed.
    pub fn dashed(mut self) -> Self {
        self.style = LineStyle::Dashed;
        self
    }
    /// Set the line style.
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }
    /// Use an explicit colour.
    pub fn color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// One subplot: its own y axis, series and legend; the x range is shared
/// with the other panels of the figure.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Optional panel caption (empty = none).
    pub title: String,
    /// Y-axis label, with units.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Logarithmic y axis (every y must then be > 0).
    pub log_y: bool,
}

impl Panel {
    /// An empty panel with a y-axis label.
    pub fn new(y_label: impl Into<String>) -> Self {
        Panel {
            y_label: y_label.into(),
            ..Panel::default()
        }
    }
    /// Set a caption drawn above the panel.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }
    /// Add a series.
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    /// Use a logarithmic y axis.
    pub fn log_y(mut self) -> Self {
        self.log_y = true;
        self
    }
}

/// A figure: a title, stacked panels sharing the x axis, and a pixel size.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Figure title.
    pub title: String,
    /// X-axis label (drawn under the bottom panel), with units.
    pub x_label: String,
    /// Panels from top to bottom.
    pub panels: Vec<Panel>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Series longer than this are thinned before drawing, keeping each
    /// bucket's minimum and maximum so peaks survive (0 = never thin).
    pub max_points_per_series: usize,
}

/// Default width in pixels.
pub const DEFAULT_WIDTH: u32 = 1000;
/// Default height per panel in pixels (a figure is at least 2 panels high).
pub const DEFAULT_PANEL_HEIGHT: u32 = 300;
/// Default decimation threshold, see [`Figure::max_points_per_series`].
pub const DEFAULT_MAX_POINTS: usize = 4000;

impl Figure {
    /// An empty figure (add panels with [`Figure::panel`]); the height grows
    /// with the number of panels unless set with [`Figure::size`].
    pub fn new(title: impl Into<String>, x_label: impl Into<String>) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            panels: Vec::new(),
            width: DEFAULT_WIDTH,
            height: 0,
            max_points_per_series: DEFAULT_MAX_POINTS,
        }
    }
    /// A one-panel figure.
    pub fn single(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        let panel = Panel {
            y_label: y_label.into(),
            series,
            ..Panel::default()
        };
        Figure::new(title, x_label).panel(panel)
    }
    /// Add a panel below the existing ones.
    pub fn panel(mut self, p: Panel) -> Self {
        self.panels.push(p);
        self
    }
    /// Set the pixel size explicitly.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    /// The pixel size the figure is drawn at.
    pub fn pixel_size(&self) -> (u32, u32) {
        if self.height > 0 {
            (self.width, self.height)
        } else {
            let n = self.panels.len().max(2) as u32;
            (self.width, 60 + n * DEFAULT_PANEL_HEIGHT)
        }
    }

    /// Checks every panel and series; the first problem found is returned.
    pub fn validate(&self) -> Result<(), PlotError> {
        let (w, h) = self.pixel_size();
        if !(64..=16_384).contains(&w) || !(64..=16_384).contains(&h) {
            return Err(PlotError::InvalidSize { width: w, height: h });
        }
        if self.panels.is_empty() {
            return Err(PlotError::NoPanels);
        }
        for (pi, panel) in self.panels.iter().enumerate() {
            if panel.series.is_empty() {
                return Err(PlotError::EmptyPanel { panel: pi });
            }
            for s in &panel.series {
                let series = || s.name.clone();
                if s.x.len() != s.y.len() {
                    return Err(PlotError::LengthMismatch {
                        panel: pi,
                        series: series(),
                        x_len: s.x.len(),
                        y_len: s.y.len(),
                    });
                }
                if s.x.is_empty() {
                    return Err(PlotError::EmptySeries {
                        panel: pi,
                        series: series(),
                    });
                }
                for (axis, values) in [(Axis::X, &s.x), (Axis::Y, &s.y)] {
                    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                        return Err(PlotError::NonFinite {
                            panel: pi,
                            series: series(),
                            axis,
                            index,
                            value,
                        });
                    }
                }
                if panel.log_y {
                    if let Some((index, &value)) = s.y.iter().enumerate().find(|(_, v)| **v <= 0.0) {
                        return Err(PlotError::NonPositiveOnLogAxis {
                            panel: pi,
                            series: series(),
                            index,
                            value,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Renders the figure as an SVG document.
    pub fn to_svg_string(&self) -> Result<String, PlotError> {
        self.validate()?;
        render::svg_string(self)
    }

    /// Writes the figure as SVG to `path` (any extension).
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<(), PlotError> {
        let path = path.as_ref();
        let svg = self.to_svg_string()?;
        std::fs::write(path, svg).map_err(|e| PlotError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Writes the figure as PNG to `path`, which must end in `.png`.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), PlotError> {
        let path = path.as_ref();
        let is_png = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if !is_png {
            return Err(PlotError::WrongExtension {
                path: path.to_path_buf(),
                expected: "png",
            });
        }
        self.validate()?;
        render::png_file(self, path)
    }
}
