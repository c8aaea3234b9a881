//! Criterion benchmarks of the kernels on UR5 and Panda, per call, cycling
//! over 256 fixed pseudo-random states (q ∈ [−3, 3], q̇, q̈, τ ∈ [−1, 1], as
//! the Pinocchio peer harness draws them). Names are `robot/kernel`.

use std::hint::black_box;

use armctl_dynamics::{
    aba, coriolis_matrix, crba, forward_kinematics, frame_jacobian, gravity, rnea, Model, ReferenceFrame,
};
use criterion::{criterion_group, criterion_main, Criterion};

const STATES: usize = 256;

struct States {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    a: Vec<Vec<f64>>,
}

fn states(n: usize) -> States {
    let mut r = armctl_rng::SplitMix64::new(0x5EED);
    let mut draw = |lo, hi| -> Vec<Vec<f64>> {
        (0..STATES)
            .map(|_| (0..n).map(|_| r.uniform_in(lo, hi)).collect())
            .collect()
    };
    States {
        q: draw(-3.0, 3.0),
        v: draw(-1.0, 1.0),
        a: draw(-1.0, 1.0),
    }
}

fn bench_robot(c: &mut Criterion, label: &str, model: &Model) {
    let s = states(model.nv());
    let mut d = model.data();
    let tip = model.tip();
    let mut k = 0usize;
    let mut next = move || {
        k = (k + 1) & (STATES - 1);
        k
    };
    c.bench_function(&format!("{label}/rnea"), |b| {
        b.iter(|| {
            let i = next();
            black_box(rnea(model, &mut d, &s.q[i], &s.v[i], &s.a[i]).unwrap()[0])
        })
    });
    c.bench_function(&format!("{label}/crba"), |b| {
        b.iter(|| {
            let i = next();
            black_box(crba(model, &mut d, &s.q[i]).unwrap()[(0, 0)])
        })
    });
    c.bench_function(&format!("{label}/aba"), |b| {
        b.iter(|| {
            let i = next();
            black_box(aba(model, &mut d, &s.q[i], &s.v[i], &s.a[i]).unwrap()[0])
        })
    });
    c.bench_function(&format!("{label}/fk"), |b| {
        b.iter(|| {
            let i = next();
            forward_kinematics(model, &mut d, &s.q[i]).unwrap();
            black_box(d.body_poses[0].translation.x)
        })
    });
    c.bench_function(&format!("{label}/jacobian"), |b| {
        b.iter(|| {
            let i = next();
            black_box(
                frame_jacobian(model, &mut d, &s.q[i], tip, ReferenceFrame::WorldAligned).unwrap()[(0, 0)],
            )
        })
    });
    c.bench_function(&format!("{label}/gravity"), |b| {
        b.iter(|| {
            let i = next();
            black_box(gravity(model, &mut d, &s.q[i]).unwrap()[0])
        })
    });
    c.bench_function(&format!("{label}/coriolis_matrix"), |b| {
        b.iter(|| {
            let i = next();
            black_box(coriolis_matrix(model, &mut d, &s.q[i], &s.v[i]).unwrap()[(0, 0)])
        })
    });
}

fn benches(c: &mut Criterion) {
    // Embedded URDFs (tips tool0 and panda_hand): no source path in the binary.
    let ur5 = armctl_dynamics::robots::ur5();
    let panda = armctl_dynamics::robots::panda();
    bench_robot(c, "ur5", &ur5);
    bench_robot(c, "panda", &panda);
}

criterion_group! {
    name = dynamics;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = benches
}
criterion_main!(dynamics);
