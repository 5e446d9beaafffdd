//! What a search prunes before it starts: the operators relaxed-reachable from its start (the
//! successor generator keeps only those) and, among them, the ones that matter to its goal (the
//! heuristic's relaxation keeps only those). Both are pure functions of the facts relaxed
//! reachability reaches from the start and of the goal, so a [`PruningCache`] keeps them for the
//! next search that reaches the same facts: the oracle plans each task of a robot from many
//! candidate states that reach the same facts, and a portfolio's stages search one start for one
//! goal in turn.

use crate::heuristic::{goal_relevant, max_relaxed_cost, RelaxedTask};
use crate::search::SuccessorGenerator;
use crate::state::State;
use crate::task::{Cost, Goal, Task};
use rustc_hash::FxHashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The operators relaxed-reachable from a start, and what follows from them alone.
pub(crate) struct Reachable {
    /// Told apart from every other entry ever made by the same cache.
    id: u64,
    /// Operator o is reachable iff `ops[o]`.
    ops: Vec<bool>,
    /// Whether they leave out at least a fifth of the operators, so that a search with real
    /// costs is worth its own successor generator.
    prunes_a_fifth: bool,
    /// That generator, built when a search first asks for it.
    successors: OnceLock<SuccessorGenerator>,
}

impl Reachable {
    /// Whether a search over these operators uses its own successor generator: when they leave
    /// out a fifth, or its heuristic wants unit costs.
    fn own_successors(&self, unit_costs: bool) -> bool {
        self.prunes_a_fifth || unit_costs
    }
}

/// One search's pruning: its successor generator (`None`: the task's own serves) and its
/// heuristic's relaxation.
pub(crate) struct Pruning {
    reachable: Arc<Reachable>,
    own_successors: bool,
    /// The relaxation restricted to the reachable operators that matter to the goal.
    pub(crate) relaxed: Arc<RelaxedTask>,
}

impl Pruning {
    /// The successor generator restricted to the reachable operators, if the search uses one.
    pub(crate) fn successors(&self, task: &Task) -> Option<&SuccessorGenerator> {
        self.own_successors.then(|| {
            self.reachable
                .successors
                .get_or_init(|| SuccessorGenerator::restricted(task, &self.reachable.ops))
        })
    }
}

/// Entries a generation of the cache holds ([`Generations`]): enough for every task of every
/// robot of a world from the few reachable sets a step meets, and a bound on memory (a
/// relaxation of a restaurant task is about a hundred kilobytes).
const REACHABLE_PER_GENERATION: usize = 16;
const RELAXATIONS_PER_GENERATION: usize = 96;

/// A map that keeps at most two generations of `per_generation` entries: a hit in the older one
/// moves to the newer, and when the newer is full the older is dropped. What is used again stays
/// (the oracle's task goals, step after step), what is not (a proxy's goal, once its portfolio is
/// done) goes within two generations.
struct Generations<K, V> {
    new: FxHashMap<K, V>,
    old: FxHashMap<K, V>,
    per_generation: usize,
}

impl<K: std::hash::Hash + Eq, V: Clone> Generations<K, V> {
    fn new(per_generation: usize) -> Self {
        Generations { new: FxHashMap::default(), old: FxHashMap::default(), per_generation }
    }

    fn get(&mut self, key: K) -> Result<V, K> {
        if let Some(v) = self.new.get(&key) {
            return Ok(v.clone());
        }
        match self.old.remove(&key) {
            Some(v) => Ok(self.insert(key, v)),
            None => Err(key),
        }
    }

    /// Inserts `value` unless `key` has one already; returns the one kept.
    fn insert(&mut self, key: K, value: V) -> V {
        if let Some(v) = self.new.get(&key) {
            return v.clone();
        }
        let value = self.old.remove(&key).unwrap_or(value);
        if self.new.len() >= self.per_generation {
            self.old = std::mem::take(&mut self.new);
        }
        self.new.entry(key).or_insert(value).clone()
    }

    fn len(&self) -> usize {
        self.new.len() + self.old.len()
    }

    fn clear(&mut self) {
        self.new.clear();
        self.old.clear();
    }
}

/// The pruning of the searches of one grounded task, kept by the facts each start reaches and
/// by goal. Shared by the threads that search the task at once; every entry is what
/// [`prune`] would compute, so a search is the same with or without it.
pub struct PruningCache {
    inner: Mutex<Entries>,
}

struct Entries {
    by_reached: Generations<State, Arc<Reachable>>,
    by_goal: Generations<(u64, bool, Goal), Arc<RelaxedTask>>,
    made: u64,
}

impl Default for PruningCache {
    fn default() -> Self {
        let entries = Entries {
            by_reached: Generations::new(REACHABLE_PER_GENERATION),
            by_goal: Generations::new(RELAXATIONS_PER_GENERATION),
            made: 0,
        };
        PruningCache { inner: Mutex::new(entries) }
    }
}

impl std::fmt::Debug for PruningCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("PruningCache(..)")
    }
}

/// The operators all of whose preconditions are among the `reached` relaxed facts.
fn reachable_ops(task: &Task, relaxed: &RelaxedTask, reached: &State, id: u64) -> Reachable {
    let ops: Vec<bool> =
        task.operators.iter().map(|o| relaxed.literals(&o.pre).iter().all(|&f| reached.has(f))).collect();
    let kept = ops.iter().filter(|&&k| k).count();
    Reachable { id, prunes_a_fifth: kept * 5 <= task.operators.len() * 4, ops, successors: OnceLock::new() }
}

/// The relaxation a search of `goal` over `reachable` evaluates its heuristic on, with the queue
/// the exploration would have used without the relevance restriction.
fn relevant_relaxation(
    task: &Task,
    relaxed: &RelaxedTask,
    reachable: &Reachable,
    goal: &Goal,
    unit_costs: bool,
) -> RelaxedTask {
    let max_cost: Cost = if reachable.own_successors(unit_costs) {
        max_relaxed_cost(task, &reachable.ops, unit_costs)
    } else {
        relaxed.max_cost()
    };
    let relevant = goal_relevant(task, &reachable.ops, goal);
    RelaxedTask::restricted(task, &relevant, unit_costs).with_queue_of(max_cost)
}

/// The pruning of a search of `task` from `init` to `goal`: from `cache` where a search before
/// reached the same facts (and, for the relaxation, had the same goal and cost type), else
/// computed anew.
pub(crate) fn prune(
    cache: Option<&PruningCache>,
    task: &Task,
    relaxed: &RelaxedTask,
    init: &State,
    goal: &Goal,
    unit_costs: bool,
) -> Pruning {
    let reached = relaxed.reachable_from(init);
    let relaxation = |reachable: &Reachable| relevant_relaxation(task, relaxed, reachable, goal, unit_costs);
    let (reachable, heuristic) = match cache {
        None => {
            let reachable = reachable_ops(task, relaxed, &reached, 0);
            let heuristic = relaxation(&reachable);
            (Arc::new(reachable), Arc::new(heuristic))
        }
        Some(cache) => {
            // Built outside the lock (another thread may build the same entry meanwhile: the
            // first inserted is kept, and both are the same).
            let known = cache.lock().by_reached.get(reached);
            let reachable = known.unwrap_or_else(|reached| {
                let id = cache.next_id();
                let r = Arc::new(reachable_ops(task, relaxed, &reached, id));
                cache.lock().by_reached.insert(reached, r)
            });
            let known = cache.lock().by_goal.get((reachable.id, unit_costs, goal.clone()));
            let heuristic = known.unwrap_or_else(|key| {
                let h = Arc::new(relaxation(&reachable));
                cache.lock().by_goal.insert(key, h)
            });
            (reachable, heuristic)
        }
    };
    Pruning { own_successors: reachable.own_successors(unit_costs), reachable, relaxed: heuristic }
}

impl PruningCache {
    fn next_id(&self) -> u64 {
        let mut e = self.lock();
        e.made += 1;
        e.made
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Entries> {
        // An entry is inserted whole or not at all, so a thread that panicked holding the lock
        // left nothing half made.
        self.inner.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Forgets every entry: the next search prunes anew, as a first search does.
    pub fn clear(&self) {
        let mut e = self.lock();
        e.by_reached.clear();
        e.by_goal.clear();
    }

    /// How many reachable sets and relaxations it holds.
    pub fn sizes(&self) -> (usize, usize) {
        let e = self.lock();
        (e.by_reached.len(), e.by_goal.len())
    }
}

#[cfg(test)]
mod tests {
    use super::Generations;

    #[test]
    fn what_is_used_again_stays_and_the_rest_goes_within_two_generations() {
        let mut g: Generations<u32, u32> = Generations::new(2);
        assert_eq!(g.insert(1, 10), 10);
        assert_eq!(g.insert(1, 11), 10, "a second value for a key replaced the first");
        g.insert(2, 20);
        // The newer generation is full: 3 starts another, and 1 and 2 become the older.
        g.insert(3, 30);
        assert_eq!(g.len(), 3);
        // A hit in the older generation moves to the newer, which is then full again.
        assert_eq!(g.get(1), Ok(10));
        g.insert(4, 40);
        // 3 and 1 were the newer generation, so 2 (not used again) is gone; 1 is not.
        assert_eq!(g.get(2), Err(2));
        assert_eq!(g.get(1), Ok(10));
        assert_eq!(g.get(4), Ok(40));
        // A key of the older generation inserted again keeps its value, once.
        g.insert(5, 50);
        assert_eq!(g.insert(4, 41), 40);
        assert_eq!(g.len(), 3);
    }
}
