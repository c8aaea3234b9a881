//! Figures from run logs (`armctl-plot`), the one mapping from a log to
//! pictures: the standard set `armctl run` writes ([`standard`]), the
//! building blocks the reproduction's figures use, and the series they are
//! drawn from.
//!
//! Joints are labelled by their index from 0, as in the log's columns,
//! warnings and `q[0]` ([`Numbering::Index`], `docs/decisions.md`); a
//! figure that reproduces a paper's figure asks for the paper's numbering
//! from 1 ([`Numbering::Paper`]) and says so in its caption.

use armctl_plot::{Figure, Panel, Series};
use armctl_sim::{Layout, Log};

/// How a figure labels joint `j` (0-based index in the model's joint order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Numbering {
    /// The index from 0, as in the log's columns (`q_0`), warnings and code.
    #[default]
    Index,
    /// From 1, as the papers number their joints.
    Paper,
}

impl Numbering {
    /// The number shown for joint `j`.
    pub fn label(self, j: usize) -> usize {
        match self {
            Numbering::Index => j,
            Numbering::Paper => j + 1,
        }
    }
}

/// What a controller logs as its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterKind {
    /// Estimates (the Koivo–Guo controllers' θ̂ = (â², b̂⁰, b̂¹, ĥ)).
    Estimates,
    /// An internal state that is not an estimate: the Li–Han controller's
    /// integrated error ΔX of (14), logged as `dX[k]`.
    ControllerState,
}

/// What `log`'s parameter columns are; `None` when it has none.
pub fn parameter_kind(log: &Log) -> Option<ParameterKind> {
    let names = log.parameter_names();
    if names.is_empty() {
        None
    } else if names.iter().all(|n| n.starts_with("dX[")) {
        Some(ParameterKind::ControllerState)
    } else {
        Some(ParameterKind::Estimates)
    }
}

/// Time column (s).
pub fn times(log: &Log) -> Vec<f64> {
    log.column(Layout::T)
}

/// True and reference position of joint `j`.
pub fn joint(log: &Log, j: usize) -> (Vec<f64>, Vec<f64>) {
    let l = log.layout;
    (log.column(l.q() + j), log.column(l.qref() + j))
}

/// Applied (after saturation) command of joint `j`.
pub fn applied(log: &Log, j: usize) -> Vec<f64> {
    log.column(log.layout.ua() + j)
}

/// Hand position error ‖p − p_ref‖ per sample (m).
pub fn hand_error(log: &Log) -> Vec<f64> {
    let l = log.layout;
    log.rows()
        .map(|r| {
            (0..3)
                .map(|c| (r[l.tip() + c] - r[l.tipref() + c]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// Hand position component `c` (0 = x) and its reference.
pub fn hand(log: &Log, c: usize) -> (Vec<f64>, Vec<f64>) {
    let l = log.layout;
    (log.column(l.tip() + c), log.column(l.tipref() + c))
}

/// Unit of joint `j`'s position ("m" for prismatic, else "rad").
pub fn unit(log: &Log, j: usize) -> &'static str {
    if log.prismatic.get(j).copied().unwrap_or(false) {
        "m"
    } else {
        "rad"
    }
}

/// A kind of parameter and its named series.
pub type ParameterGroup = (String, Vec<(String, Vec<f64>)>);

/// Controller parameter series grouped by kind: names `joint{j}.{kind}`
/// (`kind` up to a `[`), one group per kind, one series per parameter
/// (joints labelled by `numbering`). Names without a `.` form their own groups.
pub fn parameter_groups(log: &Log, numbering: Numbering) -> Vec<ParameterGroup> {
    let base = log.layout.params();
    let mut groups: Vec<ParameterGroup> = Vec::new();
    for (i, name) in log.parameter_names().iter().enumerate() {
        let (who, kind) = name.split_once('.').unwrap_or(("", name));
        let kind_key = kind.split('[').next().unwrap_or(kind).to_string();
        let label = if who.is_empty() {
            name.to_string()
        } else {
            // joint0 → joint 0 (or joint 1 in the papers' numbering)
            let idx = who
                .trim_start_matches("joint")
                .parse::<usize>()
                .map_or(who.to_string(), |j| format!("joint {}", numbering.label(j)));
            // `a2[3]` (block MIMO: the entry multiplying v(k−2) of the
            // group's joint 3) → `, v3` (or `, v4` in the papers' numbering)
            let rest = &kind[kind_key.len()..];
            match rest
                .trim_start_matches('[')
                .trim_end_matches(']')
                .parse::<usize>()
            {
                Ok(col) if !rest.is_empty() => format!("{idx}, v{}", numbering.label(col)),
                _ => format!("{idx}{rest}"),
            }
        };
        let series = log.column(base + i);
        match groups.iter_mut().find(|(k, _)| *k == kind_key) {
            Some((_, v)) => v.push((label, series)),
            None => groups.push((kind_key, vec![(label, series)])),
        }
    }
    groups
}

/// One panel per listed joint (0-based indices, labelled by `numbering`):
/// actual (solid) against the reference (dashed, labelled `reference_label`).
pub fn joint_tracking(
    title: &str,
    log: &Log,
    joints: &[usize],
    reference_label: &str,
    numbering: Numbering,
) -> Figure {
    let t = times(log);
    let mut fig = Figure::new(title, "time (s)");
    for &j in joints {
        let (q, q_ref) = joint(log, j);
        let name = log
            .joint_names
            .get(j)
            .map_or(String::new(), |n| format!(" `{n}`"));
        let n = numbering.label(j);
        fig = fig.panel(
            Panel::new(format!("q{n} ({})", unit(log, j)))
                .title(format!("joint {n}{name}"))
                .series(Series::new("actual", t.clone(), q))
                .series(Series::new(reference_label, t.clone(), q_ref).dashed()),
        );
    }
    fig.size(900, 60 + 200 * joints.len().max(1) as u32)
}

/// Joint errors q − q_ref, one panel per joint, and the hand error.
pub fn tracking_errors(title: &str, log: &Log, numbering: Numbering) -> Figure {
    let (l, t) = (log.layout, times(log));
    let mut fig = Figure::new(title, "time (s)");
    for i in 0..l.n {
        let e: Vec<f64> = log.rows().map(|r| r[l.q() + i] - r[l.qref() + i]).collect();
        let n = numbering.label(i);
        fig = fig.panel(Panel::new(format!("e{n} ({})", unit(log, i))).series(Series::new(
            format!("q{n} − ref"),
            t.clone(),
            e,
        )));
    }
    fig.panel(Panel::new("hand error (m)").series(Series::new("‖p − p_ref‖", t, hand_error(log))))
        .size(900, 200 * (l.n as u32 + 1))
}

/// Hand position x, y, z (actual solid, reference dashed), three panels.
pub fn hand_path(title: &str, log: &Log) -> Figure {
    let t = times(log);
    let mut fig = Figure::new(title, "time (s)");
    for (c, axis) in ["x", "y", "z"].iter().enumerate() {
        let (p, p_ref) = hand(log, c);
        fig = fig.panel(
            Panel::new(format!("{axis} (m)"))
                .series(Series::new("actual", t.clone(), p))
                .series(Series::new("reference", t.clone(), p_ref).dashed()),
        );
    }
    fig.size(900, 700)
}

/// The hand path seen from above: y against x.
pub fn hand_top_view(title: &str, log: &Log) -> Figure {
    let ((x, x_ref), (y, y_ref)) = (hand(log, 0), hand(log, 1));
    Figure::new(title, "x (m)")
        .panel(
            Panel::new("y (m)")
                .series(Series::new("actual", x, y))
                .series(Series::new("reference", x_ref, y_ref).dashed()),
        )
        .size(700, 600)
}

/// Hand paths in space, actual (solid) over reference (dashed), one colour
/// per run: seen from above (y against x) and from the side (z against x).
/// The papers' path figures ("unit: m") are of this kind.
pub fn hand_views(title: &str, runs: &[(String, &Log)]) -> Figure {
    let mut top = Panel::new("y (m)").title("top view");
    let mut side = Panel::new("z (m)").title("side view");
    for (i, (name, log)) in runs.iter().enumerate() {
        let color = armctl_plot::PALETTE[i % armctl_plot::PALETTE.len()];
        let ((x, x_ref), (y, y_ref), (z, z_ref)) = (hand(log, 0), hand(log, 1), hand(log, 2));
        let (actual, reference) = if runs.len() == 1 {
            ("actual".to_string(), "reference".to_string())
        } else {
            (format!("{name}: actual"), format!("{name}: reference"))
        };
        top = top
            .series(Series::new(actual.clone(), x.clone(), y).color(color))
            .series(
                Series::new(reference.clone(), x_ref.clone(), y_ref)
                    .dashed()
                    .color(color),
            );
        side = side
            .series(Series::new(actual, x, z).color(color))
            .series(Series::new(reference, x_ref, z_ref).dashed().color(color));
    }
    Figure::new(title, "x (m)").panel(top).panel(side).size(800, 1000)
}

/// Commands before (dashed) and after (solid) saturation, one panel per joint.
pub fn commands(title: &str, log: &Log, numbering: Numbering) -> Figure {
    let (l, t) = (log.layout, times(log));
    let mut fig = Figure::new(title, "time (s)");
    for i in 0..l.n {
        fig = fig.panel(
            Panel::new(format!("u{}", numbering.label(i)))
                .series(Series::new("computed", t.clone(), log.column(l.u() + i)).dashed())
                .series(Series::new("applied", t.clone(), applied(log, i))),
        );
    }
    fig.size(900, 200 * l.n.max(1) as u32)
}

/// Applied commands of every joint in one panel (`unit`: V, N m, …).
pub fn applied_commands(title: &str, log: &Log, unit: &str, numbering: Numbering) -> Figure {
    let t = times(log);
    let series = (0..log.layout.n)
        .map(|j| {
            Series::new(
                format!("joint {}", numbering.label(j)),
                t.clone(),
                applied(log, j),
            )
        })
        .collect();
    Figure::single(title, "time (s)", format!("applied command ({unit})"), series)
}

/// The controller's logged parameters, one panel per kind (a², b⁰, b¹, h;
/// Li–Han's ΔX), at most six lines per panel (block MIMO has 18 Â₂
/// entries) so every legend fits; `None` without parameters. Estimates are
/// labelled as such, a controller state ([`ParameterKind`]) is not.
pub fn parameters(title: &str, log: &Log, numbering: Numbering) -> Option<Figure> {
    let kind_of = parameter_kind(log)?;
    let groups = parameter_groups(log, numbering);
    if groups.is_empty() || log.len() < 2 {
        return None;
    }
    let t = times(log);
    let mut fig = Figure::new(title, "time (s)");
    const PER_PANEL: usize = 6;
    let mut panels = 0u32;
    for (kind, series) in &groups {
        let chunks: Vec<_> = series.chunks(PER_PANEL).collect();
        for (c, chunk) in chunks.iter().enumerate() {
            let title = if chunks.len() > 1 {
                format!("{kind} ({} of {})", c + 1, chunks.len())
            } else {
                kind.clone()
            };
            let y_label = match kind_of {
                ParameterKind::Estimates => format!("{kind} estimate"),
                ParameterKind::ControllerState => kind.clone(),
            };
            let mut panel = Panel::new(y_label).title(title);
            for (name, y) in chunk.iter() {
                panel = panel.series(Series::new(name.clone(), t.clone(), y.clone()));
            }
            fig = fig.panel(panel);
            panels += 1;
        }
    }
    Some(fig.size(900, 60 + 200 * panels))
}

/// Hand position error against time for several runs. On a log axis the
/// error is floored at 1e-4 × its largest value (the exact zero at t = 0
/// would otherwise stretch the axis); the label says so.
pub fn hand_errors(title: &str, runs: &[(String, &Log)], log_y: bool) -> Figure {
    let errors: Vec<Vec<f64>> = runs.iter().map(|(_, l)| hand_error(l)).collect();
    let peak = errors.iter().flatten().fold(0.0f64, |m, &v| m.max(v));
    let floor = (peak * 1e-4).max(1e-12);
    let label = if log_y {
        format!("hand error (m, floored at {floor:.3e})")
    } else {
        "hand error (m)".to_string()
    };
    let mut panel = Panel::new(label);
    for ((name, log), mut e) in runs.iter().zip(errors) {
        if log_y {
            for v in &mut e {
                *v = v.max(floor);
            }
        }
        panel = panel.series(Series::new(name.clone(), times(log), e));
    }
    if log_y {
        panel = panel.log_y();
    }
    Figure::new(title, "time (s)").panel(panel)
}

/// The standard figures of a run (what `armctl run` writes), joints
/// numbered from 0 like the log: `joints`, `errors`, `cartesian`,
/// `cartesian_xy`, `commands` and, for a controller with parameters,
/// `parameters` (estimates) or `controller_state` (Li–Han's ΔX).
pub fn standard(log: &Log) -> Vec<(String, Figure)> {
    let title = |what: &str| format!("{} — {what}", log.controller);
    let all: Vec<usize> = (0..log.layout.n).collect();
    let index = Numbering::Index;
    let mut out = vec![
        (
            "joints".to_string(),
            joint_tracking(&title("joint tracking"), log, &all, "reference", index),
        ),
        (
            "errors".to_string(),
            tracking_errors(&title("tracking errors"), log, index),
        ),
        ("cartesian".to_string(), hand_path(&title("hand path"), log)),
        (
            "cartesian_xy".to_string(),
            hand_top_view(&title("hand path, top view"), log),
        ),
        ("commands".to_string(), commands(&title("commands"), log, index)),
    ];
    let (stem, what) = match parameter_kind(log) {
        Some(ParameterKind::ControllerState) => ("controller_state", "controller state ΔX (Li–Han (14))"),
        _ => ("parameters", "estimated parameters"),
    };
    if let Some(p) = parameters(&title(what), log, index) {
        out.push((stem.to_string(), p));
    }
    out
}
