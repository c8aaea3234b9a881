//! The one progress bar (stderr): over the samples of one run
//! ([`RunProgress`], an `armctl-sim` observer) or over many runs or
//! experiments from parallel workers ([`ProgressBar::start`] /
//! [`ProgressBar::finish`]). Redrawn only when the bar moves or an item
//! starts or ends, so it costs nothing per sample.

use armctl_sim::Observer;
use std::io::Write;
use std::sync::Mutex;
use std::time::Instant;

const WIDTH: usize = 30;
const LINE: usize = 150;

/// A one-line progress bar on stderr, safe to update from several threads.
#[derive(Debug)]
pub struct ProgressBar {
    label: String,
    enabled: bool,
    start: Instant,
    state: Mutex<State>,
}

#[derive(Debug)]
struct State {
    total: usize,
    done: usize,
    failed: usize,
    running: Vec<String>,
    drawn: Option<usize>,
}

impl ProgressBar {
    /// A bar labelled `label` over `total` items; silent when `enabled` is false.
    pub fn new(label: &str, total: usize, enabled: bool) -> Self {
        ProgressBar {
            label: label.to_string(),
            enabled,
            start: Instant::now(),
            state: Mutex::new(State {
                total,
                done: 0,
                failed: 0,
                running: Vec::new(),
                drawn: None,
            }),
        }
    }

    /// `done` of the items are finished.
    pub fn set_done(&self, done: usize) {
        let mut s = self.lock();
        s.done = done.min(s.total);
        self.draw(&mut s, false);
    }

    /// Item `name` started (shown until it finishes).
    pub fn start(&self, name: &str) {
        let mut s = self.lock();
        s.running.push(name.to_string());
        self.draw(&mut s, true);
    }

    /// Item `name` finished; `ok` false counts it as not passed.
    pub fn finish(&self, name: &str, ok: bool) {
        let mut s = self.lock();
        if let Some(i) = s.running.iter().position(|r| r == name) {
            s.running.remove(i);
        }
        s.done = (s.done + 1).min(s.total);
        if !ok {
            s.failed += 1;
        }
        self.draw(&mut s, true);
    }

    /// Draws the final state and ends the line.
    pub fn close(&self) {
        if self.enabled {
            let mut s = self.lock();
            self.draw(&mut s, true);
            eprintln!();
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        // a worker that panicked while holding the lock leaves a usable state
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn draw(&self, s: &mut State, force: bool) {
        if !self.enabled {
            return;
        }
        let filled = (WIDTH * s.done).checked_div(s.total).unwrap_or(WIDTH).min(WIDTH);
        let percent = (100 * s.done).checked_div(s.total).unwrap_or(100);
        if !force && s.drawn == Some(percent) {
            return;
        }
        s.drawn = Some(percent);
        let bar = "#".repeat(filled) + &".".repeat(WIDTH - filled);
        let failed = if s.failed > 0 {
            format!(" ({} not passed)", s.failed)
        } else {
            String::new()
        };
        let mut line = format!(
            "\r{} [{bar}] {}/{}{failed} {:5.1}s {}",
            self.label,
            s.done,
            s.total,
            self.start.elapsed().as_secs_f64(),
            s.running.join(", ")
        );
        if let Some((i, _)) = line.char_indices().nth(LINE) {
            line.truncate(i);
        }
        // pad so a shorter line erases the previous one
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "{line:<LINE$}");
        let _ = err.flush();
    }
}

/// A [`ProgressBar`] over the samples of one run, as a runner observer.
#[derive(Debug)]
pub struct RunProgress<'a>(pub &'a ProgressBar);

impl Observer for RunProgress<'_> {
    fn on_sample(&mut self, k: usize, _total: usize, _row: &[f64]) {
        self.0.set_done(k + 1);
    }
}
