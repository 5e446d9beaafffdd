//! What the planner's file-based tests share: the repository's files, embedded so that the
//! tests also run compiled to wasm32, and grounding them.

use courtesy_pddl::{parse_domain, parse_problem, Source};
use courtesy_planner::Grounded;

/// The text of a file of the repository, by its path from the root, embedded at compile time.
#[macro_export]
macro_rules! file {
    ($path:literal) => {
        include_str!(concat!("../../../", $path))
    };
}

/// Four IPC tasks, as (domain, problem) texts, whose every reachable state the pair and mutex
/// proofs are checked against: conditional effects (miconic-fulladl), action costs
/// (elevators), and two small classics. A macro, so that `file!` resolves from the test file.
#[macro_export]
macro_rules! four_ipc_tasks {
    () => {
        [
            (file!("tests/ipc/gripper/domain.pddl"), file!("tests/ipc/gripper/prob01.pddl")),
            (file!("tests/ipc/blocks/domain.pddl"), file!("tests/ipc/blocks/probBLOCKS-4-0.pddl")),
            (file!("tests/ipc/miconic-fulladl/domain.pddl"), file!("tests/ipc/miconic-fulladl/f5-0.pddl")),
            (
                file!("tests/ipc/elevators-opt08-strips/domain.pddl"),
                file!("tests/ipc/elevators-opt08-strips/p01.pddl"),
            ),
        ]
    };
}

/// [`four_ipc_tasks`] and two more, as (domain, problem) texts: transport (action costs) and
/// parcprinter (costs too large for the relaxed exploration's bucket queue).
#[macro_export]
macro_rules! six_ipc_tasks {
    () => {{
        let [gripper, blocks, miconic, elevators] = four_ipc_tasks!();
        let transport = (
            file!("tests/ipc/transport-opt08-strips/domain.pddl"),
            file!("tests/ipc/transport-opt08-strips/p01.pddl"),
        );
        let parcprinter = (
            file!("tests/ipc/parcprinter-opt11-strips/p01-domain.pddl"),
            file!("tests/ipc/parcprinter-opt11-strips/p01.pddl"),
        );
        [gripper, blocks, miconic, elevators, transport, parcprinter]
    }};
}

/// Two restaurant problems and a home problem, as (domain, problem, goals) texts, with two
/// goals each besides the problem's own: negative preconditions, costs and disjunctive goals.
/// A macro, so that `file!` resolves from the test file.
#[macro_export]
macro_rules! world_tasks_with_goals {
    () => {
        [
            (
                file!("domains/restaurant/domain.pddl"),
                file!("tests/fixtures/restaurant/food-on-stove.pddl"),
                ["(exists (?b - bowl) (and (contains ?b pasta) (contains ?b sauce)))", "(not (dirty pan1))"],
            ),
            (
                file!("domains/restaurant/domain.pddl"),
                file!("tests/fixtures/restaurant/pan-on-high-shelf.pddl"),
                ["(exists (?p - pan) (at ?p stove))", "(and (not (dirty pan1)) (not (dirty pan2)))"],
            ),
            (
                file!("domains/home/domain.pddl"),
                file!("tests/fixtures/home/clear-sofa-seed3.pddl"),
                ["(at wrapper bin)", "(and (at apple fridge) (at mug1 shelf))"],
            ),
        ]
    };
}

/// The grounded task of a domain and a problem given as text.
pub fn grounded(domain: &str, problem: &str) -> Grounded {
    let d = parse_domain(&Source::new("domain", domain)).unwrap();
    let p = parse_problem(&Source::new("problem", problem), &d).unwrap();
    Grounded::new(d, p).unwrap()
}

/// The next number of a linear congruential generator advanced in `seed` (its high bits), the
/// same natively and in wasm.
pub fn next_random(seed: &mut u64) -> u64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    *seed >> 33
}

/// The first `steps` states of a walk of random applicable operators from the initial state,
/// fewer if it meets a state where none applies. The operators are drawn by a linear
/// congruential generator advanced in `seed`, so a walk is the same natively and in wasm, and
/// successive walks from one seed differ.
pub fn random_walk(g: &Grounded, seed: &mut u64, steps: usize) -> Vec<courtesy_planner::State> {
    let mut states = vec![g.init().clone()];
    while states.len() < steps {
        let s = states.last().unwrap();
        let applicable: Vec<_> = g.task().operators.iter().filter(|o| o.applicable(s)).collect();
        if applicable.is_empty() {
            break;
        }
        states.push(applicable[next_random(seed) as usize % applicable.len()].apply(s));
    }
    states
}

/// Up to `bound` states that breadth-first search reaches from the initial state, in the order
/// it reaches them.
#[allow(dead_code)] // Each test file compiles this module apart; not every one walks the space.
pub fn breadth_first(g: &Grounded, bound: usize) -> Vec<courtesy_planner::State> {
    let mut seen = std::collections::HashSet::from([g.init().clone()]);
    let mut order = vec![g.init().clone()];
    let mut next = 0;
    while next < order.len() {
        let s = order[next].clone();
        next += 1;
        for op in g.task().operators.iter().filter(|o| o.applicable(&s)) {
            let t = op.apply(&s);
            if seen.len() < bound && seen.insert(t.clone()) {
                order.push(t);
            }
        }
    }
    order
}

/// Asserts that both heuristics of `pair` give `state` the same value and recommend the same
/// operators; `what` and `at` name the heuristic and the state in a failure.
#[allow(dead_code)] // Each test file compiles this module apart; not every one compares heuristics.
pub fn assert_same_heuristic<H: courtesy_planner::heuristic::Heuristic>(
    pair: &mut [H; 2],
    state: &courtesy_planner::State,
    what: &str,
    at: usize,
) {
    let [a, b] = pair;
    assert_eq!(a.evaluate(state), b.evaluate(state), "{what} {at}");
    assert_eq!(a.preferred(), b.preferred(), "preferred operators of {what} {at}");
}
