//! # courtesy-pddl
//!
//! The PDDL front end of Courtesy: text to a checked, typed syntax tree. It reads the subset the
//! planner implements (STRIPS, typing, negative and disjunctive preconditions, equality,
//! quantifiers, conditional effects, action costs) and refuses everything else by name.
//!
//! Every error is a [`PddlError`] naming the file, line, column and offending text; no input
//! makes it panic (the parser is fuzzed). Nothing here grounds or plans: see `courtesy-planner`.
//!
//! ```
//! use courtesy_pddl::{parse_domain, parse_problem, Source};
//! let d = Source::new("d.pddl", "(define (domain d) (:predicates (p)) (:action a :effect (p)))");
//! let domain = parse_domain(&d).unwrap();
//! let p = Source::new("p.pddl", "(define (problem p) (:domain d) (:init) (:goal (p)))");
//! let problem = parse_problem(&p, &domain).unwrap();
//! assert_eq!(problem.name, "p");
//! ```

pub mod ast;
mod domain;
mod error;
mod formula;
mod problem;
mod reader;
pub mod sexpr;
mod source;

pub use ast::*;
pub use domain::parse_domain;
pub use error::{ErrorDetails, ErrorKind, PddlError, Result};
pub use problem::parse_problem;
pub use reader::MAX_ACTION_COST;
pub use source::{Source, Span};

/// Parses a ground formula (a goal, say) over `problem`'s objects, e.g. `(and (on a b) (clear a))`.
pub fn parse_condition(src: &Source, domain: &Domain, problem: &Problem) -> Result<Condition> {
    let objects = problem.all_objects(domain).map(|o| (o.name.clone(), o.types.clone())).collect();
    let expr = sexpr::parse_one(src)?;
    let mut scope = formula::Scope { r: reader::Reader { src }, domain, objects: &objects, vars: Vec::new() };
    scope.condition(&expr)
}
