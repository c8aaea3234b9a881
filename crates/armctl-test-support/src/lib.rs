//! Dev-only support for armctl's test suites (`publish = false`): the
//! counting global allocator behind every "this per-sample path allocates
//! nothing" test, written once instead of once per test binary.
//!
//! Rust allows one `#[global_allocator]` per binary, so each test binary
//! still names it — one line — and measures with [`count_allocations`]:
//!
//! ```
//! use armctl_test_support::{count_allocations, CountingAllocator};
//!
//! #[global_allocator]
//! static GLOBAL: CountingAllocator = CountingAllocator;
//!
//! fn main() {
//!     let (sum, n) = count_allocations(|| (1..=10).sum::<u32>());
//!     assert_eq!((sum, n), (55, 0));
//!     let (v, n) = count_allocations(|| vec![1u8; 64]);
//!     assert!(v.len() == 64 && n == 1);
//! }
//! ```
//!
//! Only the measuring thread's allocations inside [`count_allocations`]
//! count: the test harness and the other tests allocate on their own
//! threads at unpredictable times, which made global counters flaky under
//! load. (Without the allocator installed, nothing is counted and every
//! count is 0 — so each suite keeps a test that the counter sees an
//! allocation.)

// A global allocator is unsafe by definition; this is the one place.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting the allocations (and reallocations) of a
/// thread while it is inside [`count_allocations`].
#[derive(Debug, Clone, Copy, Default)]
pub struct CountingAllocator;

thread_local! {
    /// Nesting depth of `count_allocations` on this thread (0 = not counting).
    static DEPTH: Cell<u32> = const { Cell::new(0) };
    /// Allocations this thread made while counting.
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // `try_with`: the allocator also runs while thread-locals are torn down.
    if DEPTH.try_with(Cell::get).unwrap_or(0) > 0 {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }
}

// SAFETY: every call is forwarded unchanged to `System`; the bookkeeping
// touches only const-initialised thread-locals (which never allocate).
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Runs `f` and returns its result with the number of allocations it made
/// on this thread (0 unless [`CountingAllocator`] is the global allocator).
pub fn count_allocations<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = COUNT.with(Cell::get);
    DEPTH.with(|d| d.set(d.get() + 1));
    let r = f();
    DEPTH.with(|d| d.set(d.get() - 1));
    (r, COUNT.with(Cell::get) - before)
}
