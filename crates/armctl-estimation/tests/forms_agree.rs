//! The UD and covariance forms implement the same update: they agree to
//! 1e-10 on well-conditioned data, for every forgetting mode and guard.

use armctl_estimation::{FixedRls, FixedUdRls, Forgetting, Guards, RecursiveEstimator, TraceCeiling};
use proptest::prelude::*;

fn run(guards: Guards, mu: f64, seed: u64, steps: usize, sparse: bool, expect_ceiling: bool) -> f64 {
    let mut a = FixedRls::<5>::from_array(mu, [0.5; 5], 100.0, guards).unwrap();
    let mut b = FixedUdRls::<5>::from_array(mu, [0.5; 5], 100.0, guards).unwrap();
    let mut rng = armctl_rng::Rng::seed_from_u64(seed);
    let mut rnd = move || rng.uniform_in(-1.0, 1.0);
    let truth = [0.3, -1.2, 0.7, 2.0, -0.4];
    let mut worst: f64 = 0.0;
    for k in 0..steps {
        let mut phi = [0.0; 5];
        for (i, p) in phi.iter_mut().enumerate() {
            // With `sparse`, excite only some directions part of the time so
            // the ceiling and directional forgetting are exercised.
            *p = if sparse && (k / 20) % 2 == 1 && i > 1 {
                0.0
            } else {
                rnd()
            };
        }
        let y = truth.iter().zip(phi).map(|(t, p)| t * p).sum::<f64>() + 0.01 * rnd();
        assert_eq!(a.update(&phi, y).unwrap(), b.update(&phi, y).unwrap());
        let (ra, rb) = (a.last_report().unwrap(), b.last_report().unwrap());
        assert_eq!(ra.status, rb.status);
        assert_eq!(ra.ceiling_active, rb.ceiling_active, "step {k}");
        for (x, z) in a.parameters().iter().zip(b.parameters()) {
            worst = worst.max((x - z).abs() / (1.0 + x.abs()));
        }
        for i in 0..5 {
            for j in 0..5 {
                let pa = a.covariance_entry(i, j).unwrap();
                let pb = b.covariance_entry(i, j).unwrap();
                worst = worst.max((pa - pb).abs() / (1.0 + a.covariance_entry(i, i).unwrap()));
            }
        }
    }
    if expect_ceiling {
        assert!(a.stats().ceiling_hits > 0, "the ceiling was never exercised");
    }
    worst
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn ud_and_covariance_forms_agree(seed in any::<u64>(), mu in 0.9f64..1.0, mode in 0usize..4) {
        let guards = match mode {
            0 => Guards::none(),
            1 => Guards::default(),
            2 => Guards::directional(),
            _ => Guards::default()
                .with_forgetting(Forgetting::Directional)
                .with_trace_ceiling(TraceCeiling::Absolute(50.0)),
        };
        let worst = run(guards, mu, seed, 300, mode >= 1, mode == 3);
        prop_assert!(worst < 1e-10, "max relative difference {worst:e}");
    }
}
