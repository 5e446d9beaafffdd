//! Grounding and search keep to their bounds natively and in the browser alike, with the same
//! messages: each task here is a small real file whose grounding would otherwise take gigabytes
//! or hours. Run by `cargo test` and, compiled to wasm32, in headless Chromium by `wasm-pack test`.

use courtesy_pddl::{parse_domain, parse_problem, Domain, Problem, Source};
use courtesy_planner::plan::parse_plan;
use courtesy_planner::validate::{validate, ValidationError};
use courtesy_planner::{GroundError, GroundLimits, Grounded, Limit, Outcome, SearchOptions};
use wasm_bindgen_test::*;
use web_time::{Duration, Instant};

wasm_bindgen_test_configure!(run_in_browser);

macro_rules! task {
    ($dir:literal) => {
        parse(
            include_str!(concat!("../../../tests/fixtures/", $dir, "/domain.pddl")),
            include_str!(concat!("../../../tests/fixtures/", $dir, "/problem.pddl")),
        )
    };
}

fn parse(domain: &str, problem: &str) -> (Domain, Problem) {
    let d = parse_domain(&Source::new("domain.pddl", domain)).unwrap();
    let p = parse_problem(&Source::new("problem.pddl", problem), &d).unwrap();
    (d, p)
}

fn refusal(dir: (Domain, Problem), limits: GroundLimits) -> String {
    match Grounded::with_limits(dir.0, dir.1, limits) {
        Ok(g) => panic!("grounded {} operators", g.task().operators.len()),
        Err(e) => e.to_string(),
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn too_many_instances_are_refused_naming_the_action() {
    assert_eq!(
        refusal(task!("huge"), GroundLimits::instances(10_000)),
        "action `touch`: grounding stopped at 10000 reachable action instances (its parameters allow \
         656100000000); raise the bound or give the action fewer or more tightly typed parameters"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn bindings_that_all_fail_are_tried_only_up_to_the_work_bound() {
    assert_eq!(
        refusal(task!("bounds/rejecting"), GroundLimits::instances(20_000)),
        "action `touch`: grounding stopped after 1280000 steps (bindings of parameters and of \
         quantified variables), nearly all of them rejected; raise the bound or constrain the \
         parameters and quantifiers by type"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn quantifiers_are_expanded_only_up_to_the_formula_bound() {
    assert_eq!(
        refusal(task!("bounds/quantified"), GroundLimits::default()),
        "action `finish`: more than 100000 literals once its quantifiers are expanded; quantify \
         over fewer or more tightly typed variables"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn quantified_effects_are_expanded_only_up_to_the_formula_bound() {
    assert_eq!(
        refusal(task!("bounds/quantified-effect"), GroundLimits::default()),
        "action `act`: more than 100000 literals once its quantifiers are expanded; quantify \
         over fewer or more tightly typed variables"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn the_validator_gives_up_on_a_step_it_cannot_finish() {
    let (d, p) = task!("bounds/quantified-effect");
    let plan =
        parse_plan("act.plan", include_str!("../../../tests/fixtures/bounds/quantified-effect/act.plan"));
    let err = validate(&d, &p, &plan.unwrap()).unwrap_err();
    assert_eq!(err, ValidationError::TooMuchWork { step: 1, limit: courtesy_planner::validate::MAX_WORK });
}

#[wasm_bindgen_test(unsupported = test)]
fn grounding_stops_at_its_deadline() {
    let deadline = Instant::now() + Duration::from_millis(30);
    let limits = GroundLimits::default().until(Some(deadline));
    match Grounded::with_limits(task!("bounds/wide").0, task!("bounds/wide").1, limits) {
        Err(GroundError::TimeLimit { .. }) => {}
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("810,000 operators grounded in 30 ms"),
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn search_stops_at_its_memory_and_time_limits() {
    let (d, p) = task!("bounds/many-facts");
    let g = Grounded::new(d, p).unwrap();
    let memory = SearchOptions { max_memory: 1 << 20, time_limit: None, ..SearchOptions::default() };
    let r = g.search(g.init(), g.goal(), &memory);
    assert_eq!(r.outcome, Outcome::LimitReached(Limit::Memory));
    // 1 MiB holds about 120 states of 8 KB.
    assert!(r.stats.generated < 200, "{:?}", r.stats);
    // A deadline already passed stops the search before its first expansion.
    let none_left = SearchOptions { time_limit: Some(Duration::ZERO), ..SearchOptions::default() };
    let r = g.search(g.init(), g.goal(), &none_left);
    assert_eq!((r.outcome, r.stats.expanded), (Outcome::LimitReached(Limit::Time), 0));
}

#[wasm_bindgen_test(unsupported = test)]
fn the_expansion_limit_is_the_number_of_expansions_made() {
    let (d, p) = task!("ok");
    let g = Grounded::new(d, p).unwrap();
    let solved = g.search(g.init(), g.goal(), &SearchOptions::default());
    let needed = solved.stats.expanded;
    let at =
        |n| g.search(g.init(), g.goal(), &SearchOptions { max_expansions: n, ..SearchOptions::default() });
    assert_eq!(at(needed).outcome, solved.outcome);
    let short = at(needed - 1);
    assert_eq!((short.outcome, short.stats.expanded), (Outcome::LimitReached(Limit::Expansions), needed - 1));
}
