//! Threads a caller lends to one step's independent searches.
//!
//! The searches of one courteous step do not depend on one another: each proxy of focused
//! sampling is planned from the same start, and the oracle plans each task of each robot from
//! each candidate's end on its own. The core has no threads of its own (it compiles to wasm32
//! unchanged), so a native caller that has cores to spare lends [`Workers`] that run such jobs
//! at once. [`StepWorkers::map`] gathers the answers in the jobs' order, so every choice and
//! figure is the same for any number of workers; only the step's wall time changes.

use std::fmt;
use std::sync::{Arc, Mutex};

/// Runs independent jobs, possibly several at once.
pub trait Workers: Send + Sync {
    /// How many jobs it runs at once at most (1: one after another).
    fn threads(&self) -> usize;

    /// Calls `job(i)` once for every `i` in `0..jobs`, in any order and possibly at once, and
    /// returns when every call has returned.
    fn run(&self, jobs: usize, job: &(dyn Fn(usize) + Sync));
}

/// One job after another on the calling thread: the core's default, and the browser's.
#[derive(Debug, Clone, Copy, Default)]
pub struct OneAfterAnother;

impl Workers for OneAfterAnother {
    fn threads(&self) -> usize {
        1
    }

    fn run(&self, jobs: usize, job: &(dyn Fn(usize) + Sync)) {
        (0..jobs).for_each(job);
    }
}

/// The workers a step's searches share; cloned cheaply into every policy of a run.
#[derive(Clone)]
pub struct StepWorkers(Arc<dyn Workers>);

impl StepWorkers {
    /// Lends `workers` to every step.
    pub fn new(workers: impl Workers + 'static) -> StepWorkers {
        StepWorkers(Arc::new(workers))
    }

    /// How many searches of a step may run at once.
    pub fn threads(&self) -> usize {
        self.0.threads().max(1)
    }

    /// `f` of each of `items`, in their order, however the workers ran them. A job that the
    /// workers failed to run is run here, so a faulty [`Workers`] costs time, never an answer.
    pub fn map<T: Sync, R: Send>(&self, items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
        if items.len() < 2 || self.threads() < 2 {
            return items.iter().map(f).collect();
        }
        let answers: Vec<Mutex<Option<R>>> = items.iter().map(|_| Mutex::new(None)).collect();
        self.0.run(items.len(), &|i| {
            if let (Some(item), Some(slot)) = (items.get(i), answers.get(i)) {
                let answer = f(item);
                *slot.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(answer);
            }
        });
        answers
            .into_iter()
            .zip(items)
            .map(|(slot, item)| {
                slot.into_inner().unwrap_or_else(|poisoned| poisoned.into_inner()).unwrap_or_else(|| f(item))
            })
            .collect()
    }
}

impl Default for StepWorkers {
    fn default() -> Self {
        StepWorkers::new(OneAfterAnother)
    }
}

impl fmt::Debug for StepWorkers {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "StepWorkers({} at once)", self.threads())
    }
}

/// Workers compare by how many jobs they run at once: nothing else about them can show.
impl PartialEq for StepWorkers {
    fn eq(&self, other: &Self) -> bool {
        self.threads() == other.threads()
    }
}

/// Workers for the crate's tests.
#[cfg(test)]
pub(crate) mod testing {
    use super::*;

    /// Runs the jobs last first, each on a thread of its own, and skips those `skip` names: a
    /// worker pool as unlike one after another as possible.
    pub(crate) struct Backwards {
        pub(crate) skip: Vec<usize>,
    }

    impl Workers for Backwards {
        fn threads(&self) -> usize {
            3
        }

        fn run(&self, jobs: usize, job: &(dyn Fn(usize) + Sync)) {
            std::thread::scope(|s| {
                for i in (0..jobs).rev().filter(|i| !self.skip.contains(i)) {
                    s.spawn(move || job(i));
                }
            });
        }
    }

    /// [`Backwards`], skipping none.
    pub(crate) fn backwards() -> StepWorkers {
        StepWorkers::new(Backwards { skip: Vec::new() })
    }
}

#[cfg(test)]
mod tests {
    use super::testing::{backwards, Backwards};
    use super::*;

    #[test]
    fn answers_come_in_the_items_order_whoever_ran_them() {
        let items: Vec<u64> = (0..40).collect();
        let square = |x: &u64| x * x;
        let expected: Vec<u64> = items.iter().map(square).collect();
        assert_eq!(backwards().map(&items, square), expected);
        assert_eq!(StepWorkers::default().map(&items, square), expected);
    }

    #[test]
    fn a_job_the_workers_skipped_is_run_by_the_caller() {
        let items: Vec<u64> = (0..10).collect();
        let workers = StepWorkers::new(Backwards { skip: vec![0, 7] });
        assert_eq!(workers.map(&items, |x| x + 1), (1..11).collect::<Vec<u64>>());
    }

    #[test]
    fn workers_compare_and_print_by_their_threads() {
        assert_eq!(StepWorkers::default().threads(), 1);
        assert_eq!(backwards().threads(), 3);
        assert_ne!(StepWorkers::default(), backwards());
        assert_eq!(format!("{:?}", StepWorkers::default()), "StepWorkers(1 at once)");
    }
}
