//! Vector-output samples on `Rls` (`update_rows`): one sample of q rows equals the closed-form
//! exponentially weighted least squares with the weight shared by the
//! sample's rows (forgetting once per sample), in both covariance forms;
//! q = 1 is the single-output estimator; bad data skips the whole sample;
//! the covariance-scaled step; no allocation per sample.

use armctl_test_support::{count_allocations, CountingAllocator};

use armctl_estimation::{
    DynRls, DynUdRls, FixedRls, Guards, ParamBound, RecursiveEstimator, SkipReason, UpdateStatus,
};
use nalgebra::{DMatrix, DVector};

// only this thread's allocations inside `count_allocations` count (a global
// counter saw the other tests of this binary allocate in parallel)
#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

use armctl_rng::SplitMix64 as Rng;

/// θ̂(N) = argmin Σ_k μ^(N−1−k) ‖y_k − Y_k θ‖² + μ^N (θ − θ₀)ᵀ P₀⁻¹ (θ − θ₀).
fn weighted_ls(samples: &[Sample], mu: f64, theta0: &DVector<f64>, p0: f64) -> DVector<f64> {
    let p = theta0.len();
    let n = samples.len();
    let mut a = DMatrix::identity(p, p) * (mu.powi(n as i32) / p0);
    let mut b = theta0 * (mu.powi(n as i32) / p0);
    for (k, (y, t, _)) in samples.iter().enumerate() {
        let w = mu.powi((n - 1 - k) as i32);
        a += y.transpose() * y * w;
        b += y.transpose() * t * w;
    }
    a.cholesky().unwrap().solve(&b)
}

/// Y (q × p), y, and Y row-major (the layout `update_rows` takes).
type Sample = (DMatrix<f64>, DVector<f64>, Vec<f64>);

fn samples(count: usize, q: usize, p: usize, seed: u64) -> Vec<Sample> {
    let mut rng = Rng::new(seed);
    let truth: Vec<f64> = (0..p).map(|j| 0.5 + j as f64 * 0.25).collect();
    (0..count)
        .map(|_| {
            let y = DMatrix::from_fn(q, p, |_, _| rng.uniform_in(-1.0, 1.0));
            let t = &y * DVector::from_column_slice(&truth)
                + DVector::from_fn(q, |_, _| rng.uniform_in(-0.05, 0.05));
            let rows = y.transpose().as_slice().to_vec();
            (y, t, rows)
        })
        .collect()
}

#[test]
fn a_sample_of_q_rows_is_weighted_least_squares_with_one_weight_per_sample() {
    let (p, q, mu, p0) = (5, 3, 0.97, 100.0);
    let data = samples(60, q, p, 1);
    let theta0 = DVector::from_element(p, 0.1);
    let want = weighted_ls(&data, mu, &theta0, p0);
    let guards = Guards::none();
    let mut cov = DynRls::new(mu, theta0.clone(), p0, guards).unwrap();
    let mut ud = DynUdRls::new(mu, theta0.clone(), p0, guards).unwrap();
    for (_, t, rows) in &data {
        assert!(cov.update_rows(rows, t.as_slice()).unwrap().is_applied());
        assert!(ud.update_rows(rows, t.as_slice()).unwrap().is_applied());
    }
    for est in [cov.parameters(), ud.parameters()] {
        let err = (DVector::from_column_slice(est) - &want).amax();
        assert!(err < 1e-10, "{err:e}");
    }
    // Forgetting per row instead would weight the sample's rows differently:
    // the estimate differs from the per-sample closed form.
    let mut rowwise = DynRls::new(mu, theta0.clone(), p0, Guards::none()).unwrap();
    for (y, t, _) in &data {
        for i in 0..q {
            let row: Vec<f64> = y.row(i).iter().copied().collect();
            rowwise.update(&row, t[i]).unwrap();
        }
    }
    let err = (DVector::from_column_slice(rowwise.parameters()) - &want).amax();
    assert!(err > 1e-6, "row-wise forgetting should not match ({err:e})");
}

#[test]
fn one_row_is_the_single_output_estimator() {
    let data = samples(40, 1, 4, 2);
    let theta0 = [0.0; 4];
    let mut single = FixedRls::<4>::from_array(0.95, theta0, 1e3, Guards::default()).unwrap();
    let mut vector = FixedRls::<4>::from_array(0.95, theta0, 1e3, Guards::default()).unwrap();
    for (y, t, rows) in &data {
        single.update(y.as_slice(), t[0]).unwrap();
        vector.update_rows(rows, t.as_slice()).unwrap();
    }
    assert_eq!(single.parameters(), vector.parameters());
}

#[test]
fn bad_data_skips_the_whole_sample_and_sizes_are_checked() {
    let mut est = DynRls::new(1.0, DVector::zeros(3), 10.0, Guards::default()).unwrap();
    let mut y = DMatrix::from_element(2, 3, 1.0);
    y[(1, 2)] = f64::NAN;
    let s = est.update_rows(y.transpose().as_slice(), &[1.0, 2.0]).unwrap();
    assert_eq!(
        s,
        UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index: 2 })
    );
    assert_eq!(est.parameters(), &[0.0; 3]);
    assert_eq!(est.stats().applied, 0);
    let y = DMatrix::from_element(2, 3, 1.0);
    let s = est.update_rows(y.as_slice(), &[1.0, f64::INFINITY]).unwrap();
    assert_eq!(
        s,
        UpdateStatus::Skipped(SkipReason::NonFiniteTarget { output: 1 })
    );
    assert!(est.update_rows(y.as_slice(), &[1.0]).is_err());
    let mut out = [0.0; 2];
    est.predict_rows_into(y.as_slice(), &mut out).unwrap();
    assert_eq!(out, [0.0, 0.0]);
    est.set_bound(0, ParamBound::at_least(0.5)).unwrap();
    assert_eq!(est.parameters()[0], 0.5);
    est.reset();
    assert_eq!(est.parameters(), &[0.5, 0.0, 0.0]);
}

#[test]
fn step_along_covariance_is_theta_plus_gain_p_d() {
    let data = samples(10, 2, 3, 4);
    let mut est = DynRls::new(1.0, DVector::zeros(3), 10.0, Guards::none()).unwrap();
    for (_, t, rows) in &data {
        est.update_rows(rows, t.as_slice()).unwrap();
    }
    let before = DVector::from_column_slice(est.parameters());
    let p = DMatrix::from_fn(3, 3, |i, j| est.covariance_entry(i, j).unwrap());
    let d = DVector::from_column_slice(&[0.3, -1.0, 2.0]);
    est.step_along_covariance(d.as_slice(), -0.1).unwrap();
    let want = &before - 0.1 * &p * &d;
    assert!((DVector::from_column_slice(est.parameters()) - want).amax() < 1e-14);
    assert!(est.step_along_covariance(&[0.0; 2], 1.0).is_err());
    assert!(est.step_along_covariance(&[f64::NAN, 0.0, 0.0], 1.0).is_err());
}

#[test]
fn a_sample_allocates_nothing() {
    let data = samples(5, 6, 60, 5);
    let mut est = DynRls::new(0.99, DVector::zeros(60), 1e3, Guards::default()).unwrap();
    let d = vec![0.1; 60];
    let mut out = [0.0; 6];
    let ((), n) = count_allocations(|| {
        for (_, t, rows) in &data {
            est.update_rows(rows, t.as_slice()).unwrap();
            est.step_along_covariance(&d, 1e-3).unwrap();
            est.predict_rows_into(rows, &mut out).unwrap();
        }
    });
    assert_eq!(n, 0);
    assert!(count_allocations(|| std::hint::black_box(vec![1u8; 8])).1 > 0);
}
