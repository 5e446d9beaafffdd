//! # courtesy-core
//!
//! The worlds of courteous anticipatory planning and the machinery to run tasks in them:
//!
//! - [`layout`]: floor plans and walking times around walls and through doors;
//! - [`World`]: a seeded restaurant or home, its robots, objects and initial state, rendered to
//!   PDDL text or grounded directly (once per world, shared by every search in it);
//! - [`Responsibilities`]: each robot's tasks and their probabilities;
//! - [`simulate`]: persistent sequences in which each task starts where the last one ended,
//!   under a [`Policy`] (the myopic baseline here; anticipatory policies choose among
//!   candidate plans).
//!
//! Pure Rust, no threads or files: it compiles to wasm32 unchanged. Randomness comes only from
//! seeds passed in.

pub mod error;
pub mod fact;
mod gen;
pub mod home;
pub mod layout;
pub mod policy;
pub mod restaurant;
pub mod simulate;
pub mod svg;
pub mod task;
pub mod world;

pub use error::CoreError;
pub use fact::Fact;
pub use policy::{Decision, Myopic, Policy, StepContext};
pub use simulate::{draw_sequence, run_sequence, simulate, SequenceResult, StepRecord, FAILED_TASK_COST};
pub use task::{Responsibilities, Task};
pub use world::{Object, Robot, World, WorldKind};
