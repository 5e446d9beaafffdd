//! An alternation open list, as in Fast Downward's greedy searches: a queue of all entries and
//! one of entries reached by preferred operators, taken in turn; whenever the heuristic
//! improves, the preferred queue is boosted so it is taken for a while.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// How much a boost favours the preferred queue (Fast Downward's default).
const BOOST: i64 = 1000;

/// Two priority queues keyed by h, then insertion order.
pub struct AlternationOpen<T: Ord> {
    queues: [BinaryHeap<Reverse<(u64, u64, T)>>; 2],
    priority: [i64; 2],
    seq: u64,
}

impl<T: Ord> AlternationOpen<T> {
    /// Empty.
    pub fn new() -> Self {
        AlternationOpen { queues: [BinaryHeap::new(), BinaryHeap::new()], priority: [0, 0], seq: 0 }
    }

    /// Adds `item` with key `h`, to the preferred queue too if `preferred`.
    pub fn push(&mut self, h: u64, item: T, preferred: bool)
    where
        T: Clone,
    {
        self.seq += 1;
        if preferred {
            self.queues[1].push(Reverse((h, self.seq, item.clone())));
        }
        self.queues[0].push(Reverse((h, self.seq, item)));
    }

    /// Favours the preferred queue for a while.
    pub fn boost(&mut self) {
        self.priority[1] -= BOOST;
    }

    /// The next entry: from the non-empty queue taken least so far.
    pub fn pop(&mut self) -> Option<T> {
        let pick = match (self.queues[0].is_empty(), self.queues[1].is_empty()) {
            (true, true) => return None,
            (false, true) => 0,
            (true, false) => 1,
            (false, false) => usize::from(self.priority[1] < self.priority[0]),
        };
        self.priority[pick] += 1;
        self.queues[pick].pop().map(|Reverse((_, _, t))| t)
    }
}
