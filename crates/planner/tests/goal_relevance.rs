//! Restricting the heuristic's relaxation to the operators that matter to the goal
//! (`heuristic::goal_relevant`, which every search does) changes no heuristic value and no
//! preferred operator. Checked on real files with negative preconditions, conditional effects
//! and action costs, along a pseudo-random walk from each initial state: at every state h_max,
//! h_add and h_FF (with its preferred operators) from the restricted relaxation must equal those
//! from the whole one. Run natively and, compiled to wasm32, in headless Chromium.

mod common;

use common::{assert_same_heuristic, grounded, random_walk};
use courtesy_planner::heuristic::{
    goal_relevant, max_relaxed_cost, Combine, RelaxedExploration, RelaxedTask, FF,
};
use courtesy_planner::Grounded;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// Compares the heuristics along a walk of `steps` random applicable operators; returns how
/// many operators the restriction left out.
fn same_values_along_a_walk(g: &Grounded, steps: usize) -> usize {
    let task = g.task();
    let goal = g.goal();
    let whole = RelaxedTask::new(task);
    let all = vec![true; task.operators.len()];
    // The queue is chosen by the dearest operator, which the search computes without building
    // the relaxation it would otherwise use.
    assert_eq!(max_relaxed_cost(task, &all, false), whole.max_cost());
    assert_eq!(max_relaxed_cost(task, &all, true), RelaxedTask::restricted(task, &all, true).max_cost());
    let relevant = goal_relevant(task, &all, goal);
    let part = RelaxedTask::restricted(task, &relevant, false).with_queue_of(whole.max_cost());
    let mut ff = [FF::new(task, &whole, goal), FF::new(task, &part, goal)];
    let mut add = [&whole, &part].map(|r| RelaxedExploration::new(r, goal, Combine::Add));
    let mut max = [&whole, &part].map(|r| RelaxedExploration::new(r, goal, Combine::Max));
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    for (step, state) in random_walk(g, &mut seed, steps).iter().enumerate() {
        assert_same_heuristic(&mut ff, state, "h_FF at step", step);
        assert_same_heuristic(&mut add, state, "h_add at step", step);
        assert_same_heuristic(&mut max, state, "h_max at step", step);
    }
    relevant.iter().filter(|&&r| !r).count()
}

#[wasm_bindgen_test(unsupported = test)]
fn the_restaurant_with_negative_preconditions_and_costs() {
    let domain = file!("domains/restaurant/domain.pddl");
    let left_out = [
        file!("tests/fixtures/restaurant/food-on-stove.pddl"),
        file!("tests/fixtures/restaurant/pan-on-high-shelf.pddl"),
    ]
    .map(|problem| same_values_along_a_walk(&grounded(domain, problem), 300));
    assert!(left_out.iter().all(|&n| n > 0), "nothing left out: {left_out:?}");
}

/// In these every operator can matter to the goal, so the restriction must keep them all.
#[wasm_bindgen_test(unsupported = test)]
fn ipc_tasks_with_conditional_effects_and_costs() {
    for (domain, problem) in [
        (file!("tests/ipc/miconic-fulladl/domain.pddl"), file!("tests/ipc/miconic-fulladl/f5-0.pddl")),
        (
            file!("tests/ipc/elevators-opt08-strips/domain.pddl"),
            file!("tests/ipc/elevators-opt08-strips/p01.pddl"),
        ),
        (file!("tests/ipc/gripper/domain.pddl"), file!("tests/ipc/gripper/prob01.pddl")),
        (
            file!("tests/ipc/parcprinter-opt11-strips/p01-domain.pddl"),
            file!("tests/ipc/parcprinter-opt11-strips/p01.pddl"),
        ),
    ] {
        assert_eq!(same_values_along_a_walk(&grounded(domain, problem), 200), 0);
    }
}
