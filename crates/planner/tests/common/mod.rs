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

/// The grounded task of a domain and a problem given as text.
pub fn grounded(domain: &str, problem: &str) -> Grounded {
    let d = parse_domain(&Source::new("domain", domain)).unwrap();
    let p = parse_problem(&Source::new("problem", problem), &d).unwrap();
    Grounded::new(d, p).unwrap()
}
