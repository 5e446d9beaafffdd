//! h_FF for several goals searched from one start, each state explored once for all of them.
//!
//! Searches from one start for goals that differ in a literal or two (focused sampling's
//! proxies: the task's goal and one object's place) meet many of the same states: measured on
//! the restaurant's three-robot courteous steps, 33% of their evaluations were of a state
//! that another of the step's searches had evaluated for another goal. A relaxed exploration's
//! costs and best supporters do not depend on the goal, only where it stops does, so one
//! exploration that runs until each goal's own would have stopped
//! ([`RelaxedExploration::for_goals`]) gives every goal the h_FF its own gives, and
//! [`SharedFF`] keeps each state's values for the searches to come.

use super::ff::RelaxedPlan;
use super::relaxed::{Combine, RelaxedExploration, RelaxedTask};
use super::Heuristic;
use crate::state::State;
use crate::task::{Cost, Goal, Task};
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::sync::Arc;

/// A value not yet computed for a goal (no h_FF reaches it: they saturate below).
const NOT_COMPUTED: Cost = Cost::MAX - 1;
/// A dead end for a goal.
const DEAD_END: Cost = Cost::MAX;

/// Goals searched from one start, and the relaxation their shared exploration runs on: the
/// operators relaxed-reachable from the start that matter to some goal.
pub struct SharedGoals {
    relaxed: Arc<RelaxedTask>,
    /// Every goal's alternatives, goal after goal; goal k's are `first[k]..first[k + 1]`.
    combined: Goal,
    first: Vec<u32>,
    goals: Vec<Goal>,
}

impl SharedGoals {
    /// `goals`, with `combined`, the goal whose alternatives are all of theirs
    /// ([`SharedGoals::combined`]), and `relaxed`, the relaxation a search from the start
    /// would use for it.
    pub(crate) fn new(relaxed: Arc<RelaxedTask>, combined: Goal, goals: Vec<Goal>) -> SharedGoals {
        debug_assert!(combined == SharedGoals::combined(&goals), "another goal than the goals' own");
        let mut first = vec![0u32];
        for g in &goals {
            first.push(first.last().copied().unwrap_or(0) + g.alternatives.len() as u32);
        }
        SharedGoals { relaxed, combined, first, goals }
    }

    /// The goal whose alternatives are all of `goals`': its relevant operators are those that
    /// matter to some goal.
    pub(crate) fn combined(goals: &[Goal]) -> Goal {
        Goal { alternatives: goals.iter().flat_map(|g| g.alternatives.iter().cloned()).collect() }
    }

    /// The goals, in the order given.
    pub fn goals(&self) -> &[Goal] {
        &self.goals
    }

    /// The working memory that evaluates them: one per thread.
    pub fn evaluations<'s>(&'s self, task: &'s Task) -> SharedFF<'s> {
        SharedFF {
            task,
            goals: &self.goals,
            exploration: RelaxedExploration::for_goals(
                &self.relaxed,
                &self.combined,
                self.first.clone(),
                Combine::Add,
            ),
            plan: RelaxedPlan::new(task),
            values: FxHashMap::default(),
            wanted: vec![true; self.goals.len()],
            explorations: 0,
        }
    }
}

/// h_FF of each of [`SharedGoals`]' goals, explored once per state for all the goals still
/// wanted. No preferred operators: for searches that do not read them (A*).
pub struct SharedFF<'s> {
    task: &'s Task,
    goals: &'s [Goal],
    exploration: RelaxedExploration<'s>,
    plan: RelaxedPlan,
    /// Each state explored so far (its words), and every goal's value there.
    values: FxHashMap<Box<[u64]>, Box<[Cost]>>,
    /// Whether a search may still ask for goal k; the others' values are not computed.
    wanted: Vec<bool>,
    explorations: u64,
}

impl<'s> SharedFF<'s> {
    /// The goals it evaluates.
    pub fn goals(&self) -> &'s [Goal] {
        self.goals
    }

    /// h_FF of goal `k` at `state`: what [`FF`](super::FF) for that goal gives, from this
    /// state's exploration if an earlier evaluation made it.
    pub fn evaluate(&mut self, k: usize, state: &State) -> Option<Cost> {
        if self.goals[k].holds(state) {
            return Some(0);
        }
        let known = self.values.get(state.words()).map(|v| v[k]).filter(|&v| v != NOT_COMPUTED);
        let value = match known {
            Some(v) => v,
            None => self.explore(k, state),
        };
        (value != DEAD_END).then_some(value)
    }

    /// Explores `state` as far as goal `k`'s own exploration would, and keeps the value of
    /// every goal still wanted whose own would have stopped by then.
    fn explore(&mut self, k: usize, state: &State) -> Cost {
        self.explorations += 1;
        self.exploration.explore_for(state, k);
        let known = self.values.remove(state.words());
        let mut values = known.unwrap_or_else(|| vec![NOT_COMPUTED; self.goals.len()].into_boxed_slice());
        for j in 0..self.goals.len() {
            let wanted = (self.wanted[j] || j == k) && values[j] == NOT_COMPUTED;
            if !wanted || !self.exploration.goal_done(j) {
                continue;
            }
            values[j] = if self.goals[j].holds(state) {
                0
            } else {
                match self.exploration.best_alternative_of(j) {
                    Some((alt, _)) => self
                        .plan
                        .extract(self.task, &self.exploration, alt, state, None)
                        .min(NOT_COMPUTED - 1),
                    None => DEAD_END,
                }
            };
        }
        let value = values[k];
        self.values.insert(state.words().into(), values);
        value
    }

    /// No search will ask for goal `k` any more: its values are no longer computed.
    pub fn done_with(&mut self, k: usize) {
        self.wanted[k] = false;
    }

    /// How many explorations it has made (each served every goal wanted then), and how many
    /// states it keeps values for.
    pub fn counts(&self) -> (u64, usize) {
        (self.explorations, self.values.len())
    }
}

/// [`SharedFF`] as the [`Heuristic`] of a search for goal `goal`.
pub struct SharedGoal<'a, 's> {
    /// The evaluations, shared with the other goals' searches.
    pub shared: &'a RefCell<SharedFF<'s>>,
    /// Which of their goals this search's is.
    pub goal: usize,
}

impl Heuristic for SharedGoal<'_, '_> {
    fn evaluate(&mut self, state: &State) -> Option<Cost> {
        self.shared.borrow_mut().evaluate(self.goal, state)
    }
}
