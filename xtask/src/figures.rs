//! Figures from scenario logs: joint tracking (actual vs nominal), commands,
//! estimated parameters, hand error and hand path, as `armctl-plot` figures.

use crate::model::FigureOut;
use crate::scenarios::{self, Run};
use armctl_plot::{Figure, Panel, Series};

/// One panel per listed joint (0-based): actual (solid) against nominal (dashed).
pub fn joint_tracking(title: &str, run: &Run, joints: &[usize]) -> Figure {
    let t = scenarios::times(&run.log);
    let mut fig = Figure::new(title, "time (s)");
    for &j in joints {
        let (q, q_ref) = scenarios::joint(&run.log, j);
        fig = fig.panel(
            Panel::new(format!("q{} ({})", j + 1, scenarios::unit(&run.log, j)))
                .title(format!("joint {}", j + 1))
                .series(Series::new("actual", t.clone(), q))
                .series(Series::new("nominal", t.clone(), q_ref).dashed()),
        );
    }
    if joints.len() > 3 {
        fig.height = 60 + 200 * joints.len() as u32;
    }
    fig
}

/// Applied commands of every joint, one panel.
pub fn commands(title: &str, run: &Run, unit: &str) -> Figure {
    let t = scenarios::times(&run.log);
    let series = (0..run.log.layout.n)
        .map(|j| {
            Series::new(
                format!("joint {}", j + 1),
                t.clone(),
                scenarios::applied(&run.log, j),
            )
        })
        .collect();
    Figure::single(title, "time (s)", format!("applied command ({unit})"), series)
}

/// Estimated controller parameters, one panel per kind (a², b⁰, b¹, h).
pub fn parameters(title: &str, run: &Run) -> Option<Figure> {
    let groups = scenarios::parameter_groups(&run.log);
    if groups.is_empty() || run.log.len() < 2 {
        return None;
    }
    let t = scenarios::times(&run.log);
    let mut fig = Figure::new(title, "time (s)");
    // At most 6 lines per panel, so every legend fits (block MIMO has 18 Â₂ entries).
    const PER_PANEL: usize = 6;
    for (kind, series) in &groups {
        let chunks: Vec<_> = series.chunks(PER_PANEL).collect();
        for (c, chunk) in chunks.iter().enumerate() {
            let title = if chunks.len() > 1 {
                format!("{kind} ({} of {})", c + 1, chunks.len())
            } else {
                kind.clone()
            };
            let mut panel = Panel::new(format!("{kind} estimate")).title(title);
            for (name, y) in chunk.iter() {
                panel = panel.series(Series::new(name.clone(), t.clone(), y.clone()));
            }
            fig = fig.panel(panel);
        }
    }
    Some(fig)
}

/// Hand position error against time for several runs. On a log axis the
/// error is floored at 1e-4 × its largest value (the exact zero at t = 0
/// would otherwise stretch the axis); the label says so.
pub fn hand_errors(title: &str, runs: &[(String, &Run)], log_y: bool) -> Figure {
    let errors: Vec<Vec<f64>> = runs.iter().map(|(_, r)| scenarios::hand_error(&r.log)).collect();
    let peak = errors.iter().flatten().fold(0.0f64, |m, &v| m.max(v));
    let floor = (peak * 1e-4).max(1e-12);
    let label = if log_y {
        format!(
            "hand error (m, floored at {})",
            crate::model::Metric::Number(floor)
        )
    } else {
        "hand error (m)".to_string()
    };
    let mut panel = Panel::new(label);
    for ((name, run), mut e) in runs.iter().zip(errors) {
        if log_y {
            for v in &mut e {
                *v = v.max(floor);
            }
        }
        panel = panel.series(Series::new(name.clone(), scenarios::times(&run.log), e));
    }
    if log_y {
        panel = panel.log_y();
    }
    Figure::new(title, "time (s)").panel(panel)
}

/// Hand position x, y, z (actual solid, reference dashed), three panels.
pub fn hand_path(title: &str, run: &Run) -> Figure {
    let t = scenarios::times(&run.log);
    let mut fig = Figure::new(title, "time (s)");
    for (c, axis) in ["x", "y", "z"].iter().enumerate() {
        let (p, p_ref) = scenarios::hand(&run.log, c);
        fig = fig.panel(
            Panel::new(format!("{axis} (m)"))
                .series(Series::new("hand", t.clone(), p))
                .series(Series::new("reference", t.clone(), p_ref).dashed()),
        );
    }
    fig
}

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
