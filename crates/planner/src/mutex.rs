//! Mutexes: pairs of facts proven never to hold together, so that a goal asking for both (an
//! object in two places at once) is known unreachable without a search.
//!
//! A search cannot tell such a goal from a hard one: the delete relaxation reaches both facts,
//! so the heuristic sees a plan, and the search spends its whole budget before giving up.
//! Proving the pair exclusive costs one fixpoint per task.
//!
//! The proof is inductive, as in h² mutex detection but over a set of candidate pairs: the
//! pairs of facts that share their predicate or an argument (`(at pan1 rack)` and `(at pan1
//! sink)`, `(holding cook pan1)` and `(at pan1 rack)`, `(lift-at f1)` and `(lift-at f2)`). A
//! candidate survives when it does not hold in the initial state and no operator can make both
//! facts true from a state where no surviving pair holds. An operator that may add `p` keeps
//! `{p, q}` apart if it never adds `q` and `q` is false afterwards: deleted unconditionally, or
//! false before — required false, or mutex with a fact the operator requires (with the
//! effect's condition, for a conditional one). Pairs that fail are removed until none does;
//! what is left is an invariant of every state reachable from a state that respects it
//! ([`Mutexes::respected_by`]).

use crate::state::State;
use crate::task::{Conjunction, FactId, Goal, Task};
use rustc_hash::{FxHashMap, FxHashSet};

/// Candidate pairs (counted with repeats) beyond which the proof is not attempted (the task is
/// then said to have no mutexes): a bound on the fixpoint's time and memory for tasks far
/// larger than the worlds'.
pub const MAX_CANDIDATE_PAIRS: usize = 2_000_000;

/// The fact pairs of a task proven mutually exclusive.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Mutexes {
    /// For each fact, the facts it is mutex with, sorted.
    partners: Vec<Vec<FactId>>,
}

impl Mutexes {
    /// The mutexes of `task`, proven from its initial state (see the module's documentation).
    pub fn of(task: &Task) -> Mutexes {
        let Some(mut pairs) = candidates(task) else {
            return Mutexes { partners: vec![Vec::new(); task.facts.len()] };
        };
        pairs.retain(|&(p, q)| !(task.init.has(p) && task.init.has(q)));
        while remove_violated(task, &mut pairs) {}
        let mut partners = vec![Vec::new(); task.facts.len()];
        for &(p, q) in &pairs {
            partners[p as usize].push(q);
            partners[q as usize].push(p);
        }
        for list in &mut partners {
            list.sort_unstable();
        }
        Mutexes { partners }
    }

    /// Whether `p` and `q` are proven never to hold together.
    pub fn are_mutex(&self, p: FactId, q: FactId) -> bool {
        self.partners.get(p as usize).is_some_and(|l| l.binary_search(&q).is_ok())
    }

    /// How many pairs are proven.
    pub fn len(&self) -> usize {
        self.partners.iter().map(Vec::len).sum::<usize>() / 2
    }

    /// Whether no pair is proven.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether no proven pair holds in `s`: then none holds in any state reachable from it. A
    /// state set from outside the task's operators (an edit, the world acting between tasks)
    /// may break a pair, and the mutexes then say nothing about it.
    pub fn respected_by(&self, s: &State) -> bool {
        self.partners
            .iter()
            .enumerate()
            .all(|(p, list)| !s.has(p as FactId) || !list.iter().any(|&q| s.has(q)))
    }

    /// Whether two facts `c` requires are mutex, so that `c` never holds.
    pub fn contradict(&self, c: &Conjunction) -> bool {
        c.pos.iter().enumerate().any(|(i, &p)| c.pos[i + 1..].iter().any(|&q| self.are_mutex(p, q)))
    }

    /// Whether `goal` is proven unreachable from `s`: `s` respects the mutexes and every
    /// alternative of the goal asks for two facts that are mutex.
    pub fn prove_unreachable(&self, s: &State, goal: &Goal) -> bool {
        goal.alternatives.iter().all(|c| self.contradict(c)) && self.respected_by(s)
    }
}

/// Every pair `(p, q)`, `p < q`, of facts that share their predicate or an argument; none when
/// there are more than [`MAX_CANDIDATE_PAIRS`].
fn candidates(task: &Task) -> Option<FxHashSet<(FactId, FactId)>> {
    let mut by_key: FxHashMap<(&str, bool), Vec<FactId>> = FxHashMap::default();
    for (id, name) in task.facts.iter().enumerate() {
        let inner = name.trim_start_matches('(').trim_end_matches(')');
        let mut words = inner.split_whitespace();
        // The predicate is keyed apart from the objects (`(` cannot start an object's name).
        let predicate = words.next().map(|p| (p, true));
        let mut keys: Vec<(&str, bool)> = predicate.into_iter().chain(words.map(|a| (a, false))).collect();
        keys.sort_unstable();
        keys.dedup();
        for key in keys {
            by_key.entry(key).or_default().push(id as FactId);
        }
    }
    let total: usize = by_key.values().map(|l| l.len() * l.len().saturating_sub(1) / 2).sum();
    if total > MAX_CANDIDATE_PAIRS {
        return None;
    }
    let mut pairs = FxHashSet::default();
    for list in by_key.values() {
        for (i, &p) in list.iter().enumerate() {
            for &q in &list[i + 1..] {
                pairs.insert((p.min(q), p.max(q)));
            }
        }
    }
    Some(pairs)
}

/// Removes the pairs some operator can make true together from a state where every pair of
/// `pairs` is false; whether any was removed.
fn remove_violated(task: &Task, pairs: &mut FxHashSet<(FactId, FactId)>) -> bool {
    let mut partners: Vec<Vec<FactId>> = vec![Vec::new(); task.facts.len()];
    for &(p, q) in pairs.iter() {
        partners[p as usize].push(q);
        partners[q as usize].push(p);
    }
    let mutex = |a: FactId, b: FactId| pairs.contains(&(a.min(b), a.max(b)));
    let mut violated = Vec::new();
    for op in &task.operators {
        let added: FxHashSet<FactId> =
            op.add.iter().chain(op.conditional.iter().flat_map(|c| c.add.iter())).copied().collect();
        // Each way the operator may make a fact true, with what is known of the state before.
        let mut ways: Vec<(FactId, Vec<FactId>, Vec<FactId>)> =
            op.add.iter().map(|&p| (p, op.pre.pos.clone(), op.pre.neg.clone())).collect();
        for c in &op.conditional {
            let pos: Vec<FactId> = op.pre.pos.iter().chain(&c.condition.pos).copied().collect();
            let neg: Vec<FactId> = op.pre.neg.iter().chain(&c.condition.neg).copied().collect();
            ways.extend(c.add.iter().map(|&p| (p, pos.clone(), neg.clone())));
        }
        for (p, known_true, known_false) in &ways {
            for &q in &partners[*p as usize] {
                let apart = !added.contains(&q)
                    && (op.del.contains(&q)
                        || known_false.contains(&q)
                        || known_true.iter().any(|&r| r != q && mutex(r, q)));
                if !apart {
                    violated.push(((*p).min(q), (*p).max(q)));
                }
            }
        }
    }
    let before = pairs.len();
    for pair in violated {
        pairs.remove(&pair);
    }
    pairs.len() < before
}
