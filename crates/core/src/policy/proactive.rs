//! Proactivity through courteous anticipation (Sec. VI, end): a robot with no task of its own is
//! given a time budget between tasks and spends it readying the world for the others.
//!
//! It searches the states it can reach within the budget for the one that minimises the summed
//! anticipatory cost of the robots it serves, by simulated annealing. A state is reached by a
//! plan to a small set of goal literals (this object clean, that one on the counter), the same
//! proposals focused sampling makes; a neighbour adds, swaps or drops one literal. Each
//! neighbour is planned from the current world state on the grounded task, and rejected if no
//! plan within the budget reaches it.

use crate::anticipatory_cost::Estimator;
use crate::error::CoreError;
use crate::focused_sampling::{goal_destinations, object_proposals, Proxy};
use crate::planning::{plan_with, proxy_search_portfolio};
use crate::policy::{Decision, Interlude};
use crate::world::gen::rng;
use crate::world::World;
use courtesy_planner::{Cost, Goal, Grounded, Plan, State};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::sync::Arc;

/// The helper's budget and the annealing schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProactiveOptions {
    /// Act after every this many tasks.
    pub every: usize,
    /// Most the helper may spend each time, in tenths of a second (the paper: 100 s).
    pub budget: Cost,
    /// Annealing iterations per interlude.
    pub iterations: usize,
    /// Starting temperature, in tenths of a second of anticipatory cost.
    pub temperature: f64,
    /// Temperature factor per iteration.
    pub cooling: f64,
    /// Placements proposed per object.
    pub placements_per_object: usize,
}

impl Default for ProactiveOptions {
    /// The paper's budget and schedule (T = 100 s, cooling 0.95), with fewer iterations than
    /// its 1000: with the exact oracle each iteration costs one search plus a planned task per
    /// responsibility of each robot served.
    fn default() -> Self {
        ProactiveOptions {
            every: 2,
            budget: 1000,
            iterations: 40,
            temperature: 1000.0,
            cooling: 0.95,
            placements_per_object: 4,
        }
    }
}

/// The proactive helper: an [`Interlude`] for sequences.
pub struct Proactive {
    world: World,
    grounded: Arc<Grounded>,
    robot: String,
    serves: Vec<String>,
    estimator: Box<dyn Estimator>,
    options: ProactiveOptions,
    rng: ChaCha8Rng,
}

impl Proactive {
    /// `robot` readying `world` for `serves`, judging states with `estimator`; seeded.
    pub fn new(
        world: &World,
        robot: &str,
        serves: &[String],
        estimator: Box<dyn Estimator>,
        options: ProactiveOptions,
        seed: u64,
    ) -> Result<Proactive, CoreError> {
        world.robot(robot)?;
        for r in serves {
            world.robot(r)?;
        }
        Ok(Proactive {
            world: world.clone(),
            grounded: world.grounded()?,
            robot: robot.to_string(),
            serves: serves.to_vec(),
            estimator,
            options,
            rng: rng(seed, 11),
        })
    }

    /// Restarts the helper's random draws from `seed`: a session seeds each interlude from its
    /// step, so that stepping back and forth, or replaying a link, anneals the same way.
    pub fn reseed(&mut self, seed: u64) {
        self.rng = rng(seed, 11);
    }

    fn value(&mut self, state: &State) -> Result<f64, CoreError> {
        let v = self.estimator.anticipatory_costs(std::slice::from_ref(state), &self.serves)?;
        Ok(v[0].iter().sum())
    }

    /// Every single-literal proposal for every object in `state`.
    fn proposals(&self, state: &State) -> Vec<Proxy> {
        let destinations = goal_destinations(&self.world);
        self.world
            .objects
            .iter()
            .flat_map(|o| {
                object_proposals(
                    &self.world,
                    &self.grounded,
                    &o.name,
                    state,
                    self.options.placements_per_object,
                    &destinations,
                )
            })
            .collect()
    }

    fn plan_to(&self, start: &State, literals: &[&Proxy]) -> Option<Plan> {
        let hand_free = self.grounded.fact(&format!("(hand-free {})", self.robot))?;
        let goal = literals.iter().fold(Goal::all_of(vec![hand_free]), |g, p| g.and(&p.literals));
        if goal.alternatives.is_empty() {
            return None;
        }
        let plan = plan_with(&self.grounded, start, &goal, &proxy_search_portfolio()).ok()?;
        (plan.cost <= self.options.budget).then_some(plan)
    }

    /// The best plan within the budget from `start` (the helper acting), if any lowers the
    /// summed anticipatory cost.
    pub fn prepare(&mut self, start: &State) -> Result<Option<Decision>, CoreError> {
        let proposals = self.proposals(start);
        if proposals.is_empty() {
            return Ok(None);
        }
        let grounded = self.grounded.clone();
        let task = grounded.task();
        let v0 = self.value(start)?;
        let mut current: Vec<usize> = Vec::new();
        let mut current_value = v0;
        let mut best: Option<(f64, Plan)> = None;
        let mut t = self.options.temperature;
        for _ in 0..self.options.iterations {
            let next = neighbour(&current, proposals.len(), &mut self.rng);
            let chosen: Vec<&Proxy> = next.iter().map(|&i| &proposals[i]).collect();
            t *= self.options.cooling;
            let Some(plan) = self.plan_to(start, &chosen) else { continue };
            let end = plan.end_state(task, start);
            let value = self.value(&end)?;
            let accept = value <= current_value
                || self.rng.random::<f64>() < ((current_value - value) / t.max(1e-9)).exp();
            if accept {
                current = next;
                current_value = value;
            }
            if value < v0 && best.as_ref().is_none_or(|(b, p)| (value, plan.cost) < (*b, p.cost)) {
                best = Some((value, plan));
            }
        }
        Ok(best.map(|(_, plan)| {
            let end = plan.end_state(task, start);
            Decision { plan, end, candidates: Vec::new(), phases: None }
        }))
    }
}

/// A neighbour of a set of proposals, chosen at random: add one (if it has fewer than three;
/// with three, that draw drops one instead), swap one, or drop one.
fn neighbour(current: &[usize], n: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let mut next = current.to_vec();
    let pick = rng.random_range(0..n);
    match (current.len(), rng.random_range(0..3u8)) {
        (0, _) => next.push(pick),
        (len, 0) if len < 3 => next.push(pick),
        (len, 1) => next[rng.random_range(0..len)] = pick,
        (len, _) => {
            next.remove(rng.random_range(0..len));
        }
    }
    next.sort_unstable();
    next.dedup();
    next
}

impl Interlude for Proactive {
    fn robot(&self) -> &str {
        &self.robot
    }

    fn after_task(&mut self, done: usize, state: &State) -> Result<Option<Decision>, CoreError> {
        if self.options.every == 0 || done % self.options.every != 0 {
            return Ok(None);
        }
        self.prepare(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anticipatory_cost::OracleEstimator;
    use crate::world::WorldKind;

    #[test]
    fn the_helper_stays_within_budget_and_only_acts_when_it_lowers_the_others_cost() {
        let mut acted = 0;
        for seed in 0..3 {
            let world = World::generate(WorldKind::Restaurant, seed);
            let present = world.robot_ids();
            let serves = vec!["cook".to_string(), "server".to_string()];
            let options = ProactiveOptions { iterations: 12, ..ProactiveOptions::default() };
            let oracle = Box::new(OracleEstimator::new(&world).unwrap());
            let mut helper = Proactive::new(&world, "cleaner", &serves, oracle, options, seed).unwrap();
            let start = world.with_acting(&world.initial_state(&present).unwrap(), "cleaner").unwrap();
            let before = helper.value(&start).unwrap();
            if let Some(d) = helper.prepare(&start).unwrap() {
                acted += 1;
                assert!(d.plan.cost <= 1000, "seed {seed}: spent {} of 1000", d.plan.cost);
                assert!(helper.value(&d.end).unwrap() < before, "seed {seed}");
                assert_eq!(d.end, d.plan.end_state(world.grounded().unwrap().task(), &start));
            }
        }
        assert!(acted > 0, "the helper never found anything worth doing in 3 restaurants");
    }

    #[test]
    fn neighbours_stay_small_sorted_and_distinct() {
        let mut r = rng(1, 0);
        let mut current = Vec::new();
        for _ in 0..200 {
            current = neighbour(&current, 5, &mut r);
            assert!(current.len() <= 3);
            assert!(current.windows(2).all(|w| w[0] < w[1]), "{current:?}");
            assert!(current.iter().all(|&i| i < 5));
        }
    }
}
