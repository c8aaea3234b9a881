//! Instruction-count driver for the estimator updates: the work of
//! `benches/rls.rs` (same data, same estimators, same peers), without
//! criterion, so `valgrind --tool=callgrind` can count it. Load-independent,
//! unlike wall-clock time on a shared machine.
//!
//! ```text
//! cargo bench -p armctl-estimation --bench rls_count --no-run   # prints the binary
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null BINARY CASE CALLS
//! ```
//!
//! Instructions per update = (Ir at CALLS − Ir at 0 calls) / CALLS. `CASE` is
//! one of `peer`, `block_peer` or a case name of `rls.rs` (`fixed_cov_default`,
//! `structured_fixed_cov`, …); `list` prints them. Run without arguments (as
//! `cargo bench` does) it runs every case briefly and checks that each one
//! applied its updates.
//!
//! `BINARY time CASE [BATCHES]` is a development aid for a loaded machine:
//! the fastest of BATCHES (default 3000) batches of 256 updates, in ns per
//! update. Preemption only ever adds time, so the minimum is far steadier
//! than a mean under load; it is not a benchmark (no warm-up statistics, no
//! peer in the same process) — the reported numbers come from `rls.rs`.

mod common;

use std::hint::black_box;

use armctl_estimation::{MultiOutputEstimator, RecursiveEstimator};
use common::{block_data, data, Textbook, TextbookBlock, RING, TH0};
use nalgebra::SVector;

/// `Some(batches)`: time instead of count (see the module docs).
static TIME_BATCHES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();

/// Runs `step(i)` for `calls` steps, or times it in batches.
fn drive(calls: usize, mut step: impl FnMut(usize)) {
    let Some(&batches) = TIME_BATCHES.get() else {
        (0..calls).for_each(step);
        return;
    };
    const BATCH: usize = 256;
    let mut best = f64::INFINITY;
    let mut i = 0;
    for _ in 0..batches {
        let t = std::time::Instant::now();
        for _ in 0..BATCH {
            step(i);
            i += 1;
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    println!(
        "{:.1} ns/update (fastest of {batches} batches of {BATCH})",
        best / BATCH as f64 * 1e9
    );
}

fn run_siso<E: RecursiveEstimator>(mut est: E, calls: usize) {
    let (phi, y) = data(4, 1);
    drive(calls, |i| {
        let k = (i + 1) % RING;
        let s = est.update(black_box(&phi[4 * k..4 * k + 4]), y[k]).unwrap();
        assert!(s.is_applied());
        black_box(&est);
    });
}

fn run_block<E: MultiOutputEstimator>(mut est: E, calls: usize) {
    let (phi, y) = block_data();
    drive(calls, |i| {
        let k = (i + 1) % RING;
        let s = est
            .update(black_box(&phi[19 * k..19 * k + 19]), &y[6 * k..6 * k + 6])
            .unwrap();
        assert!(s.is_applied());
        black_box(&est);
    });
}

fn run_peer(calls: usize) {
    let (phi, y) = data(4, 1);
    let mut peer = Textbook::<4>::new(TH0, 1e4, 0.95);
    drive(calls, |i| {
        let k = (i + 1) % RING;
        peer.update(
            SVector::from_column_slice(black_box(&phi[4 * k..4 * k + 4])),
            y[k],
        );
        black_box(&peer.theta);
    });
}

fn run_block_peer(calls: usize) {
    let (phi, y) = block_data();
    let mut peer = TextbookBlock::new();
    drive(calls, |i| {
        let k = (i + 1) % RING;
        peer.update(black_box(&phi[19 * k..19 * k + 19]), &y[6 * k..6 * k + 6]);
        black_box(&peer.est);
    });
}

/// Runs `case` for `calls` updates; false if there is no such case.
fn run(case: &str, calls: usize) -> bool {
    match case {
        "peer" => run_peer(calls),
        "block_peer" => run_block_peer(calls),
        _ => {}
    }
    let mut found = matches!(case, "peer" | "block_peer");
    // Whether `name` is the case asked for (or `list` prints it).
    let mut pick = |name: &str| {
        if case == "list" {
            println!("{name}");
        }
        let hit = name == case;
        found |= hit;
        hit
    };
    macro_rules! siso {
        ($name:expr, $est:expr) => {
            if pick($name) {
                run_siso($est, calls)
            }
        };
    }
    macro_rules! block {
        ($name:expr, $est:expr) => {
            if pick($name) {
                run_block($est, calls)
            }
        };
    }
    siso_cases!(siso);
    block_cases!(block);
    found
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    match args.as_slice() {
        [mode, case, rest @ ..] if mode == "time" => {
            let batches = rest
                .first()
                .map_or(3000, |b| b.parse().expect("BATCHES must be a whole number"));
            TIME_BATCHES.set(batches).expect("set once");
            assert!(run(case, 0), "unknown case {case:?} (try `list`)");
        }
        [case, calls] => {
            let calls: usize = calls.parse().expect("CALLS must be a whole number");
            assert!(run(case, calls), "unknown case {case:?} (try `list`)");
        }
        [case] if case == "list" => {
            println!("peer\nblock_peer");
            run("list", 0);
        }
        [] => {
            // `cargo bench` runs every bench target: a quick smoke run.
            for case in ["peer", "block_peer", "fixed_cov_default", "structured_fixed_cov"] {
                assert!(run(case, 100));
            }
        }
        _ => panic!("usage: rls_count CASE CALLS | rls_count time CASE [BATCHES] | rls_count list"),
    }
}
