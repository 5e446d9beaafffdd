//! Progress of long runs on stderr: a rewritten line on a terminal, a line per 5% otherwise.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Progress on stderr: a rewritten line on a terminal, a line per 5% otherwise.
pub struct Progress<'a> {
    name: &'a str,
    total: usize,
    already: usize,
    done: AtomicUsize,
    start: Instant,
    terminal: bool,
}

impl<'a> Progress<'a> {
    /// Progress of `total` sequences of `name`, `already` of them done by an earlier run.
    pub fn new(name: &'a str, total: usize, already: usize) -> Progress<'a> {
        let p = Progress {
            name,
            total,
            already,
            done: AtomicUsize::new(0),
            start: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
        };
        if already > 0 {
            eprintln!("[{name}] resuming: {already}/{total} sequences already done");
        }
        p
    }

    /// One more sequence done (from any thread).
    pub fn tick(&self) {
        let fresh = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        let done = self.already + fresh;
        let elapsed = self.start.elapsed().as_secs_f64();
        let left = elapsed / fresh as f64 * (self.total - done) as f64;
        let line = format!(
            "[{}] {done}/{} sequences, {} elapsed, about {} left",
            self.name,
            self.total,
            duration(elapsed),
            duration(left)
        );
        let every = (self.total / 20).max(1);
        if self.terminal {
            eprint!("\r{line}   ");
        } else if done % every == 0 || done == self.total {
            eprintln!("{line}");
        }
    }

    /// Ends the rewritten line on a terminal.
    pub fn finish(&self) {
        if self.terminal && self.done.load(Ordering::SeqCst) > 0 {
            eprintln!();
        }
    }
}

/// `s` seconds as `1h02m` or `3m04s`.
pub fn duration(s: f64) -> String {
    let s = s.round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, s % 3600 / 60)
    } else {
        format!("{}m{:02}s", s / 60, s % 60)
    }
}
