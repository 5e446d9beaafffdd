//! Search: A*, eager and lazy greedy best-first, over one grounded task, from any state to any
//! goal, under node and time limits. Searches see heuristics only through [`Heuristic`].

mod astar;
mod gbfs;
mod lazy;
mod open;
mod pruning;
mod registry;
mod successors;

pub use pruning::PruningCache;
pub use registry::{StateId, StateRegistry};
pub use successors::SuccessorGenerator;

use crate::heuristic::{Heuristic, HeuristicKind};
use crate::state::State;
use crate::task::{Cost, OpId, Task};
use web_time::{Duration, Instant};

/// The search algorithms on offer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Eager A* (f = g + h). With h_FF this is the paper's "ff-astar".
    Astar,
    /// Eager greedy best-first search with preferred operators.
    Gbfs,
    /// Lazy greedy best-first search with preferred operators.
    LazyGbfs,
}

impl Algorithm {
    /// Every algorithm, in the order menus list them.
    pub const ALL: [Algorithm; 3] = [Algorithm::Astar, Algorithm::Gbfs, Algorithm::LazyGbfs];

    /// The name [`FromStr`](std::str::FromStr) reads (the CLI's `--search`).
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Astar => "astar",
            Algorithm::Gbfs => "gbfs",
            Algorithm::LazyGbfs => "lazy-gbfs",
        }
    }
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "astar" => Ok(Algorithm::Astar),
            "gbfs" => Ok(Algorithm::Gbfs),
            "lazy-gbfs" | "lazy" => Ok(Algorithm::LazyGbfs),
            _ => Err(format!("unknown search `{s}` (expected astar, gbfs or lazy-gbfs)")),
        }
    }
}

/// How to search, and when to give up.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOptions {
    /// The algorithm.
    pub algorithm: Algorithm,
    /// The heuristic.
    pub heuristic: HeuristicKind,
    /// Give up after expanding this many states.
    pub max_expansions: u64,
    /// Give up after registering this many states.
    pub max_states: u64,
    /// Give up once the registered states and their search nodes take more bytes than this
    /// (a task of many facts has large states: this, not `max_states`, then bounds memory).
    pub max_memory: u64,
    /// Give up after this long.
    pub time_limit: Option<Duration>,
    /// A*'s heuristic weight w in f = g + w·h (1: plain A*).
    pub weight: u32,
    /// Whether the heuristic counts every action as cost 1 (Fast Downward's `cost_type=one`).
    /// Greedy searches often do better so when a few actions are far costlier than the rest;
    /// plan costs are still the real ones.
    pub unit_cost_heuristic: bool,
    /// Told the counters now and then while the search runs, for a person watching a long one.
    pub progress: Option<Progress>,
}

/// A callback told a running search's counters every [`PROGRESS_EVERY`] expansions and
/// evaluations together (with `search_ms` so far). Searches behave the same with or without one.
/// An `Rc`, as the page's worker needs (a search runs on one thread).
#[derive(Clone)]
pub struct Progress(pub std::rc::Rc<dyn Fn(&SearchStats)>);

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Progress(..)")
    }
}

impl PartialEq for Progress {
    fn eq(&self, other: &Progress) -> bool {
        std::rc::Rc::ptr_eq(&self.0, &other.0)
    }
}

/// How often a search tells its [`Progress`], in expansions and evaluations together: cheap
/// beside the work between, which takes from a fraction of a millisecond on a small task to
/// seconds where one evaluation takes a millisecond (a caller that reports to a person
/// throttles by `search_ms`).
pub const PROGRESS_EVERY: u64 = 2048;

impl Default for SearchOptions {
    /// ff-astar, one million expansions, ten million states, 512 MiB of states, one minute.
    fn default() -> Self {
        SearchOptions {
            algorithm: Algorithm::Astar,
            heuristic: HeuristicKind::FF,
            max_expansions: 1_000_000,
            max_states: 10_000_000,
            max_memory: DEFAULT_MAX_MEMORY,
            time_limit: Some(Duration::from_secs(60)),
            weight: 1,
            unit_cost_heuristic: false,
            progress: None,
        }
    }
}

/// The expansion budget of one task planned on its own (`courtesy plan`, the web page's PDDL
/// playground): five times the default, since nothing else waits for it.
pub const ONE_TASK_MAX_EXPANSIONS: u64 = 5_000_000;

/// The time limit of one task planned on its own, seconds.
pub const ONE_TASK_TIME_LIMIT_S: f64 = 300.0;

/// [`SearchOptions::max_memory`]'s default: 512 MiB, so that a task at grounding's default
/// bound (about 1.2 GB for two million operators) and its search stay under 2 GB together.
pub const DEFAULT_MAX_MEMORY: u64 = 512 << 20;

/// Bytes a search keeps per registered state besides the state itself: its node, its slot in
/// the registry's table, its heuristic value and open-list entries, and vectors' spare capacity
/// (measured: 10 million states of 2 words took 1.2 GB).
const BYTES_PER_NODE: u64 = 104;

/// Which limit stopped a search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Limit {
    /// `max_expansions`.
    Expansions,
    /// `max_states`.
    States,
    /// `max_memory`.
    Memory,
    /// `time_limit`.
    Time,
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Limit::Expansions => "expansion limit",
            Limit::States => "state limit",
            Limit::Memory => "memory limit",
            Limit::Time => "time limit",
        })
    }
}

/// A sequence of operators and its cost.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Plan {
    /// Operator ids, in order.
    pub ops: Vec<OpId>,
    /// The sum of their costs.
    pub cost: Cost,
}

impl Plan {
    /// The steps as `(op arg ...)` strings.
    pub fn names<'t>(&self, task: &'t Task) -> Vec<&'t str> {
        self.ops.iter().map(|&o| task.operators[o as usize].name.as_str()).collect()
    }

    /// The state reached by applying the plan from `init`.
    pub fn end_state(&self, task: &Task, init: &State) -> State {
        self.ops.iter().fold(init.clone(), |s, &o| task.operators[o as usize].apply(&s))
    }
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// A plan reaching the goal.
    Solved(Plan),
    /// The search space was exhausted: no plan exists.
    Unsolvable,
    /// A limit stopped the search first.
    LimitReached(Limit),
}

/// Counters of one search.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SearchStats {
    /// States expanded.
    pub expanded: u64,
    /// Successors generated.
    pub generated: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
    /// Wall time of the search, in milliseconds.
    pub search_ms: f64,
}

/// A search's outcome and counters.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    /// How it ended.
    pub outcome: Outcome,
    /// What it did.
    pub stats: SearchStats,
}

#[derive(Debug, Clone, Copy)]
struct Node {
    parent: StateId,
    op: OpId,
    g: Cost,
    /// The g with which the node was last expanded (A*'s closed marker).
    closed_at: Option<Cost>,
}

/// The part of a search every algorithm shares: registry, search tree and counters.
pub(crate) struct SearchSpace<'t> {
    task: &'t Task,
    successors: &'t SuccessorGenerator,
    registry: StateRegistry,
    nodes: Vec<Node>,
    stats: SearchStats,
}

impl<'t> SearchSpace<'t> {
    fn root(&mut self, init: &State) -> StateId {
        let (id, _) = self.registry.insert(init);
        self.nodes.push(Node { parent: StateId::MAX, op: OpId::MAX, g: 0, closed_at: None });
        id
    }

    fn successors(&self, s: &State, out: &mut Vec<OpId>) {
        self.successors.applicable(self.task, s, out);
    }

    fn apply(&mut self, s: &State, op: OpId) -> (State, Cost) {
        self.stats.generated += 1;
        self.apply_uncounted(s, op)
    }

    fn apply_uncounted(&self, s: &State, op: OpId) -> (State, Cost) {
        let o = &self.task.operators[op as usize];
        (o.apply(s), o.cost)
    }

    /// Registers `s` as reached from `parent` by `op` with cost `g` (if it is new).
    fn register(&mut self, s: &State, parent: StateId, op: OpId, g: Cost) -> (StateId, bool) {
        let (id, new) = self.registry.insert(s);
        if new {
            self.nodes.push(Node { parent, op, g, closed_at: None });
        }
        (id, new)
    }

    fn reparent(&mut self, id: StateId, parent: StateId, op: OpId, g: Cost) {
        let n = &mut self.nodes[id as usize];
        n.parent = parent;
        n.op = op;
        n.g = g;
    }

    fn plan_to(&self, mut id: StateId) -> Plan {
        let mut ops = Vec::new();
        let cost = self.nodes[id as usize].g;
        while self.nodes[id as usize].parent != StateId::MAX {
            ops.push(self.nodes[id as usize].op);
            id = self.nodes[id as usize].parent;
        }
        ops.reverse();
        Plan { ops, cost }
    }
}

/// Counts expansions and evaluations against the limits and watches the clock.
pub(crate) struct Limits {
    max_expansions: u64,
    max_states: u64,
    max_memory: u64,
    bytes_per_state: u64,
    deadline: Option<Instant>,
    ticks: u64,
    start: Instant,
    progress: Option<Progress>,
}

/// The clock is read every this many expansions and evaluations together: an evaluation of a
/// large task can take a millisecond, and the deadline should be kept to a few.
const CLOCK_EVERY: u64 = 8;

impl Limits {
    fn new(options: &SearchOptions, start: Instant, state_words: usize) -> Self {
        Limits {
            max_expansions: options.max_expansions,
            max_states: options.max_states,
            max_memory: options.max_memory,
            bytes_per_state: state_words as u64 * 8 + BYTES_PER_NODE,
            deadline: options.time_limit.map(|t| start + t),
            ticks: 0,
            start,
            progress: options.progress.clone(),
        }
    }

    /// Counts one expansion about to be made; says which limit, if any, forbids it.
    fn expand(&mut self, space: &mut SearchSpace<'_>) -> Option<Limit> {
        if space.stats.expanded >= self.max_expansions {
            return Some(Limit::Expansions);
        }
        space.stats.expanded += 1;
        self.tick(space)
    }

    /// Counts one heuristic evaluation (made by the caller right after); says which limit, if
    /// any, is now exceeded.
    fn evaluate(&mut self, space: &mut SearchSpace<'_>) -> Option<Limit> {
        space.stats.evaluated += 1;
        self.tick(space)
    }

    fn tick(&mut self, space: &SearchSpace<'_>) -> Option<Limit> {
        let states = space.registry.len() as u64;
        if states > self.max_states {
            return Some(Limit::States);
        }
        if states.saturating_mul(self.bytes_per_state) > self.max_memory {
            return Some(Limit::Memory);
        }
        // Read at the first tick too, so that a search given no time left stops at once.
        let read = self.ticks % CLOCK_EVERY == 0;
        if let Some(progress) = self.progress.as_ref().filter(|_| self.ticks % PROGRESS_EVERY == 0) {
            let stats = SearchStats { search_ms: self.start.elapsed().as_secs_f64() * 1e3, ..space.stats };
            (progress.0)(&stats);
        }
        self.ticks += 1;
        if read && self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(Limit::Time);
        }
        None
    }
}

/// The relaxation a search from `init` to `goal` evaluates its heuristic on (with `unit_costs`,
/// every operator costing 1).
pub(crate) fn relaxation_for(
    task: &Task,
    relaxed: &crate::heuristic::RelaxedTask,
    cache: Option<&PruningCache>,
    init: &State,
    goal: &crate::task::Goal,
    unit_costs: bool,
) -> std::sync::Arc<crate::heuristic::RelaxedTask> {
    pruning::prune(cache, task, relaxed, init, goal, unit_costs).relaxed
}

/// Searches `task` from `init` to `goal`, with the pruning that `cache` (if any) keeps from
/// earlier searches, evaluating `heuristic` if given (it must equal the one `options` names on
/// every state: a [`SharedGoal`](crate::heuristic::SharedGoal) for `goal`), else the one
/// `options` names.
///
/// Operators that cannot apply in any state reachable from `init` (relaxed reachability: e.g.
/// another robot's actions while one robot acts) are left out of the search when that leaves out
/// at least a fifth of them or the heuristic wants unit costs (otherwise `successors` serves), and
/// the heuristic's relaxation keeps only the reachable operators that matter to `goal`
/// ([`goal_relevant`](crate::heuristic::goal_relevant)): the same heuristic values from fewer
/// operators.
#[allow(clippy::too_many_arguments)]
pub fn search(
    task: &Task,
    relaxed: &crate::heuristic::RelaxedTask,
    successors: &SuccessorGenerator,
    cache: Option<&PruningCache>,
    init: &State,
    goal: &crate::task::Goal,
    options: &SearchOptions,
    heuristic: Option<&mut dyn Heuristic>,
) -> SearchResult {
    let start = Instant::now();
    let unit_costs = options.unit_cost_heuristic;
    let pruning = pruning::prune(cache, task, relaxed, init, goal, unit_costs);
    let relaxed = &*pruning.relaxed;
    let successors = pruning.successors(task).unwrap_or(successors);
    let mut space = SearchSpace {
        task,
        successors,
        registry: StateRegistry::new(init.words().len()),
        nodes: Vec::new(),
        stats: SearchStats::default(),
    };
    let mut limits = Limits::new(options, start, init.words().len());
    let outcome = if goal.alternatives.is_empty() {
        Outcome::Unsolvable
    } else {
        let mut own: Option<Box<dyn Heuristic + '_>> = None;
        let h: &mut dyn Heuristic = match heuristic {
            Some(h) => h,
            None => own.insert(options.heuristic.build(task, relaxed, goal)).as_mut(),
        };
        match options.algorithm {
            Algorithm::Astar => astar::run(&mut space, h, init, goal, &mut limits, options.weight.max(1)),
            Algorithm::Gbfs => gbfs::run(&mut space, h, init, goal, &mut limits),
            Algorithm::LazyGbfs => lazy::run(&mut space, h, init, goal, &mut limits),
        }
    };
    let mut stats = space.stats;
    stats.search_ms = start.elapsed().as_secs_f64() * 1e3;
    SearchResult { outcome, stats }
}

#[cfg(test)]
mod tests {
    use super::Algorithm;

    #[test]
    fn each_algorithm_reads_back_from_its_name() {
        for a in Algorithm::ALL {
            assert_eq!(a.name().parse::<Algorithm>(), Ok(a));
        }
    }
}
