//! Update time of the recursive estimators, reported as ratios to a peer
//! measured in the same run: the textbook three-line update of Koivo–Guo
//! (11)–(12) written with nalgebra fixed-size operators (no guards, no
//! checks).
//!
//! Run: `cargo bench -p armctl-estimation --bench rls`
//!
//! * SISO joint model (22), p = 4: fixed and dynamic size, covariance and
//!   UD forms, default guards, paper-literal guards, directional forgetting.
//! * Block model (28), 19 regressors, 6 outputs, 36 free parameters:
//!   structured (6 × p = 6) in both forms, and the unstructured shared-P
//!   19 × 6 estimator for comparison.

use std::hint::black_box;

use armctl_estimation::{
    DynMultiRls, DynRls, DynUdRls, FixedRls, FixedUdRls, Guards, MultiOutputEstimator, RecursiveEstimator,
    StructuredRls,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{SMatrix, SVector};

const RING: usize = 1024;

/// Deterministic persistently exciting data ring (xorshift64*).
fn data(p: usize, m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut s = 0x1983_u64;
    let mut u = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let phi: Vec<f64> = (0..RING * p).map(|_| u()).collect();
    let y: Vec<f64> = (0..RING * m).map(|_| u()).collect();
    (phi, y)
}

fn bench_siso<E: RecursiveEstimator>(c: &mut Criterion, name: &str, mut est: E) {
    let (phi, y) = data(4, 1);
    let mut k = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % RING;
            black_box(est.update(black_box(&phi[4 * k..4 * k + 4]), y[k]).unwrap());
        })
    });
}

fn siso(c: &mut Criterion) {
    let th0 = [1.0, 0.0, 0.0, 0.0];
    // Peer: the textbook update with nalgebra operators.
    {
        let (phi, y) = data(4, 1);
        let mut theta = SVector::<f64, 4>::from(th0);
        let mut p = SMatrix::<f64, 4, 4>::identity() * 1e4;
        let mu = 0.95;
        let mut k = 0;
        c.bench_function("siso_p4/textbook_nalgebra_peer", |b| {
            b.iter(|| {
                k = (k + 1) % RING;
                let f = SVector::<f64, 4>::from_column_slice(black_box(&phi[4 * k..4 * k + 4]));
                let e = y[k] - theta.dot(&f);
                let g = p * f;
                p = (p - g * g.transpose() / (mu + f.dot(&g))) / mu;
                theta += p * f * e;
                black_box(&theta);
            })
        });
    }
    let g = Guards::default();
    bench_siso(
        c,
        "siso_p4/fixed_cov_default",
        FixedRls::<4>::from_array(0.95, th0, 1e4, g).unwrap(),
    );
    bench_siso(
        c,
        "siso_p4/fixed_cov_literal",
        FixedRls::<4>::from_array(0.95, th0, 1e4, Guards::none()).unwrap(),
    );
    bench_siso(
        c,
        "siso_p4/fixed_cov_directional",
        FixedRls::<4>::from_array(0.95, th0, 1e4, Guards::directional()).unwrap(),
    );
    bench_siso(
        c,
        "siso_p4/fixed_ud_default",
        FixedUdRls::<4>::from_array(0.95, th0, 1e4, g).unwrap(),
    );
    bench_siso(
        c,
        "siso_p4/fixed_ud_directional",
        FixedUdRls::<4>::from_array(0.95, th0, 1e4, Guards::directional()).unwrap(),
    );
    bench_siso(
        c,
        "siso_p4/dyn_cov_default",
        DynRls::from_slice(0.95, &th0, 1e4, g).unwrap(),
    );
    bench_siso(
        c,
        "siso_p4/dyn_ud_default",
        DynUdRls::from_slice(0.95, &th0, 1e4, g).unwrap(),
    );
}

fn bench_block<E: MultiOutputEstimator>(c: &mut Criterion, name: &str, mut est: E) {
    let (mut phi, y) = data(19, 6);
    for k in 0..RING {
        phi[19 * k + 18] = 1.0;
    }
    let mut k = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % RING;
            black_box(
                est.update(black_box(&phi[19 * k..19 * k + 19]), &y[6 * k..6 * k + 6])
                    .unwrap(),
            );
        })
    });
}

fn block(c: &mut Criterion) {
    // Peer: six textbook p = 6 updates (Koivo–Guo (11)–(12) with nalgebra
    // operators) on the selected regressor entries.
    {
        let (mut phi, y) = data(19, 6);
        for k in 0..RING {
            phi[19 * k + 18] = 1.0;
        }
        let sel: Vec<[usize; 6]> = (0..6)
            .map(|i| armctl_estimation::koivo_guo_block_selection(i).unwrap())
            .collect();
        let mut theta = [SVector::<f64, 6>::zeros(); 6];
        let mut p = [SMatrix::<f64, 6, 6>::identity() * 1e4; 6];
        let mu = 0.95;
        let mut k = 0;
        c.bench_function("block_19x6/textbook_nalgebra_peer", |b| {
            b.iter(|| {
                k = (k + 1) % RING;
                let row = black_box(&phi[19 * k..19 * k + 19]);
                for i in 0..6 {
                    let f = SVector::<f64, 6>::from_fn(|j, _| row[sel[i][j]]);
                    let e = y[6 * k + i] - theta[i].dot(&f);
                    let g = p[i] * f;
                    p[i] = (p[i] - g * g.transpose() / (mu + f.dot(&g))) / mu;
                    theta[i] += p[i] * f * e;
                }
                black_box(&theta);
            })
        });
    }
    let g = Guards::default();
    bench_block(
        c,
        "block_19x6/structured_fixed_cov",
        StructuredRls::koivo_guo_block(|_, th| FixedRls::<6>::from_array(0.95, th, 1e4, g)).unwrap(),
    );
    bench_block(
        c,
        "block_19x6/structured_fixed_ud",
        StructuredRls::koivo_guo_block(|_, th| FixedUdRls::<6>::from_array(0.95, th, 1e4, g)).unwrap(),
    );
    bench_block(
        c,
        "block_19x6/structured_dyn_cov",
        StructuredRls::koivo_guo_block(|_, th| DynRls::from_slice(0.95, &th, 1e4, g)).unwrap(),
    );
    bench_block(
        c,
        "block_19x6/unstructured_shared_p_dyn",
        DynMultiRls::new(0.95, nalgebra::DMatrix::zeros(19, 6), 1e4, g).unwrap(),
    );
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(50)
}

criterion_group! { name = benches; config = config(); targets = siso, block }
criterion_main!(benches);
