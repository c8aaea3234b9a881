//! Findings about a built reference that do not stop the run, over the
//! run's own time span (`sim.duration_s`, not the whole path): a joint
//! reference beyond the model's joint limits, a hand path beyond the arm's
//! reach, IK misses of a converted hand path. Each names its joint (from 0,
//! as in the log) and its times.

use armctl_dynamics::Model;
use armctl_sim::TrajectoryReference;
use armctl_trajectory::{ConversionReport, JointSample};
use nalgebra::Vector3;

/// At most this many reference samples are checked; a longer run is
/// checked at evenly spaced times (multiples of the controller period).
const MAX_CHECKS: usize = 200_000;

/// The sample times checked over a run of `duration` s at period `period`:
/// `k · stride · period`, the last sample included.
fn check_times(duration: f64, period: f64) -> impl Iterator<Item = f64> {
    let samples = (duration / period + 1e-9).floor() as usize + 1;
    let stride = samples.div_ceil(MAX_CHECKS).max(1);
    let last = samples - 1;
    (0..samples)
        .step_by(stride)
        .chain((last % stride != 0).then_some(last))
        .map(move |k| k as f64 * period)
}

/// An excursion: first time, samples, worst value and its time.
#[derive(Debug, Clone, Copy)]
struct Excursion {
    first: f64,
    samples: usize,
    worst: f64,
    worst_t: f64,
    worst_by: f64,
}

impl Excursion {
    fn add(e: &mut Option<Excursion>, t: f64, value: f64, by: f64) {
        match e {
            None => {
                *e = Some(Excursion {
                    first: t,
                    samples: 1,
                    worst: value,
                    worst_t: t,
                    worst_by: by,
                })
            }
            Some(x) => {
                x.samples += 1;
                if by > x.worst_by {
                    x.worst = value;
                    x.worst_t = t;
                    x.worst_by = by;
                }
            }
        }
    }
}

/// An upper bound on the distance of the tip from the origin of the chain's
/// first joint, whatever the joint positions: the lengths of the joint and
/// tip offsets along the chain plus each prismatic joint's stroke. `None`
/// when the tip is on the base or a prismatic joint is unlimited. Returns
/// the first joint's index, its origin (base frame) and the bound (m).
pub(crate) fn reach(model: &Model) -> Option<(usize, Vector3<f64>, f64)> {
    let frame = model.frames().get(model.tip())?;
    let mut radius = frame.placement.translation.vector.norm();
    let mut j = frame.parent?;
    loop {
        let joint = &model.joints()[j];
        if joint.joint_type.is_prismatic() {
            let stroke = joint.limits.lower.abs().max(joint.limits.upper.abs());
            if !stroke.is_finite() {
                return None;
            }
            radius += stroke;
        }
        match joint.parent {
            Some(p) => {
                radius += joint.placement.translation.vector.norm();
                j = p;
            }
            None => return Some((j, joint.placement.translation.vector, radius)),
        }
    }
}

/// The warnings of a run of `duration` s at period `period` with
/// `reference` on `model` (the nominal model: its limits and reach), given
/// the report of the hand path's IK conversion, if any (its misses within
/// the run are warned about; its limit excursions, over the whole path, are
/// not used: the joint reference is checked over the run instead), and
/// whether the plant has joint stops on (the limit warning says what
/// happens there).
pub(crate) fn run_warnings(
    model: &Model,
    reference: &TrajectoryReference,
    conversion: Option<&ConversionReport>,
    (duration, period): (f64, f64),
    stops: bool,
) -> Vec<String> {
    let mut out = Vec::new();
    if !(duration.is_finite() && period.is_finite() && period > 0.0) {
        return out; // the runner rejects these settings
    }
    if let Some(joint) = &reference.joint {
        let n = joint.dof().min(model.joints().len());
        let mut excursions: Vec<Option<Excursion>> = vec![None; n];
        let mut s = JointSample::zeros(joint.dof());
        for t in check_times(duration, period) {
            joint.sample_into(t, &mut s);
            for (i, e) in excursions.iter_mut().enumerate() {
                let (q, l) = (s.q[i], &model.joints()[i].limits);
                let by = (l.lower - q).max(q - l.upper);
                if by > 0.0 {
                    Excursion::add(e, t, q, by);
                }
            }
        }
        for (i, e) in excursions.iter().enumerate() {
            if let Some(e) = e {
                let j = &model.joints()[i];
                let consequence = if stops {
                    "the plant's joint stops hold the joint near its limit, so it cannot follow there"
                } else {
                    "the plant does not enforce joint limits"
                };
                out.push(format!(
                    "joint {i} `{}`: the joint reference leaves its limits [{:.4}, {:.4}] from t = {:.3} s \
                     ({} samples, worst {:.4} at t = {:.3} s); {consequence}",
                    j.name, j.limits.lower, j.limits.upper, e.first, e.samples, e.worst, e.worst_t
                ));
            }
        }
    }
    if let (Some(hand), Some((root, origin, radius))) = (&reference.cartesian, reach(model)) {
        let mut e: Option<Excursion> = None;
        for t in check_times(duration, period) {
            let d = (hand.sample(t).position - origin).norm();
            if d > radius * (1.0 + 1e-9) {
                Excursion::add(&mut e, t, d, d);
            }
        }
        if let Some(e) = e {
            out.push(format!(
                "the hand path leaves the arm's workspace from t = {:.3} s ({} samples, farthest {:.3} m at \
                 t = {:.3} s from the origin of joint {root} `{}`, which the tip cannot be farther from than \
                 {:.3} m): the hand error cannot reach zero there",
                e.first,
                e.samples,
                e.worst,
                e.worst_t,
                model.joints()[root].name,
                radius
            ));
        }
    }
    let misses: Vec<_> = conversion
        .iter()
        .flat_map(|r| &r.ik_failures)
        .filter(|f| f.time <= duration + 1e-9 * period)
        .collect();
    if let Some(f) = misses.first() {
        out.push(format!(
            "IK missed its tolerance at {} samples (first at t = {:.3} s: residual {:.2e} m, {:.2e} rad)",
            misses.len(),
            f.time,
            f.position_residual,
            f.orientation_residual
        ));
    }
    out
}
