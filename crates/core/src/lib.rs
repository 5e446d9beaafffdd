//! # courtesy-core
//!
//! The worlds of courteous anticipatory planning and the machinery to run tasks in them:
//!
//! - [`layout`]: floor plans and walking times around walls and through doors;
//! - [`World`]: a seeded restaurant or home, its robots, objects and initial state, rendered to
//!   PDDL text or grounded directly (once per world, shared by every search in it);
//! - [`Responsibilities`]: each robot's tasks and their probabilities;
//! - [`simulate`]: persistent sequences in which each task starts where the last one ended,
//!   under a [`Policy`]: [`Myopic`], or [`Anticipatory`] (selfish or courteous), which picks
//!   among the candidate plans of [`focused_sampling`] by plan cost plus anticipatory cost;
//! - [`Estimator`]: anticipatory cost `V_ap^r(s)`, exact with [`OracleEstimator`];
//! - [`Proactive`]: a robot without tasks readying the world for the others between tasks;
//! - [`edit`]: changing a world by hand; [`Scenario`]: a world, its edits, robots and tasks as
//!   one line of text; [`Session`]: stepping every policy through tasks one at a time.
//!
//! Pure Rust, no threads or files: it compiles to wasm32 unchanged. Randomness comes only from
//! seeds passed in.

pub mod anticipatory;
pub mod dataset;
pub mod edit;
pub mod error;
pub mod estimate;
pub mod fact;
mod gen;
pub mod home;
pub mod layout;
pub mod learned;
pub mod policy;
pub mod proactive;
pub mod restaurant;
pub mod sampling;
pub mod scenario;
pub mod scene_graph;
pub mod session;
pub mod simulate;
pub mod svg;
pub mod task;
pub mod world;

pub use anticipatory::{Anticipatory, Objective, ScoredCandidate};
pub use error::CoreError;
pub use estimate::{estimator_named, Estimator, OracleEstimator, Shared};
pub use fact::Fact;
pub use policy::{Decision, Myopic, Policy, StepContext};
pub use proactive::{Proactive, ProactiveOptions};
pub use sampling::{focused_sampling, Candidate, SamplingOptions};
pub use scenario::Scenario;
pub use session::{Session, StepView};
pub use simulate::{
    draw_sequence, run_sequence, run_sequence_with, simulate, Interlude, SequenceResult, StepRecord,
    FAILED_TASK_COST,
};
pub use task::{Responsibilities, Task};
pub use world::{Object, Robot, World, WorldKind};
