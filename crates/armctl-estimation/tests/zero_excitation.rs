//! Koivo–Guo's known hazard: with μ = 0.95 and no excitation, the literal
//! update (12) grows P like μ⁻ᵏ until it overflows. The default guards keep P
//! bounded, symmetric and positive definite for 10⁶ samples; the unguarded
//! form is shown to blow up (documented behaviour) and to report it.

mod common;

use armctl_estimation::{
    EstimatorDiagnostics, FixedRls, FixedUdRls, Guards, RecursiveEstimator, SkipReason, UpdateStatus,
};
use common::is_spd;

const MU: f64 = 0.95;
const P0: f64 = 1e4;
const STEPS: usize = 1_000_000;

/// Two "no excitation" regressors: φ = 0, and a joint at rest under a
/// constant input (φ = [0, u, u, 1], one direction only).
const AT_REST: [[f64; 4]; 2] = [[0.0; 4], [0.0, 2.0, 2.0, 1.0]];

fn check_bounded<E: RecursiveEstimator + EstimatorDiagnostics>(mut est: E, phi: [f64; 4], y: f64) {
    let ceiling = 4.0 * P0;
    for k in 0..STEPS {
        let status = est.update(&phi, y).unwrap();
        assert!(status.is_applied(), "step {k}: {status:?}");
        if k % 50_000 == 0 || k == STEPS - 1 {
            let tr = est.covariance_trace();
            assert!(
                tr.is_finite() && tr <= ceiling * (1.0 + 1e-9),
                "step {k}: trace {tr}"
            );
            assert!(
                is_spd(4, |i, j| est.covariance_entry(i, j).unwrap()),
                "step {k}: P not symmetric positive definite"
            );
        }
    }
    assert!(est.parameters().iter().all(|v| v.is_finite()));
    assert_eq!(est.stats().breakdowns, 0);
    assert_eq!(est.stats().applied, STEPS as u64);
}

#[test]
fn default_guards_keep_p_bounded_spd_for_a_million_idle_samples() {
    for phi in AT_REST {
        let th0 = [1.0, 0.0, 0.0, 0.0];
        check_bounded(
            FixedRls::<4>::from_array(MU, th0, P0, Guards::default()).unwrap(),
            phi,
            0.5,
        );
        check_bounded(
            FixedUdRls::<4>::from_array(MU, th0, P0, Guards::default()).unwrap(),
            phi,
            0.5,
        );
        check_bounded(
            FixedRls::<4>::from_array(MU, th0, P0, Guards::directional()).unwrap(),
            phi,
            0.5,
        );
        check_bounded(
            FixedUdRls::<4>::from_array(MU, th0, P0, Guards::directional()).unwrap(),
            phi,
            0.5,
        );
    }
}

/// The unguarded (paper-literal) update: tr P(k) = tr P(0) μ⁻ᵏ exactly while
/// it is representable, then the overflow is detected and every further
/// sample is refused with `NumericalBreakdown`; θ̂ never becomes NaN.
fn check_blow_up<E: RecursiveEstimator + EstimatorDiagnostics>(mut est: E) {
    let tr0 = est.covariance_trace();
    // tr P(0) μ⁻ᵏ = 4e4 μ⁻ᵏ exceeds f64::MAX ≈ 1.8e308 after
    // ln(1.8e308 / 4e4) / ln(1/0.95) ≈ 13 631 samples.
    let expected = ((f64::MAX / tr0).ln() / (1.0 / MU).ln()).floor() as usize;
    let mut first_breakdown = None;
    let mut frozen: Option<(f64, Vec<f64>)> = None;
    for k in 1..=20_000usize {
        let status = est.update(&[0.0; 4], 0.5).unwrap();
        let rep = est.last_report().unwrap();
        assert_eq!(rep.status, status);
        match status {
            UpdateStatus::Applied => {
                assert!(first_breakdown.is_none(), "applied after breakdown at {k}");
                if k % 1000 == 0 {
                    let tr = est.covariance_trace();
                    let model = tr0 * MU.powi(-(k as i32));
                    assert!((tr / model - 1.0).abs() < 1e-9, "k = {k}: {tr:e} vs {model:e}");
                }
            }
            UpdateStatus::Skipped(SkipReason::NumericalBreakdown) => {
                first_breakdown.get_or_insert(k);
                assert!(!rep.covariance_reset);
                // A refused sample leaves the state exactly as it was.
                let state = (est.covariance_trace(), est.parameters().to_vec());
                frozen.get_or_insert_with(|| state.clone());
                assert_eq!(frozen.as_ref(), Some(&state));
            }
            other => panic!("unexpected {other:?}"),
        }
    }
    let k = first_breakdown.expect("the unguarded update must blow up");
    assert!(
        k.abs_diff(expected) <= 2,
        "overflow at {k}, expected ≈ {expected}"
    );
    // At 16 ms per sample that is under four minutes.
    assert!(k as f64 * 0.016 < 240.0);
    assert!(est.covariance_trace() > 1e300);
    assert!(est.parameters().iter().all(|v| v.is_finite()));
    assert_eq!(est.stats().breakdowns, (20_000 - k + 1) as u64);
}

#[test]
fn unguarded_update_blows_up_like_mu_to_the_minus_k() {
    let th0 = [1.0, 0.0, 0.0, 0.0];
    check_blow_up(FixedRls::<4>::from_array(MU, th0, P0, Guards::none()).unwrap());
    check_blow_up(FixedUdRls::<4>::from_array(MU, th0, P0, Guards::none()).unwrap());
}

/// With resetting on breakdown but no ceiling, the estimator survives by
/// resetting P to P(0) at each overflow.
#[test]
fn reset_on_breakdown_recovers() {
    let mut g = Guards::none();
    g.reset.on_breakdown = true;
    let mut est = FixedRls::<4>::from_array(MU, [1.0, 0.0, 0.0, 0.0], P0, g).unwrap();
    let mut resets = 0;
    for _ in 0..30_000 {
        est.update(&[0.0; 4], 0.5).unwrap();
        resets += est.last_report().unwrap().covariance_reset as u32;
    }
    assert_eq!(resets, 2);
    assert!(est.covariance_trace().is_finite());
}
