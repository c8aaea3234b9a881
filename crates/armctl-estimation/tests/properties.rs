//! Property tests of the recursive estimators against independent answers:
//! the true parameters of noiseless data, and batch least squares on faer.

mod common;

use armctl_estimation::{
    koivo_guo_block_selection, BatchLeastSquares, BatchMethod, BatchOptions, DynMultiRls, DynRls, DynUdRls,
    FixedRls, FixedUdRls, Guards, MultiOutputEstimator, RecursiveEstimator, StructuredRls,
};
use common::Rng;
use proptest::prelude::*;

/// Feed `n` noiseless samples of y = θᵀφ with i.i.d. uniform regressors.
fn feed_noiseless<E: RecursiveEstimator>(est: &mut E, truth: &[f64], rng: &mut Rng, n: usize) {
    let mut phi = vec![0.0; truth.len()];
    for _ in 0..n {
        for p in phi.iter_mut() {
            *p = rng.uniform();
        }
        let y: f64 = truth.iter().zip(&phi).map(|(a, b)| a * b).sum();
        let rep = est.update(&phi, y).unwrap();
        assert!(rep.is_applied());
    }
}

fn max_err(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Noiseless, persistently exciting data: θ recovered to 1e-9 by every
    /// form and size, with the paper's P(0) = 10⁴ I and θ̂(0) = [1, 0, 0, 0].
    #[test]
    fn noiseless_pe_data_recovers_theta(
        seed in any::<u64>(),
        mu in 0.85f64..0.98,
        truth in prop::array::uniform4(-3.0f64..3.0),
        directional in any::<bool>(),
    ) {
        let g = if directional { Guards::directional() } else { Guards::default() };
        let th0 = [1.0, 0.0, 0.0, 0.0];
        let mut a = FixedRls::<4>::from_array(mu, th0, 1e4, g).unwrap();
        let mut b = FixedUdRls::<4>::from_array(mu, th0, 1e4, g).unwrap();
        let mut c = DynRls::from_slice(mu, &th0, 1e4, g).unwrap();
        let mut d = DynUdRls::from_slice(mu, &th0, 1e4, g).unwrap();
        // Directional forgetting forgets only along φ: with p = 4 random
        // directions the prior decays like (1 − (1 − μ)/4)ᵏ instead of μᵏ.
        let n = if directional { 4000 } else { 1000 };
        feed_noiseless(&mut a, &truth, &mut Rng::new(seed), n);
        feed_noiseless(&mut b, &truth, &mut Rng::new(seed), n);
        feed_noiseless(&mut c, &truth, &mut Rng::new(seed), n);
        feed_noiseless(&mut d, &truth, &mut Rng::new(seed), n);
        for est in [a.parameters(), b.parameters(), c.parameters(), d.parameters()] {
            let e = max_err(est, &truth);
            prop_assert!(e < 1e-9, "error {e:e}");
        }
    }

    /// μ = 1 and a large P(0): RLS equals batch least squares (faer QR and
    /// normal equations) to 1e-8 after N noisy samples.
    #[test]
    fn rls_with_mu_one_equals_batch_ls(
        seed in any::<u64>(),
        p in 2usize..8,
        n in 60usize..300,
    ) {
        let mut rng = Rng::new(seed);
        let truth: Vec<f64> = (0..p).map(|_| 2.0 * rng.uniform()).collect();
        let mut rls = DynRls::from_slice(1.0, &vec![0.0; p], 1e8, Guards::none()).unwrap();
        let mut ud = DynUdRls::from_slice(1.0, &vec![0.0; p], 1e8, Guards::none()).unwrap();
        let mut batch = BatchLeastSquares::new(p, 1).unwrap();
        let mut phi = vec![0.0; p];
        for _ in 0..n {
            for v in phi.iter_mut() { *v = rng.uniform(); }
            let y = truth.iter().zip(&phi).map(|(a, b)| a * b).sum::<f64>() + 0.1 * rng.uniform();
            rls.update(&phi, y).unwrap();
            ud.update(&phi, y).unwrap();
            batch.push(&phi, &[y]).unwrap();
        }
        for method in [BatchMethod::Qr, BatchMethod::NormalEquations] {
            let sol = batch.solve(BatchOptions { method, ..BatchOptions::default() }).unwrap();
            let reference = sol.output(0).unwrap();
            let e1 = max_err(rls.parameters(), reference);
            let e2 = max_err(ud.parameters(), reference);
            prop_assert!(e1 < 1e-8 && e2 < 1e-8, "{method:?}: rls {e1:e}, ud {e2:e}");
        }
    }

    /// With forgetting μ < 1, RLS equals exponentially weighted batch LS.
    #[test]
    fn rls_with_forgetting_equals_weighted_batch_ls(
        seed in any::<u64>(),
        mu in 0.9f64..0.99,
    ) {
        let mut rng = Rng::new(seed);
        let p = 4;
        let truth = [0.9, 0.4, -0.3, 0.2];
        let mut rls = DynRls::from_slice(mu, &[0.0; 4], 1e6, Guards::none()).unwrap();
        let mut batch = BatchLeastSquares::new(p, 1).unwrap();
        let mut phi = [0.0; 4];
        for _ in 0..600 {
            for v in phi.iter_mut() { *v = rng.uniform(); }
            let y = truth.iter().zip(&phi).map(|(a, b)| a * b).sum::<f64>() + 0.1 * rng.uniform();
            rls.update(&phi, y).unwrap();
            batch.push(&phi, &[y]).unwrap();
        }
        let sol = batch.solve(BatchOptions { forgetting: mu, ..BatchOptions::default() }).unwrap();
        let e = max_err(rls.parameters(), sol.output(0).unwrap());
        prop_assert!(e < 1e-8, "error {e:e}");
    }

    /// Shared-P multi-output RLS equals batch LS per output.
    #[test]
    fn multi_output_rls_equals_batch_ls(seed in any::<u64>(), p in 2usize..7, m in 1usize..5) {
        let mut rng = Rng::new(seed);
        let truth: Vec<f64> = (0..p * m).map(|_| rng.uniform()).collect();
        let theta0 = nalgebra::DMatrix::<f64>::zeros(p, m);
        let mut est = DynMultiRls::new(1.0, theta0, 1e8, Guards::none()).unwrap();
        let mut batch = BatchLeastSquares::new(p, m).unwrap();
        let mut phi = vec![0.0; p];
        let mut y = vec![0.0; m];
        for _ in 0..200 {
            for v in phi.iter_mut() { *v = rng.uniform(); }
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = (0..p).map(|j| truth[j + i * p] * phi[j]).sum::<f64>() + 0.05 * rng.uniform();
            }
            est.update(&phi, &y).unwrap();
            batch.push(&phi, &y).unwrap();
        }
        let sol = batch.solve(BatchOptions::default()).unwrap();
        let e = max_err(est.parameters(), &sol.theta);
        prop_assert!(e < 1e-8, "error {e:e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The covariance forms keep P bit-exactly symmetric and positive
    /// definite on random data, for every guard set (no symmetrisation
    /// step is needed).
    #[test]
    fn covariance_form_p_is_exactly_symmetric(seed in any::<u64>(), mu in 0.5f64..1.0, mode in 0usize..3) {
        let g = [Guards::none(), Guards::default(), Guards::directional()][mode];
        let mut rng = Rng::new(seed);
        let mut est = DynRls::from_slice(mu, &[0.0; 5], 1e3, g).unwrap();
        let theta0 = nalgebra::DMatrix::<f64>::zeros(5, 2);
        let mut multi = DynMultiRls::new(mu, theta0, 1e3, g).unwrap();
        let mut phi = [0.0; 5];
        for k in 0..300 {
            for (i, v) in phi.iter_mut().enumerate() {
                // Rank-deficient stretches exercise the unexcited directions.
                *v = if k % 50 > 30 && i > 1 { 0.0 } else { rng.uniform() * 10f64.powi(i as i32 - 2) };
            }
            let y = rng.uniform();
            est.update(&phi, y).unwrap();
            multi.update(&phi, &[y, -y]).unwrap();
        }
        let p = est.covariance();
        prop_assert!(common::is_spd(5, |i, j| p[(i, j)]));
        let q = multi.covariance();
        prop_assert!(common::is_spd(5, |i, j| q[(i, j)]));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// The 19-regressor, 6-output block model (28): structured RLS equals
    /// the structured batch solution, structural zeros are exactly zero and
    /// 36 parameters are estimated.
    #[test]
    fn structured_block_model_equals_structured_batch(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let mut est = StructuredRls::koivo_guo_block(|_, th0| {
            FixedRls::<6>::from_array(1.0, th0, 1e8, Guards::none())
        }).unwrap();
        prop_assert_eq!(est.n_free_parameters(), 36);
        let sels: Vec<[usize; 6]> = (0..6).map(|i| koivo_guo_block_selection(i).unwrap()).collect();
        let mut truth = vec![0.0; 19 * 6];
        for (i, sel) in sels.iter().enumerate() {
            for &j in sel { truth[j + 19 * i] = rng.uniform(); }
        }
        let mut batch = BatchLeastSquares::new(19, 6).unwrap();
        let mut phi = [0.0; 19];
        let mut y = [0.0; 6];
        for _ in 0..300 {
            for v in phi[..18].iter_mut() { *v = rng.uniform(); }
            phi[18] = 1.0;
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = (0..19).map(|j| truth[j + 19 * i] * phi[j]).sum::<f64>() + 0.05 * rng.uniform();
            }
            let rep = est.update(&phi, &y).unwrap();
            prop_assert!(rep.is_applied());
            batch.push(&phi, &y).unwrap();
        }
        let sel_refs: Vec<&[usize]> = sels.iter().map(|s| &s[..]).collect();
        let sol = batch.solve_structured(&sel_refs, BatchOptions::default()).unwrap();
        let e = max_err(est.parameters(), &sol.theta);
        prop_assert!(e < 1e-8, "error {e:e}");
        for (i, sel) in sels.iter().enumerate() {
            for j in 0..19 {
                if !sel.contains(&j) {
                    prop_assert_eq!(est.parameter(j, i), Some(0.0));
                }
            }
        }
    }
}
