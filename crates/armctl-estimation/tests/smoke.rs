//! Basic behaviour of the covariance-form RLS: recovery, bad input, errors.

use armctl_estimation::{
    EstimationError, FixedRls, Guards, ParamBound, RecursiveEstimator, SkipReason, UpdateStatus,
};

#[test]
fn recovers_a_known_siso_model_noiseless() {
    let truth = [0.8, 0.5, -0.2, 0.1];
    let mut est = FixedRls::<4>::from_array(0.95, [1.0, 0.0, 0.0, 0.0], 1e4, Guards::default()).unwrap();
    let (mut v1, mut v2, mut u1, mut u2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..400 {
        let u = ((k as f64) * 0.7).sin() + 0.5 * ((k as f64) * 0.31).cos();
        let phi = [v2, u1, u2, 1.0];
        let v = truth.iter().zip(phi).map(|(a, b)| a * b).sum::<f64>();
        est.update(&phi, v).unwrap();
        v2 = v1;
        v1 = v;
        u2 = u1;
        u1 = u;
    }
    for (a, b) in est.parameters().iter().zip(truth) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}

#[test]
fn non_finite_input_is_skipped_and_reported() {
    let mut est = FixedRls::<2>::from_array(0.99, [1.0, 2.0], 100.0, Guards::default()).unwrap();
    let r = est.update(&[f64::NAN, 1.0], 1.0).unwrap();
    assert_eq!(
        r,
        UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index: 0 })
    );
    assert_eq!(est.last_report().unwrap().status, r);
    let r = est.update(&[1.0, 1.0], f64::INFINITY).unwrap();
    assert_eq!(
        r,
        UpdateStatus::Skipped(SkipReason::NonFiniteTarget { output: 0 })
    );
    assert_eq!(est.parameters(), &[1.0, 2.0]);
    assert_eq!(est.covariance_trace(), 200.0);
    assert_eq!(est.stats().skipped_non_finite, 2);
}

#[test]
fn construction_errors_are_typed() {
    for mu in [0.0, -0.1, 1.0000001, f64::NAN] {
        assert!(matches!(
            FixedRls::<2>::from_array(mu, [0.0; 2], 1.0, Guards::default()),
            Err(EstimationError::ForgettingFactorOutOfRange { .. })
        ));
    }
    assert!(matches!(
        FixedRls::<2>::from_array(0.9, [0.0; 2], -1.0, Guards::default()),
        Err(EstimationError::NotPositiveDefinite { .. })
    ));
    let p0 = nalgebra::Matrix2::new(1.0, 2.0, 2.0, 1.0); // indefinite
    assert!(matches!(
        FixedRls::<2>::with_covariance(0.9, nalgebra::Vector2::zeros(), p0, Guards::default()),
        Err(EstimationError::NotPositiveDefinite { .. })
    ));
    let p0 = nalgebra::Matrix2::new(2.0, 1.0, 0.0, 2.0); // asymmetric
    assert!(matches!(
        FixedRls::<2>::with_covariance(0.9, nalgebra::Vector2::zeros(), p0, Guards::default()),
        Err(EstimationError::NotSymmetric { .. })
    ));
    let mut est = FixedRls::<2>::from_array(0.9, [0.0; 2], 1.0, Guards::default()).unwrap();
    assert!(matches!(
        est.update(&[1.0, 2.0, 3.0], 1.0),
        Err(EstimationError::DimensionMismatch {
            expected: 2,
            got: 3,
            ..
        })
    ));
    assert!(matches!(
        est.set_bound(2, ParamBound::at_least(0.0)),
        Err(EstimationError::IndexOutOfRange { .. })
    ));
    assert!(matches!(
        est.set_bound(0, ParamBound::interval(1.0, 0.0)),
        Err(EstimationError::EmptyBound { .. })
    ));
}

#[test]
fn projection_keeps_gain_above_floor() {
    let mut est = FixedRls::<2>::from_array(0.95, [0.0, 1.0], 1e4, Guards::default()).unwrap();
    est.set_bound(1, ParamBound::at_least(0.05)).unwrap();
    // Data generated with a negative gain: the estimate must stay on the floor.
    for k in 0..50 {
        let u = if k % 2 == 0 { 1.0 } else { -0.5 };
        let r = est.update(&[1.0, u], 0.2 - 0.3 * u).unwrap();
        assert!(r.is_applied());
        assert!(est.parameters()[1] >= 0.05);
    }
    assert_eq!(est.parameters()[1], 0.05);
    assert!(est.stats().projections > 0);
}
