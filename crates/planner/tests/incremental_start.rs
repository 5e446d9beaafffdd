//! An exploration that starts from the facts that changed since the last state it explored,
//! and follows only the literals that a precondition or the goal names, gives the same
//! heuristic values and preferred operators as the exploration before either (every fact of
//! each state settled from the queue, every literal followed). Checked along random walks (one
//! operator apart, as a search's successive states mostly are) and between states of different
//! walks (many facts apart), in the restaurant and the home (negative preconditions, costs,
//! disjunctive goals) and IPC tasks with conditional effects (miconic-fulladl) and costs
//! (transport), where the exploration starts from what changed; and in two where it must not
//! (elevators has operators of cost 0, parcprinter costs too large for the bucket queue). Run
//! natively and, compiled to wasm32, in headless Chromium.

mod common;

use common::{assert_same_heuristic, grounded, random_walk};
use courtesy_planner::heuristic::{Combine, RelaxedExploration, RelaxedTask, FF};
use courtesy_planner::{Goal, Grounded, State};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// States of `walks` random walks of `steps`, walk after walk, then the same states with the
/// walks interleaved, so that successive states are far apart.
fn states(g: &Grounded, walks: usize, steps: usize) -> Vec<State> {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let walks: Vec<Vec<State>> = (0..walks).map(|_| random_walk(g, &mut seed, steps)).collect();
    let longest = walks.iter().map(Vec::len).max().unwrap_or(0);
    let interleaved = (0..longest).flat_map(|i| walks.iter().filter_map(move |w| w.get(i).cloned()));
    walks.iter().flatten().cloned().chain(interleaved).collect()
}

/// An exploration for `goal` and its reference.
fn with_reference<'t>(
    relaxed: &'t RelaxedTask,
    goal: &'t Goal,
    combine: Combine,
) -> [RelaxedExploration<'t>; 2] {
    let reference = RelaxedExploration::new(relaxed, goal, combine).settling_everything_from_the_queue();
    [RelaxedExploration::new(relaxed, goal, combine), reference]
}

/// Compares h_FF (with its preferred operators), h_add and h_max against the reference at
/// every state; returns how many states the goal did not hold in and how many of those the
/// exploration started from what changed.
fn same_values(g: &Grounded, goal: &Goal, states: &[State]) -> (usize, usize) {
    let task = g.task();
    let relaxed = RelaxedTask::new(task);
    let mut ff =
        [FF::new(task, &relaxed, goal), FF::new(task, &relaxed, goal).settling_everything_from_the_queue()];
    let nowhere = Goal { alternatives: Vec::new() };
    let (mut add, mut max, mut whole) = (
        with_reference(&relaxed, goal, Combine::Add),
        with_reference(&relaxed, goal, Combine::Max),
        with_reference(&relaxed, &nowhere, Combine::Max),
    );
    let mut incremental = 0;
    for (i, state) in states.iter().enumerate() {
        incremental += usize::from(!goal.holds(state) && add[0].starts_from_what_changed(state));
        assert_same_heuristic(&mut ff, state, "h_FF at state", i);
        assert_same_heuristic(&mut add, state, "h_add at state", i);
        assert_same_heuristic(&mut max, state, "h_max at state", i);
        // With no goal every fact is explored, as the search's reachability analysis does.
        let [a, b] = &mut whole;
        a.explore(state);
        b.explore(state);
        assert!(
            (0..2 * task.num_facts() as u32).all(|f| a.reached(f) == b.reached(f)),
            "reached at state {i}"
        );
    }
    (states.iter().filter(|s| !goal.holds(s)).count(), incremental)
}

#[wasm_bindgen_test(unsupported = test)]
fn in_the_restaurant_and_the_home() {
    for (domain, problem, goals) in world_tasks_with_goals!() {
        let g = grounded(domain, problem);
        let states = states(&g, 3, 120);
        assert!(states.len() > 300, "{}", g.problem().name);
        let (mut open, mut incremental) = same_values(&g, g.goal(), &states);
        for text in goals {
            let goal = g.parse_goal("goal", text).unwrap_or_else(|e| panic!("{text}: {e}"));
            let (o, i) = same_values(&g, &goal, &states);
            (open, incremental) = (open + o, incremental + i);
        }
        assert!(open > states.len(), "{}: the goals hold almost everywhere", g.problem().name);
        assert_eq!(
            incremental,
            open,
            "{}: not every exploration started from what changed",
            g.problem().name
        );
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn in_ipc_tasks_with_conditional_effects_and_costs() {
    // Elevators has operators of cost 0 and parcprinter costs too large for the bucket queue.
    let starts_from_what_changed = [true, true, true, false, true, false];
    for ((domain, problem), starts_from_what_changed) in
        six_ipc_tasks!().into_iter().zip(starts_from_what_changed)
    {
        let g = grounded(domain, problem);
        let (open, incremental) = same_values(&g, g.goal(), &states(&g, 3, 100));
        assert!(open > 0, "{}", g.problem().name);
        let expected = if starts_from_what_changed { open } else { 0 };
        assert_eq!(
            incremental,
            expected,
            "{}: explorations that started from what changed",
            g.problem().name
        );
    }
}
