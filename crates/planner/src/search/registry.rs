//! The state registry: every state a search has seen, stored once in one arena, numbered.

use crate::state::State;
use hashbrown::HashTable;
use rustc_hash::FxHasher;
use std::hash::Hasher;

/// Index of a registered state.
pub type StateId = u32;

/// States packed word by word in one vector; a hash table maps contents to ids.
pub struct StateRegistry {
    words: usize,
    data: Vec<u64>,
    table: HashTable<StateId>,
}

fn hash(words: &[u64]) -> u64 {
    let mut h = FxHasher::default();
    for &w in words {
        h.write_u64(w);
    }
    h.finish()
}

impl StateRegistry {
    /// For states of `words` words each.
    pub fn new(words: usize) -> Self {
        StateRegistry { words, data: Vec::new(), table: HashTable::new() }
    }

    /// How many states are registered.
    pub fn len(&self) -> usize {
        self.data.len() / self.words
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    fn slice(&self, id: StateId) -> &[u64] {
        let a = id as usize * self.words;
        &self.data[a..a + self.words]
    }

    /// The id of `s`, registering it if new; the flag says whether it was.
    pub fn insert(&mut self, s: &State) -> (StateId, bool) {
        let w = s.words();
        let h = hash(w);
        let (data, words) = (&self.data, self.words);
        let eq = |&id: &StateId| &data[id as usize * words..(id as usize + 1) * words] == w;
        if let Some(&id) = self.table.find(h, eq) {
            return (id, false);
        }
        let id = self.len() as StateId;
        self.data.extend_from_slice(w);
        let (data, words) = (&self.data, self.words);
        self.table.insert_unique(h, id, |&i| hash(&data[i as usize * words..(i as usize + 1) * words]));
        (id, true)
    }

    /// The state with id `id`.
    pub fn get(&self, id: StateId) -> State {
        State::from_words(self.slice(id))
    }
}
