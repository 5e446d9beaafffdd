//! h² reachability from a state (`PairReachability`) over-approximates what plans reach: every
//! pair of literals true in a state that search reaches from the start is marked, in IPC tasks
//! with conditional effects and costs and along random walks in the restaurant. And it proves
//! the restaurant's dead end that the delete relaxation misses. Run natively and, compiled to
//! wasm32, in headless Chromium.

mod common;

use common::{breadth_first, grounded, next_random, random_walk};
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

/// Counting help calls (`PairReachability::with_one_more`): along random walks in the
/// restaurant that call help often, every pair true after k help calls is marked in the table
/// of at most k calls (a table that missed one would prove a plan needs more help than it does).
#[wasm_bindgen_test(unsupported = test)]
fn in_the_restaurant_every_pair_after_k_help_calls_is_marked_in_the_kth_table() {
    let g = grounded(
        file!("domains/restaurant/domain.pddl"),
        file!("tests/fixtures/restaurant/food-on-stove.pddl"),
    );
    let ops = &g.task().operators;
    let help: Vec<bool> = ops.iter().map(|o| o.name.starts_with("(help-")).collect();
    let free: Vec<bool> = help.iter().map(|&h| !h).collect();
    let mut tables = vec![PairReachability::from_state_with(g.task(), g.init(), &free).unwrap()];
    for k in 1..=3 {
        let more = tables[k - 1].with_one_more(g.task(), &help, &free);
        assert_eq!(unmarked_pair(&g, &more, g.init()), None);
        tables.push(more);
    }
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut calls_seen = [0usize; 4];
    for _ in 0..40 {
        let (mut s, mut calls) = (g.init().clone(), 0);
        for _ in 0..150 {
            let applicable: Vec<usize> = (0..ops.len()).filter(|&o| ops[o].applicable(&s)).collect();
            let helping: Vec<usize> = applicable.iter().copied().filter(|&o| help[o]).collect();
            // Half the time a help call, when one applies, so that walks reach several.
            let pick =
                if !helping.is_empty() && next_random(&mut seed) % 2 == 0 { &helping } else { &applicable };
            let Some(&o) = pick.get(next_random(&mut seed) as usize % pick.len().max(1)) else { break };
            s = ops[o].apply(&s);
            calls += usize::from(help[o]);
            if calls > 3 {
                break;
            }
            calls_seen[calls] += 1;
            assert_eq!(unmarked_pair(&g, &tables[calls], &s), None, "after {calls} help calls");
        }
    }
    assert!(calls_seen.iter().all(|&n| n > 0), "states seen after 0..=3 calls: {calls_seen:?}");
}
