//! Circle arcs: centre, plane normal, start point on the circle, swept
//! angle, and a rest-to-rest time law on the swept angle (Koivo–Guo
//! trajectory 2).

use crate::error::{finite, finite3, positive, TrajectoryError};
use crate::profile::TimeLaw;
use crate::sample::{CartesianSample, CartesianTrajectory};
use nalgebra::{Unit, Vector3};

/// Relative tolerance for "the start point is on the circle".
pub const ON_CIRCLE_TOLERANCE: f64 = 1e-9;

/// An arc p(φ) = c + r (cos φ u + sin φ v), φ = Φ s(t), with u pointing from
/// the centre to the start point and v = n × u, so a positive swept angle
/// turns right-handedly about the normal n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleArc {
    centre: Vector3<f64>,
    normal: Unit<Vector3<f64>>,
    radius: f64,
    u: Vector3<f64>,
    v: Vector3<f64>,
    sweep: f64,
    law: TimeLaw,
}

impl CircleArc {
    /// Arc from `start` about `centre` in the plane with normal `normal`,
    /// sweeping `sweep` rad (sign = direction about the normal). The radius
    /// is |start − centre|; `start` must lie in the plane (relative
    /// tolerance [`ON_CIRCLE_TOLERANCE`]).
    pub fn new(
        centre: Vector3<f64>,
        normal: Vector3<f64>,
        start: Vector3<f64>,
        sweep: f64,
        law: TimeLaw,
    ) -> Result<Self, TrajectoryError> {
        finite3("circle start", &start)?;
        let radius = (start - centre).norm();
        Self::with_radius(centre, normal, radius, start, sweep, law)
    }

    /// As [`CircleArc::new`] but with the radius given, checked against the
    /// start point.
    pub fn with_radius(
        centre: Vector3<f64>,
        normal: Vector3<f64>,
        radius: f64,
        start: Vector3<f64>,
        sweep: f64,
        law: TimeLaw,
    ) -> Result<Self, TrajectoryError> {
        finite3("circle centre", &centre)?;
        finite3("circle normal", &normal)?;
        finite3("circle start", &start)?;
        finite("swept angle", sweep)?;
        positive("radius", radius)?;
        let n_norm = normal.norm();
        if n_norm == 0.0 {
            return Err(TrajectoryError::NotPositive {
                what: "circle normal length",
                value: 0.0,
            });
        }
        if sweep == 0.0 {
            return Err(TrajectoryError::ZeroLength { segment: 0 });
        }
        let normal = Unit::new_unchecked(normal / n_norm);
        let rel = start - centre;
        let off_plane = rel.dot(&normal);
        let dist = rel.norm();
        let tol = ON_CIRCLE_TOLERANCE * radius.max(1.0);
        if off_plane.abs() > tol || (dist - radius).abs() > tol {
            return Err(TrajectoryError::StartNotOnCircle {
                distance_from_plane: off_plane.abs(),
                distance_from_centre: dist,
                radius,
            });
        }
        let in_plane = rel - normal.into_inner() * off_plane;
        let u = in_plane / in_plane.norm();
        let v = normal.cross(&u);
        Ok(CircleArc {
            centre,
            normal,
            radius,
            u,
            v,
            sweep,
            law,
        })
    }

    /// Centre (m).
    pub fn centre(&self) -> Vector3<f64> {
        self.centre
    }
    /// Unit plane normal.
    pub fn normal(&self) -> Unit<Vector3<f64>> {
        self.normal
    }
    /// Radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// Swept angle (rad).
    pub fn sweep(&self) -> f64 {
        self.sweep
    }
    /// Arc length (m).
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }
    /// Peak tangential speed (m/s).
    pub fn peak_speed(&self) -> f64 {
        self.length() * self.law.peak_rate()
    }
    /// The time law on the swept angle.
    pub fn law(&self) -> TimeLaw {
        self.law
    }
}

impl CartesianTrajectory for CircleArc {
    fn duration(&self) -> f64 {
        self.law.duration()
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let p = self.law.eval(t);
        let phi = self.sweep * p.s;
        let phid = self.sweep * p.sd;
        let phidd = self.sweep * p.sdd;
        let (s, c) = phi.sin_cos();
        let radial = self.u * c + self.v * s;
        let tangent = self.v * c - self.u * s;
        CartesianSample {
            position: self.centre + radial * self.radius,
            velocity: tangent * (self.radius * phid),
            acceleration: tangent * (self.radius * phidd) - radial * (self.radius * phid * phid),
            ..CartesianSample::at_rest(self.centre)
        }
    }
}
