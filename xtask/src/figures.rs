//! The reproduction's own figure helpers: a figure with its stem and
//! caption, and y-against-x summaries (error against speed). Figures of a
//! run's log (joint tracking, commands, parameters, hand error and path)
//! are `armctl_scenario::figures`, shared with `armctl run`.

use crate::model::FigureOut;
use armctl_plot::{Figure, Series};

/// A figure with a stem and caption.
pub fn out(stem: &str, caption: impl Into<String>, figure: Figure) -> FigureOut {
    FigureOut {
        stem: stem.to_string(),
        caption: caption.into(),
        figure,
    }
}

/// A y-against-x figure of named series (e.g. error against speed).
pub fn xy(title: &str, x_label: &str, y_label: &str, series: Vec<(String, Vec<f64>, Vec<f64>)>) -> Figure {
    let s = series
        .into_iter()
        .map(|(name, x, y)| Series::new(name, x, y))
        .collect();
    Figure::single(title, x_label, y_label, s)
}
