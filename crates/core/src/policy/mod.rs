//! Policies choose the plan a robot executes for its task: the [`myopic`] baseline takes the
//! planner's plan; the [`anticipatory`] policies of the paper (Eq. 2, Eq. 3, Alg. 1) choose
//! among the candidates of focused sampling by plan cost plus anticipatory cost; the
//! [`proactive`] helper readies the world between tasks.

pub mod anticipatory;
pub mod myopic;
pub mod proactive;

use crate::anticipatory_cost::Estimator;
use crate::error::CoreError;
use crate::focused_sampling::{SamplingOptions, SamplingReport};
use crate::planning::Failure;
use crate::world::task::Task;
use crate::world::World;
use courtesy_planner::{Goal, Grounded, Plan, State};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Everything a policy may look at when choosing a plan for one task.
pub struct StepContext<'a> {
    /// The world.
    pub world: &'a World,
    /// Its grounded task.
    pub grounded: &'a Grounded,
    /// The current state, with the task's robot acting.
    pub state: &'a State,
    /// The task.
    pub task: &'a Task,
    /// Its goal.
    pub goal: &'a Goal,
    /// The robots present (who can help).
    pub present: &'a [String],
    /// The robots that receive tasks in this sequence (whose futures courtesy weighs): the
    /// robots present, unless some present robot is only there to help.
    pub tasked: &'a [String],
    /// Whether this is the last task of the sequence (no future to anticipate).
    pub is_last: bool,
}

/// Where one anticipatory step's planning time went, in milliseconds: the base plan, focused
/// sampling (its proxy searches), estimating the candidates' anticipatory costs (with the world's
/// doings between tasks applied to each end), and scoring and choosing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StepPhases {
    /// What focused sampling did with its proxies (zero in results written before it was kept).
    #[serde(default)]
    pub proxies: SamplingReport,
    /// Planning the task itself.
    pub base_plan_ms: f64,
    /// Focused sampling: proposing and planning the proxies.
    pub sampling_ms: f64,
    /// The estimator on every candidate's end.
    pub estimation_ms: f64,
    /// Scoring the candidates and choosing one.
    pub choice_ms: f64,
}

/// A chosen plan, the state it ends in, and why it was chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The plan.
    pub plan: Plan,
    /// Its terminal state, the next task's start.
    pub end: State,
    /// The candidates the policy weighed, scored, the chosen one marked (empty for a policy
    /// that does not choose among candidates, and for a task planned myopically).
    pub candidates: Vec<ScoredCandidate>,
    /// Where the time went, for a policy that chose among candidates.
    pub phases: Option<StepPhases>,
}

impl Decision {
    /// The plan, taken as it is, from `start`.
    pub fn of_plan(grounded: &Grounded, start: &State, plan: Plan) -> Decision {
        let end = plan.end_state(grounded.task(), start);
        Decision { plan, end, candidates: Vec::new(), phases: None }
    }
}

/// One candidate as a policy scored it: the "why this plan" of a step. Costs are in seconds.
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
    pub end: State,
}

fn no_state() -> State {
    State::empty(0)
}

/// Chooses plans.
pub trait Policy {
    /// Which policy this is.
    fn kind(&self) -> PolicyKind;

    /// The plan for the task, or why none was found; an error if the policy could not judge
    /// the candidates (e.g. its estimator failed).
    fn decide(&mut self, ctx: &StepContext<'_>) -> Result<Result<Decision, Failure>, CoreError>;
}

/// The policies the paper compares, in the order they are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PolicyKind {
    /// Least cost for the task at hand ([`myopic::Myopic`]).
    Myopic,
    /// Plus the acting robot's own anticipatory cost (Eq. 2).
    Selfish,
    /// Plus every tasked robot's anticipatory cost (Eq. 3).
    Courteous,
}

impl PolicyKind {
    /// Every policy, in the order they are shown.
    pub const ALL: [PolicyKind; 3] = [PolicyKind::Myopic, PolicyKind::Selfish, PolicyKind::Courteous];

    /// `myopic`, `selfish` or `courteous`.
    pub fn name(self) -> &'static str {
        match self {
            PolicyKind::Myopic => "myopic",
            PolicyKind::Selfish => "selfish",
            PolicyKind::Courteous => "courteous",
        }
    }

    /// Whose future it anticipates; `None` for the myopic policy, which needs no estimator.
    pub fn objective(self) -> Option<anticipatory::Objective> {
        match self {
            PolicyKind::Myopic => None,
            PolicyKind::Selfish => Some(anticipatory::Objective::Selfish),
            PolicyKind::Courteous => Some(anticipatory::Objective::Courteous),
        }
    }

    /// The policy, its anticipatory cost estimated by what `estimator` builds (called only for
    /// an anticipatory policy), sampling candidates with `sampling`.
    pub fn build(
        self,
        estimator: impl FnOnce() -> Result<Box<dyn Estimator>, CoreError>,
        sampling: &SamplingOptions,
    ) -> Result<Box<dyn Policy>, CoreError> {
        Ok(match self.objective() {
            None => Box::new(myopic::Myopic),
            Some(objective) => {
                Box::new(anticipatory::Anticipatory::new(objective, estimator()?, sampling.clone()))
            }
        })
    }
}

impl fmt::Display for PolicyKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PolicyKind {
    type Err = CoreError;

    fn from_str(s: &str) -> Result<PolicyKind, CoreError> {
        PolicyKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| CoreError::UnknownPolicy(s.to_string()))
    }
}

/// Something a robot without tasks does between tasks: the proactive helper of Sec. VI.
pub trait Interlude {
    /// The robot that acts in the interlude.
    fn robot(&self) -> &str;
    /// Called after each task with the number of tasks done and the state; returns what the
    /// robot does now (with its own robot acting), if anything.
    fn after_task(&mut self, done: usize, state: &State) -> Result<Option<Decision>, CoreError>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn policy_kinds_read_and_print_their_names() {
        for kind in PolicyKind::ALL {
            assert_eq!(kind.name().parse::<PolicyKind>().unwrap(), kind);
            assert_eq!(kind.to_string(), kind.name());
        }
        let err = "greedy".parse::<PolicyKind>().unwrap_err().to_string();
        assert!(err.contains("unknown policy `greedy`: expected myopic, selfish or courteous"), "{err}");
    }
}
