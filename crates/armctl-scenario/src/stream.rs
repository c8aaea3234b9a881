//! A run whose log goes to disk as it is made: the CSV rows (every `[log]
//! every`-th sample from t = 0, plus the last) are written while the run
//! goes, the summary is accumulated sample by sample ([`crate::Summariser`]),
//! and memory keeps only a decimated copy of the log for figures
//! ([`StreamOptions::keep_rows`]). Memory does not grow with the run's
//! length; the disk does, by [`csv_size`] (checked before the run by
//! `armctl run`).

use crate::build::Built;
use crate::run::{run_built, Outcome};
use armctl_sim::Log;
use armctl_sim::{logged_rows, Observer};
use std::io::Write;
use std::num::NonZeroUsize;

/// How a streamed run keeps its log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StreamOptions {
    /// At most about this many rows stay in memory (in [`Outcome::log`],
    /// for figures): every `m`-th sample, `m` a multiple of `[log] every`
    /// so they are rows of the CSV too.
    pub keep_rows: NonZeroUsize,
}

impl Default for StreamOptions {
    /// 20 000 rows: more points than a figure can show.
    fn default() -> Self {
        StreamOptions {
            keep_rows: NonZeroUsize::new(20_000).unwrap_or(NonZeroUsize::MIN),
        }
    }
}

/// Rows and an estimate of the bytes of the CSV a run of `built` writes:
/// 24 bytes per value (a shortest round-trip `f64` and its comma is at
/// most 25, typically 18–22), so it is an upper estimate in practice.
pub fn csv_size(built: &Built) -> (usize, u128) {
    let rows = logged_rows(built.runner.samples(), built.log_every.get());
    let columns = built.runner.log_columns().len();
    (rows, rows as u128 * columns as u128 * 24)
}

/// Writes the rows the CSV keeps as the runner reports them.
struct CsvRows<W: Write> {
    every: usize,
    out: W,
    /// The last row seen, when the CSV skipped it (written at the end).
    pending: Vec<f64>,
    has_pending: bool,
    rows: usize,
    error: Option<std::io::Error>,
}

impl<W: Write> CsvRows<W> {
    fn write(&mut self, row: &[f64]) {
        if self.error.is_none() {
            if let Err(e) = Log::write_csv_row(&mut self.out, row) {
                self.error = Some(e);
            }
            self.rows += 1;
        }
    }
}

impl<W: Write> Observer for CsvRows<W> {
    fn on_sample(&mut self, k: usize, _total: usize, row: &[f64]) {
        if k % self.every == 0 {
            self.write(row);
            self.has_pending = false;
        } else {
            self.pending.copy_from_slice(row);
            self.has_pending = true;
        }
    }
}

/// Both the caller's observer and the CSV.
struct Tee<'a, A, B>(&'a mut A, &'a mut B);
impl<A: Observer, B: Observer> Observer for Tee<'_, A, B> {
    fn on_sample(&mut self, k: usize, total: usize, row: &[f64]) {
        self.0.on_sample(k, total, row);
        self.1.on_sample(k, total, row);
    }
}

/// A streamed run: its outcome (the summary from every sample, the log a
/// decimated copy for figures) and the rows written to the CSV.
#[derive(Debug, Clone)]
pub struct Streamed {
    /// Summary and the in-memory (decimated) log.
    pub outcome: Outcome,
    /// Data rows written to the CSV (header not counted).
    pub csv_rows: usize,
    /// Every how many samples the in-memory log keeps one.
    pub kept_every: usize,
}

/// Runs `built`, writing its log as CSV (the same bytes
/// [`Log::write_csv`] writes for the log `[log] every` keeps) to `csv` as
/// the run goes; `observer` sees every sample (e.g. a progress bar). A run
/// that fails still writes its rows up to the failure. An error writing
/// `csv` does not stop the run (it is the simulation's result that
/// matters) and is returned at the end.
pub fn run_streamed<W: Write, O: Observer>(
    built: &mut Built,
    csv: W,
    options: StreamOptions,
    observer: &mut O,
) -> Result<Streamed, std::io::Error> {
    let every = built.log_every.get();
    let rows = logged_rows(built.runner.samples(), every);
    // in memory: every `every · c`-th sample, at most about keep_rows of them
    let c = rows.div_ceil(options.keep_rows.get()).max(1);
    let kept_every = every.saturating_mul(c);
    let columns = built.runner.log_columns();
    let width = columns.len();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, csv);
    writeln!(out, "{}", columns.join(","))?;
    let mut rows = CsvRows {
        every,
        out,
        pending: vec![0.0; width],
        has_pending: false,
        rows: 0,
        error: None,
    };
    let configured = built.log_every;
    built
        .runner
        .set_log_every(NonZeroUsize::new(kept_every).unwrap_or(NonZeroUsize::MIN));
    let outcome = run_built(built, &mut Tee(observer, &mut rows));
    built.runner.set_log_every(configured);
    if rows.has_pending {
        let last = std::mem::take(&mut rows.pending);
        rows.write(&last);
    }
    if let Some(e) = rows.error.take() {
        return Err(e);
    }
    rows.out.flush()?;
    Ok(Streamed {
        outcome,
        csv_rows: rows.rows,
        kept_every,
    })
}
