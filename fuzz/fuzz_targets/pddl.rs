//! Fuzzes the PDDL front end: any input, read as a domain and as a problem of a fixed domain,
//! must give a value or a located error, never a panic, a hang or a stack overflow. Inputs that
//! parse as a problem are also grounded and searched under tight limits.
#![no_main]

use courtesy_pddl::{parse_domain, parse_problem, Source};
use courtesy_planner::{Grounded, SearchOptions};
use libfuzzer_sys::fuzz_target;
use std::time::Duration;

const KITCHEN: &str = include_str!("../../tests/fixtures/ok/domain.pddl");

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let src = Source::new("fuzz.pddl", text.as_ref());
    if let Err(e) = parse_domain(&src) {
        let _ = e.render();
    }
    let domain = parse_domain(&Source::new("kitchen", KITCHEN)).expect("fixture parses");
    if let Ok(problem) = parse_problem(&src, &domain) {
        if let Ok(g) = Grounded::new(domain, problem) {
            let options = SearchOptions {
                max_expansions: 200,
                time_limit: Some(Duration::from_millis(50)),
                ..SearchOptions::default()
            };
            let _ = g.search(g.init(), g.goal(), &options);
        }
    }
});
