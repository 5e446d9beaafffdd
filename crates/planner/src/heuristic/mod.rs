//! Heuristics: estimates of the cost from a state to a goal. A heuristic knows the task and the
//! goal it was built for, never the search that calls it.

mod blind;
mod ff;
mod relaxed;
mod shared;

pub use blind::Blind;
pub use ff::FF;
pub use relaxed::{goal_relevant, max_relaxed_cost, Combine, RelaxedExploration, RelaxedTask};
pub use shared::{SharedFF, SharedGoal, SharedGoals};

use crate::state::State;
use crate::task::{Cost, Goal, OpId, Task};

/// An estimate of the cost to the goal.
pub trait Heuristic {
    /// h(s), or `None` if the goal is unreachable from `s` (a dead end).
    fn evaluate(&mut self, state: &State) -> Option<Cost>;

    /// Operators this heuristic recommends in the state last evaluated (empty if it has none).
    fn preferred(&self) -> &[OpId] {
        &[]
    }
}

/// The heuristics on offer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HeuristicKind {
    /// 0 at the goal, else the cheapest action's cost. Admissible.
    Blind,
    /// h_max (Bonet & Geffner): the costliest goal in the delete relaxation. Admissible.
    Max,
    /// h_add: the sum of the goals' relaxed costs. Informative, not admissible.
    Add,
    /// h_FF (Hoffmann & Nebel), cost-aware as in Fast Downward: the cost of a relaxed plan built
    /// from h_add's best supporters. Gives preferred operators.
    FF,
}

impl HeuristicKind {
    /// Builds the heuristic for `goal`.
    pub fn build<'t>(
        self,
        task: &'t Task,
        relaxed: &'t RelaxedTask,
        goal: &'t Goal,
    ) -> Box<dyn Heuristic + 't> {
        match self {
            HeuristicKind::Blind => Box::new(Blind::new(task, goal)),
            HeuristicKind::Max => Box::new(RelaxedExploration::new(relaxed, goal, Combine::Max)),
            HeuristicKind::Add => Box::new(RelaxedExploration::new(relaxed, goal, Combine::Add)),
            HeuristicKind::FF => Box::new(FF::new(task, relaxed, goal)),
        }
    }
}

impl HeuristicKind {
    /// Every heuristic, in the order menus list them.
    pub const ALL: [HeuristicKind; 4] =
        [HeuristicKind::FF, HeuristicKind::Add, HeuristicKind::Max, HeuristicKind::Blind];

    /// The name [`FromStr`](std::str::FromStr) reads (the CLI's `--heuristic`).
    pub fn name(self) -> &'static str {
        match self {
            HeuristicKind::Blind => "blind",
            HeuristicKind::Max => "max",
            HeuristicKind::Add => "add",
            HeuristicKind::FF => "ff",
        }
    }
}

impl std::str::FromStr for HeuristicKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "blind" => Ok(HeuristicKind::Blind),
            "max" | "hmax" => Ok(HeuristicKind::Max),
            "add" | "hadd" => Ok(HeuristicKind::Add),
            "ff" | "hff" => Ok(HeuristicKind::FF),
            _ => Err(format!("unknown heuristic `{s}` (expected ff, add, max or blind)")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::HeuristicKind;

    #[test]
    fn each_heuristic_reads_back_from_its_name() {
        for h in HeuristicKind::ALL {
            assert_eq!(h.name().parse::<HeuristicKind>(), Ok(h));
        }
    }
}
