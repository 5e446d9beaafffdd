//! h_FF: the cost of a relaxed plan extracted from h_add's best supporters, as Fast Downward
//! defines it (each operator counted once), and the relaxed plan's applicable operators as
//! preferred operators.

use super::relaxed::{Combine, RelaxedExploration, RelaxedTask};
use super::Heuristic;
use crate::state::State;
use crate::task::{Cost, FactId, Goal, OpId, Task};

/// The FF heuristic.
pub struct FF<'t> {
    task: &'t Task,
    exploration: RelaxedExploration<'t>,
    plan: RelaxedPlan,
    preferred: Vec<OpId>,
}

impl<'t> FF<'t> {
    /// For `goal` in `task`.
    pub fn new(task: &'t Task, relaxed: &'t RelaxedTask, goal: &'t Goal) -> Self {
        FF {
            task,
            exploration: RelaxedExploration::new(relaxed, goal, Combine::Add),
            plan: RelaxedPlan::new(task),
            preferred: Vec::new(),
        }
    }

    /// The same heuristic over the exploration as it was before it started from what changed
    /// ([`RelaxedExploration::settling_everything_from_the_queue`]): the reference.
    pub fn settling_everything_from_the_queue(mut self) -> Self {
        self.exploration = self.exploration.settling_everything_from_the_queue();
        self
    }
}

impl Heuristic for FF<'_> {
    fn evaluate(&mut self, state: &State) -> Option<Cost> {
        self.preferred.clear();
        if self.exploration.goal.holds(state) {
            return Some(0);
        }
        self.exploration.explore(state);
        let (alt, _) = self.exploration.best_alternative()?;
        Some(self.plan.extract(self.task, &self.exploration, alt, state, Some(&mut self.preferred)))
    }

    fn preferred(&self) -> &[OpId] {
        &self.preferred
    }
}

/// The working memory of relaxed plan extraction, reused between evaluations: which operators
/// the plan has and which facts were marked.
pub(crate) struct RelaxedPlan {
    in_plan: Vec<bool>,
    marked: Vec<bool>,
    plan: Vec<OpId>,
    touched: Vec<FactId>,
    stack: Vec<FactId>,
}

impl RelaxedPlan {
    pub(crate) fn new(task: &Task) -> RelaxedPlan {
        RelaxedPlan {
            in_plan: vec![false; task.operators.len()],
            marked: vec![false; 2 * task.num_facts()],
            plan: Vec::new(),
            touched: Vec::new(),
            stack: Vec::new(),
        }
    }

    /// The cost of the relaxed plan that `exploration`'s best supporters give goal alternative
    /// `alt` from `state` (each operator counted once); with `preferred`, its operators that
    /// apply in `state` go there, in increasing order.
    pub(crate) fn extract(
        &mut self,
        task: &Task,
        exploration: &RelaxedExploration<'_>,
        alt: usize,
        state: &State,
        preferred: Option<&mut Vec<OpId>>,
    ) -> Cost {
        for &o in &self.plan {
            self.in_plan[o as usize] = false;
        }
        for &f in &self.touched {
            self.marked[f as usize] = false;
        }
        self.plan.clear();
        self.touched.clear();
        let relaxed = exploration.relaxed;
        self.stack.clear();
        self.stack.extend_from_slice(&exploration.goal_facts[alt]);
        let mut h: Cost = 0;
        while let Some(f) = self.stack.pop() {
            if relaxed.holds(state, f) || self.marked[f as usize] {
                continue;
            }
            self.marked[f as usize] = true;
            self.touched.push(f);
            // Supporters are not cleared between explorations: only those of facts reached and
            // not holding are this exploration's.
            debug_assert!(
                exploration.fact_cost[f as usize] != super::relaxed::INFINITE,
                "fact {f} unreached"
            );
            let u = exploration.reached_by[f as usize];
            let op = relaxed.op[u as usize];
            if !self.in_plan[op as usize] {
                self.in_plan[op as usize] = true;
                self.plan.push(op);
                h = h.saturating_add(task.operators[op as usize].cost);
            }
            self.stack.extend_from_slice(relaxed.pre_of(u));
        }
        if let Some(preferred) = preferred {
            preferred.extend(
                self.plan.iter().copied().filter(|&op| task.operators[op as usize].applicable(state)),
            );
            preferred.sort_unstable();
        }
        h
    }
}
