//! The myopic baseline: each task at least cost as the planner finds it.

use crate::error::CoreError;
use crate::planning::{plan_task, Failure};
use crate::policy::{Decision, Policy, PolicyKind, StepContext};

/// Solves each task at least cost as the planner finds it, with no thought for the future.
#[derive(Debug, Default, Clone)]
pub struct Myopic;

impl Policy for Myopic {
    fn kind(&self) -> PolicyKind {
        PolicyKind::Myopic
    }

    fn decide(&mut self, ctx: &StepContext<'_>) -> Result<Result<Decision, Failure>, CoreError> {
        Ok(plan_task(ctx.grounded, ctx.state, ctx.goal)
            .map(|plan| Decision::of_plan(ctx.grounded, ctx.state, plan)))
    }
}
