//! Optional joint stops of the rigid-body plant: a stiff one-sided
//! spring-damper on each joint beyond its limit (issue 12 item 7).
//!
//! Why a spring-damper and not an inelastic impact: the plant's integrators
//! are fixed-step explicit (RK4, semi-implicit Euler; RK45 adapts only
//! inside a step) and have no event handling, so a velocity jump at the
//! instant of contact cannot be placed. A penalty force is smooth in the
//! state between steps and needs none: the joint penetrates its limit by
//! about τ/k under a steady load τ (static deflection), and the stop only
//! removes energy (see [`JointStops::torque`]).
//!
//! Off by default: a plant without stops integrates exactly the equations
//! it integrated before (not even a zero is added to the drive torque).

use crate::error::{invalid, SimError};

/// Stop settings shared by every joint with finite limits (a joint without
/// limits, ±∞, never touches its stop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointStops {
    /// Stiffness k beyond the limit (N m/rad on revolute joints, N/m on
    /// prismatic ones; finite, > 0).
    pub stiffness: f64,
    /// Damping c while beyond the limit (N m s/rad or N s/m; finite, ≥ 0).
    pub damping: f64,
}

impl JointStops {
    /// Stops of stiffness `stiffness` and damping `damping`, checked.
    pub fn new(stiffness: f64, damping: f64) -> Result<Self, SimError> {
        let s = JointStops { stiffness, damping };
        s.validate()?;
        Ok(s)
    }

    /// Refuses a non-finite or non-positive stiffness and a non-finite or
    /// negative damping (typed [`SimError::InvalidSetting`]).
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(invalid(
                "joint_stops.stiffness",
                format!("must be finite and > 0, got {}", self.stiffness),
            ));
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(invalid(
                "joint_stops.damping",
                format!("must be finite and ≥ 0, got {}", self.damping),
            ));
        }
        Ok(())
    }

    /// The stop's torque on a joint at position `q`, velocity `v` with
    /// limits `[lower, upper]`: zero inside; beyond the lower limit by
    /// δ = lower − q > 0 it is max(0, k δ − c v), beyond the upper limit by
    /// δ = q − upper it is −max(0, k δ + c v). The clamp keeps the stop from
    /// pulling a joint that leaves it (no sticking), and with it the power
    /// into arm plus stop spring is −c v² or −k δ |v|, never positive.
    #[inline]
    pub fn torque(&self, q: f64, v: f64, lower: f64, upper: f64) -> f64 {
        if q < lower {
            (self.stiffness * (lower - q) - self.damping * v).max(0.0)
        } else if q > upper {
            -(self.stiffness * (q - upper) + self.damping * v).max(0.0)
        } else {
            0.0
        }
    }

    /// Energy stored in the stop spring at `q` (J): ½ k δ² beyond a limit.
    #[inline]
    pub fn energy(&self, q: f64, lower: f64, upper: f64) -> f64 {
        let d = if q < lower {
            lower - q
        } else if q > upper {
            q - upper
        } else {
            0.0
        };
        0.5 * self.stiffness * d * d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stop_pushes_back_and_never_pulls() {
        let s = JointStops::new(1000.0, 10.0).unwrap();
        assert_eq!(s.torque(0.5, 3.0, -1.0, 1.0), 0.0);
        assert_eq!(s.torque(-1.01, 0.0, -1.0, 1.0), 1000.0 * (-1.0f64 - -1.01));
        assert!(s.torque(1.01, 0.0, -1.0, 1.0) < 0.0);
        // leaving the lower stop fast: damping would pull, the clamp refuses
        assert_eq!(s.torque(-1.001, 5.0, -1.0, 1.0), 0.0);
        assert_eq!(s.torque(1.001, -5.0, -1.0, 1.0), 0.0);
        assert_eq!(s.torque(1e9, 0.0, f64::NEG_INFINITY, f64::INFINITY), 0.0);
    }
}
