//! Policies choose the plan a robot executes for its task. The myopic baseline takes the
//! planner's plan; the anticipatory policies of the paper choose among candidate plans.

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
    /// The robots present.
    pub present: &'a [String],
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
    /// The plan for the task, or `None` if none was found within the limits.
    fn decide(&mut self, ctx: &StepContext<'_>) -> Option<Decision>;
}

/// The searches every policy uses for one task, tried in turn: weighted A* (w = 2) with h_FF,
/// close to the paper's "ff-astar" in plan cost and far faster on long tasks; then, if it runs
/// out of expansions, eager greedy search with unit-cost h_FF and preferred operators, which
/// finds plans for the long help-laden tasks that A* cannot finish (with real costs the 100 s
/// help actions flatten the heuristic into plateaus); last, lazy greedy search, which solves a
/// few tasks on which eager search stalls.
pub fn task_search_portfolio() -> [SearchOptions; 3] {
    let greedy = |algorithm, max_expansions| SearchOptions {
        algorithm,
        unit_cost_heuristic: true,
        max_expansions,
        time_limit: Some(Duration::from_secs(10)),
        ..SearchOptions::default()
    };
    [
        SearchOptions {
            algorithm: Algorithm::Astar,
            weight: 2,
            max_expansions: 2_000,
            time_limit: Some(Duration::from_secs(10)),
            ..SearchOptions::default()
        },
        greedy(Algorithm::Gbfs, 20_000),
        greedy(Algorithm::LazyGbfs, 50_000),
    ]
}

/// Plans `goal` from `state` with [`task_search_portfolio`]; `None` if no search found a plan.
pub fn plan_task(grounded: &Grounded, state: &State, goal: &Goal) -> Option<Plan> {
    for options in task_search_portfolio() {
        match grounded.search(state, goal, &options).outcome {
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

    fn decide(&mut self, ctx: &StepContext<'_>) -> Option<Decision> {
        let plan = plan_task(ctx.grounded, ctx.state, ctx.goal)?;
        let end = plan.end_state(ctx.grounded.task(), ctx.state);
        Some(Decision { plan, end })
    }
}
