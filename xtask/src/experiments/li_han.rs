//! Li–Han experiments: the transpose-Jacobian law (14) with constant and
//! nonlinear (18) gain on the 3-DOF arm and the PUMA 560, and the baselines
//! on the same tasks.

use super::Method;
use crate::figures;
use crate::model::{Ctx, Outcome, RunFailure};
use crate::scenarios::{self, float, floats, integer, string, Override, Run};
use armctl_scenario::figures as plots;

/// Start transient excluded from the 3-DOF curve's max error (s): the
/// settling window of its damping rule.
pub const CURVE_TRANSIENT_S: f64 = crate::gains::LH3_SETTLING_S;
/// Durations in quick mode (s): long runs are cut to this.
pub(super) const QUICK_DURATION_S: f64 = 3.0;
/// Scales of the rule's K_d in the damping sweeps (1 = the rule).
pub const DAMPING_SCALES: [f64; 8] = [0.1, 0.3, 0.5, 0.7, 1.0, 1.4, 2.0, 3.0];

pub(super) fn method_name(m: Method) -> &'static str {
    match m {
        Method::Paper => "Li–Han law (14)",
        Method::JointPdIk => "joint PD (IK reference)",
        Method::ComputedTorque => "computed torque (IK reference)",
    }
}

/// 3-DOF scenario of a method; `reference` overrides select the task.
fn lh3_file(paper_file: &'static str, m: Method) -> &'static str {
    match m {
        Method::Paper => paper_file,
        Method::JointPdIk => "lh3_joint_pd.toml",
        Method::ComputedTorque => "lh3_computed_torque.toml",
    }
}

pub(super) fn quick(ctx: &Ctx, mut ov: Vec<Override>) -> Vec<Override> {
    if ctx.quick {
        ov.push(float("sim.duration_s", QUICK_DURATION_S));
    }
    ov
}

pub(super) fn notes(out: &mut Outcome, run: &Run) {
    scenarios::observe(out, run);
}

pub(super) fn stopped(out: &mut Outcome, run: &Run, what: &str) {
    if let Some(e) = run.error() {
        out.fail(format!("{what}: the run stopped: {e}"));
    }
}

pub(super) fn setup(run: &Run, m: Method, robot: &str) -> String {
    format!(
        "{}: {robot}, {} ({} samples, T = {} ms, plant step {} ms; start q = {}).",
        run.describe(),
        method_name(m),
        run.summary.samples,
        run.summary.period_s * 1e3,
        run.summary.dt_s * 1e3,
        start_q(run)
    )
}

/// The logged start configuration (rad or m), for setup texts.
pub(super) fn start_q(run: &Run) -> String {
    if run.log.is_empty() {
        return "—".into();
    }
    let l = run.log.layout;
    let row = run.log.row(0);
    let v: Vec<String> = (0..l.n).map(|i| format!("{:.4}", row[l.q() + i])).collect();
    format!("({})", v.join(", "))
}

/// Hand error against time and the hand path in space (top and side views).
pub(super) fn hand_figures(out: &mut Outcome, run: &Run, what: &str, log_y: bool) {
    if run.log.len() < 2 {
        return;
    }
    out.figures.push(figures::out(
        "hand_error",
        format!("{what}: hand position error ‖X − X_d‖ against time"),
        plots::hand_errors(
            &format!("{what}: hand error"),
            &[(what.to_string(), &run.log)],
            log_y,
        ),
    ));
    out.figures.push(figures::out(
        "hand_path",
        format!("{what}: the hand path in space, actual (solid) over desired (dashed), seen from above and from the side (the paper's figures, \"unit: m\")"),
        plots::hand_views(&format!("{what}: hand path"), &[(what.to_string(), &run.log)]),
    ));
}

/// The K_d a scenario file holds by the rule (`controller.joint_damping`).
pub(super) fn rule_damping(file: &str) -> Result<Vec<f64>, RunFailure> {
    crate::gains::scenario_gains()
        .map_err(RunFailure)?
        .into_iter()
        .find(|(f, k, _)| *f == file && *k == "controller.joint_damping")
        .map(|(_, _, v)| v)
        .ok_or_else(|| RunFailure(format!("no damping rule for {file}")))
}

/// K_d × `scale` on the joints the spring reaches; an unsprung joint (PUMA
/// wrist) keeps its time-constant damping, which costs no accuracy.
pub(super) fn scaled_damping(base: &[f64], sprung: &[bool], scale: f64) -> Vec<f64> {
    base.iter()
        .zip(sprung)
        .map(|(k, s)| if *s { k * scale } else { *k })
        .collect()
}

/// Error against K_d scale, log y, with a horizontal criterion line and the
/// rule (scale 1) marked.
pub(super) fn damping_figure(
    title: &str,
    criterion_m: f64,
    rows: Vec<(String, Vec<f64>)>,
) -> armctl_plot::Figure {
    let scales = DAMPING_SCALES.to_vec();
    let all: Vec<f64> = rows
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .filter(|v| *v > 0.0)
        .collect();
    let lo = all.iter().copied().fold(criterion_m, f64::min) * 0.5;
    let hi = all.iter().copied().fold(criterion_m, f64::max) * 2.0;
    let mut panel = armctl_plot::Panel::new("max hand error after settling (m)").log_y();
    for (name, v) in rows {
        // a diverged run (−1) is drawn at the top of the axis
        let v = v.iter().map(|e| if *e > 0.0 { *e } else { hi }).collect();
        panel = panel.series(armctl_plot::Series::new(name, scales.clone(), v));
    }
    let (s0, s1) = (scales[0], scales[scales.len() - 1]);
    panel = panel
        .series(armctl_plot::Series::new("criterion", vec![s0, s1], vec![criterion_m, criterion_m]).dashed())
        .series(armctl_plot::Series::new("the rule (×1)", vec![1.0, 1.0], vec![lo, hi]).dashed());
    armctl_plot::Figure::new(title, "K_d scale (× the balanced-damping rule)").panel(panel)
}

// ------------------------------------------------------------------ 3-DOF curve

fn curve_run(ctx: &Ctx, file: &str, speed: Option<f64>) -> Result<Run, RunFailure> {
    let mut ov = vec![string("reference.kind", "li_han_smooth_curve")];
    if let Some(v) = speed {
        ov.push(float("reference.speed_m_s", v));
    }
    scenarios::run(ctx, file, &quick(ctx, ov))
}

/// `li_han_3dof_curve` and its baselines.
pub fn curve_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let run = curve_run(ctx, lh3_file("lh3_curve.toml", m), Some(0.2))?;
    let mut out = Outcome {
        setup: setup(&run, m, "Li–Han 3-DOF arm, smooth curve at 0.2 m/s"),
        pass: true,
        ..Outcome::default()
    };
    let after = run.log.metrics_window(CURVE_TRANSIENT_S, f64::INFINITY);
    out.number("transient_s", CURVE_TRANSIENT_S);
    out.number("max_hand_error_m", after.max_hand_error_m);
    out.number("rms_hand_error_m", after.rms_hand_error_m);
    out.number("max_hand_error_whole_run_m", run.summary.all.max_hand_error_m);
    if m == Method::Paper {
        out.number("beta_n_per_m", 300.0);
    }
    notes(&mut out, &run);
    stopped(&mut out, &run, "curve");
    if m == Method::Paper {
        let base = rule_damping("lh3_curve.toml")?;
        let sprung = vec![true; base.len()];
        let mut errors = Vec::new();
        for k in DAMPING_SCALES {
            let mut ov = vec![floats(
                "controller.joint_damping",
                &scaled_damping(&base, &sprung, k),
            )];
            ov.push(string("reference.kind", "li_han_smooth_curve"));
            ov.push(float("reference.speed_m_s", 0.2));
            let r = scenarios::run(ctx, "lh3_curve.toml", &quick(ctx, ov))?;
            scenarios::observe_sweep(&mut out, &r);
            errors.push(if r.ok() {
                r.log
                    .metrics_window(CURVE_TRANSIENT_S, f64::INFINITY)
                    .max_hand_error_m
            } else {
                -1.0
            });
        }
        out.list("damping_scales", DAMPING_SCALES.to_vec());
        out.list("max_hand_error_m_per_damping_scale", errors.clone());
        let best = errors
            .iter()
            .copied()
            .filter(|e| *e > 0.0)
            .fold(f64::INFINITY, f64::min);
        out.number("best_max_hand_error_m_over_damping", best);
        out.figures.push(figures::out(
            "error_vs_damping",
            "3-DOF curve at 0.2 m/s, constant β = 300 N/m: max hand error after the 1 s transient against the K_d scale (1 = the balanced-damping rule); dashed: the 0.045 m criterion (the paper's ≈ 3 cm + 50 %)",
            damping_figure(
                "3-DOF curve: error against K_d",
                0.045,
                vec![("β = 300 N/m, 0.2 m/s".into(), errors)],
            ),
        ));
    }
    if after.max_hand_error_m > 0.045 {
        out.fail(format!(
            "max hand error after {CURVE_TRANSIENT_S} s is {:.4} m > 0.045 m",
            after.max_hand_error_m
        ));
    }
    hand_figures(
        &mut out,
        &run,
        &format!("{} — 3-DOF curve", method_name(m)),
        false,
    );
    scenarios::write_log(
        ctx,
        &mut out,
        &format!("li_han_3dof_curve{}", m.suffix()),
        &run.log,
    )?;
    Ok(out)
}

/// `li_han_3dof_speed_sweep`: constant gain and gain (18) at 0.1–0.4 m/s.
pub fn speed_sweep_3dof(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    let speeds = [0.1, 0.2, 0.3, 0.4];
    let mut out = Outcome {
        setup: "`xtask/scenarios/lh3_curve.toml` (constant β = 300 N/m) and `lh3_curve_gain18.toml` (gain (18)) with `reference.speed_m_s` = 0.1, 0.2, 0.3, 0.4; max hand error after the first 1 s.".into(),
        pass: true,
        ..Outcome::default()
    };
    let mut constant = Vec::new();
    let mut gain18 = Vec::new();
    for v in speeds {
        for (file, into) in [
            ("lh3_curve.toml", &mut constant),
            ("lh3_curve_gain18.toml", &mut gain18),
        ] {
            let run = curve_run(ctx, file, Some(v))?;
            notes(&mut out, &run);
            stopped(&mut out, &run, &format!("{file} at {v} m/s"));
            into.push(
                run.log
                    .metrics_window(CURVE_TRANSIENT_S, f64::INFINITY)
                    .max_hand_error_m,
            );
        }
    }
    out.list("speeds_m_per_s", speeds.to_vec());
    out.list("max_hand_error_m_per_speed", constant.clone());
    out.list("max_hand_error_m_per_speed_gain18", gain18.clone());
    for k in 1..constant.len() {
        if constant[k] <= constant[k - 1] {
            out.fail(format!(
                "constant gain: error at {} m/s ({:.4} m) is not above that at {} m/s ({:.4} m)",
                speeds[k],
                constant[k],
                speeds[k - 1],
                constant[k - 1]
            ));
        }
    }
    out.figures.push(figures::out(
        "error_vs_speed",
        "Max hand error after the start transient against hand speed: constant gain β = 300 N/m and the nonlinear gain (18)",
        figures::xy(
            "3-DOF curve: error against speed",
            "hand speed (m/s)",
            "max hand error (m)",
            vec![
                ("constant β = 300 N/m".into(), speeds.to_vec(), constant),
                ("gain (18)".into(), speeds.to_vec(), gain18),
            ],
        ),
    ));
    Ok(out)
}

// ------------------------------------------------------------------ 3-DOF lines

/// Distances above the singular origin of the line sweep (m): the Fig. 4
/// line at every height in turn.
pub const LINE_DISTANCES_M: [f64; 9] = [0.2, 0.15, 0.1, 0.07, 0.05, 0.03, 0.02, 0.01, 0.0];
/// Hold after each line (s).
pub const LINE_HOLD_S: f64 = 1.0;

/// The i-th Fig. 4 line for method `m`: its own start for law (14), the
/// elbow-up IK seed for the IK baselines.
fn line_overrides(m: Method, i: usize, q0: &[f64]) -> Vec<Override> {
    let mut ov = vec![
        string("reference.kind", "li_han_line"),
        integer("reference.index", i as i64),
        float("reference.hold", LINE_HOLD_S),
    ];
    if m == Method::Paper {
        ov.push(floats("initial.q", q0));
    } else {
        ov.push(floats(
            "reference.ik_seed",
            &armctl_trajectory::paper::seeds::LI_HAN_LINE_ELBOW_UP,
        ));
    }
    ov
}

/// The in-plane singular value of every logged sample: the second of the
/// 3×3 position Jacobian's three. On the lines, which all cross the base
/// axis (where joint 1 cannot move the hand and the smallest singular value
/// is 0 on every line, harmlessly: no motion out of the plane y = 0 is
/// needed), this is the one that falls with the distance to the origin.
fn second_singular_values(run: &Run) -> Vec<f64> {
    singular_value_profile(run)
        .into_iter()
        .map(|s| s.get(1).copied().unwrap_or(f64::NAN))
        .collect()
}

/// `li_han_3dof_lines` and its baselines.
pub fn lines_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let file = lh3_file("lh3_lines.toml", m);
    let starts = crate::gains::starts().map_err(RunFailure)?;
    let mut runs = Vec::new();
    for i in 0..3 {
        let ov = line_overrides(
            m,
            i,
            &starts.lines[i]
                .iter()
                .map(|x| crate::gains::round6(*x))
                .collect::<Vec<_>>(),
        );
        runs.push(scenarios::run(ctx, file, &quick(ctx, ov))?);
    }
    let heights = armctl_trajectory::paper::LI_HAN_LINE_HEIGHTS;
    let mut out = Outcome {
        setup: format!(
            "{} with `reference.index` = 0, 1, 2: in the plane y = 0 through the base axis, from x = 0.5 to −0.1 m at heights {heights:?} m above the singular origin (the last through it), 0.2 m/s, each run from rest at its own start (elbow up), then a {LINE_HOLD_S} s hold. Li–Han 3-DOF arm, {}.",
            runs[0].describe(),
            method_name(m)
        ),
        pass: true,
        ..Outcome::default()
    };
    let max_err: Vec<f64> = runs.iter().map(|r| r.summary.all.max_hand_error_m).collect();
    let end_of_move: Vec<f64> = runs
        .iter()
        .map(|r| {
            r.summary
                .parts
                .iter()
                .find(|p| p.label == "move")
                .map_or(r.summary.all.final_hand_error_m, |p| p.metrics.final_hand_error_m)
        })
        .collect();
    let min_dist: Vec<f64> = runs
        .iter()
        .map(|r| {
            let l = r.log.layout;
            r.log
                .rows()
                .map(|row| (0..3).map(|c| row[l.tip() + c].powi(2)).sum::<f64>().sqrt())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    out.list("line_heights_m", heights.to_vec());
    out.list("max_hand_error_m_per_line", max_err.clone());
    out.list("min_distance_to_origin_m_per_line", min_dist);
    out.list("end_of_move_hand_error_m_per_line", end_of_move.clone());
    out.list(
        "final_hand_error_m_per_line",
        runs.iter().map(|r| r.summary.all.final_hand_error_m).collect(),
    );
    out.list(
        "min_in_plane_singular_value_per_line",
        runs.iter()
            .map(|r| {
                second_singular_values(r)
                    .into_iter()
                    .fold(f64::INFINITY, f64::min)
            })
            .collect(),
    );
    for (i, r) in runs.iter().enumerate() {
        notes(&mut out, r);
        stopped(&mut out, r, &format!("line {}", i + 1));
    }
    if max_err[2] <= max_err[0] {
        out.fail(format!(
            "error on the line through the origin ({:.4} m) is not above the farthest line's ({:.4} m)",
            max_err[2], max_err[0]
        ));
    }
    if end_of_move[2] > 0.03 {
        out.fail(format!(
            "hand error at the end of line 3 is {:.4} m > 0.03 m: tracking did not continue",
            end_of_move[2]
        ));
    }
    if m == Method::Paper {
        distance_sweep(ctx, &mut out, file)?;
    }
    let what = format!("{} — 3 lines", method_name(m));
    let named: Vec<(String, &armctl_sim::Log)> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            (
                format!("line {} ({} m above the origin)", i + 1, heights[i]),
                &r.log,
            )
        })
        .collect();
    out.figures.push(figures::out(
        "hand_error",
        format!("{what}: hand error on each line; line 3 passes through the singular origin"),
        plots::hand_errors(&format!("{what}: hand error"), &named, false),
    ));
    out.figures.push(figures::out(
        "hand_path",
        format!("{what}: the three hand paths in space, actual (solid) over desired (dashed); the side view is the plane of the lines (Fig. 4, \"from top to bottom\")"),
        plots::hand_views(&format!("{what}: hand paths"), &named),
    ));
    for (i, r) in runs.iter().enumerate() {
        scenarios::write_log(
            ctx,
            &mut out,
            &format!("li_han_3dof_lines{}_line{}", m.suffix(), i + 1),
            &r.log,
        )?;
    }
    Ok(out)
}

/// Supplementary (not judged): the same line at every distance of
/// [`LINE_DISTANCES_M`] above the origin, law (14), each from its own start.
fn distance_sweep(ctx: &Ctx, out: &mut Outcome, file: &str) -> Result<(), RunFailure> {
    use armctl_trajectory::paper;
    let model = armctl_dynamics::robots::li_han_3dof();
    let mut errors = Vec::new();
    for d in LINE_DISTANCES_M {
        let line = paper::li_han_line_at(d).map_err(|e| RunFailure(e.to_string()))?;
        let q0 = crate::gains::start_configuration(&model, line.start(), &paper::seeds::LI_HAN_LINE_ELBOW_UP)
            .map_err(RunFailure)?;
        let (a, b) = (line.start(), line.end());
        let ov = vec![
            scenarios::table(
                "reference",
                vec![
                    string("kind", "line"),
                    floats("from_m", &[a.x, a.y, a.z]),
                    floats("to_m", &[b.x, b.y, b.z]),
                    float("speed_m_s", paper::LI_HAN_FIG3_SPEED),
                    float("blend_s", paper::LI_HAN_BLEND_TIME),
                    float("hold", LINE_HOLD_S),
                ],
            ),
            floats("initial.q", &q0),
        ];
        let r = scenarios::run(ctx, file, &quick(ctx, ov))?;
        scenarios::observe_sweep(out, &r);
        errors.push(if r.ok() {
            r.summary.all.max_hand_error_m
        } else {
            -1.0
        });
    }
    out.list("distances_m", LINE_DISTANCES_M.to_vec());
    out.list("max_hand_error_m_per_distance", errors.clone());
    out.figures.push(figures::out(
        "error_vs_distance",
        "Max hand error of the Fig. 4 line against its distance above the singular origin (same speed, length, direction and K_d; supplementary, not judged)",
        figures::xy(
            "3-DOF lines: error against distance to the origin",
            "distance of the line above the origin (m)",
            "max hand error (m)",
            vec![("law (14), β = 300 N/m".into(), LINE_DISTANCES_M.to_vec(), errors)],
        ),
    ));
    Ok(())
}

// ------------------------------------------------------------------ 3-DOF triangle

/// The 3×n position Jacobian's singular values (descending) per logged sample.
fn singular_value_profile(run: &Run) -> Vec<Vec<f64>> {
    let model = armctl_dynamics::robots::li_han_3dof();
    let mut data = model.data();
    let l = run.log.layout;
    run.log
        .rows()
        .map(|r| {
            let q = &r[l.q()..l.q() + l.n];
            match armctl_dynamics::frame_position_jacobian(&model, &mut data, q, model.tip()) {
                Ok((_, j)) => {
                    let j = nalgebra::DMatrix::from_fn(3, j.ncols(), |a, b| j[(a, b)]);
                    let mut s: Vec<f64> = j.singular_values().iter().copied().collect();
                    s.sort_by(|a, b| b.total_cmp(a));
                    s
                }
                Err(_) => vec![f64::NAN; 3],
            }
        })
        .collect()
}

/// Smallest singular value of the 3×n position Jacobian per logged sample.
fn singular_values(run: &Run) -> Vec<f64> {
    singular_value_profile(run)
        .into_iter()
        .map(|s| s.last().copied().unwrap_or(f64::NAN))
        .collect()
}

/// `li_han_3dof_triangle` and its baselines.
pub fn triangle_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let file = lh3_file("lh3_triangle.toml", m);
    let ov = vec![string("reference.kind", "li_han_triangle")];
    // The quick cut would drop segment 3; run the triangle whole (12 s).
    let run = match scenarios::run(ctx, file, &ov) {
        Ok(r) => r,
        // The IK-based baselines need a joint path before they can start; the
        // third vertex is on the shoulder singularity. That is a result about
        // the method (the paper's point against IK), not a broken setup.
        Err(RunFailure(msg)) if m != Method::Paper && msg.contains("IK conversion") => {
            let mut out = Outcome {
                setup: format!(
                    "`xtask/scenarios/{file}` with `reference.kind = \"li_han_triangle\"`: Li–Han 3-DOF arm, {}.",
                    method_name(m)
                ),
                pass: true,
                ..Outcome::default()
            };
            out.fail(format!(
                "the IK-converted reference does not exist, so the method cannot run this task: {msg}"
            ));
            out.note("No metrics: the simulation never starts, because inverse kinematics finds no joint path through the vertex (0, 0, 0.5) m on the base axis (a shoulder singularity). The transpose-Jacobian law needs no IK and runs through it.");
            return Ok(out);
        }
        Err(e) => return Err(e),
    };
    let mut out = Outcome {
        setup: setup(&run, m, "Li–Han 3-DOF arm, the hard triangle"),
        pass: true,
        ..Outcome::default()
    };
    let segments: Vec<&armctl_scenario::WindowMetrics> = run
        .summary
        .parts
        .iter()
        .filter(|p| p.label.starts_with("segment"))
        .collect();
    let err: Vec<f64> = segments.iter().map(|w| w.metrics.max_hand_error_m).collect();
    let sv: Vec<f64> = segments.iter().map(|w| w.min_singular_value).collect();
    let sv_all = singular_values(&run);
    let sv_start = sv_all.first().copied().unwrap_or(f64::NAN);
    out.list("max_hand_error_m_per_segment", err.clone());
    out.list("min_singular_value_per_segment", sv.clone());
    out.number("singular_value_at_start", sv_start);
    notes(&mut out, &run);
    stopped(&mut out, &run, "triangle");
    if err.len() != 3 {
        out.fail(format!("{} segment windows, expected 3", err.len()));
    } else {
        if err[2] <= 2.0 * err[0].max(err[1]) {
            out.fail(format!(
                "segment 3 error {:.4} m is not above 2 × max(segment 1, 2) = {:.4} m",
                err[2],
                2.0 * err[0].max(err[1])
            ));
        }
        if sv[2] > 0.05 * sv_start {
            out.fail(format!(
                "smallest singular value on segment 3 is {:.4}, above 5 % of its start value {:.4}",
                sv[2], sv_start
            ));
        }
    }
    let what = format!("{} — triangle", method_name(m));
    let t = plots::times(&run.log);
    if t.len() >= 2 {
        out.figures.push(figures::out(
            "singular_values",
            format!("{what}: smallest singular value of the 3×3 position Jacobian along the run (segments of ~4 s each)"),
            figures::xy(
                &format!("{what}: smallest singular value of J"),
                "time (s)",
                "σ_min (m)",
                vec![("σ_min(J)".into(), t, sv_all)],
            ),
        ));
    }
    hand_figures(&mut out, &run, &what, false);
    scenarios::write_log(
        ctx,
        &mut out,
        &format!("li_han_3dof_triangle{}", m.suffix()),
        &run.log,
    )?;
    Ok(out)
}

// ------------------------------------------------------------------ moving target

/// `li_han_3dof_moving_target` and its baselines.
pub fn moving_target_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let file = lh3_file("lh3_moving_target.toml", m);
    let mut ov = vec![string("reference.kind", "li_han_moving_target")];
    if m != Method::Paper {
        // Same start as the paper's run: at rest at q = 0, 0.46 m from the target.
        ov.push(float("metrics.within_m", 0.01));
        ov.push(floats("initial.q", &[0.0, 0.0, 0.0]));
    }
    let run = scenarios::run(ctx, file, &ov)?;
    let mut out = Outcome {
        setup: setup(&run, m, "Li–Han 3-DOF arm, moving target from rest"),
        pass: true,
        ..Outcome::default()
    };
    notes(&mut out, &run);
    stopped(&mut out, &run, "moving target");
    let duration = run.summary.duration_s;
    match run.summary.time_to_within_s {
        Some(t) => out.number("time_to_within_1cm_s", t),
        None => {
            out.number("time_to_within_1cm_s", duration);
            out.fail(format!(
                "the hand never stayed within 1 cm (time_to_within_1cm_s reported as the run length, {duration} s)"
            ));
        }
    }
    out.number("max_hand_error_m", run.summary.all.max_hand_error_m);
    out.number("final_hand_error_m", run.summary.all.final_hand_error_m);
    hand_figures(
        &mut out,
        &run,
        &format!("{} — moving target", method_name(m)),
        true,
    );
    scenarios::write_log(
        ctx,
        &mut out,
        &format!("li_han_3dof_moving_target{}", m.suffix()),
        &run.log,
    )?;
    Ok(out)
}
