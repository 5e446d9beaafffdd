//! The exact anticipatory cost: every task of a robot's responsibilities planned from the
//! state, weighted by its probability. The reference the learned estimators are judged against,
//! and the labeller of their training data.

use crate::anticipatory_cost::Estimator;
use crate::error::CoreError;
use crate::planning::FAILED_TASK_COST;
use crate::planning::{plan_task, relaxed_unsolvable};
use crate::world::task::Task;
use crate::world::World;
use courtesy_planner::{Goal, Grounded, State};
use std::collections::HashMap;
use std::sync::Arc;

/// The exact expectation: `V_ap^r(s) = Σ_τ P_r(τ) · cost(plan for τ from s)` over the tasks
/// that need doing in s, their probabilities renormalised ([`expectation`]), with the plan
/// found by the same searches the robots execute ([`plan_task`]); a task with no plan counts
/// [`FAILED_TASK_COST`], as it does in a sequence. Values are cached by (robot, state): the
/// terminal states of candidate plans repeat across steps and policies.
pub struct OracleEstimator {
    world: World,
    grounded: Arc<Grounded>,
    goals: HashMap<String, Vec<(Task, Goal, f64)>>,
    cache: HashMap<(usize, State), f64>,
    searches: u64,
}

impl OracleEstimator {
    /// The oracle for `world`.
    pub fn new(world: &World) -> Result<OracleEstimator, CoreError> {
        let grounded = world.grounded()?;
        let mut goals = HashMap::new();
        for r in &world.responsibilities {
            let tasks = r
                .tasks
                .iter()
                .map(|(t, p)| Ok((t.clone(), world.goal(t)?, *p)))
                .collect::<Result<Vec<_>, CoreError>>()?;
            goals.insert(r.robot.clone(), tasks);
        }
        Ok(OracleEstimator { world: world.clone(), grounded, goals, cache: HashMap::new(), searches: 0 })
    }

    /// How many task searches the oracle has run (cache misses times tasks).
    pub fn searches(&self) -> u64 {
        self.searches
    }

    /// The cost of each task of `robot`'s responsibilities from `state`, in tenths, with its
    /// probability: the terms of the expectation, for people who want to see them.
    pub fn task_costs(&mut self, state: &State, robot: &str) -> Result<Vec<(Task, f64, u64)>, CoreError> {
        let start = self.world.with_acting(state, robot)?;
        Ok(self.costs_from(&start, robot)?.into_iter().map(|t| (t.task, t.probability, t.cost)).collect())
    }

    /// The terms of the expectation from `start`, in which `robot` (checked) already acts.
    fn costs_from(&mut self, start: &State, robot: &str) -> Result<Vec<Term>, CoreError> {
        // Every robot has responsibilities.
        let tasks = &self.goals[robot];
        let mut out = Vec::with_capacity(tasks.len());
        for (task, goal, p) in tasks {
            self.searches += 1;
            // Each task starts where the world puts it (a make-* throws out stale food).
            let (from, _) = self.world.start_of(start, task)?;
            let (cost, replacement) = match plan_task(&self.grounded, &from, goal) {
                Ok(plan) => (plan.cost, plan.cost > 0),
                Err(_) => (FAILED_TASK_COST, !relaxed_unsolvable(&self.grounded, &from, goal)),
            };
            out.push(Term { task: task.clone(), probability: *p, cost, replacement });
        }
        Ok(out)
    }

    fn value(&mut self, state: &State, robot: &str) -> Result<f64, CoreError> {
        let key = (self.world.robot_index(robot)?, self.world.with_acting(state, robot)?);
        if let Some(&v) = self.cache.get(&key) {
            return Ok(v);
        }
        let v = expectation(&self.costs_from(&key.1, robot)?);
        self.cache.insert(key, v);
        Ok(v)
    }
}

/// One task's part in the expectation.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The task.
    pub task: Task,
    /// P_r(τ).
    pub probability: f64,
    /// What it costs from the state, in tenths ([`FAILED_TASK_COST`] if it has no plan; 0 if
    /// its goal holds).
    pub cost: u64,
    /// Whether it may replace a task whose goal holds: it needs doing and relaxed
    /// reachability does not prove it impossible.
    pub replacement: bool,
}

/// The expected cost of the task a robot is assigned next, as
/// [`crate::run::sequence::Assignment::Needed`] assigns it: a drawn task that needs doing is
/// planned (or fails); one whose goal holds (cost 0) is replaced by a task drawn among the
/// replacements, probabilities renormalised, or stands if there is none.
pub fn expectation(terms: &[Term]) -> f64 {
    let drawn: f64 = terms.iter().map(|t| t.probability * t.cost as f64).sum();
    let holds: f64 = terms.iter().filter(|t| t.cost == 0).map(|t| t.probability).sum();
    let (mass, sum) = terms
        .iter()
        .filter(|t| t.replacement)
        .fold((0.0, 0.0), |(m, s), t| (m + t.probability, s + t.probability * t.cost as f64));
    if mass > 0.0 {
        drawn + holds * sum / mass
    } else {
        drawn
    }
}

impl Estimator for OracleEstimator {
    fn name(&self) -> &'static str {
        "oracle"
    }

    fn anticipatory_costs(
        &mut self,
        states: &[State],
        robots: &[String],
    ) -> Result<Vec<Vec<f64>>, CoreError> {
        states.iter().map(|s| robots.iter().map(|r| self.value(s, r)).collect()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::WorldKind;

    #[test]
    fn the_oracle_is_the_expected_task_cost_and_caches_by_state() {
        let world = World::generate(WorldKind::Restaurant, 3);
        let robots = vec!["cook".to_string(), "cleaner".to_string()];
        let state = world.initial_state(&robots).unwrap();
        let mut oracle = OracleEstimator::new(&world).unwrap();
        let v = oracle.anticipatory_costs(std::slice::from_ref(&state), &robots).unwrap();
        let searches = oracle.searches();
        for (i, r) in robots.iter().enumerate() {
            let terms = oracle.task_costs(&state, r).unwrap();
            assert_eq!(terms.len(), world.responsibilities(r).unwrap().tasks.len());
            // Every task can be done from here, so each that needs doing is a replacement.
            assert!(terms.iter().all(|(_, _, c)| *c < FAILED_TASK_COST), "{r}: {terms:?}");
            let drawn: f64 = terms.iter().map(|(_, p, c)| p * *c as f64).sum();
            let holds: f64 = terms.iter().filter(|(_, _, c)| *c == 0).map(|(_, p, _)| p).sum();
            let needed: f64 = terms.iter().filter(|(_, _, c)| *c > 0).map(|(_, p, _)| p).sum();
            let expected = drawn + holds * drawn / needed;
            assert!((v[0][i] - expected).abs() < 1e-9, "{r}: {} != {expected}", v[0][i]);
            assert!(v[0][i] > 0.0);
        }
        let after_terms = oracle.searches();
        let again = oracle.anticipatory_costs(&[state], &robots).unwrap();
        assert_eq!(again, v);
        assert_eq!(oracle.searches(), after_terms, "a cached state was planned again");
        assert!(searches > 0);
    }

    #[test]
    fn a_task_that_holds_is_replaced_in_the_expectation_by_one_that_needs_doing() {
        let t = |id: &str, probability: f64, cost: u64, replacement: bool| Term {
            task: Task { robot: "cleaner".into(), id: id.into(), args: vec![] },
            probability,
            cost,
            replacement,
        };
        // Half the mass holds (cost 0): it goes to b and c as they are drawn among
        // themselves; d is impossible, so it is drawn as itself only.
        let terms =
            [t("a", 0.4, 0, false), t("b", 0.2, 100, true), t("c", 0.2, 300, true), t("d", 0.2, 4000, false)];
        assert!((expectation(&terms) - (880.0 + 0.4 * 200.0)).abs() < 1e-9);
        assert_eq!(expectation(&[t("a", 1.0, 0, false)]), 0.0);
        let none_holds = [t("b", 0.4, 10, true), t("c", 0.6, 20, true)];
        assert!((expectation(&none_holds) - 16.0).abs() < 1e-9);
    }

    #[test]
    fn an_unknown_robot_is_an_error_naming_it() {
        let world = World::generate(WorldKind::Home, 0);
        let mut oracle = OracleEstimator::new(&world).unwrap();
        let state = world.initial_state(&world.robot_ids()).unwrap();
        let err = oracle.anticipatory_costs(&[state], &["butler".to_string()]).unwrap_err();
        assert!(err.to_string().contains("unknown robot `butler`"), "{err}");
    }
}
