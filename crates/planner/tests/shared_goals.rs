//! Several goals searched from one start with one shared exploration a state
//! (`heuristic::SharedGoals`) get, goal by goal, the h_FF that each goal's own heuristic gives,
//! and searches that read the shared values find the same plans with the same counts. Checked
//! along random walks in the restaurant and the home (negative preconditions, costs,
//! disjunctive goals), in IPC tasks with conditional effects (miconic-fulladl) and costs
//! (transport), and in two where the exploration cannot start from what changed (elevators has
//! operators of cost 0, parcprinter costs too large for the bucket queue). Run natively and,
//! compiled to wasm32, in headless Chromium.

mod common;

use common::{grounded, next_random, random_walk};
use courtesy_planner::heuristic::{Combine, Heuristic, RelaxedExploration, RelaxedTask, SharedGoal, FF};
use courtesy_planner::{Algorithm, Conjunction, Goal, Grounded, SearchOptions, State};
use std::cell::RefCell;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// The task's goal, each half of its first alternative and each of that alternative's first
/// few literals alone: goals that share most of their literals, as focused sampling's proxies
/// share the task's.
fn related_goals(g: &Grounded) -> Vec<Goal> {
    let mut goals = vec![g.goal().clone()];
    if let Some(first) = g.goal().alternatives.first() {
        let half = first.pos.len() / 2;
        let (a, b) = first.pos.split_at(half);
        for pos in [a, b] {
            goals
                .push(Goal { alternatives: vec![Conjunction { pos: pos.to_vec(), neg: first.neg.clone() }] });
        }
        for &f in first.pos.iter().take(4) {
            goals.push(Goal::all_of(vec![f]));
        }
    }
    goals.retain(|goal| {
        !goal.alternatives.is_empty()
            && goal.alternatives.iter().all(|a| !a.pos.is_empty() || !a.neg.is_empty())
    });
    goals
}

/// States of three random walks from the initial state, walk after walk.
fn states(g: &Grounded, steps: usize) -> Vec<State> {
    let mut seed = 0x51f1_5eed_1234_abcd_u64;
    (0..3).flat_map(|_| random_walk(g, &mut seed, steps)).collect()
}

/// Asks the shared values of every goal at every state, in an order that changes from state to
/// state (so that one goal's exploration serves another's later question), and a goal no
/// longer wanted once a third of the states are done (asked again anyway), against each goal's
/// own h_FF; returns how many explorations the shared values made against the questions asked.
fn same_values(g: &Grounded, goals: &[Goal], states: &[State]) -> (u64, usize) {
    let task = g.task();
    let whole = RelaxedTask::new(task);
    let mut own: Vec<FF<'_>> = goals.iter().map(|goal| FF::new(task, &whole, goal)).collect();
    let shared = g.shared_goals(g.init(), goals.to_vec());
    let mut values = shared.evaluations(task);
    let mut seed = 7u64;
    let mut asked = 0;
    for (i, state) in states.iter().enumerate() {
        if i == states.len() / 3 {
            values.done_with(0);
        }
        let first = next_random(&mut seed) as usize;
        for j in 0..goals.len() {
            let k = (first + j) % goals.len();
            asked += 1;
            assert_eq!(values.evaluate(k, state), own[k].evaluate(state), "goal {k} at state {i}");
        }
    }
    (values.counts().0, asked)
}

/// One exploration for all `goals` against each goal's own, with h_add and h_max: after
/// exploring for goal k, every goal it reports done has the best alternative (and value) its own
/// exploration gives. Returns how many of the explorations for several goals started from what
/// changed, and how many could have (at states where no goal holds).
fn same_best_alternatives(g: &Grounded, goals: &[Goal], states: &[State]) -> (usize, usize) {
    let relaxed = RelaxedTask::new(g.task());
    let combined = Goal { alternatives: goals.iter().flat_map(|goal| goal.alternatives.clone()).collect() };
    let mut first = vec![0u32];
    for goal in goals {
        first.push(first.last().unwrap() + goal.alternatives.len() as u32);
    }
    let (mut incremental, mut explored) = (0, 0);
    for combine in [Combine::Add, Combine::Max] {
        let mut all = RelaxedExploration::for_goals(&relaxed, &combined, first.clone(), combine);
        let mut own: Vec<_> =
            goals.iter().map(|goal| RelaxedExploration::new(&relaxed, goal, combine)).collect();
        for (i, state) in states.iter().enumerate() {
            let k = i % goals.len();
            if !goals.iter().any(|goal| goal.holds(state)) {
                incremental += usize::from(all.starts_from_what_changed(state));
                explored += 1;
            }
            all.explore_for(state, k);
            assert!(all.goal_done(k), "goal {k} at state {i}: not explored as far as its own");
            for (j, own) in own.iter_mut().enumerate().filter(|(j, _)| all.goal_done(*j)) {
                own.explore(state);
                let mine = own.best_alternative().map(|(alt, v)| (alt + first[j] as usize, v));
                assert_eq!(
                    all.best_alternative_of(j),
                    mine,
                    "{combine:?}, goal {j} after goal {k}, state {i}"
                );
            }
        }
    }
    (incremental, explored)
}

/// Each goal searched by weighted A* from the start, with its own h_FF and with the shared
/// values, goal after goal as focused sampling plans its proxies: the same outcome and counts.
fn same_searches(g: &Grounded, goals: &[Goal]) {
    let options = SearchOptions {
        algorithm: Algorithm::Astar,
        weight: 2,
        max_expansions: 300,
        ..SearchOptions::default()
    };
    let shared = g.shared_goals(g.init(), goals.to_vec());
    let values = RefCell::new(shared.evaluations(g.task()));
    for (k, goal) in goals.iter().enumerate() {
        let alone = g.search(g.init(), goal, &options);
        let with = g.search_with(g.init(), goal, &options, &mut SharedGoal { shared: &values, goal: k });
        assert_eq!(alone.outcome, with.outcome, "{}: goal {k}", g.problem().name);
        let counts = |s: &courtesy_planner::SearchStats| (s.expanded, s.generated, s.evaluated);
        assert_eq!(counts(&alone.stats), counts(&with.stats), "{}: goal {k}", g.problem().name);
        values.borrow_mut().done_with(k);
    }
}

fn check(domain: &str, problem: &str, extra: &[&str]) -> (u64, usize) {
    let g = grounded(domain, problem);
    let mut goals = related_goals(&g);
    for text in extra {
        goals.push(g.parse_goal("goal", text).unwrap_or_else(|e| panic!("{text}: {e}")));
    }
    assert!(goals.len() >= 3, "{}: too few goals", g.problem().name);
    same_searches(&g, &goals);
    let states = states(&g, 60);
    let (incremental, could) = same_best_alternatives(&g, &goals, &states);
    if incremental == 0 && could > 0 {
        // Where no exploration may start from what changed (operators of cost 0, or costs past
        // the bucket queue), the task says so.
        let relaxed = RelaxedTask::new(g.task());
        let own = RelaxedExploration::new(&relaxed, &goals[0], Combine::Add);
        assert!(
            !states
                .iter()
                .any(|s| !goals.iter().any(|goal| goal.holds(s)) && own.starts_from_what_changed(s)),
            "{}: a goal's own exploration starts from what changed, the shared one never",
            g.problem().name
        );
    }
    same_values(&g, &goals, &states)
}

#[wasm_bindgen_test(unsupported = test)]
fn in_the_restaurant_and_the_home() {
    let mut shared = (0, 0);
    for (domain, problem, goals) in world_tasks_with_goals!() {
        let (explorations, asked) = check(domain, problem, &goals);
        shared = (shared.0 + explorations, shared.1 + asked);
    }
    // A test that can fail: were each question its own exploration, nothing would be shared.
    assert!(shared.0 * 2 < shared.1 as u64, "{} explorations for {} questions", shared.0, shared.1);
}

#[wasm_bindgen_test(unsupported = test)]
fn in_ipc_tasks_with_conditional_effects_and_costs() {
    for (domain, problem) in six_ipc_tasks!() {
        check(domain, problem, &[]);
    }
}
