//! # courtesy-core
//!
//! Courteous anticipatory planning for robots that share a persistent world. The modules are
//! the paper's concepts, each importing only those above it in this list:
//!
//! - [`error`], [`cost`] and [`workers`], below everything: what can go wrong, the cost unit
//!   (tenths of a second in plans, seconds for people), and the threads a caller may lend to a
//!   step's independent searches;
//! - [`world`]: the seeded restaurant and home — floor plans and walking times, robots, objects,
//!   [`Responsibilities`], tasks, hand edits — rendered to PDDL or grounded once per world;
//! - [`planning`]: the search portfolio that plans one task, help calls, the failed-task cost
//!   and the tasks that have no plan;
//! - [`anticipatory_cost`]: `V_ap^r(s)` behind the [`Estimator`] trait — exact
//!   ([`anticipatory_cost::oracle`]) or learned (one GNN per robot over the
//!   [`anticipatory_cost::scene_graph`], feature `learned`);
//! - [`focused_sampling`](mod@focused_sampling): the candidate plans of one task (Sec. V-A);
//! - [`policy`]: [`Policy`] — myopic, selfish (Eq. 2) and courteous (Eq. 3, Alg. 1) in
//!   [`policy::anticipatory`], and the [`policy::proactive`] helper;
//! - [`run`]: persistent sequences, interactive sessions and their scenarios, the paper's
//!   experiments and statistics, training data.
//!
//! Pure Rust, no threads of its own and no files: it compiles to wasm32 unchanged (a native
//! caller may lend [`workers::Workers`]; the answers do not depend on them). Randomness comes
//! only from seeds passed in.

pub mod anticipatory_cost;
pub mod cost;
pub mod error;
pub mod focused_sampling;
pub mod planning;
pub mod policy;
pub mod run;
pub mod workers;
pub mod world;

pub use anticipatory_cost::{Estimator, EstimatorKind, OracleEstimator, Shared};
pub use error::CoreError;
pub use focused_sampling::{
    focused_sampling, screened_sampling, Candidate, SamplingOptions, SamplingReport, Screen,
};
pub use policy::anticipatory::{Anticipatory, Objective};
pub use policy::myopic::Myopic;
pub use policy::proactive::{Proactive, ProactiveOptions};
pub use policy::{Decision, Interlude, Policy, PolicyKind, ScoredCandidate, StepContext, StepPhases};
pub use run::scenario::Scenario;
pub use run::sequence::{
    assign, draw_sequence, run_sequence, run_sequence_with, simulate, Assignment, SequenceResult, StepRecord,
};
pub use run::session::{Session, StepView};
pub use workers::{StepWorkers, Workers};
pub use world::fact::Fact;
pub use world::task::{Responsibilities, Task};
pub use world::{Object, Robot, World, WorldKind};
