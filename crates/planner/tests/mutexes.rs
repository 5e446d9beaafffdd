//! The mutexes `Grounded::mutexes` proves are invariants: no state reachable from the initial
//! one makes a proven pair true together. Checked over every state breadth-first search reaches
//! (up to a bound) in IPC tasks with conditional effects and costs, and along long random walks
//! in the restaurant; and the pairs the restaurant's proxies need (an item in one place, held or
//! placed) are among them. Run natively and, compiled to wasm32, in headless Chromium.

mod common;

use common::{breadth_first, grounded, random_walk};
use courtesy_planner::{Grounded, Mutexes, State};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// The first proven pair that holds in `s`, by name.
fn broken_pair(g: &Grounded, m: &Mutexes, s: &State) -> Option<(String, String)> {
    let facts = &g.task().facts;
    let true_facts: Vec<u32> = (0..facts.len() as u32).filter(|&f| s.has(f)).collect();
    true_facts.iter().enumerate().find_map(|(i, &p)| {
        true_facts[i + 1..]
            .iter()
            .find(|&&q| m.are_mutex(p, q))
            .map(|&q| (facts[p as usize].clone(), facts[q as usize].clone()))
    })
}

fn mutex(g: &Grounded, a: &str, b: &str) -> bool {
    let fact = |name: &str| g.fact(name).unwrap_or_else(|| panic!("no fact {name}"));
    g.mutexes().are_mutex(fact(a), fact(b))
}

#[wasm_bindgen_test(unsupported = test)]
fn proven_pairs_never_hold_together_in_ipc_tasks() {
    for (domain, problem) in four_ipc_tasks!() {
        let g = grounded(domain, problem);
        assert!(!g.mutexes().is_empty(), "no mutex proven in {}", g.problem().name);
        let states = breadth_first(&g, 20_000);
        assert!(states.len() > 100);
        for s in &states {
            assert!(
                g.mutexes().respected_by(s),
                "a proven pair holds together: {:?}",
                broken_pair(&g, g.mutexes(), s)
            );
        }
    }
    let g = grounded(file!("tests/ipc/gripper/domain.pddl"), file!("tests/ipc/gripper/prob01.pddl"));
    assert!(mutex(&g, "(at ball1 rooma)", "(at ball1 roomb)"));
    assert!(mutex(&g, "(carry ball1 left)", "(at ball1 rooma)"));
    assert!(mutex(&g, "(carry ball1 left)", "(free left)"));
    assert!(!mutex(&g, "(at ball1 rooma)", "(at ball2 rooma)"));
    assert!(!mutex(&g, "(at-robby rooma)", "(at ball1 rooma)"));
}

#[wasm_bindgen_test(unsupported = test)]
fn in_the_restaurant_an_item_is_in_one_place_and_proxies_asking_two_are_unreachable() {
    let domain = file!("domains/restaurant/domain.pddl");
    let g = grounded(domain, file!("tests/fixtures/restaurant/food-on-stove.pddl"));
    assert!(mutex(&g, "(at pan2 rack)", "(at pan2 sink)"));
    assert!(mutex(&g, "(holding server pan2)", "(at pan2 rack)"));
    assert!(mutex(&g, "(holding server pan2)", "(hand-free server)"));
    assert!(mutex(&g, "(robot-at server rack)", "(robot-at server sink)"));
    assert!(!mutex(&g, "(at pan2 sink)", "(at bowl1 sink)"));
    assert!(!mutex(&g, "(dirty pan2)", "(at pan2 sink)"));

    // The Server's restock goal with a proxy that leaves the box elsewhere.
    let restock = g.parse_goal("restock", "(and (not (empty pasta-box1)) (at pasta-box1 pantry))").unwrap();
    let elsewhere = g.fact("(at pasta-box1 sink)").unwrap();
    let proxy = restock.and(&courtesy_planner::Conjunction { pos: vec![elsewhere], neg: Vec::new() });
    assert!(g.mutexes().prove_unreachable(g.init(), &proxy));
    assert!(!g.mutexes().prove_unreachable(g.init(), &restock));
    // Some dish with food at table1: one alternative per dish, each reachable.
    let serve =
        g.parse_goal("serve", "(exists (?d - dish) (and (at ?d table1) (contains ?d oats)))").unwrap();
    assert!(!g.mutexes().prove_unreachable(g.init(), &serve));

    // Random walks: every state respects the mutexes.
    let m = g.mutexes();
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    for _ in 0..20 {
        for s in random_walk(&g, &mut seed, 300) {
            assert!(m.respected_by(&s), "a proven pair holds together: {:?}", broken_pair(&g, m, &s));
        }
    }
}

/// A state set from outside the operators that makes a proven pair true gets no verdict.
#[wasm_bindgen_test(unsupported = test)]
fn a_state_that_breaks_a_pair_proves_nothing() {
    let g = grounded(file!("tests/ipc/gripper/domain.pddl"), file!("tests/ipc/gripper/prob01.pddl"));
    let both = ["(at ball1 rooma)", "(at ball1 roomb)"].map(|f| g.fact(f).unwrap());
    let goal = courtesy_planner::Goal::all_of(both.to_vec());
    assert!(g.mutexes().prove_unreachable(g.init(), &goal));
    let mut odd = g.init().clone();
    odd.insert(both[1]);
    assert!(!g.mutexes().respected_by(&odd));
    assert!(!g.mutexes().prove_unreachable(&odd, &goal));
}
