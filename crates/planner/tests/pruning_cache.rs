//! The pruning a search makes before it starts (relaxed reachability from its start, then the
//! operators that matter to its goal), kept by `Grounded` for the searches after it, changes no
//! search: from states along pseudo-random walks, toward the problem's goal and toward facts that
//! later states of the walk hold, each search through the cache must expand, generate and
//! evaluate exactly what the same search computing its pruning anew does, and end the same way.
//! The reachability it prunes by is the exploration's: a fact is reachable exactly when h_max gives
//! it a finite cost. Run natively and, compiled to wasm32, in headless Chromium.

mod common;

use common::{grounded, next_random, random_walk};
use courtesy_planner::heuristic::{Combine, RelaxedExploration, RelaxedTask};
use courtesy_planner::search::{search, SuccessorGenerator};
use courtesy_planner::{Algorithm, Goal, Grounded, SearchOptions, State};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// The searches of the worlds' portfolios, small: weighted A* with real costs, eager greedy
/// search with unit costs.
fn portfolio() -> [SearchOptions; 2] {
    [
        SearchOptions {
            algorithm: Algorithm::Astar,
            weight: 2,
            max_expansions: 150,
            ..SearchOptions::default()
        },
        SearchOptions {
            algorithm: Algorithm::Gbfs,
            unit_cost_heuristic: true,
            max_expansions: 150,
            ..SearchOptions::default()
        },
    ]
}

/// Searches every (start, goal) twice over, through `g`'s cache and without one, and compares.
/// Returns how many reachable sets the cache ended with.
fn same_searches(g: &Grounded, starts: &[State], goals: &[Goal]) -> usize {
    let task = g.task();
    let relaxed = RelaxedTask::new(task);
    let successors = SuccessorGenerator::new(task);
    for round in 0..2 {
        for (i, start) in starts.iter().enumerate() {
            for (j, goal) in goals.iter().enumerate() {
                for options in &portfolio() {
                    let cached = g.search(start, goal, options);
                    let fresh = search(task, &relaxed, &successors, None, start, goal, options, None);
                    let at = format!("round {round}, start {i}, goal {j}, {:?}", options.algorithm);
                    assert_eq!(cached.outcome, fresh.outcome, "{at}");
                    let counts = |r: &courtesy_planner::SearchResult| {
                        (r.stats.expanded, r.stats.generated, r.stats.evaluated)
                    };
                    assert_eq!(counts(&cached), counts(&fresh), "{at}");
                }
            }
        }
    }
    let sets = g.pruning().sizes().0;
    g.pruning().clear();
    assert_eq!(g.pruning().sizes(), (0, 0));
    sets
}

/// Starts along a walk, and goals: single facts that some later state of the walk holds and its
/// start does not, then the problem's (the narrow goals first, so that a relaxation kept for the
/// wrong goal would lack operators that the problem's goal needs).
fn starts_and_goals(g: &Grounded, steps: usize) -> (Vec<State>, Vec<Goal>) {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let walk = random_walk(g, &mut seed, steps);
    let starts: Vec<State> = walk.iter().step_by(4).cloned().collect();
    let (first, last) = (&walk[0], walk.last().unwrap());
    let mut goals: Vec<Goal> =
        last.facts().filter(|&f| !first.has(f)).take(3).map(|f| Goal::all_of(vec![f])).collect();
    goals.push(g.goal().clone());
    (starts, goals)
}

#[wasm_bindgen_test(unsupported = test)]
fn the_restaurant_searches_the_same_through_the_cache() {
    let domain = file!("domains/restaurant/domain.pddl");
    for problem in [
        file!("tests/fixtures/restaurant/food-on-stove.pddl"),
        file!("tests/fixtures/restaurant/pan-on-high-shelf.pddl"),
    ] {
        let g = grounded(domain, problem);
        let (starts, goals) = starts_and_goals(&g, 40);
        assert!(goals.len() > 1, "the walk changed nothing");
        let reachable_sets = same_searches(&g, &starts, &goals);
        // The cache is used: far fewer sets than searches.
        assert!(reachable_sets >= 1 && reachable_sets <= starts.len(), "{reachable_sets}");
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn ipc_tasks_search_the_same_through_the_cache() {
    for (domain, problem) in four_ipc_tasks!() {
        let g = grounded(domain, problem);
        let (starts, goals) = starts_and_goals(&g, 24);
        same_searches(&g, &starts, &goals);
    }
}

/// `RelaxedTask::reachable_from` against h_max's exploration toward no goal (which explores
/// everything), at every state of a walk and at as many random sets of facts (no search reaches
/// them, but they cut off far more than the walk's states do); returns how many facts were
/// unreachable somewhere.
fn reachability_is_the_explorations(g: &Grounded, steps: usize) -> usize {
    let relaxed = RelaxedTask::new(g.task());
    let nowhere = Goal { alternatives: Vec::new() };
    let mut exploration = RelaxedExploration::new(&relaxed, &nowhere, Combine::Max);
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let n = g.task().num_facts();
    let mut states = random_walk(g, &mut seed, steps);
    for _ in 0..steps {
        let mut s = State::empty(n);
        for f in 0..n as u32 {
            if next_random(&mut seed) % 3 == 0 {
                s.insert(f);
            }
        }
        states.push(s);
    }
    let mut unreachable = 0;
    for (i, state) in states.iter().enumerate() {
        exploration.explore(state);
        let reachable = relaxed.reachable_from(state);
        for f in 0..2 * n as u32 {
            let reached = reachable.has(f);
            assert_eq!(reached, exploration.reached(f), "relaxed fact {f} from state {i}");
            unreachable += usize::from(!reached);
        }
    }
    unreachable
}

#[wasm_bindgen_test(unsupported = test)]
fn reachability_is_the_explorations_everywhere() {
    let restaurant = file!("domains/restaurant/domain.pddl");
    for (domain, problem) in four_ipc_tasks!().into_iter().chain([
        (restaurant, file!("tests/fixtures/restaurant/food-on-stove.pddl")),
        (restaurant, file!("tests/fixtures/restaurant/pan-on-high-shelf.pddl")),
    ]) {
        let g = grounded(domain, problem);
        let unreachable = reachability_is_the_explorations(&g, 60);
        // Enough cut off for a wrong reachability to show.
        assert!(unreachable > 60 * g.task().num_facts() / 10, "{unreachable} facts unreachable");
    }
}
