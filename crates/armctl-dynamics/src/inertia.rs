//! Rigid-body inertia in the user-facing form ([`Inertia`]: mass, centre of
//! mass, rotational inertia about it), its physical-consistency check and
//! the typed error that check returns ([`InertiaError`]).

use std::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::spatial::BodyInertia;

/// Largest accepted body mass (kg): beyond it the dynamics overflow long
/// before the number means a robot.
pub const MAX_MASS: f64 = 1e7;
/// Largest accepted length (joint offset, centre of mass) (m).
pub const MAX_LENGTH: f64 = 1e4;
/// Largest accepted rotational inertia entry (kg m²).
pub const MAX_INERTIA: f64 = 1e10;

/// Mass, centre of mass (in the body frame) and rotational inertia about the
/// centre of mass (in the body frame's axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes (kg m²).
    pub inertia_com: Matrix3<f64>,
}

/// Why an [`Inertia`] is not physical (the first problem found by
/// [`Inertia::validate`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum InertiaError {
    /// Mass or a centre-of-mass coordinate is NaN or infinite.
    NonFiniteMass,
    /// A rotational-inertia entry is NaN or infinite.
    NonFiniteInertia,
    /// Mass below zero (kg).
    NegativeMass {
        /// The mass given.
        mass: f64,
    },
    /// Mass above [`MAX_MASS`] or centre of mass farther than [`MAX_LENGTH`].
    ImplausibleMass {
        /// The mass given (kg).
        mass: f64,
        /// The centre of mass given (m).
        com: [f64; 3],
    },
    /// A rotational-inertia entry above [`MAX_INERTIA`] (kg m²).
    ImplausibleInertia {
        /// The largest entry's magnitude.
        largest: f64,
    },
    /// The rotational inertia is not symmetric (beyond 1e-9 relative).
    Asymmetric,
    /// A principal moment is negative.
    NotPositive {
        /// Principal moments, ascending (kg m²).
        principal_moments: [f64; 3],
    },
    /// Principal moments violate the triangle inequality (no real mass
    /// distribution has them).
    TriangleInequality {
        /// Principal moments, ascending (kg m²).
        principal_moments: [f64; 3],
    },
}

impl fmt::Display for InertiaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InertiaError::NonFiniteMass => write!(f, "mass or centre of mass is not finite"),
            InertiaError::NonFiniteInertia => write!(f, "inertia is not finite"),
            InertiaError::NegativeMass { mass } => write!(f, "negative mass {mass}"),
            InertiaError::ImplausibleMass { mass, com } => write!(
                f,
                "implausible magnitude (mass {mass} kg, centre of mass {com:?} m; limits {MAX_MASS:e} kg, {MAX_LENGTH:e} m)"
            ),
            InertiaError::ImplausibleInertia { largest } => write!(
                f,
                "implausible inertia {largest:e} kg m² (limit {MAX_INERTIA:e} kg m²)"
            ),
            InertiaError::Asymmetric => write!(f, "inertia matrix is not symmetric"),
            InertiaError::NotPositive {
                principal_moments: [a, b, c],
            } => write!(
                f,
                "inertia is not positive-definite (principal moments {a:.6e}, {b:.6e}, {c:.6e})"
            ),
            InertiaError::TriangleInequality {
                principal_moments: [a, b, c],
            } => write!(
                f,
                "principal moments {a:.6e}, {b:.6e}, {c:.6e} violate the triangle inequality"
            ),
        }
    }
}

impl std::error::Error for InertiaError {}

impl Inertia {
    /// A point mass at `com`.
    pub fn point_mass(mass: f64, com: Vector3<f64>) -> Self {
        Inertia {
            mass,
            com,
            inertia_com: Matrix3::zeros(),
        }
    }
    /// No mass (a link without `<inertial>`).
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
        }
    }
    /// True if mass and rotational inertia are all zero.
    pub fn is_zero(&self) -> bool {
        self.mass == 0.0 && self.inertia_com.iter().all(|x| *x == 0.0)
    }

    /// Checks physical consistency: finite, mass ≥ 0, inertia symmetric,
    /// positive semi-definite, principal moments obeying the triangle
    /// inequality, magnitudes within [`MAX_MASS`], [`MAX_LENGTH`],
    /// [`MAX_INERTIA`]. Returns the first problem found.
    pub fn validate(&self) -> Result<(), InertiaError> {
        if !self.mass.is_finite() || !self.com.iter().all(|x| x.is_finite()) {
            return Err(InertiaError::NonFiniteMass);
        }
        if !self.inertia_com.iter().all(|x| x.is_finite()) {
            return Err(InertiaError::NonFiniteInertia);
        }
        if self.mass < 0.0 {
            return Err(InertiaError::NegativeMass { mass: self.mass });
        }
        if self.mass > MAX_MASS || self.com.amax() > MAX_LENGTH {
            return Err(InertiaError::ImplausibleMass {
                mass: self.mass,
                com: self.com.into(),
            });
        }
        let largest = self.inertia_com.amax();
        if largest > MAX_INERTIA {
            return Err(InertiaError::ImplausibleInertia { largest });
        }
        let i = &self.inertia_com;
        let own = i.abs().max();
        // Tolerances are relative to the body's rotational scale, the parallel
        // axis term m |c|² included: an inertia about the COM derived from
        // one about the link origin (every model edit, the canonical frames)
        // carries rounding of ≈ ε (|I_c| + m |c|²), which for a point mass
        // (I_c = 0) is all there is (−1.6e-16 on the planar 2R); judged
        // against its own size that noise would fail every check.
        let scale = own
            .max(self.mass * self.com.norm_squared())
            .max(f64::MIN_POSITIVE);
        let asym = (i - i.transpose()).abs().max();
        if asym > 1e-9 * scale {
            return Err(InertiaError::Asymmetric);
        }
        if own <= f64::MIN_POSITIVE {
            return Ok(());
        }
        let mut eig = nalgebra::SymmetricEigen::new(*i).eigenvalues;
        eig.as_mut_slice().sort_by(f64::total_cmp);
        let tol = 1e-9 * scale;
        let principal_moments = [eig[0], eig[1], eig[2]];
        let [a, b, c] = principal_moments;
        if a < -tol {
            return Err(InertiaError::NotPositive { principal_moments });
        }
        // Sorted ascending, only the largest moment can exceed the sum of the other two.
        if a + b < c - tol {
            return Err(InertiaError::TriangleInequality { principal_moments });
        }
        Ok(())
    }

    /// The same body with mass and rotational inertia multiplied by `factor`
    /// (centre of mass unchanged).
    pub(crate) fn scaled(&self, factor: f64) -> Inertia {
        Inertia {
            mass: self.mass * factor,
            com: self.com,
            inertia_com: self.inertia_com * factor,
        }
    }

    pub(crate) fn to_body(self) -> BodyInertia {
        BodyInertia::from_com(self.mass, &self.com, &self.inertia_com)
    }

    pub(crate) fn from_body(b: &BodyInertia) -> Inertia {
        if b.m <= 0.0 {
            return Inertia {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia_com: b.i.to_matrix(),
            };
        }
        let c = b.h / b.m;
        let ic = b.i.to_matrix() - b.m * (Matrix3::identity() * c.dot(&c) - c * c.transpose());
        Inertia {
            mass: b.m,
            com: c,
            inertia_com: ic,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_problem_has_its_variant() {
        let ok = Inertia {
            mass: 1.0,
            com: Vector3::new(0.1, 0.0, 0.0),
            inertia_com: Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.025)),
        };
        assert_eq!(ok.validate(), Ok(()));
        let with = |f: &dyn Fn(&mut Inertia)| {
            let mut x = ok;
            f(&mut x);
            x.validate().unwrap_err()
        };
        assert_eq!(with(&|x| x.mass = f64::NAN), InertiaError::NonFiniteMass);
        assert_eq!(
            with(&|x| x.inertia_com[(0, 1)] = f64::INFINITY),
            InertiaError::NonFiniteInertia
        );
        assert_eq!(
            with(&|x| x.mass = -2.0),
            InertiaError::NegativeMass { mass: -2.0 }
        );
        assert!(matches!(
            with(&|x| x.mass = 1e8),
            InertiaError::ImplausibleMass { .. }
        ));
        assert!(matches!(
            with(&|x| x.inertia_com[(2, 2)] = 1e11),
            InertiaError::ImplausibleInertia { .. }
        ));
        assert_eq!(with(&|x| x.inertia_com[(0, 1)] = 1e-3), InertiaError::Asymmetric);
        assert!(matches!(
            with(&|x| x.inertia_com[(1, 1)] = -0.02),
            InertiaError::NotPositive { .. }
        ));
        match with(&|x| x.inertia_com[(2, 2)] = 0.05) {
            InertiaError::TriangleInequality { principal_moments } => {
                assert_eq!(principal_moments, [0.01, 0.02, 0.05]);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn rounding_noise_is_judged_against_the_body_scale() {
        // A 1 kg point mass 1 m out whose COM inertia is rounding noise (what
        // the I_O → I_c round trip leaves): accepted.
        let noisy = Inertia {
            mass: 1.0,
            com: Vector3::new(1.0, 0.0, 0.0),
            inertia_com: Matrix3::from_diagonal(&Vector3::new(-1.6e-16, 2.2e-16, 0.0)),
        };
        assert_eq!(noisy.validate(), Ok(()));
        // A real defect at that scale still fails.
        let bad = Inertia {
            inertia_com: Matrix3::from_diagonal(&Vector3::new(-1e-6, 1e-3, 1e-3)),
            ..noisy
        };
        assert!(matches!(bad.validate(), Err(InertiaError::NotPositive { .. })));
        // −1e-10 kg m² is noise beside m |c|² = 1 kg m², not beside 1e-3
        // kg m² with the mass at the origin (the scale is then the inertia's own).
        let slight = Inertia {
            inertia_com: Matrix3::from_diagonal(&Vector3::new(-1e-10, 1e-3, 1e-3)),
            ..noisy
        };
        assert_eq!(slight.validate(), Ok(()));
        let at_origin = Inertia {
            com: Vector3::zeros(),
            ..slight
        };
        assert!(matches!(
            at_origin.validate(),
            Err(InertiaError::NotPositive { .. })
        ));
    }
}
