//! The exact anticipatory cost: every task of a robot's responsibilities planned from the
//! state, weighted by its probability. The reference the learned estimators are judged against,
//! and the labeller of their training data.

use crate::anticipatory_cost::Estimator;
use crate::error::CoreError;
use crate::planning::plan_task;
use crate::planning::FAILED_TASK_COST;
use crate::world::task::Task;
use crate::world::World;
use courtesy_planner::{Goal, Grounded, State};
use std::collections::HashMap;
use std::sync::Arc;

/// The exact expectation: `V_ap^r(s) = Σ_τ P_r(τ) · cost(plan for τ from s)`, with the plan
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
        Ok(self.costs_from(&start, robot))
    }

    /// The terms of the expectation from `start`, in which `robot` (checked) already acts.
    fn costs_from(&mut self, start: &State, robot: &str) -> Vec<(Task, f64, u64)> {
        // Every robot has responsibilities.
        let tasks = &self.goals[robot];
        let mut out = Vec::with_capacity(tasks.len());
        for (task, goal, p) in tasks {
            self.searches += 1;
            let cost = plan_task(&self.grounded, start, goal).map_or(FAILED_TASK_COST, |plan| plan.cost);
            out.push((task.clone(), *p, cost));
        }
        out
    }

    fn value(&mut self, state: &State, robot: &str) -> Result<f64, CoreError> {
        let key = (self.world.robot_index(robot)?, self.world.with_acting(state, robot)?);
        if let Some(&v) = self.cache.get(&key) {
            return Ok(v);
        }
        let v = self.costs_from(&key.1, robot).iter().map(|(_, p, c)| p * *c as f64).sum();
        self.cache.insert(key, v);
        Ok(v)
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
            let expected: f64 = terms.iter().map(|(_, p, c)| p * *c as f64).sum();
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
    fn an_unknown_robot_is_an_error_naming_it() {
        let world = World::generate(WorldKind::Home, 0);
        let mut oracle = OracleEstimator::new(&world).unwrap();
        let state = world.initial_state(&world.robot_ids()).unwrap();
        let err = oracle.anticipatory_costs(&[state], &["butler".to_string()]).unwrap_err();
        assert!(err.to_string().contains("unknown robot `butler`"), "{err}");
    }
}
