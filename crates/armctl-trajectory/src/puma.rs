//! Closed-form inverse kinematics of the PUMA 560 (standard DH, Corke RTB
//! `Puma560`, `armctl_dynamics::robots::puma560_dh()`), all eight branches,
//! for comparison with the numerical solver.
//!
//! With θᵢ = qᵢ + offsetᵢ and the RTB table (α = π/2, 0, −π/2, π/2, −π/2, 0;
//! a₂, a₃; d₁, d₃, d₄, d₆), the wrist centre p_w = p − d₆ a (a the approach
//! axis) satisfies
//!
//! ```text
//! p_w = Rz(θ₁) (X, −d₃, Y) + (0, 0, d₁),
//! X = a₂ c₂ + a₃ c₂₃ − d₄ s₂₃,   Y = a₂ s₂ + a₃ s₂₃ + d₄ c₂₃,
//! ```
//!
//! so X = ±√(p_x² + p_y² − d₃²) (shoulder branch), θ₁ = atan2(p_y, p_x) −
//! atan2(−d₃, X); (X, Y) = a₂ u(θ₂) + L u(θ₂ + θ₃ + φ) with L = √(a₃² + d₄²),
//! φ = atan2(d₄, a₃) is a planar two-link problem (elbow branch); and the
//! wrist rotation R₃⁶ = R₀³ᵀ R = Rz(θ₄) Ry(−θ₅) Rz(θ₆) is a ZYZ Euler
//! decomposition (wrist branch: the sign of θ₅).

use crate::error::{IkError, IkErrorKind, TrajectoryError};
use armctl_dynamics::DhLink;
use nalgebra::{DVector, Isometry3, Matrix3, Rotation3, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Shoulder branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shoulder {
    /// X ≥ 0: the wrist centre is on the side the upper arm points to at
    /// q = 0 (the branch of the zero pose).
    Right,
    /// X < 0: joint 1 turned by about π, the arm reaching over.
    Left,
}

/// Elbow branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Elbow {
    /// The elbow above the shoulder–wrist line.
    Up,
    /// The elbow below it.
    Down,
}

/// Wrist branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Wrist {
    /// θ₅ ≥ 0.
    NoFlip,
    /// θ₅ < 0 (θ₄ and θ₆ turned by π).
    Flip,
}

/// One of the eight solution branches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PumaBranch {
    /// Shoulder.
    pub shoulder: Shoulder,
    /// Elbow.
    pub elbow: Elbow,
    /// Wrist.
    pub wrist: Wrist,
}

const fn b(shoulder: Shoulder, elbow: Elbow, wrist: Wrist) -> PumaBranch {
    PumaBranch {
        shoulder,
        elbow,
        wrist,
    }
}

impl PumaBranch {
    /// All eight branches.
    pub const ALL: [PumaBranch; 8] = {
        use Elbow::*;
        use Shoulder::*;
        use Wrist::*;
        [
            b(Right, Up, NoFlip),
            b(Right, Up, Flip),
            b(Right, Down, NoFlip),
            b(Right, Down, Flip),
            b(Left, Up, NoFlip),
            b(Left, Up, Flip),
            b(Left, Down, NoFlip),
            b(Left, Down, Flip),
        ]
    };
}

/// Closed-form PUMA 560 solver built from a DH table.
#[derive(Debug, Clone, PartialEq)]
pub struct PumaIk {
    a2: f64,
    a3: f64,
    d1: f64,
    d3: f64,
    d4: f64,
    d6: f64,
    offsets: [f64; 6],
    lower: [f64; 6],
    upper: [f64; 6],
}

/// Tolerance on the DH structure check.
const STRUCTURE_TOLERANCE: f64 = 1e-12;

impl PumaIk {
    /// From a standard-DH table with the PUMA structure (six revolute
    /// joints; α = π/2, 0, −π/2, π/2, −π/2, 0; a₁ = a₄ = a₅ = a₆ = 0;
    /// d₂ = d₅ = 0; a₂ > 0).
    pub fn from_dh(links: &[DhLink]) -> Result<Self, TrajectoryError> {
        let unsupported = |reason: String| TrajectoryError::UnsupportedModel { reason };
        if links.len() != 6 {
            return Err(unsupported(format!(
                "PUMA solver needs 6 links, got {}",
                links.len()
            )));
        }
        let alphas = [FRAC_PI_2, 0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, 0.0];
        for (i, (l, a)) in links.iter().zip(alphas).enumerate() {
            if l.prismatic {
                return Err(unsupported(format!("link {} is prismatic", i + 1)));
            }
            if (l.alpha - a).abs() > STRUCTURE_TOLERANCE {
                return Err(unsupported(format!(
                    "link {}: alpha {} is not {a}",
                    i + 1,
                    l.alpha
                )));
            }
        }
        for (i, what, v) in [
            (1, "a", links[0].a),
            (4, "a", links[3].a),
            (5, "a", links[4].a),
            (6, "a", links[5].a),
            (2, "d", links[1].d),
            (5, "d", links[4].d),
        ] {
            if v.abs() > STRUCTURE_TOLERANCE {
                return Err(unsupported(format!("link {i}: {what} = {v} must be 0")));
            }
        }
        if links[1].a.is_nan() || links[1].a <= 0.0 {
            return Err(unsupported("a2 must be positive".to_string()));
        }
        let mut offsets = [0.0; 6];
        let mut lower = [0.0; 6];
        let mut upper = [0.0; 6];
        for i in 0..6 {
            offsets[i] = links[i].theta_offset;
            lower[i] = links[i].limits.lower;
            upper[i] = links[i].limits.upper;
        }
        Ok(PumaIk {
            a2: links[1].a,
            a3: links[2].a,
            d1: links[0].d,
            d3: links[2].d,
            d4: links[3].d,
            d6: links[5].d,
            offsets,
            lower,
            upper,
        })
    }

    /// The solver for `armctl_dynamics::robots::puma560()`.
    pub fn puma560() -> Result<Self, TrajectoryError> {
        Self::from_dh(&armctl_dynamics::robots::puma560_dh())
    }

    /// The joint angles of `branch` reaching `pose` (tip = link-6 frame).
    /// Angles are wrapped to (−π, π], then shifted by ±2π into the joint
    /// limits where that helps; the result may still lie outside the limits
    /// (check with [`PumaIk::within_limits`]). At a wrist singularity
    /// (θ₅ = 0) θ₄ is set to 0 and θ₆ takes the whole rotation.
    pub fn solve(&self, pose: &Isometry3<f64>, branch: PumaBranch) -> Result<[f64; 6], IkError> {
        let fail = |kind, residual: f64| IkError {
            kind,
            closest: DVector::zeros(6),
            position_residual: residual,
            orientation_residual: f64::INFINITY,
            iterations: 0,
        };
        let r = pose.rotation.to_rotation_matrix();
        let p = pose.translation.vector;
        if !(p.iter().all(|x| x.is_finite()) && r.matrix().iter().all(|x| x.is_finite())) {
            return Err(fail(
                IkErrorKind::BadInput {
                    what: "pose is not finite",
                },
                f64::INFINITY,
            ));
        }
        let approach = r.matrix().column(2).into_owned();
        let w = p - approach * self.d6 - Vector3::new(0.0, 0.0, self.d1);
        // Shoulder.
        let rho2 = w.x * w.x + w.y * w.y - self.d3 * self.d3;
        if rho2 < 0.0 {
            return Err(fail(IkErrorKind::Unreachable, (-rho2).sqrt()));
        }
        let x_abs = rho2.sqrt();
        let x = match branch.shoulder {
            Shoulder::Right => x_abs,
            Shoulder::Left => -x_abs,
        };
        let th1 = w.y.atan2(w.x) - (-self.d3).atan2(x);
        let y = w.z;
        // Elbow.
        let l = (self.a3 * self.a3 + self.d4 * self.d4).sqrt();
        let phi = self.d4.atan2(self.a3);
        let d = (x * x + y * y - self.a2 * self.a2 - l * l) / (2.0 * self.a2 * l);
        if d.abs() > 1.0 + 1e-12 {
            let reach = (x * x + y * y).sqrt();
            let miss = if d > 0.0 {
                reach - (self.a2 + l)
            } else {
                (self.a2 - l).abs() - reach
            };
            return Err(fail(IkErrorKind::Unreachable, miss.abs()));
        }
        let acos = d.clamp(-1.0, 1.0).acos();
        // Up ⇔ sin β < 0 on the right shoulder, sin β > 0 on the left.
        let beta = match (branch.shoulder, branch.elbow) {
            (Shoulder::Right, Elbow::Up) | (Shoulder::Left, Elbow::Down) => -acos,
            _ => acos,
        };
        let th3 = beta - phi;
        let th2 = y.atan2(x) - (l * beta.sin()).atan2(self.a2 + l * beta.cos());
        // Wrist: R₃⁶ = R₀³ᵀ R.
        let r03 = Rotation3::from_axis_angle(&Vector3::z_axis(), th1)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), th2 + th3)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2);
        let m: Matrix3<f64> = r03.matrix().transpose() * r.matrix();
        let s5 = (m[(0, 2)] * m[(0, 2)] + m[(1, 2)] * m[(1, 2)]).sqrt();
        let (mut th4, mut th5, mut th6);
        if s5 < 1e-12 {
            // Wrist singular: only θ₄ + θ₆ (c₅ = 1) or θ₆ − θ₄ (c₅ = −1) is defined.
            th4 = 0.0;
            if m[(2, 2)] > 0.0 {
                th5 = 0.0;
                th6 = m[(1, 0)].atan2(m[(0, 0)]);
            } else {
                th5 = PI;
                th6 = -(m[(1, 0)].atan2(-m[(0, 0)]));
            }
        } else {
            th5 = s5.atan2(m[(2, 2)]);
            th4 = (-m[(1, 2)]).atan2(-m[(0, 2)]);
            th6 = (-m[(2, 1)]).atan2(m[(2, 0)]);
        }
        if branch.wrist == Wrist::Flip {
            th4 += PI;
            th5 = -th5;
            th6 += PI;
        }
        let theta = [th1, th2, th3, th4, th5, th6];
        let mut q = [0.0; 6];
        for i in 0..6 {
            q[i] = self.fit(i, wrap(theta[i] - self.offsets[i]));
        }
        Ok(q)
    }

    /// All eight branches (None where a branch cannot reach the pose).
    pub fn solve_all(&self, pose: &Isometry3<f64>) -> [Option<[f64; 6]>; 8] {
        PumaBranch::ALL.map(|b| self.solve(pose, b).ok())
    }

    /// The branch a configuration belongs to.
    pub fn branch_of(&self, q: &[f64; 6]) -> PumaBranch {
        let th: [f64; 6] = std::array::from_fn(|i| q[i] + self.offsets[i]);
        let phi = self.d4.atan2(self.a3);
        let c2 = th[1].cos();
        let (c23, s23) = ((th[1] + th[2]).cos(), (th[1] + th[2]).sin());
        let x = self.a2 * c2 + self.a3 * c23 - self.d4 * s23;
        let beta_sin = (th[2] + phi).sin();
        let shoulder = if x >= 0.0 { Shoulder::Right } else { Shoulder::Left };
        let elbow = match shoulder {
            Shoulder::Right if beta_sin < 0.0 => Elbow::Up,
            Shoulder::Left if beta_sin > 0.0 => Elbow::Up,
            _ => Elbow::Down,
        };
        let wrist = if wrap(th[4]) >= 0.0 {
            Wrist::NoFlip
        } else {
            Wrist::Flip
        };
        PumaBranch {
            shoulder,
            elbow,
            wrist,
        }
    }

    /// True when every joint of `q` is inside its limits.
    pub fn within_limits(&self, q: &[f64; 6]) -> bool {
        (0..6).all(|i| q[i] >= self.lower[i] && q[i] <= self.upper[i])
    }

    /// Shifts an angle by ±2π into the limits when that helps.
    fn fit(&self, i: usize, x: f64) -> f64 {
        let (lo, hi) = (self.lower[i], self.upper[i]);
        if x >= lo && x <= hi {
            return x;
        }
        for k in [-2.0, 2.0] {
            let y = x + k * PI;
            if y >= lo && y <= hi {
                return y;
            }
        }
        x
    }
}

/// Wraps to (−π, π].
fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI {
        y + 2.0 * PI
    } else {
        y
    }
}
