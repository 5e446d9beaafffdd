//! The blind heuristic: it knows only whether the goal holds.

use super::Heuristic;
use crate::state::State;
use crate::task::{Cost, Goal, Task};

/// 0 in goal states, else the cheapest operator's cost (so it stays admissible).
pub struct Blind<'t> {
    goal: &'t Goal,
    min_cost: Cost,
}

impl<'t> Blind<'t> {
    /// For `goal` in `task`.
    pub fn new(task: &'t Task, goal: &'t Goal) -> Self {
        Blind { goal, min_cost: task.operators.iter().map(|o| o.cost).min().unwrap_or(0) }
    }
}

impl Heuristic for Blind<'_> {
    fn evaluate(&mut self, state: &State) -> Option<Cost> {
        Some(if self.goal.holds(state) { 0 } else { self.min_cost })
    }
}
