//! The planner gives the same plans natively and in the browser. Each task here is a real IPC
//! file embedded at compile time; its plan must equal the golden plan file byte for byte. The
//! tests run under `cargo test` and, compiled to wasm32, in headless Chromium under
//! `wasm-pack test --headless --chrome crates/planner`.

use courtesy_pddl::{parse_domain, parse_problem, Source};
use courtesy_planner::plan::write_plan;
use courtesy_planner::search::ONE_TASK_MAX_EXPANSIONS;
use courtesy_planner::{Grounded, Outcome, Progress, SearchOptions, SearchStats};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn plan_text(domain: &str, problem: &str) -> String {
    let d = parse_domain(&Source::new("domain", domain)).unwrap();
    let p = parse_problem(&Source::new("problem", problem), &d).unwrap();
    let g = Grounded::new(d, p).unwrap();
    // The CLI's defaults, so the golden files are what `courtesy plan --out` writes.
    let options = SearchOptions { max_expansions: ONE_TASK_MAX_EXPANSIONS, ..SearchOptions::default() };
    let Outcome::Solved(plan) = g.search(g.init(), g.goal(), &options).outcome else { panic!("not solved") };
    write_plan(&plan.names(g.task()), plan.cost, g.task().has_costs)
}

macro_rules! ipc {
    ($path:literal) => {
        include_str!(concat!("../../../tests/ipc/", $path))
    };
}

macro_rules! golden {
    ($name:literal) => {
        include_str!(concat!("../../../tests/fixtures/golden/", $name, ".plan"))
    };
}

#[wasm_bindgen_test(unsupported = test)]
fn gripper_strips() {
    assert_eq!(
        plan_text(ipc!("gripper/domain.pddl"), ipc!("gripper/prob01.pddl")),
        golden!("gripper-prob01")
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn miconic_adl_with_quantifiers_and_conditional_effects() {
    let plan = plan_text(ipc!("miconic-fulladl/domain.pddl"), ipc!("miconic-fulladl/f5-0.pddl"));
    assert_eq!(plan, golden!("miconic-fulladl-f5-0"));
}

#[wasm_bindgen_test(unsupported = test)]
fn elevators_with_action_costs() {
    let plan = plan_text(ipc!("elevators-opt08-strips/domain.pddl"), ipc!("elevators-opt08-strips/p01.pddl"));
    assert_eq!(plan, golden!("elevators-p01"));
}

#[wasm_bindgen_test(unsupported = test)]
fn a_watched_search_is_told_its_counters_and_finds_the_same_plan() {
    let d = parse_domain(&Source::new("domain", ipc!("gripper/domain.pddl"))).unwrap();
    let p = parse_problem(&Source::new("problem", ipc!("gripper/prob03.pddl")), &d).unwrap();
    let g = Grounded::new(d, p).unwrap();
    // Blind search, so that it expands enough states to be told several times.
    let options =
        SearchOptions { heuristic: courtesy_planner::HeuristicKind::Blind, ..SearchOptions::default() };
    let told: Rc<RefCell<Vec<SearchStats>>> = Rc::default();
    let sink = told.clone();
    let watched = SearchOptions {
        progress: Some(Progress(Rc::new(move |s: &SearchStats| sink.borrow_mut().push(*s)))),
        ..options.clone()
    };
    let plain = g.search(g.init(), g.goal(), &options);
    let seen = g.search(g.init(), g.goal(), &watched);
    assert_eq!(seen.outcome, plain.outcome);
    assert_eq!(seen.stats.expanded, plain.stats.expanded);
    let told = told.borrow();
    assert!(told.len() >= 2, "told {} times in {} expansions", told.len(), seen.stats.expanded);
    assert!(told.windows(2).all(|w| w[0].expanded <= w[1].expanded && w[0].search_ms <= w[1].search_ms));
    assert!(told.last().unwrap().expanded <= seen.stats.expanded);
}
