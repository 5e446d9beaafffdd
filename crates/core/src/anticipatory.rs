//! The anticipatory policies (Eq. 2 and Eq. 3, Alg. 1): sample candidate plans, score each by
//! its cost plus anticipatory cost, take the least.
//!
//! Selfish anticipatory planning adds only the acting robot's `V_ap`; courteous anticipatory
//! planning adds `V_ap^r` of every robot that receives tasks (Eq. 3's R: the robots present,
//! except a helper that only helps, whose future holds no tasks). Both see the same candidates,
//! from [`focused_sampling`]; the last task of a sequence has no future and is planned
//! myopically.

use crate::error::CoreError;
use crate::estimate::Estimator;
use crate::policy::{plan_task, Decision, Policy, StepContext};
use crate::sampling::{focused_sampling, Candidate, SamplingOptions};
use serde::{Deserialize, Serialize};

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
    /// `selfish` or `courteous`.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Selfish => "selfish",
            Objective::Courteous => "courteous",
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

/// One candidate as the policy scored it: the "why this plan" of a step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScoredCandidate {
    /// The goal augmentation that produced it (empty: the base plan).
    pub augmentation: Vec<String>,
    /// Its plan, `(action arg ...)` per step.
    pub plan: Vec<String>,
    /// Its cost, in seconds.
    pub cost: f64,
    /// Help calls in it.
    pub help_calls: usize,
    /// `(robot, V_ap in seconds)` for each robot the objective counts.
    pub anticipatory: Vec<(String, f64)>,
    /// Cost plus the anticipatory costs, in seconds.
    pub total: f64,
    /// Whether the policy chose it.
    pub chosen: bool,
    /// Its terminal state (not serialised, and empty when read back: it only means something
    /// with its grounding; the web app gets it described as facts).
    #[serde(skip, default = "no_state")]
    pub end: courtesy_planner::State,
}

fn no_state() -> courtesy_planner::State {
    courtesy_planner::State::empty(0)
}

/// Selfish or courteous anticipatory planning with an estimator of `V_ap`.
pub struct Anticipatory {
    objective: Objective,
    estimator: Box<dyn Estimator>,
    sampling: SamplingOptions,
    last: Vec<ScoredCandidate>,
}

impl Anticipatory {
    /// The policy for `objective`, estimating with `estimator`, sampling with `sampling`.
    pub fn new(
        objective: Objective,
        estimator: Box<dyn Estimator>,
        sampling: SamplingOptions,
    ) -> Anticipatory {
        Anticipatory { objective, estimator, sampling, last: Vec::new() }
    }

    fn score(
        &mut self,
        ctx: &StepContext<'_>,
        candidates: &[Candidate],
    ) -> Result<Vec<ScoredCandidate>, CoreError> {
        let robots = self.objective.robots(&ctx.task.robot, ctx.tasked);
        let ends: Vec<_> = candidates.iter().map(|c| c.end.clone()).collect();
        let values = self.estimator.anticipatory_costs(&ends, &robots)?;
        let task = ctx.grounded.task();
        let scored: Vec<ScoredCandidate> = candidates
            .iter()
            .zip(values)
            .map(|(c, v)| {
                let future: f64 = v.iter().sum();
                ScoredCandidate {
                    augmentation: c.augmentation.clone(),
                    plan: c.plan.names(task).into_iter().map(str::to_string).collect(),
                    cost: c.plan.cost as f64 / 10.0,
                    help_calls: c.help_calls,
                    anticipatory: robots.iter().cloned().zip(v.iter().map(|x| x / 10.0)).collect(),
                    total: (c.plan.cost as f64 + future) / 10.0,
                    chosen: false,
                    end: c.end.clone(),
                }
            })
            .collect();
        Ok(scored)
    }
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
    fn name(&self) -> &'static str {
        self.objective.name()
    }

    /// Empty after the last task of a sequence, which is planned myopically.
    fn explanation(&self) -> &[ScoredCandidate] {
        &self.last
    }

    fn decide(&mut self, ctx: &StepContext<'_>) -> Result<Option<Decision>, CoreError> {
        self.last.clear();
        let Some(base) = plan_task(ctx.grounded, ctx.state, ctx.goal) else { return Ok(None) };
        if ctx.is_last {
            let end = base.end_state(ctx.grounded.task(), ctx.state);
            return Ok(Some(Decision { plan: base, end }));
        }
        let mut candidates =
            focused_sampling(ctx.world, ctx.grounded, ctx.state, ctx.goal, &base, &self.sampling);
        let mut scored = self.score(ctx, &candidates)?;
        let best = choose(&scored);
        scored[best].chosen = true;
        self.last = scored;
        let c = candidates.swap_remove(best);
        Ok(Some(Decision { plan: c.plan, end: c.end }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scored(cost: f64, total: f64) -> ScoredCandidate {
        ScoredCandidate {
            augmentation: Vec::new(),
            plan: Vec::new(),
            cost,
            help_calls: 0,
            anticipatory: Vec::new(),
            total,
            chosen: false,
            end: courtesy_planner::State::empty(0),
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
