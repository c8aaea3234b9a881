//! A one-line progress bar on stderr, safe to update from rayon workers.

use std::io::Write;
use std::sync::Mutex;
use std::time::Instant;

/// Progress over a known number of experiments.
#[derive(Debug)]
pub struct Progress {
    enabled: bool,
    start: Instant,
    state: Mutex<State>,
}

#[derive(Debug)]
struct State {
    total: usize,
    done: usize,
    failed: usize,
    running: Vec<&'static str>,
}

const WIDTH: usize = 30;

impl Progress {
    /// A bar over `total` items; draws nothing when `enabled` is false.
    pub fn new(total: usize, enabled: bool) -> Self {
        Progress {
            enabled,
            start: Instant::now(),
            state: Mutex::new(State {
                total,
                done: 0,
                failed: 0,
                running: Vec::new(),
            }),
        }
    }

    /// An item started.
    pub fn start(&self, id: &'static str) {
        let mut s = self.lock();
        s.running.push(id);
        self.draw(&s);
    }

    /// An item finished (`ok` = passed).
    pub fn finish(&self, id: &'static str, ok: bool) {
        let mut s = self.lock();
        s.running.retain(|r| *r != id);
        s.done += 1;
        if !ok {
            s.failed += 1;
        }
        self.draw(&s);
    }

    /// Ends the bar with a newline.
    pub fn close(&self) {
        if self.enabled {
            let s = self.lock();
            self.draw(&s);
            eprintln!();
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        // A worker that panicked while holding the lock leaves a usable state.
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn draw(&self, s: &State) {
        if !self.enabled {
            return;
        }
        let filled = (WIDTH * s.done).checked_div(s.total).unwrap_or(WIDTH).min(WIDTH);
        let bar: String = "#".repeat(filled) + &".".repeat(WIDTH - filled);
        let running = s.running.join(", ");
        let mut line = format!(
            "\r[{bar}] {}/{} ({} not passed) {:5.1}s {running}",
            s.done,
            s.total,
            s.failed,
            self.start.elapsed().as_secs_f64()
        );
        line.truncate(150);
        // Pad so a shorter line erases the previous one.
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "{line:<150}");
        let _ = err.flush();
    }
}
