//! Every per-sample path allocates nothing: a counting global allocator
//! wraps the system one, and each update path (applied, skipped, breakdown,
//! reset, projection, ceiling, directional; every form and size) is run
//! between two reads of the counter.

use armctl_test_support::{count_allocations, CountingAllocator};

use armctl_estimation::{
    DynMultiRls, DynRls, DynUdRls, EstimatorDiagnostics, FixedMultiRls, FixedRls, FixedUdRls, Guards,
    MultiOutputDiagnostics, MultiOutputEstimator, ParamBound, RecursiveEstimator, ResetPolicy, StructuredRls,
    TraceCeiling,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations_during(f: impl FnOnce()) -> usize {
    count_allocations(f).1
}

/// Regressors and targets that drive every branch: rich excitation, zero
/// excitation (ceiling), non-finite regressor and target (skips), a huge
/// residual (reset), a target that pushes a bounded parameter (projection).
fn script(p: usize, k: usize, phi: &mut [f64]) -> f64 {
    for (i, v) in phi.iter_mut().enumerate() {
        *v = (((k * 7 + i * 13) % 17) as f64 - 8.0) / 8.0;
    }
    match k % 10 {
        3 => phi.iter_mut().for_each(|v| *v = 0.0),
        4 => phi[p - 1] = f64::NAN,
        5 => return f64::INFINITY,
        6 => return 1e6,
        _ => {}
    }
    -3.0 * phi[0]
}

fn guard_sets() -> [Guards; 4] {
    let reset = ResetPolicy {
        every: Some(37),
        trace_below: Some(1e-6),
        prior_residual_above: Some(1e3),
        on_breakdown: true,
    };
    [
        Guards::none(),
        Guards::default().with_reset(reset),
        Guards::directional().with_trace_ceiling(TraceCeiling::Absolute(1.0)),
        Guards::default().with_trace_ceiling(TraceCeiling::Absolute(0.5)),
    ]
}

fn exercise<E: RecursiveEstimator + EstimatorDiagnostics>(mut est: E) -> E {
    est.set_bound(0, ParamBound::at_least(0.1)).unwrap();
    let p = est.n_params();
    let mut phi = vec![0.0; p];
    let n = allocations_during(|| {
        for k in 0..200 {
            let y = script(p, k, &mut phi);
            let status = est.update(&phi, y).unwrap();
            std::hint::black_box((status, est.last_report()));
            std::hint::black_box(est.predict(&phi).unwrap());
        }
    });
    assert_eq!(n, 0, "{} allocations in {} updates", n, 200);
    assert!(est.stats().projections > 0);
    assert_eq!(allocations_during(|| est.reset()), 0, "reset allocates");
    assert_eq!(est.stats().applied, 0);
    est
}

fn exercise_multi<E: MultiOutputEstimator + MultiOutputDiagnostics>(mut est: E) {
    let (p, m) = (est.n_regressors(), est.n_outputs());
    let mut phi = vec![0.0; p];
    let mut y = vec![0.0; m];
    let mut pred = vec![0.0; m];
    let n = allocations_during(|| {
        for k in 0..200 {
            let t = script(p, k, &mut phi);
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = t + i as f64;
            }
            std::hint::black_box(est.update(&phi, &y).unwrap());
            std::hint::black_box((est.last_report(), est.prior_residual(m - 1)));
            est.predict_into(&phi, &mut pred).unwrap();
        }
        est.reset();
    });
    assert_eq!(n, 0, "{n} allocations in multi-output updates");
}

#[test]
fn no_update_path_allocates() {
    // The counter itself works.
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(vec![1u8; 16]))),
        1
    );
    let mut breakdowns = 0;
    for g in guard_sets() {
        let th = [0.5, 0.0, 0.0, 0.0];
        exercise(FixedRls::<4>::from_array(0.95, th, 1e4, g).unwrap());
        exercise(FixedUdRls::<4>::from_array(0.95, th, 1e4, g).unwrap());
        exercise(DynRls::from_slice(0.95, &th, 1e4, g).unwrap());
        exercise(DynUdRls::from_slice(0.95, &th, 1e4, g).unwrap());
        exercise_multi(FixedMultiRls::<4, 3>::new(0.95, nalgebra::SMatrix::zeros(), 1e4, g).unwrap());
        exercise_multi(DynMultiRls::new(0.95, nalgebra::DMatrix::zeros(19, 6), 1e4, g).unwrap());
        exercise_multi(
            StructuredRls::koivo_guo_block(|_, th| FixedRls::<6>::from_array(0.95, th, 1e4, g)).unwrap(),
        );
        exercise_multi(
            StructuredRls::koivo_guo_block(|_, th| DynUdRls::from_slice(0.95, &th, 1e4, g)).unwrap(),
        );
    }
    // The breakdown path: the unguarded update overflowing under zero excitation.
    let mut est = FixedRls::<4>::from_array(0.5, [0.0; 4], 1e4, Guards::none()).unwrap();
    let n = allocations_during(|| {
        for _ in 0..2000 {
            std::hint::black_box(est.update(&[0.0; 4], 1.0).unwrap());
        }
    });
    assert_eq!(n, 0);
    breakdowns += est.stats().breakdowns;
    let mut ud = FixedUdRls::<4>::from_array(0.5, [0.0; 4], 1e4, Guards::none()).unwrap();
    let n = allocations_during(|| {
        for _ in 0..2000 {
            std::hint::black_box(ud.update(&[0.0; 4], 1.0).unwrap());
        }
    });
    assert_eq!(n, 0);
    breakdowns += ud.stats().breakdowns;
    assert!(breakdowns > 0, "the breakdown path was not exercised");
}
