//! `[reference]` and `[initial]`: the named path (a hand path, or a joint
//! path), time scaling, repeats, out-and-back and holds with their labelled
//! windows; the IK conversion of a hand path for a controller that reads
//! joints (its IK misses and joint-limit excursions become warnings,
//! over the run only: [`super::warnings`]); and the start state (on a hand
//! path, the project's [`IkSolver`](armctl_trajectory::IkSolver) at the
//! path's start point).

use super::joint_list;
use super::Part;
use crate::error::{at, Problem, ScenarioError};
use crate::schema::{HoldSpec, InitialSpec, PathSpec, Provide, ReferenceShared, ReferenceSpec};
use armctl_control::{Controller, ReferenceKind};
use armctl_dynamics::Model;
use armctl_sim::{ReferenceSource, TrajectoryReference};
use armctl_trajectory::{
    self as traj, cartesian_to_joint, CartesianTrajectory, ConversionOptions, ConversionReport, IkOptions,
    IkSolver, IkTarget, JointTrajectory, OrientationMode, SharedPath,
};
use nalgebra::{DVector, Vector3};
use std::sync::Arc;

type SharedJoint = Arc<dyn JointTrajectory + Send + Sync>;

/// The reference, its windows, and the start state.
pub(crate) struct ReferenceParts {
    pub reference: TrajectoryReference,
    pub parts: Vec<Part>,
    pub repeats: Vec<Part>,
    pub duration: f64,
    /// The IK conversion's report, when a hand path was converted.
    pub conversion: Option<ConversionReport>,
    pub q0: Vec<f64>,
    pub qd0: Vec<f64>,
}

/// A reference under construction.
struct Paths {
    cartesian: Option<SharedPath>,
    joint: Option<SharedJoint>,
    parts: Vec<Part>,
    repeats: Vec<Part>,
    /// Start configuration when no joint reference gives one.
    default_q0: Option<Vec<f64>>,
}

fn invalid(key: &str, problem: Problem) -> ScenarioError {
    ScenarioError::invalid(key, problem)
}

/// A hold time: finite and ≥ 0.
fn seconds(h: f64) -> Result<f64, ScenarioError> {
    if h.is_finite() && h >= 0.0 {
        Ok(h)
    } else {
        Err(invalid("reference.hold", Problem::Negative(h)))
    }
}

fn window(label: impl Into<String>, t0: f64, t1: f64) -> Part {
    Part {
        label: label.into(),
        t0,
        t1,
    }
}

/// Builds the reference for `controller` (what it reads decides whether a
/// hand path is IK-converted) and the start state.
pub(crate) fn build(
    r: &ReferenceSpec,
    init: &InitialSpec,
    nominal: &Model,
    controller: &dyn Controller,
    period: f64,
) -> Result<ReferenceParts, ScenarioError> {
    let n = nominal.nv();
    let s = &r.shared;
    let reads = controller.info().reference();
    let mut refs = match hand_move(&r.path)? {
        Some((base, parts)) => {
            let (path, parts, repeats) = compose_hand(s, base, parts)?;
            Paths {
                cartesian: Some(path),
                joint: None,
                parts,
                repeats,
                default_q0: None,
            }
        }
        None => joint_path(&r.kind, &r.path, s, n, init.q.as_deref())?,
    };
    let needs_joint = matches!(s.provide, Provide::Joint | Provide::Both)
        || (s.provide == Provide::Auto && reads == ReferenceKind::Joint);
    let wants_cartesian = matches!(s.provide, Provide::Cartesian | Provide::Both)
        || (s.provide == Provide::Auto && reads == ReferenceKind::Cartesian);
    if refs.cartesian.is_none() && wants_cartesian {
        return Err(invalid(
            "reference.kind",
            Problem::NeedsHandPath {
                controller: controller.info().name().to_string(),
            },
        ));
    }
    let seed = match &s.ik_seed {
        Some(v) => joint_list("reference.ik_seed", v, n)?,
        None => traj::mid_range(nominal),
    };
    let mut conversion = None;
    if let (true, None, Some(hand)) = (needs_joint, &refs.joint, &refs.cartesian) {
        let mut options = ConversionOptions::new(period);
        if n < 6 {
            options.orientation = OrientationMode::PositionOnly;
        }
        let path = cartesian_to_joint(nominal, nominal.tip(), hand.as_ref(), &seed, &options)
            .map_err(at("reference"))?;
        conversion = Some(path.report);
        refs.joint = Some(Arc::new(path.trajectory));
    }
    // the hand path is always logged as the tip reference when there is one
    let reference = TrajectoryReference {
        joint: if needs_joint || refs.cartesian.is_none() {
            refs.joint
                .clone()
                .map(|j| Box::new(j) as Box<dyn JointTrajectory + Send + Sync>)
        } else {
            None
        },
        cartesian: refs
            .cartesian
            .clone()
            .map(|c| Box::new(c) as Box<dyn CartesianTrajectory + Send + Sync>),
    };
    let duration = reference.duration();
    let (q0, qd0) = start_state(init, &refs, nominal, &seed)?;
    Ok(ReferenceParts {
        reference,
        parts: refs.parts,
        repeats: refs.repeats,
        duration,
        conversion,
        q0,
        qd0,
    })
}

/// The configuration putting the tip at `target` (position only), by the
/// project's IK from `seed` with its deterministic restarts, inside the
/// joint limits.
fn reach(nominal: &Model, target: Vector3<f64>, seed: &[f64]) -> Result<Vec<f64>, ScenarioError> {
    let mut ik = IkSolver::for_tip(nominal, IkOptions::default()).map_err(at("initial.q"))?;
    ik.solve(nominal, &IkTarget::Position(target), seed)
        .map_err(at("initial.q"))?;
    Ok(ik.solution().as_slice().to_vec())
}

/// `[initial]` over the reference's start: the joint reference at t = 0,
/// else the path's default, else the IK of the hand path's start point.
fn start_state(
    init: &InitialSpec,
    refs: &Paths,
    nominal: &Model,
    seed: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), ScenarioError> {
    let n = nominal.nv();
    let mut q0 = match &init.q {
        Some(q) => joint_list("initial.q", q, n)?,
        None => match (&refs.joint, &refs.default_q0, &refs.cartesian) {
            (Some(j), _, _) => j.sample_at(0.0).q.as_slice().to_vec(),
            (None, Some(q), _) => q.clone(),
            (None, None, Some(h)) => reach(nominal, h.sample(0.0).position, seed)?,
            (None, None, None) => vec![0.0; n],
        },
    };
    if let Some(off) = &init.q_offset {
        for (q, d) in q0.iter_mut().zip(joint_list("initial.q_offset", off, n)?) {
            *q += d;
        }
    }
    let qd0 = match &init.qd {
        Some(v) => joint_list("initial.qd", v, n)?,
        None => vec![0.0; n],
    };
    Ok((q0, qd0))
}

/// The base move of a hand path, with its own part windows; `None` for a joint path.
fn hand_move(path: &PathSpec) -> Result<Option<(SharedPath, Vec<Part>)>, ScenarioError> {
    let e = at::<traj::TrajectoryError>("reference");
    let one = |p: SharedPath| {
        let d = p.duration();
        (p, vec![window("move", 0.0, d)])
    };
    let paper_blend = traj::paper::LI_HAN_BLEND_TIME;
    Ok(Some(match path {
        PathSpec::KoivoGuoLine {} => one(Arc::new(traj::paper::koivo_guo_line().map_err(&e)?)),
        PathSpec::KoivoGuoCircle {} => one(Arc::new(traj::paper::koivo_guo_circle().map_err(&e)?)),
        PathSpec::LiHanCurve17 {
            origin_m,
            revolutions,
        } => {
            let c = traj::paper::li_han_curve17_turns(revolutions.unwrap_or(1.0))
                .map_err(at("reference.revolutions"))?;
            let c = match origin_m {
                Some(o) => c.with_origin(Vector3::from(*o)).map_err(&e)?,
                None => c,
            };
            one(Arc::new(c))
        }
        PathSpec::LiHanSmoothCurve { speed_m_s } => one(Arc::new(
            traj::paper::li_han_smooth_curve(speed_m_s.unwrap_or(traj::paper::LI_HAN_FIG3_SPEED))
                .map_err(&e)?,
        )),
        PathSpec::LiHanLine { index, speed_m_s } => {
            let lines = traj::paper::li_han_lines().map_err(&e)?;
            let Some(line) = lines.get(*index).copied() else {
                return Err(invalid(
                    "reference.index",
                    Problem::OutOfRange {
                        value: *index as f64,
                        expected: "0, 1 or 2",
                    },
                ));
            };
            let line = match speed_m_s {
                Some(v) => traj::LinePath::at_speed(line.start(), line.end(), *v, paper_blend).map_err(&e)?,
                None => line,
            };
            one(Arc::new(line))
        }
        PathSpec::LiHanTriangle { speed_m_s } => {
            let tri = traj::paper::li_han_triangle().map_err(&e)?;
            let tri = match speed_m_s {
                Some(v) => {
                    let segs = tri.segments();
                    let mut pts: Vec<Vector3<f64>> = segs.iter().map(|s| s.start()).collect();
                    pts.extend(segs.last().map(|s| s.end()));
                    polyline(&pts, *v, paper_blend)?
                }
                None => tri,
            };
            let parts = polyline_parts(&tri);
            (Arc::new(tri) as SharedPath, parts)
        }
        PathSpec::LiHanMovingTarget {} => one(Arc::new(traj::paper::li_han_moving_target().map_err(&e)?)),
        PathSpec::Line {
            from_m,
            to_m,
            duration_s,
            speed_m_s,
            blend_s,
        } => {
            let (from, to) = (Vector3::from(*from_m), Vector3::from(*to_m));
            let line = match (duration_s, speed_m_s, blend_s) {
                (Some(d), None, None) => {
                    let law = traj::TimeLaw::trapezoidal(*d, 0.25 * d).map_err(&e)?;
                    traj::LinePath::new(from, to, law).map_err(&e)?
                }
                (None, Some(v), Some(b)) => traj::LinePath::at_speed(from, to, *v, *b).map_err(&e)?,
                (Some(_), Some(_), _) => {
                    return Err(invalid(
                        "reference.duration_s",
                        Problem::Conflicts { with: "speed_m_s" },
                    ))
                }
                (None, Some(_), None) => {
                    return Err(invalid(
                        "reference.blend_s",
                        Problem::Required {
                            by: "a line given by `speed_m_s`".into(),
                        },
                    ))
                }
                (Some(_), None, Some(_)) => {
                    return Err(invalid(
                        "reference.blend_s",
                        Problem::NotApplicable {
                            to: "a line given by `duration_s`".into(),
                        },
                    ))
                }
                (None, None, _) => {
                    return Err(invalid(
                        "reference.duration_s",
                        Problem::Required {
                            by: "a `line` (or `speed_m_s` with `blend_s`)".into(),
                        },
                    ))
                }
            };
            one(Arc::new(line))
        }
        PathSpec::Polyline {
            points_m,
            speed_m_s,
            blend_s,
        } => {
            let pts: Vec<Vector3<f64>> = points_m.iter().map(|p| Vector3::from(*p)).collect();
            let poly = polyline(&pts, *speed_m_s, *blend_s)?;
            let parts = polyline_parts(&poly);
            (Arc::new(poly) as SharedPath, parts)
        }
        PathSpec::JointSetpoint { .. } | PathSpec::JointQuintic { .. } | PathSpec::JointFourier { .. } => {
            return Ok(None)
        }
    }))
}

fn polyline(points: &[Vector3<f64>], speed: f64, blend_time: f64) -> Result<traj::Polyline, ScenarioError> {
    traj::Polyline::stop_at_corners(points, traj::SegmentTiming::Speed { speed, blend_time })
        .map_err(at("reference"))
}

fn polyline_parts(p: &traj::Polyline) -> Vec<Part> {
    let starts = p.segment_starts();
    (0..p.segment_count())
        .map(|i| {
            let t1 = starts.get(i + 1).copied().unwrap_or(p.duration());
            window(format!("segment {}", i + 1), starts[i], t1)
        })
        .collect()
}

fn shift_parts(parts: &[Part], dt: f64, suffix: &str) -> Vec<Part> {
    parts
        .iter()
        .map(|p| window(format!("{}{suffix}", p.label), p.t0 + dt, p.t1 + dt))
        .collect()
}

/// Applies time scaling, repeats / out-and-back and holds to a hand move.
fn compose_hand(
    s: &ReferenceShared,
    base: SharedPath,
    parts: Vec<Part>,
) -> Result<(SharedPath, Vec<Part>, Vec<Part>), ScenarioError> {
    let e = at::<traj::TrajectoryError>("reference");
    let (mut path, mut parts) = (base, parts);
    let scale = match (s.time_scale, s.peak_speed_m_s) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                "reference.time_scale",
                Problem::Conflicts {
                    with: "peak_speed_m_s",
                },
            ))
        }
        (Some(k), None) => k,
        (None, Some(v)) => traj::peak_speed(path.as_ref()) / v,
        (None, None) => 1.0,
    };
    if scale != 1.0 {
        path = Arc::new(traj::TimeScaled::new(path, scale).map_err(at("reference.time_scale"))?);
        for p in &mut parts {
            p.t0 *= scale;
            p.t1 *= scale;
        }
    }
    let move_d = path.duration();
    let hold = match s.hold {
        Some(HoldSpec::Seconds(h)) => seconds(h)?,
        Some(HoldSpec::AsLongAsMove) => move_d,
        None => 0.0,
    };
    let repeats = s.repeats.unwrap_or(1);
    if repeats == 0 {
        return Err(invalid(
            "reference.repeats",
            Problem::OutOfRange {
                value: 0.0,
                expected: "≥ 1",
            },
        ));
    }
    let out_and_back = s.out_and_back.unwrap_or(false);
    if repeats > 1 && !out_and_back {
        return Err(invalid(
            "reference.out_and_back",
            Problem::Required {
                by: "repeats > 1 (a path must end where it starts)".into(),
            },
        ));
    }
    let mut seq: Vec<SharedPath> = Vec::new();
    let (mut all_parts, mut cycles) = (Vec::new(), Vec::new());
    let mut t = 0.0;
    let end_hold = |p: &SharedPath, at_end: bool, d: f64| -> Result<SharedPath, ScenarioError> {
        let sample = p.sample(if at_end { p.duration() } else { 0.0 });
        Ok(Arc::new(
            traj::Stationary::new(sample, d).map_err(at("reference.hold"))?,
        ))
    };
    for k in 0..repeats {
        let suffix = if repeats > 1 {
            format!(" {}", k + 1)
        } else {
            String::new()
        };
        let c0 = t;
        seq.push(path.clone());
        let move_suffix = if out_and_back {
            format!(" out{suffix}")
        } else {
            suffix.clone()
        };
        all_parts.extend(shift_parts(&parts, t, &move_suffix));
        t += move_d;
        if hold > 0.0 {
            seq.push(end_hold(&path, true, hold)?);
            all_parts.push(window(format!("hold{suffix}"), t, t + hold));
            t += hold;
        }
        if out_and_back {
            seq.push(Arc::new(traj::Reversed::new(path.clone())));
            all_parts.push(window(format!("back{suffix}"), t, t + move_d));
            t += move_d;
            if hold > 0.0 {
                seq.push(end_hold(&path, false, hold)?);
                all_parts.push(window(format!("hold back{suffix}"), t, t + hold));
                t += hold;
            }
        }
        cycles.push(window(format!("repeat {}", k + 1), c0, t));
    }
    let path: SharedPath = if seq.len() == 1 {
        seq.swap_remove(0)
    } else {
        Arc::new(traj::Sequence::new(seq).map_err(&e)?)
    };
    Ok((path, all_parts, if repeats > 1 { cycles } else { Vec::new() }))
}

/// A joint path (`joint_setpoint`, `joint_quintic`) with its hold.
fn joint_path(
    kind: &str,
    path: &PathSpec,
    s: &ReferenceShared,
    n: usize,
    q_initial: Option<&[f64]>,
) -> Result<Paths, ScenarioError> {
    let for_hand_paths = [
        ("reference.time_scale", s.time_scale.is_some()),
        ("reference.peak_speed_m_s", s.peak_speed_m_s.is_some()),
        ("reference.repeats", s.repeats.is_some()),
        ("reference.out_and_back", s.out_and_back.is_some()),
    ];
    if let Some((key, _)) = for_hand_paths.iter().find(|(_, set)| *set) {
        return Err(invalid(
            key,
            Problem::NotApplicable {
                to: format!("the joint path `{kind}`"),
            },
        ));
    }
    let hold = match s.hold {
        Some(HoldSpec::Seconds(h)) => seconds(h)?,
        Some(HoldSpec::AsLongAsMove) => {
            return Err(invalid(
                "reference.hold",
                Problem::NotApplicable {
                    to: format!("the joint path `{kind}` (give seconds)"),
                },
            ))
        }
        None => 0.0,
    };
    let e = at::<traj::TrajectoryError>("reference");
    match path {
        PathSpec::JointSetpoint { q_target } => {
            let target = joint_list("reference.q_target", q_target, n)?;
            Ok(Paths {
                cartesian: None,
                joint: Some(Arc::new(traj::JointSetpoint::new(target).map_err(&e)?)),
                parts: vec![window("hold", 0.0, hold)],
                repeats: Vec::new(),
                default_q0: Some(vec![0.0; n]),
            })
        }
        PathSpec::JointQuintic {
            q_target,
            q_start,
            duration_s,
        } => {
            let target = joint_list("reference.q_target", q_target, n)?;
            let start = match (q_start, q_initial) {
                (Some(q), _) => joint_list("reference.q_start", q, n)?,
                (None, Some(q)) => q.to_vec(),
                (None, None) => vec![0.0; n],
            };
            let d = *duration_s;
            let q = traj::QuinticJoint::rest_to_rest(
                &DVector::from_vec(start.clone()),
                &DVector::from_vec(target),
                d,
            )
            .map_err(&e)?;
            let mut parts = vec![window("move", 0.0, d)];
            if hold > 0.0 {
                parts.push(window("hold", d, d + hold));
            }
            Ok(Paths {
                cartesian: None,
                joint: Some(Arc::new(traj::HoldJoint::new(q, hold).map_err(&e)?)),
                parts,
                repeats: Vec::new(),
                default_q0: Some(start),
            })
        }
        PathSpec::JointFourier {
            base_hz,
            q_centre,
            a,
            b,
            periods,
        } => {
            let q0 = joint_list("reference.q_centre", q_centre, n)?;
            let series = traj::FourierExcitation::new(*base_hz, q0, a.clone(), b.clone(), *periods)
                .map_err(at("reference"))?;
            let start = traj::JointTrajectory::sample_at(&series, 0.0)
                .q
                .as_slice()
                .to_vec();
            let d = traj::JointTrajectory::duration(&series);
            let mut parts: Vec<Part> = (0..periods.ceil() as usize)
                .map(|k| {
                    let t0 = k as f64 / base_hz;
                    window(format!("period {}", k + 1), t0, (t0 + 1.0 / base_hz).min(d))
                })
                .collect();
            if hold > 0.0 {
                parts.push(window("hold", d, d + hold));
            }
            Ok(Paths {
                cartesian: None,
                joint: Some(Arc::new(traj::HoldJoint::new(series, hold).map_err(&e)?)),
                parts,
                repeats: Vec::new(),
                default_q0: Some(start),
            })
        }
        _ => unreachable!("hand paths are built by hand_move"),
    }
}
