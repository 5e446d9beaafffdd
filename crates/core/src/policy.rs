//! Policies choose the plan a robot executes for its task. The myopic baseline takes the
//! planner's plan; the anticipatory policies of the paper choose among candidate plans.

use crate::error::CoreError;
use crate::task::Task;
use crate::world::World;
use courtesy_planner::{Algorithm, Goal, Grounded, Outcome, Plan, SearchOptions, State};
use std::time::Duration;

/// Everything a policy may look at when choosing a plan for one task.
pub struct StepContext<'a> {
    /// The world.
    pub world: &'a World,
    /// Its grounded task.
    pub grounded: &'a Grounded,
    /// The current state, with the task's robot acting.
    pub state: &'a State,
    /// The task.
    pub task: &'a Task,
    /// Its goal.
    pub goal: &'a Goal,
    /// The robots present (who can help).
    pub present: &'a [String],
    /// The robots that receive tasks in this sequence (whose futures courtesy weighs): the
    /// robots present, unless some present robot is only there to help.
    pub tasked: &'a [String],
    /// Whether this is the last task of the sequence (no future to anticipate).
    pub is_last: bool,
}

/// A chosen plan and the state it ends in.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The plan.
    pub plan: Plan,
    /// Its terminal state, the next task's start.
    pub end: State,
}

/// Chooses plans.
pub trait Policy {
    /// A short name: `myopic`, `selfish`, `courteous`.
    fn name(&self) -> &'static str;
    /// The plan for the task, or `None` if none was found within the limits; an error if the
    /// policy could not judge the candidates (e.g. its estimator failed).
    fn decide(&mut self, ctx: &StepContext<'_>) -> Result<Option<Decision>, CoreError>;

    /// The candidates the last decision weighed, scored: why it chose its plan (none for a
    /// policy that does not choose among candidates).
    fn explanation(&self) -> &[crate::anticipatory::ScoredCandidate] {
        &[]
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

/// The cheaper searches for proxy tasks of focused sampling: a proxy that these do not solve
/// is dropped, not chased (there are many proxies, and the base plan is always a candidate).
pub fn proxy_search_portfolio() -> [SearchOptions; 2] {
    let [astar, greedy, _, _] = task_search_portfolio();
    [astar, greedy]
}

/// Plans `goal` from `state` with [`task_search_portfolio`]; `None` if no search found a plan.
pub fn plan_task(grounded: &Grounded, state: &State, goal: &Goal) -> Option<Plan> {
    plan_with(grounded, state, goal, &task_search_portfolio())
}

/// Plans `goal` from `state` with each of `portfolio` in turn until one finds a plan or proves
/// there is none.
pub fn plan_with(
    grounded: &Grounded,
    state: &State,
    goal: &Goal,
    portfolio: &[SearchOptions],
) -> Option<Plan> {
    if goal.holds(state) {
        return Some(Plan::default());
    }
    for options in portfolio {
        match grounded.search(state, goal, options).outcome {
            Outcome::Solved(plan) => return Some(plan),
            Outcome::Unsolvable => return None,
            Outcome::LimitReached(_) => {}
        }
    }
    None
}

/// Solves each task at least cost as the planner finds it, with no thought for the future.
#[derive(Debug, Default, Clone)]
pub struct Myopic;

impl Policy for Myopic {
    fn name(&self) -> &'static str {
        "myopic"
    }

    fn decide(&mut self, ctx: &StepContext<'_>) -> Result<Option<Decision>, CoreError> {
        let Some(plan) = plan_task(ctx.grounded, ctx.state, ctx.goal) else { return Ok(None) };
        let end = plan.end_state(ctx.grounded.task(), ctx.state);
        Ok(Some(Decision { plan, end }))
    }
}
