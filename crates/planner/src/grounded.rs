//! [`Grounded`]: a task grounded once, then searched from many initial states toward many goals.

use crate::ground::{self, lifted::AtomKey, GroundError, GroundLimits};
use crate::heuristic::RelaxedTask;
use crate::mutex::Mutexes;
use crate::search::{self, PruningCache, SearchOptions, SearchResult, SuccessorGenerator};
use crate::state::State;
use crate::task::{FactId, Goal, Task};
use courtesy_pddl::{self as pddl, PddlError, Source};
use rustc_hash::FxHashMap;
use std::sync::OnceLock;

/// Why a goal given as PDDL text could not be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GoalError {
    /// It does not parse or check against the domain and objects.
    #[error(transparent)]
    Pddl(#[from] PddlError),
    /// It is too complex to ground.
    #[error(transparent)]
    Ground(#[from] GroundError),
}

/// A grounded task with everything search needs, built once.
///
/// Grounding is the expensive, shared part; proxy tasks of focused sampling and the oracle's
/// rollouts differ only in initial state and goal, so they all search this one object.
pub struct Grounded {
    task: Task,
    relaxed: RelaxedTask,
    successors: SuccessorGenerator,
    universe: ground::lifted::Universe,
    fact_of: FxHashMap<AtomKey, FactId>,
    domain: pddl::Domain,
    problem: pddl::Problem,
    mutexes: OnceLock<Mutexes>,
    pruning: PruningCache,
}

impl Grounded {
    /// Grounds `problem` of `domain` within the default [`GroundLimits`] (at most
    /// [`crate::DEFAULT_MAX_INSTANCES`] action instances, no deadline).
    pub fn new(domain: pddl::Domain, problem: pddl::Problem) -> Result<Grounded, GroundError> {
        Self::with_limits(domain, problem, GroundLimits::default())
    }

    /// Grounds `problem` of `domain` within `limits`, refusing with an error that names the
    /// action concerned once it would make more instances or spend more work or time.
    pub fn with_limits(
        domain: pddl::Domain,
        problem: pddl::Problem,
        limits: GroundLimits,
    ) -> Result<Grounded, GroundError> {
        Self::build(domain, problem, &[], limits)
    }

    /// Grounds `problem`, keeping the predicates named in `fluent` as facts of the task even if
    /// no action changes them, so that searches may start from states that set them otherwise
    /// (e.g. which robot acts). Reachability starts from the problem's init, so it should hold
    /// every such atom that any later start state may hold.
    pub fn with_fluents(
        domain: pddl::Domain,
        problem: pddl::Problem,
        fluent: &[&str],
    ) -> Result<Grounded, GroundError> {
        Self::build(domain, problem, fluent, GroundLimits::default())
    }

    fn build(
        domain: pddl::Domain,
        problem: pddl::Problem,
        fluent: &[&str],
        limits: GroundLimits,
    ) -> Result<Grounded, GroundError> {
        let g = ground::ground_task(&domain, &problem, fluent, limits)?;
        let relaxed = RelaxedTask::new(&g.task);
        let successors = SuccessorGenerator::new(&g.task);
        Ok(Grounded {
            task: g.task,
            relaxed,
            successors,
            universe: g.universe,
            fact_of: g.fact_of,
            domain,
            problem,
            mutexes: OnceLock::new(),
            pruning: PruningCache::default(),
        })
    }

    /// The grounded task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The task's mutexes, proven on first use (a fixpoint over the pairs of facts that share
    /// their predicate or an argument; 40–60 ms for the worlds' tasks) and kept.
    pub fn mutexes(&self) -> &Mutexes {
        self.mutexes.get_or_init(|| Mutexes::of(&self.task))
    }

    /// What its searches have pruned so far, kept for the searches to come.
    pub fn pruning(&self) -> &PruningCache {
        &self.pruning
    }

    /// The lifted domain it was grounded from.
    pub fn domain(&self) -> &pddl::Domain {
        &self.domain
    }

    /// The lifted problem it was grounded from.
    pub fn problem(&self) -> &pddl::Problem {
        &self.problem
    }

    /// The problem's initial state.
    pub fn init(&self) -> &State {
        &self.task.init
    }

    /// The problem's goal.
    pub fn goal(&self) -> &Goal {
        &self.task.goal
    }

    /// The fact written `(pred arg ...)`, if it is a reachable fluent.
    pub fn fact(&self, atom: &str) -> Option<FactId> {
        let inner = atom.trim().strip_prefix('(')?.strip_suffix(')')?.to_lowercase();
        let mut parts = inner.split_whitespace();
        let pred = *self.universe.predicate_index.get(parts.next()?)?;
        let mut key = vec![pred];
        for p in parts {
            key.push(*self.universe.object_index.get(p)?);
        }
        self.fact_of.get(key.as_slice()).copied()
    }

    /// Grounds a goal written in PDDL over this task's objects, e.g.
    /// `(exists (?m - mug) (and (filled ?m) (on ?m table)))`. `name` labels errors.
    pub fn parse_goal(&self, name: &str, text: &str) -> Result<Goal, GoalError> {
        let src = Source::new(name, text);
        let cond = pddl::parse_condition(&src, &self.domain, &self.problem)?;
        Ok(self.ground_goal(&cond)?)
    }

    /// Grounds a checked goal formula.
    pub fn ground_goal(&self, cond: &pddl::Condition) -> Result<Goal, GroundError> {
        ground::ground_goal(&self.universe, &self.fact_of, cond)
    }

    /// Searches from `init` to `goal`. What the search prunes before it starts is kept for the
    /// searches after it ([`PruningCache`]): the same search either way, without the set-up.
    pub fn search(&self, init: &State, goal: &Goal, options: &SearchOptions) -> SearchResult {
        self.search_evaluating(init, goal, options, None)
    }

    /// [`search`](Self::search) with `heuristic` in place of the one `options` names, which it
    /// must equal on every state (a [`SharedGoal`](crate::heuristic::SharedGoal) for `goal`).
    pub fn search_with(
        &self,
        init: &State,
        goal: &Goal,
        options: &SearchOptions,
        heuristic: &mut dyn crate::heuristic::Heuristic,
    ) -> SearchResult {
        self.search_evaluating(init, goal, options, Some(heuristic))
    }

    fn search_evaluating(
        &self,
        init: &State,
        goal: &Goal,
        options: &SearchOptions,
        heuristic: Option<&mut dyn crate::heuristic::Heuristic>,
    ) -> SearchResult {
        let (task, relaxed, successors, cache) =
            (&self.task, &self.relaxed, &self.successors, Some(&self.pruning));
        search::search(task, relaxed, successors, cache, init, goal, options, heuristic)
    }

    /// `goals`, to be searched from `init` with h_FF of real costs sharing each state's
    /// exploration ([`SharedGoals`](crate::heuristic::SharedGoals)).
    pub fn shared_goals(&self, init: &State, goals: Vec<Goal>) -> crate::heuristic::SharedGoals {
        let combined = crate::heuristic::SharedGoals::combined(&goals);
        let relaxed =
            search::relaxation_for(&self.task, &self.relaxed, Some(&self.pruning), init, &combined, false);
        crate::heuristic::SharedGoals::new(relaxed, combined, goals)
    }
}
