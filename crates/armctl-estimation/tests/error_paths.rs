//! Error paths of the multi-output, structured and batch estimators: typed
//! errors, never panics; skips leave the estimate untouched.

use armctl_estimation::{
    koivo_guo_block_selection, BatchLeastSquares, BatchMethod, BatchOptions, DynMultiRls, DynRls,
    EstimationError, EstimatorDiagnostics, FixedMultiRls, FixedRls, FixedUdRls, Guards,
    MultiOutputDiagnostics, MultiOutputEstimator, ParamBound, RecursiveEstimator, ResetPolicy, SkipReason,
    StructuredRls, TraceCeiling, UpdateReport, UpdateStatus,
};
use nalgebra::{DMatrix, SMatrix};

#[test]
fn dynamic_construction_errors() {
    assert!(matches!(
        DynRls::from_slice(0.9, &[], 1.0, Guards::default()),
        Err(EstimationError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        DynRls::with_covariance(
            0.9,
            nalgebra::DVector::zeros(3),
            DMatrix::identity(2, 2),
            Guards::default()
        ),
        Err(EstimationError::DimensionMismatch {
            what: "initial covariance rows",
            expected: 3,
            got: 2
        })
    ));
    assert!(matches!(
        DynRls::from_slice(0.9, &[f64::NAN], 1.0, Guards::default()),
        Err(EstimationError::InvalidSetting { .. })
    ));
    let mut p0 = DMatrix::identity(3, 3);
    p0[(1, 1)] = f64::INFINITY;
    assert!(matches!(
        DynRls::with_covariance(0.9, nalgebra::DVector::zeros(3), p0, Guards::default()),
        Err(EstimationError::InvalidSetting { .. })
    ));
    // Singular (PSD but not PD) P(0).
    let p0 = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    assert!(matches!(
        DynRls::with_covariance(0.9, nalgebra::DVector::zeros(2), p0, Guards::default()),
        Err(EstimationError::NotPositiveDefinite { index: 0, .. })
    ));
}

#[test]
fn guard_setting_errors() {
    let bad = [
        Guards::default().with_trace_ceiling(TraceCeiling::Absolute(-1.0)),
        Guards::default().with_trace_ceiling(TraceCeiling::RelativeToInitial(f64::NAN)),
        Guards::default().with_reset(ResetPolicy {
            every: Some(0),
            ..ResetPolicy::default()
        }),
        Guards::default().with_reset(ResetPolicy {
            trace_below: Some(0.0),
            ..ResetPolicy::default()
        }),
    ];
    for g in bad {
        assert!(matches!(
            FixedUdRls::<2>::from_array(0.9, [0.0; 2], 1.0, g),
            Err(EstimationError::InvalidSetting { .. })
        ));
    }
}

#[test]
fn every_error_displays() {
    let e = FixedRls::<2>::from_array(1.5, [0.0; 2], 1.0, Guards::default()).unwrap_err();
    assert_eq!(e.to_string(), "forgetting factor mu = 1.5 is outside (0, 1]");
    let boxed: Box<dyn std::error::Error> = Box::new(e);
    assert!(!boxed.to_string().is_empty());
}

#[test]
fn multi_output_skips_and_errors() {
    let mut est = FixedMultiRls::<3, 2>::new(0.95, SMatrix::zeros(), 10.0, Guards::default()).unwrap();
    est.update(&[1.0, 2.0, 3.0], &[1.0, 2.0]).unwrap();
    let before = est.parameters().to_vec();
    let r = est.update(&[1.0, 2.0, 3.0], &[1.0, f64::NAN]).unwrap();
    assert_eq!(
        r,
        UpdateStatus::Skipped(SkipReason::NonFiniteTarget { output: 1 })
    );
    assert_eq!(est.prior_residual(0), None, "no residual from a skipped sample");
    let r = est.update(&[1.0, f64::NEG_INFINITY, 3.0], &[1.0, 1.0]).unwrap();
    assert_eq!(
        r,
        UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index: 1 })
    );
    assert_eq!(est.parameters(), &before[..]);
    assert!(matches!(
        est.update(&[1.0, 2.0], &[1.0, 2.0]),
        Err(EstimationError::DimensionMismatch {
            what: "regressor",
            ..
        })
    ));
    assert!(matches!(
        est.update(&[1.0, 2.0, 3.0], &[1.0]),
        Err(EstimationError::DimensionMismatch { what: "targets", .. })
    ));
    assert!(matches!(
        est.set_bound(0, 2, ParamBound::FREE),
        Err(EstimationError::IndexOutOfRange { what: "output", .. })
    ));
    assert!(matches!(
        DynMultiRls::new(0.95, DMatrix::zeros(0, 2), 1.0, Guards::default()),
        Err(EstimationError::DimensionMismatch { .. })
    ));
    let mut out = [0.0; 3];
    assert!(est.predict_into(&[1.0, 2.0, 3.0], &mut out).is_err());
}

#[test]
fn structured_skips_only_affected_outputs() {
    let mut est =
        StructuredRls::koivo_guo_block(|_, th| FixedRls::<6>::from_array(0.95, th, 1e4, Guards::default()))
            .unwrap();
    assert!(est.last_report().is_none() && est.output_report(0).is_none());
    let mut phi = [0.1; 19];
    phi[18] = 1.0;
    // v(k−2) of joint 5 (group 2) is NaN: outputs 3..6 skip, 0..3 update.
    phi[4] = f64::NAN;
    let r = est.update(&phi, &[0.1; 6]).unwrap();
    assert_eq!(
        r,
        UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index: 4 })
    );
    assert_eq!(est.last_report().unwrap().status, r);
    let reps: Vec<UpdateReport> = (0..6).map(|i| est.output_report(i).unwrap()).collect();
    assert!(reps[..3].iter().all(|r| r.is_applied()));
    assert!(reps[3..].iter().all(|r| !r.is_applied()));
    // Skips are reported with the index in the full φ, not the subset.
    assert_eq!(
        reps[3].status,
        UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index: 4 })
    );
    assert!(est.prior_residual(0).is_some() && est.prior_residual(3).is_none());
    // Structural zeros cannot be bounded; free parameters can.
    assert!(est.set_bound(6 + 1, 0, ParamBound::FREE).is_err()); // u_1 in output 0
    est.set_bound(6, 0, ParamBound::at_least(0.2)).unwrap(); // b⁰ of joint 1
    assert_eq!(est.parameter(6, 0), Some(0.2));
    // Bad construction.
    let bad = StructuredRls::new(
        19,
        vec![(
            vec![0, 0, 1, 2, 3, 4],
            FixedRls::<6>::from_array(0.9, [0.0; 6], 1.0, Guards::default()).unwrap(),
        )],
    );
    assert!(matches!(bad, Err(EstimationError::InvalidSetting { .. })));
    let bad = StructuredRls::new(
        5,
        vec![(
            koivo_guo_block_selection(0).unwrap().to_vec(),
            FixedRls::<6>::from_array(0.9, [0.0; 6], 1.0, Guards::default()).unwrap(),
        )],
    );
    assert!(matches!(bad, Err(EstimationError::IndexOutOfRange { .. })));
    assert!(koivo_guo_block_selection(6).is_none());
}

#[test]
fn batch_errors() {
    assert!(matches!(
        BatchLeastSquares::new(0, 1),
        Err(EstimationError::DimensionMismatch { .. })
    ));
    let mut b = BatchLeastSquares::new(3, 1).unwrap();
    assert!(matches!(
        b.push(&[1.0, 2.0], &[1.0]),
        Err(EstimationError::DimensionMismatch { .. })
    ));
    b.push(&[1.0, 2.0, 3.0], &[1.0]).unwrap();
    assert!(matches!(
        b.push(&[1.0, f64::NAN, 3.0], &[1.0]),
        Err(EstimationError::NonFiniteData { row: 1, col: 1 })
    ));
    assert!(matches!(
        b.solve(BatchOptions::default()),
        Err(EstimationError::Underdetermined { rows: 1, cols: 3 })
    ));
    // Collinear columns: ill-conditioned for both solvers.
    let mut b = BatchLeastSquares::new(2, 1).unwrap();
    for k in 0..50 {
        let x = k as f64 * 0.1;
        b.push(&[x, 2.0 * x], &[x]).unwrap();
    }
    for method in [BatchMethod::Qr, BatchMethod::NormalEquations] {
        assert!(matches!(
            b.solve(BatchOptions {
                method,
                ..BatchOptions::default()
            }),
            Err(EstimationError::IllConditioned { .. })
        ));
    }
    // Moderately conditioned (cond(Φ) ~ 1e4): QR accepts, the normal
    // equations (cond ~ 1e8) are rejected with a tighter limit.
    let mut b = BatchLeastSquares::new(2, 1).unwrap();
    for k in 0..50 {
        let x = (k as f64 * 0.37).sin();
        b.push(&[x, x + 1e-4 * (k as f64 * 1.3).cos()], &[x]).unwrap();
    }
    let opts = BatchOptions {
        max_condition: 1e6,
        ..BatchOptions::default()
    };
    let qr = b.solve(opts).unwrap();
    assert!(qr.condition > 1e3 && qr.condition < 1e6, "{}", qr.condition);
    let ne = b.solve(BatchOptions {
        method: BatchMethod::NormalEquations,
        ..opts
    });
    assert!(matches!(ne, Err(EstimationError::IllConditioned { .. })));
    assert!(matches!(
        BatchLeastSquares::from_rows(2, 1, vec![1.0; 5], vec![1.0; 2]),
        Err(EstimationError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        BatchLeastSquares::from_rows(2, 1, vec![1.0; 4], vec![1.0, f64::NAN]),
        Err(EstimationError::NonFiniteData {
            row: 1,
            col: usize::MAX
        })
    ));
}

#[test]
fn covariance_reset_policies_fire() {
    let g = Guards::default().with_reset(ResetPolicy {
        every: Some(10),
        ..ResetPolicy::default()
    });
    let mut est = FixedRls::<2>::from_array(0.99, [0.0; 2], 100.0, g).unwrap();
    let mut resets = 0;
    for k in 0..100 {
        est.update(&[1.0, (k as f64).sin()], 1.0).unwrap();
        resets += est.last_report().unwrap().covariance_reset as u32;
    }
    assert_eq!(resets, 10);
    let g = Guards::default().with_reset(ResetPolicy {
        prior_residual_above: Some(5.0),
        ..ResetPolicy::default()
    });
    let mut est = FixedUdRls::<2>::from_array(0.99, [0.0; 2], 100.0, g).unwrap();
    for k in 0..100 {
        est.update(&[1.0, (k as f64).sin()], 1.0).unwrap();
    }
    assert!(est.covariance_trace() < 1.0);
    est.update(&[1.0, 0.5], 100.0).unwrap();
    assert!(est.last_report().unwrap().covariance_reset);
    assert_eq!(est.covariance_trace(), 200.0);
}

/// A skipped sample leaves θ̂ and P bit-identical, in every form and size.
fn skip_is_a_no_op<E: RecursiveEstimator + EstimatorDiagnostics>(mut est: E) {
    for k in 0..20 {
        let x = k as f64;
        est.update(&[x.sin(), x.cos(), 1.0], 0.3 * x.sin()).unwrap();
    }
    let theta = est.parameters().to_vec();
    let cov: Vec<f64> = (0..9)
        .map(|i| est.covariance_entry(i / 3, i % 3).unwrap())
        .collect();
    let bad: [(&[f64], f64); 3] = [
        (&[f64::NAN, 0.0, 1.0], 1.0),
        (&[0.0, f64::INFINITY, 1.0], 1.0),
        (&[0.0, 0.0, 1.0], f64::NAN),
    ];
    for (phi, y) in bad {
        let rep = est.update(phi, y).unwrap();
        assert!(!rep.is_applied());
        assert_eq!(est.parameters(), &theta[..]);
        let now: Vec<f64> = (0..9)
            .map(|i| est.covariance_entry(i / 3, i % 3).unwrap())
            .collect();
        assert_eq!(now, cov);
    }
    assert_eq!(est.stats().skipped_non_finite, 3);
    assert_eq!(est.covariance_entry(3, 0), None);
}

#[test]
fn skipped_samples_leave_state_bit_identical() {
    use armctl_estimation::DynUdRls;
    for g in [Guards::default(), Guards::none(), Guards::directional()] {
        skip_is_a_no_op(FixedRls::<3>::from_array(0.95, [0.0; 3], 1e4, g).unwrap());
        skip_is_a_no_op(FixedUdRls::<3>::from_array(0.95, [0.0; 3], 1e4, g).unwrap());
        skip_is_a_no_op(DynRls::from_slice(0.95, &[0.0; 3], 1e4, g).unwrap());
        skip_is_a_no_op(DynUdRls::from_slice(0.95, &[0.0; 3], 1e4, g).unwrap());
    }
}
