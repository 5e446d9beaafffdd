//! States as bitsets over the grounded facts.

use crate::task::FactId;

/// A set of true facts; every other fact is false (closed world).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct State {
    words: Box<[u64]>,
}

impl State {
    /// The state over `num_facts` facts in which none holds.
    pub fn empty(num_facts: usize) -> State {
        State { words: vec![0; num_facts.div_ceil(64).max(1)].into_boxed_slice() }
    }

    /// The state from its words (see [`State::words`]).
    pub fn from_words(words: &[u64]) -> State {
        State { words: words.into() }
    }

    /// Whether fact `f` holds.
    #[inline]
    pub fn has(&self, f: FactId) -> bool {
        let f = f as usize;
        self.words[f / 64] >> (f % 64) & 1 == 1
    }

    /// Makes `f` true.
    #[inline]
    pub fn insert(&mut self, f: FactId) {
        let f = f as usize;
        self.words[f / 64] |= 1 << (f % 64);
    }

    /// Makes `f` false.
    #[inline]
    pub fn remove(&mut self, f: FactId) {
        let f = f as usize;
        self.words[f / 64] &= !(1 << (f % 64));
    }

    /// The raw words, 64 facts each.
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// The true facts, in increasing order.
    pub fn facts(&self) -> impl Iterator<Item = FactId> + '_ {
        self.words.iter().enumerate().flat_map(|(i, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let b = w.trailing_zeros();
                w &= w - 1;
                Some((i * 64) as FactId + b)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_remove_iterate() {
        let mut s = State::empty(130);
        for f in [0, 63, 64, 129] {
            s.insert(f);
        }
        s.remove(63);
        assert!(s.has(129) && !s.has(63));
        assert_eq!(s.facts().collect::<Vec<_>>(), vec![0, 64, 129]);
    }
}
