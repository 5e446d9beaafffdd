//! h² reachability from a state (`PairReachability`) over-approximates what plans reach: every
//! pair of literals true in a state that search reaches from the start is marked, in IPC tasks
//! with conditional effects and costs and along random walks in the restaurant. And it proves
//! the restaurant's dead end that the delete relaxation misses. Run natively and, compiled to
//! wasm32, in headless Chromium.

mod common;

use common::{breadth_first, grounded, random_walk};
use courtesy_planner::{Grounded, Outcome, PairReachability, SearchOptions, State};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// The first pair of literals true in `s` that `r` does not mark, by name.
fn unmarked_pair(g: &Grounded, r: &PairReachability, s: &State) -> Option<(String, String)> {
    let facts = &g.task().facts;
    let n = facts.len() as u32;
    let literals: Vec<u32> = (0..n).map(|f| if s.has(f) { f } else { n + f }).collect();
    let name =
        |l: u32| if l < n { facts[l as usize].clone() } else { format!("(not {})", facts[(l - n) as usize]) };
    literals
        .iter()
        .enumerate()
        .find_map(|(i, &a)| literals[i..].iter().find(|&&b| !r.pair(a, b)).map(|&b| (name(a), name(b))))
}

#[wasm_bindgen_test(unsupported = test)]
fn every_pair_of_a_reached_state_is_marked_in_ipc_tasks() {
    for (domain, problem) in four_ipc_tasks!() {
        let g = grounded(domain, problem);
        let r = PairReachability::from_state(g.task(), g.init()).unwrap();
        let states = breadth_first(&g, 5_000);
        assert!(states.len() > 100);
        for s in &states {
            assert_eq!(unmarked_pair(&g, &r, s), None, "a reached state has an unmarked pair");
        }
        // The problem's own goal is solvable, so it must be reachable.
        assert!(r.reaches(g.goal()), "{}", g.problem().name);
    }
    // Pairs that never hold together are not marked: a ball in two rooms, held and in a room.
    let g = grounded(file!("tests/ipc/gripper/domain.pddl"), file!("tests/ipc/gripper/prob01.pddl"));
    let r = PairReachability::from_state(g.task(), g.init()).unwrap();
    let fact = |name: &str| g.fact(name).unwrap_or_else(|| panic!("no fact {name}"));
    assert!(!r.pair(fact("(at ball1 rooma)"), fact("(at ball1 roomb)")));
    assert!(!r.pair(fact("(carry ball1 left)"), fact("(at ball1 rooma)")));
    assert!(r.pair(fact("(carry ball1 left)"), fact("(at ball2 roomb)")));
}

#[wasm_bindgen_test(unsupported = test)]
fn in_the_restaurant_random_walks_stay_within_the_marked_pairs() {
    let g = grounded(
        file!("domains/restaurant/domain.pddl"),
        file!("tests/fixtures/restaurant/food-on-stove.pddl"),
    );
    let r = PairReachability::from_state(g.task(), g.init()).unwrap();
    assert!(r.reaches(g.goal()));
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    for _ in 0..10 {
        for s in random_walk(&g, &mut seed, 200) {
            assert_eq!(unmarked_pair(&g, &r, &s), None, "a walk reached an unmarked pair");
        }
    }
}

/// The fixture's dead end: only the pan on the dining table is clean, and taking it off the
/// table dirties it for good. The relaxation sees a plan; the pairs do not.
#[wasm_bindgen_test(unsupported = test)]
fn a_clean_pan_on_a_table_without_the_cleaner_is_a_dead_end_the_pairs_prove() {
    let g = grounded(
        file!("domains/restaurant/domain.pddl"),
        file!("tests/fixtures/restaurant/clean-pan-on-a-table-without-the-cleaner.pddl"),
    );
    let relaxed =
        g.search(g.init(), g.goal(), &SearchOptions { max_expansions: 0, ..SearchOptions::default() });
    assert!(matches!(relaxed.outcome, Outcome::LimitReached(_)), "{:?}", relaxed.outcome);
    let r = PairReachability::from_state(g.task(), g.init()).unwrap();
    assert!(!r.reaches(g.goal()));
    let fact = |name: &str| g.fact(name).unwrap_or_else(|| panic!("no fact {name}"));
    let n = g.task().num_facts() as u32;
    assert!(r.pair(fact("(holding server pan1)"), fact("(holding server pan1)")));
    assert!(!r.pair(fact("(holding server pan1)"), n + fact("(dirty pan1)")), "held and clean");
    // Coffee needs no pan: that task stays reachable.
    let coffee = g.parse_goal("coffee", "(exists (?m - mug) (contains ?m coffee))").unwrap();
    assert!(r.reaches(&coffee));
}
