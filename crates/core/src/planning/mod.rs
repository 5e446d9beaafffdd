//! Planning one task: the portfolio of searches every policy, the oracle, focused sampling and
//! the proactive helper use, what a plan's help calls are, what a task with no plan costs, and
//! which tasks have no plan. Costs are in [`crate::cost`]'s unit.

use crate::error::CoreError;
use crate::world::task::Task;
use crate::world::World;
use courtesy_planner::heuristic::{SharedFF, SharedGoal};
use courtesy_planner::{
    Algorithm, Cost, Goal, Grounded, HeuristicKind, OpId, Outcome, PairReachability, Plan, SearchOptions,
    State,
};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::time::Duration;

/// What one `help-*` action costs, in tenths of a second (100 s, the paper's; the domains
/// write it as `(increase (total-cost) 1000)`).
pub const HELP_COST: Cost = 1000;

/// What a task costs when no plan is found for it, in tenths of a second: four help calls
/// (400 s), the lab code's ratio of failure charge to help cost. The task is then skipped and
/// the world left as it was.
pub const FAILED_TASK_COST: Cost = 4 * HELP_COST;

/// Why a task has no plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Failure {
    /// A proof that none exists (relaxed reachability, h² pair reachability, the task's
    /// mutexes, or the whole reachable state space searched): nobody present can do some step of
    /// it.
    Unsolvable,
    /// Every search stopped at its limits, the larger budget of [`retry_search_portfolio`]
    /// included: a plan may exist.
    LimitReached,
}

impl Failure {
    /// `unsolvable` or `limit-reached`.
    pub fn name(self) -> &'static str {
        match self {
            Failure::Unsolvable => "unsolvable",
            Failure::LimitReached => "limit-reached",
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Failure::Unsolvable => "no plan exists with the robots present",
            Failure::LimitReached => "the searches reached their limits (a plan may exist)",
        })
    }
}

/// The searches every policy (and the oracle) uses for one task, tried in turn: weighted A*
/// (w = 2) with h_FF, close to the paper's "ff-astar" in plan cost, for the tasks it finishes
/// within 300 expansions (most of them); then eager greedy search with h_FF and preferred
/// operators, for the long help-laden tasks where the 100 s help actions flatten A*'s
/// f-values into plateaus, first with real then with unit costs; last lazy greedy search,
/// which solves in milliseconds the few tasks on which eager search stalls for seconds.
///
/// Measured on every task of 16 restaurant and 16 home worlds (`examples/portfolio_probe.rs`):
/// against A* with 2000 expansions before the greedy searches, 2.1x (restaurant) and 4.3x
/// (home) faster, with plan costs 1.4% higher (restaurant) and 1.5% lower (home). Capping the
/// eager greedy stages at 1000 expansions (20,000 before) changes no plan there and removes the
/// multi-second searches met along sequences (`examples/slow_probe.rs`); the lazy stage's
/// 10,000 expansions (it needed at most 2,888 there) bound the time spent on the tasks that
/// have no plan but that relaxed reachability does not prove so.
///
/// The expansion caps bound every stage; the time limit is only a guard against hangs, far
/// above the slowest stage measured (about 0.7 s), because a limit that fires makes plans
/// depend on the machine's speed and load.
pub fn task_search_portfolio() -> [SearchOptions; 4] {
    let greedy = |algorithm, unit_cost_heuristic, max_expansions| SearchOptions {
        algorithm,
        unit_cost_heuristic,
        max_expansions,
        time_limit: Some(GUARD_TIME),
        ..SearchOptions::default()
    };
    [
        SearchOptions {
            algorithm: Algorithm::Astar,
            weight: 2,
            max_expansions: 300,
            time_limit: Some(GUARD_TIME),
            ..SearchOptions::default()
        },
        greedy(Algorithm::Gbfs, false, 1_000),
        greedy(Algorithm::Gbfs, true, 1_000),
        greedy(Algorithm::LazyGbfs, true, 10_000),
    ]
}

/// The per-stage time limit of [`task_search_portfolio`].
const GUARD_TIME: Duration = Duration::from_secs(60);

/// The larger budget a task gets when every search of [`task_search_portfolio`] stopped at its
/// caps, before it is failed: weighted A* (w = 2) with h_add instead of h_FF, then the greedy
/// searches with twenty times their expansions. A task that these do not solve either is failed
/// as [`Failure::LimitReached`], not as unsolvable. The h_add stage is there because h_FF can
/// mislead every search of the portfolio: two `clear-containers` tasks met along three-robot
/// sequences (six and nine items at the sink; seeds 2 and 11) exhausted 300,000 eager and lazy
/// greedy expansions and A* with h_FF at every weight from 1 to 5, and A* with h_add solved
/// each in 0.01 s.
pub fn retry_search_portfolio() -> [SearchOptions; 3] {
    let greedy = |algorithm, max_expansions| SearchOptions {
        algorithm,
        unit_cost_heuristic: true,
        max_expansions,
        time_limit: Some(GUARD_TIME),
        ..SearchOptions::default()
    };
    [
        SearchOptions {
            algorithm: Algorithm::Astar,
            heuristic: HeuristicKind::Add,
            weight: 2,
            max_expansions: 50_000,
            time_limit: Some(GUARD_TIME),
            ..SearchOptions::default()
        },
        greedy(Algorithm::Gbfs, 20_000),
        greedy(Algorithm::LazyGbfs, 200_000),
    ]
}

/// The cheaper searches for proxy tasks of focused sampling: a proxy that these do not solve
/// is dropped, not chased (there are many proxies, and the base plan is always a candidate).
pub fn proxy_search_portfolio() -> [SearchOptions; 2] {
    let [astar, greedy, _, _] = task_search_portfolio();
    [astar, greedy]
}

/// Plans `goal` from `state` with [`task_search_portfolio`], then, if every search stopped at
/// its caps, with [`retry_search_portfolio`]; the failure says which way none was found.
pub fn plan_task(grounded: &Grounded, state: &State, goal: &Goal) -> Result<Plan, Failure> {
    match plan_with(grounded, state, goal, &task_search_portfolio()) {
        Err(Failure::LimitReached) => plan_with(grounded, state, goal, &retry_search_portfolio()),
        found => found,
    }
}

/// Whether h² reachability from `state` proves that `goal` has no plan ([`PairReachability`]):
/// asked of a goal that a portfolio's first stage did not reach, since the dead ends the
/// relaxation misses (a pan that only a robot who is absent could clean again) would otherwise
/// spend every later stage's budget, and the larger budget's (about 30 s) after them.
pub fn pairs_unreachable(grounded: &Grounded, state: &State, goal: &Goal) -> bool {
    PairReachability::from_state(grounded.task(), state).is_some_and(|r| !r.reaches(goal))
}

/// Plans `goal` from `state` with each of `portfolio` in turn until one finds a plan or proves
/// there is none.
pub fn plan_with(
    grounded: &Grounded,
    state: &State,
    goal: &Goal,
    portfolio: &[SearchOptions],
) -> Result<Plan, Failure> {
    plan_with_effort(grounded, state, goal, portfolio).0
}

/// What the searches of one [`plan_with_effort`] did, summed over the stages it ran.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SearchEffort {
    /// States expanded.
    pub expanded: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
}

/// [`plan_with`], and what its searches did.
pub fn plan_with_effort(
    grounded: &Grounded,
    state: &State,
    goal: &Goal,
    portfolio: &[SearchOptions],
) -> (Result<Plan, Failure>, SearchEffort) {
    plan_stages(grounded, state, goal, portfolio, None)
}

/// [`plan_with_effort`] for goal `k` of the goals that `shared` evaluates from `state`: the
/// portfolio's weighted A* stages with h_FF of real costs read its values, which are that
/// h_FF's (a state is explored once for all the goals), so the plan and the effort are the
/// same as without it.
pub fn plan_with_effort_shared(
    grounded: &Grounded,
    state: &State,
    (shared, k): (&RefCell<SharedFF<'_>>, usize),
    portfolio: &[SearchOptions],
) -> (Result<Plan, Failure>, SearchEffort) {
    let goals = shared.borrow().goals();
    plan_stages(grounded, state, &goals[k], portfolio, Some((shared, k)))
}

fn plan_stages(
    grounded: &Grounded,
    state: &State,
    goal: &Goal,
    portfolio: &[SearchOptions],
    shared: Option<(&RefCell<SharedFF<'_>>, usize)>,
) -> (Result<Plan, Failure>, SearchEffort) {
    let mut effort = SearchEffort::default();
    if goal.holds(state) {
        return (Ok(Plan::default()), effort);
    }
    // A goal that asks for two facts that never hold together (a box at the pantry and at the
    // sink) would otherwise cost every stage its whole budget: the relaxation reaches both.
    if grounded.mutexes().prove_unreachable(state, goal) {
        return (Err(Failure::Unsolvable), effort);
    }
    for (stage, options) in portfolio.iter().enumerate() {
        // A goal the first stage did not reach may be a dead end that the relaxation misses;
        // proving it costs a few milliseconds, the later stages far more.
        if stage == 1 && pairs_unreachable(grounded, state, goal) {
            return (Err(Failure::Unsolvable), effort);
        }
        // A* reads no preferred operators, which the shared values do not give.
        let shares = options.algorithm == Algorithm::Astar
            && options.heuristic == HeuristicKind::FF
            && !options.unit_cost_heuristic;
        let result = match shared.filter(|_| shares) {
            Some((shared, goal_index)) => {
                grounded.search_with(state, goal, options, &mut SharedGoal { shared, goal: goal_index })
            }
            None => grounded.search(state, goal, options),
        };
        effort.expanded += result.stats.expanded;
        effort.evaluated += result.stats.evaluated;
        match result.outcome {
            Outcome::Solved(plan) => return (Ok(plan), effort),
            Outcome::Unsolvable => return (Err(Failure::Unsolvable), effort),
            Outcome::LimitReached(_) => {}
        }
    }
    (Err(Failure::LimitReached), effort)
}

/// Whether relaxed reachability alone proves that `goal` cannot be reached from `state` (no
/// search: one evaluation of h_FF): a task nobody present can do. Cheap enough to ask of every
/// task of a robot whenever one is reassigned.
pub fn relaxed_unsolvable(grounded: &Grounded, state: &State, goal: &Goal) -> bool {
    let probe = SearchOptions { max_expansions: 0, ..SearchOptions::default() };
    !goal.holds(state) && grounded.search(state, goal, &probe).outcome == Outcome::Unsolvable
}

/// Whether operator `op` of `grounded` is a `help-*` action: another robot's costly help.
pub fn is_help(grounded: &Grounded, op: OpId) -> bool {
    grounded.task().operators[op as usize].name.starts_with("(help-")
}

/// The operators of `grounded` that are not help actions ([`is_help`]); `None` when it has
/// none, so that leaving them out would change nothing.
pub fn operators_without_help(grounded: &Grounded) -> Option<Vec<bool>> {
    let ops = 0..grounded.task().operators.len() as OpId;
    let keep: Vec<bool> = ops.map(|o| !is_help(grounded, o)).collect();
    keep.contains(&false).then_some(keep)
}

/// How many help actions ([`is_help`]) `plan` calls.
pub fn help_calls(grounded: &Grounded, plan: &Plan) -> usize {
    plan.ops.iter().filter(|&&o| is_help(grounded, o)).count()
}

/// The tasks of `tasked` robots that have no plan from the world's initial state (with
/// `present` robots there to help): what an edit broke, to show beside it.
pub fn unsolvable_tasks(
    world: &World,
    present: &[String],
    tasked: &[String],
) -> Result<Vec<Task>, CoreError> {
    let grounded = world.grounded()?;
    let init = world.initial_state(present)?;
    let mut out = Vec::new();
    for robot in tasked {
        let start = world.with_acting(&init, robot)?;
        for (task, _) in &world.responsibilities(robot)?.tasks {
            if plan_task(&grounded, &start, &world.goal(task)?).is_err() {
                out.push(task.clone());
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::edit::{apply, Edit};
    use crate::world::WorldKind;

    fn edit(text: &str) -> Edit {
        text.parse().unwrap()
    }

    #[test]
    fn a_broken_task_is_reported() {
        let w = World::generate(WorldKind::Restaurant, 1);
        let robots = vec!["cleaner".to_string()];
        let is_clean_pans = |t: &Task| t.id == "clean-item" && t.args == ["pan"];
        assert!(!unsolvable_tasks(&w, &robots, &robots).unwrap().iter().any(is_clean_pans));
        // Every pan on the high shelf and the Cook absent: nobody can bring one down to wash it.
        let mut dirty = w.clone();
        for p in w.objects.iter().filter(|o| o.class == "pan") {
            dirty = apply(&dirty, &edit(&format!("mvo:{}:high-shelf", p.name))).unwrap();
            dirty = apply(&dirty, &edit(&format!("set:{}:dirty:1", p.name))).unwrap();
        }
        let broken = unsolvable_tasks(&dirty, &robots, &robots).unwrap();
        assert!(broken.iter().any(is_clean_pans), "{broken:?}");
        // The same cleaner present but given no tasks (a free robot): none of its are listed.
        let with_server = vec!["server".to_string(), "cleaner".to_string()];
        let broken = unsolvable_tasks(&dirty, &with_server, &with_server[..1]).unwrap();
        assert!(broken.iter().all(|t| t.robot == "server"), "{broken:?}");
    }
}
