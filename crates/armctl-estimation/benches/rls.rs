//! Update time of the recursive estimators, reported as ratios to a peer
//! measured in the same run: the textbook three-line update of Koivo–Guo
//! (11)–(12) written with nalgebra fixed-size operators (no guards, no
//! checks, no report).
//!
//! Run: `cargo bench -p armctl-estimation --bench rls`
//!
//! * SISO joint model (22), p = 4: fixed and dynamic size, covariance and
//!   UD forms, default guards, paper-literal guards, directional forgetting.
//! * Block model (28), 19 regressors, 6 outputs, 36 free parameters:
//!   structured (6 × p = 6) in both forms, and the unstructured shared-P
//!   19 × 6 estimator for comparison.
//!
//! The peers run first in each group and again last, so drift during the
//! run shows as a difference between the two peer rows. Instruction counts
//! of the same work: `benches/rls_count.rs`.

mod common;

use std::hint::black_box;

use armctl_estimation::{MultiOutputEstimator, RecursiveEstimator};
use common::{block_data, data, Textbook, TextbookBlock, RING, TH0};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::SVector;

/// Benchmarks `step(k)` cycling over the data ring.
fn bench_ring(c: &mut Criterion, name: &str, mut step: impl FnMut(usize)) {
    let mut k = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % RING;
            step(k);
        })
    });
}

fn bench_siso<E: RecursiveEstimator>(c: &mut Criterion, name: &str, mut est: E) {
    let (phi, y) = data(4, 1);
    bench_ring(c, &format!("siso_p4/{name}"), |k| {
        black_box(est.update(black_box(&phi[4 * k..4 * k + 4]), y[k]).unwrap());
        black_box(&est);
    });
}

fn siso_peer(c: &mut Criterion, name: &str) {
    let (phi, y) = data(4, 1);
    let mut peer = Textbook::<4>::new(TH0, 1e4, 0.95);
    bench_ring(c, &format!("siso_p4/{name}"), |k| {
        peer.update(
            SVector::from_column_slice(black_box(&phi[4 * k..4 * k + 4])),
            y[k],
        );
        black_box(&peer.theta);
    });
}

fn bench_block<E: MultiOutputEstimator>(c: &mut Criterion, name: &str, mut est: E) {
    let (phi, y) = block_data();
    bench_ring(c, &format!("block_19x6/{name}"), |k| {
        let targets = &y[6 * k..6 * k + 6];
        black_box(est.update(black_box(&phi[19 * k..19 * k + 19]), targets).unwrap());
        black_box(&est);
    });
}

fn block_peer(c: &mut Criterion, name: &str) {
    let (phi, y) = block_data();
    let mut peer = TextbookBlock::new();
    bench_ring(c, &format!("block_19x6/{name}"), |k| {
        peer.update(black_box(&phi[19 * k..19 * k + 19]), &y[6 * k..6 * k + 6]);
        black_box(&peer.est);
    });
}

fn siso(c: &mut Criterion) {
    siso_peer(c, "textbook_nalgebra_peer");
    macro_rules! run {
        ($name:expr, $est:expr) => {
            bench_siso(c, $name, $est)
        };
    }
    siso_cases!(run);
    siso_peer(c, "textbook_nalgebra_peer_again");
}

fn block(c: &mut Criterion) {
    block_peer(c, "textbook_nalgebra_peer");
    macro_rules! run {
        ($name:expr, $est:expr) => {
            bench_block(c, $name, $est)
        };
    }
    block_cases!(run);
    block_peer(c, "textbook_nalgebra_peer_again");
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(50)
}

criterion_group! { name = benches; config = config(); targets = siso, block }
criterion_main!(benches);
