//! Build-time reduction of a joint to the canonical form of `joint.rs`:
//! choose the body's internal frame (model frame rotated by `Q`) so that the
//! joint is `translation · rotation about an axis` (or a translation along
//! it) in the parent's internal frame, with the axis a coordinate axis when
//! the geometry allows.
//!
//! With `P̃ = Q_parentᵀ P` (the placement rotation seen from the parent's
//! internal frame) and `a` the joint axis in the model frame:
//!
//! - revolute, `ã = P̃ a = ±e_k`, `a` a coordinate axis: `P̃ = R_ã(β) S`
//!   with `S` a signed permutation for a suitable angle β (always exists:
//!   `P̃` maps the plane ⊥ `a` onto the plane ⊥ ã); `Q = Sᵀ` makes the
//!   joint a rotation about `e_k` by `±q + β` (β = 0 and `Q = Sᵀ = 1` are
//!   preferred, so e.g. a URDF placement that turns about the joint's own
//!   axis becomes an angle offset and no frame change);
//! - revolute otherwise: `Q = P̃ᵀ`, a rotation about the general axis ã;
//! - prismatic: `Q = P̃ᵀ` (a signed permutation if `P̃` is one), a
//!   translation along ã.
//!
//! "Is a coordinate axis / signed permutation" allows [`SNAP`] of rounding
//! in each entry (a URDF `rpy="1.5707963267948966 0 0"` is a quarter turn
//! to within 6e-17); a placement off a quarter turn by more than that (the
//! UR5's `1.57079632679`, 4.9e-12 short) is handled exactly by the offset β
//! when it turns about the joint axis, and by the general path otherwise.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::joint::{Axis, FrameRot, JointModel};
use crate::model::JointType;
use crate::spatial::BodyInertia;

/// Largest entry deviation snapped to 0 or ±1.
pub(crate) const SNAP: f64 = 1e-14;

/// The canonical form of one joint (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Canonical {
    pub axis: Axis,
    pub sign: f64,
    pub offset: f64,
    /// Joint origin in the parent's internal frame.
    pub trans: Vector3<f64>,
    /// `Q` (None = identity).
    pub frame_rot: Option<FrameRot>,
}

impl Canonical {
    /// The joint this canonical form describes, under `parent`, with no
    /// inertia yet (the builder sets it with `set_model_inertia`).
    pub(crate) fn massless_joint(&self, parent: usize, prismatic: bool) -> JointModel {
        JointModel {
            parent,
            prismatic,
            axis: self.axis,
            sign: self.sign,
            offset: self.offset,
            trans: self.trans,
            inertia: BodyInertia::ZERO,
            body: BodyInertia::ZERO,
            frame_rot: self.frame_rot,
        }
    }
}

/// `x` rounded to 0 or ±1 if within [`SNAP`].
fn snap(x: f64) -> Option<f64> {
    [0.0, 1.0, -1.0].into_iter().find(|t| (x - t).abs() <= SNAP)
}

/// `v` as (coordinate index, sign) if it is ±e_k up to [`SNAP`].
fn coordinate_axis(v: &Vector3<f64>) -> Option<(usize, f64)> {
    let s: Vec<f64> = v.iter().map(|x| snap(*x)).collect::<Option<_>>()?;
    let k = s.iter().position(|x| *x != 0.0)?;
    (s.iter().filter(|x| **x != 0.0).count() == 1).then_some((k, s[k]))
}

/// `m` rounded to a signed permutation matrix (a rotation) if within [`SNAP`].
fn signed_permutation(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let mut out = Matrix3::zeros();
    for (o, x) in out.iter_mut().zip(m.iter()) {
        *o = snap(*x)?;
    }
    let ones_per_row = (0..3).all(|i| out.row(i).iter().filter(|x| **x != 0.0).count() == 1);
    let ones_per_col = (0..3).all(|j| out.column(j).iter().filter(|x| **x != 0.0).count() == 1);
    (ones_per_row && ones_per_col && out.determinant() > 0.0).then_some(out)
}

/// Rotation about coordinate axis `k` by `angle` (the convention of
/// `joint::AxisRot`).
fn axis_rotation(k: usize, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
    let mut r = Matrix3::identity();
    r[(k1, k1)] = c;
    r[(k2, k1)] = s;
    r[(k1, k2)] = -s;
    r[(k2, k2)] = c;
    r
}

fn frame_rot(q: Matrix3<f64>) -> Option<FrameRot> {
    if q == Matrix3::identity() {
        return None;
    }
    let rot = nalgebra::Rotation3::from_matrix_unchecked(q.transpose());
    Some(FrameRot {
        q,
        qt: UnitQuaternion::from_rotation_matrix(&rot),
    })
}

/// `(Axis, sign)` of a unit vector: a coordinate axis if it is one up to
/// [`SNAP`], else the general (renormalised) direction.
fn classify(v: &Vector3<f64>) -> (Axis, f64) {
    match coordinate_axis(v) {
        Some((k, s)) => ([Axis::X, Axis::Y, Axis::Z][k], s),
        None => (Axis::General(v.normalize()), 1.0),
    }
}

/// Canonical form of a joint with placement `(placement_rot, placement_t)`
/// in its parent's model frame, whose parent's internal frame is
/// `parent_q` (identity for the base).
pub(crate) fn canonicalise(
    parent_q: &Matrix3<f64>,
    placement_rot: &Matrix3<f64>,
    placement_t: &Vector3<f64>,
    joint_type: &JointType,
) -> Canonical {
    let pt = parent_q.transpose() * placement_rot;
    let trans = parent_q.transpose() * placement_t;
    let a = joint_type.axis().into_inner();
    let a_tilde = pt * a;
    if joint_type.is_prismatic() {
        let q = signed_permutation(&pt).unwrap_or(pt).transpose();
        let (axis, sign) = classify(&(q.transpose() * a));
        return Canonical {
            axis,
            sign,
            offset: 0.0,
            trans,
            frame_rot: frame_rot(q),
        };
    }
    if let (Some((k, sign)), Some((ja, _))) = (coordinate_axis(&a_tilde), coordinate_axis(&a)) {
        // A model-frame coordinate axis other than a, seen from the parent's
        // internal frame: it lies in the plane ⊥ e_k; its angle there is the
        // offset that turns it onto a coordinate axis.
        let v = pt.column((ja + 1) % 3).into_owned();
        let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
        let phi = v[k2].atan2(v[k1]);
        let mut best: Option<(bool, f64, f64, Matrix3<f64>)> = None;
        for m in 0..4 {
            let mut off = phi - m as f64 * std::f64::consts::FRAC_PI_2;
            if off > std::f64::consts::PI {
                off -= 2.0 * std::f64::consts::PI;
            } else if off <= -std::f64::consts::PI {
                off += 2.0 * std::f64::consts::PI;
            }
            if off.abs() <= SNAP {
                off = 0.0;
            }
            let Some(s) = signed_permutation(&(axis_rotation(k, -off) * pt)) else {
                continue;
            };
            // S must map a onto ã exactly, and R(off) S must be the placement.
            let residual = (axis_rotation(k, off) * s - pt).amax();
            let maps_axis = coordinate_axis(&(s * a)) == Some((k, sign));
            if residual > 1e3 * SNAP || !maps_axis {
                continue;
            }
            let identity = s == Matrix3::identity();
            let better = match &best {
                None => true,
                Some((bi, boff, _, _)) => (identity && !bi) || (identity == *bi && off.abs() < boff.abs()),
            };
            if better {
                best = Some((identity, off, off.abs(), s));
            }
        }
        if let Some((_, offset, _, s)) = best {
            return Canonical {
                axis: [Axis::X, Axis::Y, Axis::Z][k],
                sign,
                offset,
                trans,
                frame_rot: frame_rot(s.transpose()),
            };
        }
    }
    let (axis, sign) = classify(&a_tilde);
    Canonical {
        axis,
        sign,
        offset: 0.0,
        trans,
        frame_rot: frame_rot(pt.transpose()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint::{with_joint, JointOps};
    use nalgebra::{Rotation3, Unit};

    /// Parent-internal ← child-internal rotation of the canonical joint
    /// equals `Q_pᵀ · P · R_a(q) · Q` of the model.
    fn check(parent_q: &Matrix3<f64>, placement: &Matrix3<f64>, jt: JointType) -> Canonical {
        let c = canonicalise(parent_q, placement, &Vector3::new(0.1, -0.2, 0.3), &jt);
        let jm = c.massless_joint(0, jt.is_prismatic());
        let q_child = c.frame_rot.map_or(Matrix3::identity(), |f| f.q);
        for q in [-2.9, -0.4, 0.0, 0.7, 3.1] {
            let joint = if jt.is_prismatic() {
                Matrix3::identity()
            } else {
                *Rotation3::from_axis_angle(&jt.axis(), q).matrix()
            };
            let want = parent_q.transpose() * placement * joint * q_child;
            let mut g = Matrix3::identity();
            let x = jm.xform(q, &mut g);
            let got = with_joint!(&jm, &x, &g, |j| j.to_se3()).r;
            assert!((got - want).amax() < 1e-13, "{jt:?} q={q}: {got} vs {want}");
            if jt.is_prismatic() {
                assert_eq!(got, Matrix3::identity());
                let dp = x.p - c.trans;
                let want_dp = parent_q.transpose() * placement * jt.axis().into_inner() * q;
                assert!((dp - want_dp).amax() < 1e-13);
            }
        }
        c
    }

    #[test]
    fn quarter_turn_placements_become_coordinate_axes() {
        let rx = *Rotation3::from_euler_angles(-std::f64::consts::FRAC_PI_2, 0.0, 0.0).matrix();
        let c = check(&Matrix3::identity(), &rx, JointType::revolute_z());
        assert_eq!((c.axis, c.sign, c.offset), (Axis::Y, 1.0, 0.0));
        assert!(c.frame_rot.is_some());
        // Seen from that body's internal frame, the next quarter turn back is no rotation.
        let q = c.frame_rot.unwrap().q;
        let rx2 = *Rotation3::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0).matrix();
        let c2 = check(&q, &rx2, JointType::revolute_z());
        assert!(matches!(c2.axis, Axis::X | Axis::Y | Axis::Z));
    }

    #[test]
    #[allow(clippy::approx_constant)] // the UR5 URDF's own digits
    fn a_turn_about_the_joint_axis_becomes_an_offset() {
        // UR5: rpy (0, 1.57079632679, 0), axis y: not a quarter turn to 1e-14,
        // but about the joint's own axis.
        const UR5_QUARTER: f64 = 1.570_796_326_79;
        let ry = *Rotation3::from_euler_angles(0.0, UR5_QUARTER, 0.0).matrix();
        let c = check(
            &Matrix3::identity(),
            &ry,
            JointType::Revolute {
                axis: Vector3::y_axis(),
            },
        );
        assert_eq!((c.axis, c.sign), (Axis::Y, 1.0));
        assert!((c.offset - UR5_QUARTER).abs() < 1e-15);
        assert!(c.frame_rot.is_none());
    }

    #[test]
    fn general_placements_and_axes_stay_exact() {
        let r = *Rotation3::from_euler_angles(0.3, -0.7, 1.1).matrix();
        let skew = JointType::Revolute {
            axis: Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)),
        };
        let c = check(&Matrix3::identity(), &r, skew);
        assert!(matches!(c.axis, Axis::General(_)));
        let c = check(&r, &r, JointType::revolute_z());
        assert_eq!(c.axis, Axis::Z);
        let c = check(&Matrix3::identity(), &r, JointType::revolute_z());
        assert!(matches!(c.axis, Axis::General(_)));
        let c = check(
            &r,
            &Matrix3::identity(),
            JointType::Prismatic {
                axis: -Vector3::y_axis(),
            },
        );
        assert!(c.frame_rot.is_some());
        let c = check(
            &Matrix3::identity(),
            &Matrix3::identity(),
            JointType::Prismatic {
                axis: -Vector3::y_axis(),
            },
        );
        assert_eq!((c.axis, c.sign), (Axis::Y, -1.0));
        assert!(c.frame_rot.is_none());
    }
}

#[cfg(test)]
mod robot_tests {
    use crate::joint::Axis;
    use crate::robots;

    /// The arms the benchmarks run on reduce to coordinate-axis joints (the
    /// fast path); the UR5 keeps its URDF frames (its two off-quarter-turn
    /// placements turn about the joint axis and become angle offsets).
    #[test]
    fn built_in_arms_get_coordinate_axes() {
        let ur5 = robots::ur5();
        assert!(ur5.jm.iter().all(|j| !matches!(j.axis, Axis::General(_))));
        assert!(ur5.jm.iter().all(|j| j.frame_rot.is_none()));
        let panda = robots::panda();
        assert!(panda.jm[..7].iter().all(|j| !matches!(j.axis, Axis::General(_))));
        for m in [robots::puma560(), robots::stanford(), robots::li_han_3dof()] {
            assert!(
                m.jm.iter().all(|j| !matches!(j.axis, Axis::General(_))),
                "{}",
                m.name()
            );
        }
    }
}
