//! # courtesy-planner
//!
//! A classical planner for the PDDL that `courtesy-pddl` reads: ground once, search many.
//!
//! - [`ground`]: relaxed reachability over the lifted actions, then instantiation with
//!   quantifiers, disjunctions and conditional effects compiled away ([`Grounded::new`]).
//! - [`heuristic`]: blind, h_max, h_add and h_FF over the delete relaxation.
//! - [`mutex`]: fact pairs proven never to hold together, which make some goals unreachable
//!   without a search.
//! - [`search`]: eager A*, eager and lazy greedy best-first search, with node and time limits.
//! - [`validate`]: checks a plan against the *lifted* task, independently of the grounder.
//! - [`plan`]: the IPC plan format.
//!
//! The crate is pure Rust with no threads, files or clocks that fail in WebAssembly: it runs
//! unchanged in a browser.
//!
//! ```
//! use courtesy_pddl::{parse_domain, parse_problem, Source};
//! use courtesy_planner::{Grounded, Outcome, SearchOptions};
//! let d = parse_domain(&Source::new("d", "(define (domain d) (:predicates (a) (b))
//!     (:action go :precondition (a) :effect (and (b) (not (a)))))")).unwrap();
//! let p = parse_problem(&Source::new("p", "(define (problem p) (:domain d) (:init (a)) (:goal (b)))"), &d).unwrap();
//! let g = Grounded::new(d, p).unwrap();
//! let r = g.search(g.init(), g.goal(), &SearchOptions::default());
//! let Outcome::Solved(plan) = r.outcome else { panic!() };
//! assert_eq!(plan.names(g.task()), ["(go)"]);
//! // The same grounded task, another goal:
//! let back = g.parse_goal("goal", "(a)").unwrap();
//! assert_eq!(g.search(g.init(), &back, &SearchOptions::default()).outcome, Outcome::Solved(Default::default()));
//! ```

pub mod ground;
mod grounded;
pub mod heuristic;
pub mod mutex;
pub mod pair_reachability;
pub mod plan;
pub mod search;
mod state;
mod task;
pub mod validate;

pub use ground::{GroundError, GroundLimits, DEFAULT_MAX_INSTANCES};
pub use grounded::{GoalError, Grounded};
pub use heuristic::HeuristicKind;
pub use mutex::Mutexes;
pub use pair_reachability::PairReachability;
pub use search::{Algorithm, Limit, Outcome, Plan, Progress, SearchOptions, SearchResult, SearchStats};
pub use state::State;
pub use task::{ConditionalEffect, Conjunction, Cost, FactId, Goal, OpId, Operator, Task};
