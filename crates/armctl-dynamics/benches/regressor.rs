//! Criterion benchmarks of the regressors beside one RNEA on the same states
//! (UR5 and Panda, 256 fixed pseudo-random states drawn like
//! `benches/dynamics.rs`: q ∈ [−3, 3], q̇, q̈ ∈ [−1, 1]). Names are
//! `regressor/robot/kernel`; the target is `torque_regressor` within 2× of
//! `rnea` measured in the same run.

use std::hint::black_box;

use armctl_dynamics::{rnea, slotine_li_regressor, torque_regressor, Model};
use criterion::{criterion_group, criterion_main, Criterion};

const STATES: usize = 256;

use armctl_rng::SplitMix64 as Rng;

fn bench_robot(c: &mut Criterion, label: &str, model: &Model) {
    let n = model.nv();
    let mut r = Rng::new(0x5EED);
    let mut draw = |lo, hi| -> Vec<Vec<f64>> {
        (0..STATES)
            .map(|_| (0..n).map(|_| r.uniform_in(lo, hi)).collect())
            .collect()
    };
    let (q, v, a) = (draw(-3.0, 3.0), draw(-1.0, 1.0), draw(-1.0, 1.0));
    let mut d = model.data();
    let mut k = 0usize;
    let mut next = move || {
        k = (k + 1) & (STATES - 1);
        k
    };
    c.bench_function(&format!("regressor/{label}/rnea"), |b| {
        b.iter(|| {
            let i = next();
            black_box(rnea(model, &mut d, &q[i], &v[i], &a[i]).unwrap()[0])
        })
    });
    c.bench_function(&format!("regressor/{label}/torque_regressor"), |b| {
        b.iter(|| {
            let i = next();
            black_box(torque_regressor(model, &mut d, &q[i], &v[i], &a[i]).unwrap()[(0, 0)])
        })
    });
    c.bench_function(&format!("regressor/{label}/slotine_li_regressor"), |b| {
        b.iter(|| {
            let i = next();
            let j = (i + 1) & (STATES - 1);
            black_box(slotine_li_regressor(model, &mut d, &q[i], &v[i], &v[j], &a[i]).unwrap()[(0, 0)])
        })
    });
}

fn benches(c: &mut Criterion) {
    let dir = env!("CARGO_MANIFEST_DIR");
    let ur5 = Model::from_urdf_file(format!("{dir}/urdf/ur5.urdf")).unwrap();
    let panda = Model::from_urdf_file(format!("{dir}/urdf/panda.urdf")).unwrap();
    bench_robot(c, "ur5", &ur5);
    bench_robot(c, "panda", &panda);
}

criterion_group! {
    name = regressor;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = benches
}
criterion_main!(regressor);
