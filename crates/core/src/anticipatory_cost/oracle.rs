//! The exact anticipatory cost: every task of a robot's responsibilities planned from the
//! state, weighted by its probability. The reference the learned estimators are judged against,
//! and the labeller of their training data.

use crate::anticipatory_cost::Estimator;
use crate::error::CoreError;
use crate::planning::FAILED_TASK_COST;
use crate::planning::{plan_task, relaxed_unsolvable};
use crate::workers::StepWorkers;
use crate::world::task::Task;
use crate::world::World;
use courtesy_planner::{Goal, Grounded, State};
use std::collections::HashMap;
use std::sync::Arc;

/// The exact expectation: `V_ap^r(s) = Σ_τ P_r(τ) · cost(plan for τ from s)` over the tasks
/// that need doing in s, their probabilities renormalised ([`expectation`]), with the plan
/// found by the same searches the robots execute ([`plan_task`]); a task with no plan counts
/// [`FAILED_TASK_COST`], as it does in a sequence. Values are cached by (robot, state): the
/// terminal states of candidate plans repeat across steps and policies. The values a batch
/// misses are planned on the workers lent to it ([`Estimator::lend_workers`]), each (robot,
/// state) on its own.
pub struct OracleEstimator {
    world: World,
    grounded: Arc<Grounded>,
    goals: HashMap<String, Vec<(Task, Goal, f64)>>,
    cache: HashMap<(usize, State), f64>,
    searches: u64,
    workers: StepWorkers,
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
        Ok(OracleEstimator {
            world: world.clone(),
            grounded,
            goals,
            cache: HashMap::new(),
            searches: 0,
            workers: StepWorkers::default(),
        })
    }

    /// How many task searches the oracle has run (cache misses times tasks).
    pub fn searches(&self) -> u64 {
        self.searches
    }

    /// The cost of each task of `robot`'s responsibilities from `state`, in tenths, with its
    /// probability: the terms of the expectation, for people who want to see them.
    pub fn task_costs(&mut self, state: &State, robot: &str) -> Result<Vec<(Task, f64, u64)>, CoreError> {
        let start = self.world.with_acting(state, robot)?;
        let terms = self.costs_from(&start, robot)?;
        self.searches += terms.len() as u64;
        Ok(terms.into_iter().map(|t| (t.task, t.probability, t.cost)).collect())
    }

    /// The terms of the expectation from `start`, in which `robot` (checked) already acts.
    fn costs_from(&self, start: &State, robot: &str) -> Result<Vec<Term>, CoreError> {
        // Every robot has responsibilities.
        let tasks = &self.goals[robot];
        let mut out = Vec::with_capacity(tasks.len());
        for (task, goal, p) in tasks {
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

    /// `V_ap` of each of `robots` from each of `states`: the cached values, and the others
    /// planned on the workers, each (robot, state) missing from the cache once.
    fn values(&mut self, states: &[State], robots: &[String]) -> Result<Vec<Vec<f64>>, CoreError> {
        let mut keys = Vec::with_capacity(states.len());
        for state in states {
            let row = robots
                .iter()
                .map(|r| Ok((self.world.robot_index(r)?, self.world.with_acting(state, r)?)))
                .collect::<Result<Vec<_>, CoreError>>()?;
            keys.push(row);
        }
        let mut missing: Vec<(&str, &(usize, State))> = Vec::new();
        let mut queued: std::collections::HashSet<&(usize, State)> = std::collections::HashSet::new();
        for row in &keys {
            for (robot, key) in robots.iter().zip(row) {
                if !self.cache.contains_key(key) && queued.insert(key) {
                    missing.push((robot, key));
                }
            }
        }
        let oracle = &*self;
        let planned = self.workers.map(&missing, |&(robot, key)| oracle.costs_from(&key.1, robot));
        for ((_, key), terms) in missing.into_iter().zip(planned) {
            let terms = terms?;
            self.searches += terms.len() as u64;
            self.cache.insert(key.clone(), expectation(&terms));
        }
        Ok(keys.iter().map(|row| row.iter().map(|key| self.cache[key]).collect()).collect())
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
        self.values(states, robots)
    }

    fn lend_workers(&mut self, workers: &StepWorkers) {
        self.workers = workers.clone();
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
    fn workers_lent_to_the_oracle_change_no_value_and_no_count() {
        let world = World::generate(WorldKind::Restaurant, 5);
        let robots = world.robot_ids();
        let first = world.initial_state(&robots).unwrap();
        let cook = world.with_acting(&first, "cook").unwrap();
        let oats = world.goal(&world.task("cook", "make-oats", &[]).unwrap()).unwrap();
        let grounded = world.grounded().unwrap();
        let cooked =
            crate::planning::plan_task(&grounded, &cook, &oats).unwrap().end_state(grounded.task(), &cook);
        // A state twice in one batch is planned once.
        let states = [first.clone(), cooked, first];
        let mut serial = OracleEstimator::new(&world).unwrap();
        let mut at_once = OracleEstimator::new(&world).unwrap();
        at_once.lend_workers(&crate::workers::testing::backwards());
        let a = serial.anticipatory_costs(&states, &robots).unwrap();
        let b = at_once.anticipatory_costs(&states, &robots).unwrap();
        assert_eq!(a, b);
        assert_eq!(a[0], a[2]);
        assert_eq!(serial.searches(), at_once.searches());
        let tasks: usize = robots.iter().map(|r| world.responsibilities(r).unwrap().tasks.len()).sum();
        assert_eq!(serial.searches() as usize, 2 * tasks);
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
