//! Figures from logged series: joint tracking (actual vs nominal), hand
//! error, commands, parameters, as `armctl-plot` figures.

use armctl_plot::{Figure, Panel, Series};

/// One panel per listed joint: actual (solid) against nominal (dashed).
/// `q[i]` / `q_ref[i]` are joint `i`'s series; `units[i]` is "rad" or "m".
pub fn joint_tracking(
    title: &str,
    t: &[f64],
    q: &[Vec<f64>],
    q_ref: &[Vec<f64>],
    joints: &[usize],
    units: &[&str],
) -> Figure {
    let mut fig = Figure::new(title, "time (s)");
    for &j in joints {
        fig = fig.panel(
            Panel::new(format!("q{} ({})", j + 1, units[j]))
                .title(format!("joint {}", j + 1))
                .series(Series::new("actual", t.to_vec(), q[j].clone()))
                .series(Series::new("nominal", t.to_vec(), q_ref[j].clone()).dashed()),
        );
    }
    fig
}

/// One panel with one line per named series (e.g. commands of every joint).
pub fn lines(title: &str, x_label: &str, y_label: &str, x: &[f64], ys: &[(String, Vec<f64>)]) -> Figure {
    let series = ys
        .iter()
        .map(|(name, y)| Series::new(name.clone(), x.to_vec(), y.clone()))
        .collect();
    Figure::single(title, x_label, y_label, series)
}

/// A one-panel figure with a log-y axis; values are floored at `floor` so a
/// zero error does not break the axis (the floor is stated in the label).
pub fn log_lines(
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    ys: &[(String, Vec<f64>)],
    floor: f64,
) -> Figure {
    let series = ys
        .iter()
        .map(|(name, y)| Series::new(name.clone(), x.to_vec(), y.iter().map(|v| v.max(floor)).collect()))
        .collect();
    let mut fig = Figure::single(
        title,
        x_label,
        format!("{y_label} (floored at {floor:e})"),
        series,
    );
    fig.panels[0].log_y = true;
    fig
}
