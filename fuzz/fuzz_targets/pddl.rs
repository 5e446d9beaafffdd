//! Fuzzes the planner from its text input to a checked plan: any input, split at its first NUL
//! byte into a domain and a problem (without one, a problem of a fixed domain), must give a
//! value or a located error, never a panic, a hang or a stack overflow. What parses is grounded
//! and searched under tight bounds, and every plan found must pass the lifted validator at the
//! cost the planner claims.
#![no_main]

use courtesy_pddl::{parse_domain, parse_problem, Source};
use courtesy_planner::validate::{validate, ValidationError};
use courtesy_planner::{plan::steps_of, GroundLimits, Grounded, Outcome, SearchOptions};
use libfuzzer_sys::fuzz_target;
use std::time::{Duration, Instant};

const KITCHEN: &str = include_str!("../../tests/fixtures/ok/domain.pddl");

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (domain_text, problem_text) = match text.split_once('\0') {
        Some((d, p)) => (d, p),
        None => (KITCHEN, text.as_ref()),
    };
    let domain = match parse_domain(&Source::new("domain.pddl", domain_text)) {
        Ok(d) => d,
        Err(e) => return drop(e.render()),
    };
    let problem = match parse_problem(&Source::new("problem.pddl", problem_text), &domain) {
        Ok(p) => p,
        Err(e) => return drop(e.render()),
    };
    let limits = GroundLimits::instances(20_000).until(Some(Instant::now() + Duration::from_millis(200)));
    let Ok(g) = Grounded::with_limits(domain.clone(), problem.clone(), limits) else { return };
    let options = SearchOptions {
        max_expansions: 500,
        max_memory: 16 << 20,
        time_limit: Some(Duration::from_millis(100)),
        ..SearchOptions::default()
    };
    if let Outcome::Solved(plan) = g.search(g.init(), g.goal(), &options).outcome {
        let steps = steps_of(&plan.names(g.task())).expect("operator names read as plan steps");
        match validate(&domain, &problem, &steps) {
            Ok(cost) => assert_eq!(cost, plan.cost, "plan {:?}", plan.names(g.task())),
            Err(ValidationError::TooMuchWork { .. }) => {}
            Err(e) => panic!("the planner's plan {:?} is invalid: {e}", plan.names(g.task())),
        }
    }
});
