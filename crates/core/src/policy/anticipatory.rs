//! The anticipatory policies (Eq. 2 and Eq. 3, Alg. 1): sample candidate plans, score each by
//! its cost plus anticipatory cost, take the least.
//!
//! Selfish anticipatory planning adds only the acting robot's `V_ap`; courteous anticipatory
//! planning adds `V_ap^r` of every robot that receives tasks (Eq. 3's R: the robots present,
//! except a helper that only helps, whose future holds no tasks). Both see the same candidates,
//! from [`focused_sampling`]; the last task of a sequence has no future and is planned
//! myopically.

use crate::anticipatory_cost::Estimator;
use crate::cost::{plan_seconds, seconds};
use crate::error::CoreError;
use crate::focused_sampling::{
    focused_sampling, imagined_sampling, screened_sampling, Candidate, SamplingOptions,
};
use crate::planning::{plan_task, Failure};
use crate::policy::{Decision, Policy, PolicyKind, ScoredCandidate, StepContext, StepPhases};
use courtesy_planner::State;
use serde::Serialize;
use web_time::Instant;

/// Whose future a policy anticipates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// The acting robot's own (Eq. 2).
    Selfish,
    /// Every robot present (Eq. 3).
    Courteous,
}

impl Objective {
    /// The policy that anticipates this way.
    pub fn kind(self) -> PolicyKind {
        match self {
            Objective::Selfish => PolicyKind::Selfish,
            Objective::Courteous => PolicyKind::Courteous,
        }
    }

    /// The robots whose anticipatory cost counts when `actor` acts among `tasked`, the robots
    /// that receive tasks.
    pub fn robots(self, actor: &str, tasked: &[String]) -> Vec<String> {
        match self {
            Objective::Selfish => vec![actor.to_string()],
            Objective::Courteous => tasked.to_vec(),
        }
    }
}

/// Selfish or courteous anticipatory planning with an estimator of `V_ap`.
pub struct Anticipatory {
    objective: Objective,
    estimator: Box<dyn Estimator>,
    sampling: SamplingOptions,
}

impl Anticipatory {
    /// The policy for `objective`, estimating with `estimator`, sampling with `sampling`.
    /// The sampling's workers are lent to the estimator too.
    pub fn new(
        objective: Objective,
        mut estimator: Box<dyn Estimator>,
        sampling: SamplingOptions,
    ) -> Anticipatory {
        estimator.lend_workers(&sampling.workers);
        Anticipatory { objective, estimator, sampling }
    }

    /// Each candidate's `V_ap` per robot whose future counts, and those robots.
    fn estimate(
        &mut self,
        ctx: &StepContext<'_>,
        candidates: &[Candidate],
    ) -> Result<(Vec<Vec<f64>>, Vec<String>), CoreError> {
        let robots = self.objective.robots(&ctx.task.robot, ctx.tasked);
        let ends: Vec<&State> = candidates.iter().map(|c| &c.end).collect();
        Ok((futures(ctx, self.estimator.as_mut(), &ends, &robots)?, robots))
    }
}

/// `V_ap` per robot of `robots` from each of `ends`. The next task starts once the world has
/// done what it does between tasks (the restaurant's diners eat), so that is the state whose
/// future is estimated.
fn futures(
    ctx: &StepContext<'_>,
    estimator: &mut dyn Estimator,
    ends: &[&State],
    robots: &[String],
) -> Result<Vec<Vec<f64>>, CoreError> {
    estimator.anticipatory_costs(&next_starts(ctx, ends)?, robots)
}

/// Where the next task starts from each of `ends`: after the world's doings between tasks.
fn next_starts(ctx: &StepContext<'_>, ends: &[&State]) -> Result<Vec<State>, CoreError> {
    ends.iter().map(|e| Ok(ctx.world.between_tasks(e)?.0)).collect()
}

/// The candidates with their scores: plan cost plus the summed `V_ap` of `robots`.
fn score(
    ctx: &StepContext<'_>,
    candidates: &[Candidate],
    values: Vec<Vec<f64>>,
    robots: &[String],
) -> Vec<ScoredCandidate> {
    let task = ctx.grounded.task();
    candidates
        .iter()
        .zip(values)
        .map(|(c, v)| {
            let future: f64 = v.iter().sum();
            ScoredCandidate {
                augmentation: c.augmentation.clone(),
                plan: c.plan.names(task).into_iter().map(str::to_string).collect(),
                cost: plan_seconds(c.plan.cost),
                help_calls: c.help_calls,
                anticipatory: robots.iter().cloned().zip(v.iter().map(|&x| seconds(x))).collect(),
                total: seconds(c.plan.cost as f64 + future),
                chosen: false,
                end: c.end.clone(),
            }
        })
        .collect()
}

/// The index of the least total; ties go to the cheaper plan, then to the earlier candidate
/// (the base plan first), so choices never depend on anything but the scores. (Alg. 1's `≤`
/// would keep the last of equal candidates; preferring the base plan keeps the anticipatory
/// policies identical to the myopic one wherever the future cannot tell plans apart.)
pub fn choose(scored: &[ScoredCandidate]) -> usize {
    let key = |c: &ScoredCandidate| (c.total, c.cost);
    let mut best = 0;
    for (i, c) in scored.iter().enumerate().skip(1) {
        if key(c).partial_cmp(&key(&scored[best])) == Some(std::cmp::Ordering::Less) {
            best = i;
        }
    }
    best
}

impl Policy for Anticipatory {
    fn kind(&self) -> PolicyKind {
        self.objective.kind()
    }

    /// The decision carries the scored candidates; none after the last task of a sequence,
    /// which is planned myopically.
    fn decide(&mut self, ctx: &StepContext<'_>) -> Result<Result<Decision, Failure>, CoreError> {
        let clock = Instant::now();
        let lap = || clock.elapsed().as_secs_f64() * 1e3;
        let base = match plan_task(ctx.grounded, ctx.state, ctx.goal) {
            Ok(plan) => plan,
            Err(failure) => return Ok(Err(failure)),
        };
        if ctx.is_last {
            return Ok(Ok(Decision::of_plan(ctx.grounded, ctx.state, base)));
        }
        let planned = lap();
        let screens = self.estimator.screens_proposals();
        let (mut candidates, proxies) =
            if screens && (self.sampling.imagine.is_some() || self.sampling.screen) {
                let robots = self.objective.robots(&ctx.task.robot, ctx.tasked);
                let estimator = self.estimator.as_mut();
                let mut screen = |ends: &[State]| -> Result<Vec<f64>, CoreError> {
                    let next = next_starts(ctx, &ends.iter().collect::<Vec<_>>())?;
                    let values = estimator.screening_costs(&next, &robots)?;
                    Ok(values.iter().map(|v| v.iter().sum()).collect())
                };
                let (world, grounded, sampling) = (ctx.world, ctx.grounded, &self.sampling);
                if sampling.imagine.is_some() {
                    imagined_sampling(world, grounded, ctx.state, ctx.goal, &base, sampling, &mut screen)?
                } else {
                    screened_sampling(world, grounded, ctx.state, ctx.goal, &base, sampling, &mut screen)?
                }
            } else {
                focused_sampling(ctx.world, ctx.grounded, ctx.state, ctx.goal, &base, &self.sampling)
            };
        let sampled = lap();
        let (values, robots) = self.estimate(ctx, &candidates)?;
        let estimated = lap();
        let mut scored = score(ctx, &candidates, values, &robots);
        let best = choose(&scored);
        scored[best].chosen = true;
        let c = candidates.swap_remove(best);
        let phases = StepPhases {
            base_plan_ms: planned,
            sampling_ms: sampled - planned,
            estimation_ms: estimated - sampled,
            choice_ms: lap() - estimated,
            proxies,
        };
        Ok(Ok(Decision { plan: c.plan, end: c.end, candidates: scored, phases: Some(phases) }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use courtesy_planner::State;

    fn scored(cost: f64, total: f64) -> ScoredCandidate {
        ScoredCandidate {
            augmentation: Vec::new(),
            plan: Vec::new(),
            cost,
            help_calls: 0,
            anticipatory: Vec::new(),
            total,
            chosen: false,
            end: State::empty(0),
        }
    }

    #[test]
    fn the_least_total_wins_then_the_cheaper_plan_then_the_earlier() {
        assert_eq!(choose(&[scored(10.0, 50.0), scored(20.0, 40.0), scored(5.0, 45.0)]), 1);
        assert_eq!(choose(&[scored(10.0, 40.0), scored(5.0, 40.0)]), 1);
        assert_eq!(choose(&[scored(10.0, 40.0), scored(10.0, 40.0)]), 0);
    }

    #[test]
    fn selfish_counts_the_actor_courteous_everyone_tasked() {
        let tasked = vec!["cook".to_string(), "server".to_string()];
        assert_eq!(Objective::Selfish.robots("cook", &tasked), vec!["cook".to_string()]);
        assert_eq!(Objective::Courteous.robots("cook", &tasked), tasked);
    }
}
