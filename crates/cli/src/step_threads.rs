//! The threads the command line lends to a courteous step's independent searches
//! (`--step-threads`): the core has none of its own ([`courtesy_core::workers`]).

use courtesy_core::{StepWorkers, Workers};
use std::sync::atomic::{AtomicUsize, Ordering};

/// `n` jobs at once on scoped threads, the calling thread among them; each takes the next job
/// not yet taken, so a long search does not hold up the others.
#[derive(Debug, Clone, Copy)]
struct ScopedThreads(usize);

impl Workers for ScopedThreads {
    fn threads(&self) -> usize {
        self.0
    }

    fn run(&self, jobs: usize, job: &(dyn Fn(usize) + Sync)) {
        let next = AtomicUsize::new(0);
        let work = || loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= jobs {
                break;
            }
            job(i);
        };
        std::thread::scope(|s| {
            for _ in 1..self.0.min(jobs) {
                s.spawn(work);
            }
            work();
        });
    }
}

/// The workers for `--step-threads N` (1: one search after another).
pub fn step_workers(threads: usize) -> StepWorkers {
    if threads <= 1 {
        StepWorkers::default()
    } else {
        StepWorkers::new(ScopedThreads(threads))
    }
}

/// `--step-threads`: at least one.
pub fn parse(value: &str) -> Result<usize, String> {
    match value.parse::<usize>() {
        Ok(0) => Err("needs at least 1 thread".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("`{value}` is not a thread count: {e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_job_runs_once_and_answers_keep_their_order() {
        let items: Vec<u64> = (0..100).collect();
        let workers = step_workers(4);
        assert_eq!(workers.threads(), 4);
        assert_eq!(workers.map(&items, |x| x * 3), items.iter().map(|x| x * 3).collect::<Vec<_>>());
        let ran = AtomicUsize::new(0);
        ScopedThreads(3).run(17, &|_| {
            ran.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(ran.into_inner(), 17);
    }

    #[test]
    fn a_thread_count_must_be_a_positive_number() {
        assert_eq!(parse("2"), Ok(2));
        assert!(parse("0").unwrap_err().contains("at least 1"));
        assert!(parse("two").unwrap_err().contains("`two` is not a thread count"));
        assert_eq!(step_workers(1).threads(), 1);
    }
}
