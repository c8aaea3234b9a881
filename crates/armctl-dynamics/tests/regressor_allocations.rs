//! The regressors run allocation-free on a preallocated `Data` (and, for the
//! `_into` forms, a caller-owned output matrix): a counting global allocator
//! sees no allocation inside them, on every robot of the property tests.

// A global allocator is unsafe by nature; this test binary needs one of its own.
#![allow(unsafe_code)]

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use armctl_dynamics::{
    coriolis_transpose_regressor, coriolis_transpose_regressor_into, momentum_regressor,
    momentum_regressor_into, slotine_li_regressor, slotine_li_regressor_into, torque_regressor,
    torque_regressor_into, JointTerms,
};
use nalgebra::DMatrix;

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCS.load(Ordering::SeqCst);
    let r = f();
    (ALLOCS.load(Ordering::SeqCst) - before, r)
}

#[test]
fn regressors_do_not_allocate() {
    for m in common::robots() {
        let n = m.nv();
        let mut d = m.data();
        let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.7).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        let terms = JointTerms::ALL;
        let mut out = DMatrix::zeros(3 * n, terms.columns(&m));
        let checks = [
            (
                "torque_regressor",
                count(|| torque_regressor(&m, &mut d, &q, &qd, &qdd).map(|_| ())),
            ),
            (
                "slotine_li_regressor",
                count(|| slotine_li_regressor(&m, &mut d, &q, &qd, &qdd, &qd).map(|_| ())),
            ),
            (
                "torque_regressor_into",
                count(|| torque_regressor_into(&m, &mut d, &q, &qd, &qdd, terms, out.rows_mut(n, n))),
            ),
            (
                "slotine_li_regressor_into",
                count(|| {
                    slotine_li_regressor_into(&m, &mut d, &q, &qd, &qdd, &qd, terms, out.rows_mut(0, n))
                }),
            ),
            (
                "momentum_regressor",
                count(|| momentum_regressor(&m, &mut d, &q, &qd).map(|_| ())),
            ),
            (
                "coriolis_transpose_regressor",
                count(|| coriolis_transpose_regressor(&m, &mut d, &q, &qd).map(|_| ())),
            ),
            (
                "momentum_regressor_into",
                count(|| momentum_regressor_into(&m, &mut d, &q, &qd, terms, out.rows_mut(0, n))),
            ),
            (
                "coriolis_transpose_regressor_into",
                count(|| coriolis_transpose_regressor_into(&m, &mut d, &q, &qd, terms, out.rows_mut(0, n))),
            ),
        ];
        for (name, (allocs, result)) in checks {
            result.unwrap();
            assert_eq!(allocs, 0, "{name} allocated {allocs} times on {}", m.name());
        }
    }
    let (n, v) = count(|| vec![1u8; 16]);
    assert!(n >= 1 && v.len() == 16);
}
