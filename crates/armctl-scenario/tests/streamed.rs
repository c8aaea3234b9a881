//! A streamed run ([`run_streamed`]): its CSV is the log a stored run
//! writes, its summary is the stored run's to the bit (metrics accumulated
//! sample by sample), and its memory does not grow with the run's length —
//! a counting allocator measures the peak heap of a 20 s and a 200 s run.

// A global allocator is unsafe by nature; this test binary is the one place we need it.
#![allow(unsafe_code)]

use armctl_scenario::{build, load_str, run_built, run_streamed, StreamOptions};
use armctl_sim::NoObserver;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::num::NonZeroUsize;
use std::path::Path;

struct Counting;

thread_local! {
    // Per thread: libtest's own threads and the other tests allocate too.
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn grow(by: isize) {
    LIVE.with(|l| {
        let now = l.get() + by;
        l.set(now);
        PEAK.with(|p| p.set(p.get().max(now)));
    });
}

/// The most heap `f` held at once on this thread (bytes).
fn peak_of(f: impl FnOnce()) -> isize {
    let start = LIVE.with(|l| l.get());
    PEAK.with(|p| p.set(start));
    f();
    PEAK.with(|p| p.get()) - start
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grow(layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        grow(-(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        grow(new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// PD + gravity on the planar 2R arm to a quintic set-point, then holding
/// it for the rest of `duration` s.
fn scenario(duration: f64, every: usize) -> String {
    format!(
        r#"
name = "streamed"
[robot]
model = "planar_2r"
[plant]
dt_s = 0.005
[controller]
kind = "pd_gravity"
period_s = 0.01
kp = [40.0, 20.0]
kv = [8.0, 4.0]
[reference]
kind = "joint_quintic"
q_target = [0.5, -0.3]
duration_s = 1.0
hold = 0.5
[sim]
duration_s = {duration}
[metrics]
settling_time_s = 1.0
windows_s = [[0.2, 0.7]]
within_m = 0.01
[log]
every = {every}
"#
    )
}

fn built(duration: f64, every: usize) -> armctl_scenario::Built {
    let loaded = load_str(&scenario(duration, every), "streamed.toml", Path::new(".")).unwrap();
    build(&loaded).unwrap()
}

#[test]
fn streamed_csv_and_summary_equal_the_stored_run() {
    let mut stored = built(3.0, 1);
    let reference = run_built(&mut stored, &mut NoObserver);
    let full_csv = reference.log.to_csv();
    let lines: Vec<&str> = full_csv.lines().collect();
    for every in [1, 7] {
        let mut b = built(3.0, every);
        let mut csv = Vec::new();
        let s = run_streamed(&mut b, &mut csv, StreamOptions::default(), &mut NoObserver).unwrap();
        let mut expected = reference.summary.clone();
        expected.log_every = every;
        assert_eq!(
            s.outcome.summary, expected,
            "every = {every}: the summary uses every sample"
        );
        // header, then rows 0, every, 2·every, … and the last
        let last = lines.len() - 1;
        let kept: Vec<&str> = (0..lines.len())
            .filter(|&i| i == 0 || (i - 1) % every == 0 || i == last)
            .map(|i| lines[i])
            .collect();
        let text = String::from_utf8(csv).unwrap();
        assert_eq!(text.lines().collect::<Vec<_>>(), kept, "every = {every}");
        assert_eq!(s.csv_rows, kept.len() - 1);
        if every == 1 {
            assert_eq!(text, full_csv, "byte for byte");
        }
        // a stored run with `[log] every` keeps the same rows in memory
        let mut b = built(3.0, every);
        let thinned = run_built(&mut b, &mut NoObserver);
        assert_eq!(
            thinned.log.to_csv().lines().collect::<Vec<_>>(),
            kept,
            "stored, every = {every}"
        );
        assert_eq!(thinned.summary, expected);
    }
}

#[test]
fn streamed_memory_does_not_grow_with_the_run() {
    let keep = StreamOptions {
        keep_rows: NonZeroUsize::new(100).unwrap(),
    };
    let streamed = |duration: f64| {
        let mut b = built(duration, 1);
        peak_of(|| {
            let s = run_streamed(&mut b, std::io::sink(), keep, &mut NoObserver).unwrap();
            assert!(s.outcome.log.len() <= 102, "{} rows kept", s.outcome.log.len());
            assert_eq!(s.outcome.summary.samples, (duration / 0.01).round() as usize + 1);
        })
    };
    let (short, long) = (streamed(20.0), streamed(200.0));
    eprintln!("streamed: peak heap {short} B (20 s), {long} B (200 s)");
    // a stored row is 8 bytes × 34 columns: 200 s is 20 001 rows ≈ 5.4 MB;
    // the streamed peaks must agree to far less than that
    assert!(
        (long - short).abs() < 16 * 1024,
        "streamed: peak heap {short} B (20 s) vs {long} B (200 s)"
    );
    // the stored run, for contrast, holds its whole log
    let stored = |duration: f64| {
        let mut b = built(duration, 1);
        peak_of(|| {
            run_built(&mut b, &mut NoObserver);
        })
    };
    let (s_short, s_long) = (stored(20.0), stored(200.0));
    eprintln!("stored: peak heap {s_short} B (20 s), {s_long} B (200 s)");
    assert!(
        s_long - s_short > 4_000_000,
        "stored: peak heap {s_short} B (20 s) vs {s_long} B (200 s)"
    );
}
