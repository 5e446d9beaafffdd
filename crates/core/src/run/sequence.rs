//! Persistent task sequences: tasks arrive one at a time, each from a robot's responsibilities;
//! the terminal state of one task is the start of the next.

use crate::cost::plan_seconds;
use crate::error::CoreError;
use crate::planning::help_calls;
use crate::planning::FAILED_TASK_COST;
use crate::policy::{Decision, Interlude, Policy, ScoredCandidate, StepContext};
use crate::world::gen::rng;
use crate::world::task::Task;
use crate::world::World;
use courtesy_planner::State;
use rand::seq::SliceRandom;
use rand::Rng;
use serde::{Deserialize, Serialize};
use web_time::Instant;

/// One task of a sequence, as it went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Position in the sequence, from 1.
    pub step: usize,
    /// The robot that acted.
    pub robot: String,
    /// The task, e.g. `serve-food table1`.
    pub task: String,
    /// Its cost in seconds ([`FAILED_TASK_COST`] if no plan was found).
    pub cost: f64,
    /// How many `help-*` actions the plan used.
    pub help_calls: usize,
    /// Whether no plan was found.
    pub failed: bool,
    /// The plan, `(action arg ...)` per step.
    pub plan: Vec<String>,
    /// Time the policy took, in milliseconds.
    pub planner_ms: f64,
    /// The candidate plans the policy weighed and how it scored them (anticipatory policies).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub candidates: Vec<ScoredCandidate>,
}

/// A whole sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SequenceResult {
    /// The world kind.
    pub world: String,
    /// The world's seed (also the sequence's).
    pub seed: u64,
    /// The robots present.
    pub robots: Vec<String>,
    /// The policy.
    pub policy: String,
    /// Sum of the step costs, in seconds.
    pub total_cost: f64,
    /// Total help calls.
    pub help_calls: usize,
    /// The steps.
    pub steps: Vec<StepRecord>,
    /// What a helper without tasks did between tasks (`step` = tasks done before it); not
    /// counted in `total_cost`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub interludes: Vec<StepRecord>,
}

/// The most tasks a sequence may have: the paper's are 30 long; a million would take days to
/// plan, and the tasks are drawn (and held) up front.
pub const MAX_SEQUENCE_TASKS: usize = 100_000;

/// Draws the sequence: `n` tasks per robot in random order, each from that robot's
/// responsibilities. It depends only on the world, the robots and the seed, so every policy
/// meets the same tasks. More than [`MAX_SEQUENCE_TASKS`] in all is an error.
pub fn draw_sequence(world: &World, robots: &[String], n: usize, seed: u64) -> Result<Vec<Task>, CoreError> {
    if robots.is_empty() {
        return Err(CoreError::NoRobots);
    }
    if robots.len().checked_mul(n).is_none_or(|total| total > MAX_SEQUENCE_TASKS) {
        return Err(CoreError::SequenceTooLong {
            robots: robots.len(),
            per_robot: n,
            most: MAX_SEQUENCE_TASKS,
        });
    }
    let r = &mut rng(seed, 7);
    let mut order: Vec<&String> = robots.iter().flat_map(|robot| std::iter::repeat_n(robot, n)).collect();
    order.shuffle(r);
    order
        .into_iter()
        .map(|robot| Ok(world.responsibilities(robot)?.draw(r.random::<f64>()).clone()))
        .collect()
}

/// Runs a sequence of `tasks_per_robot` tasks per robot present under `policy`.
pub fn simulate(
    world: &World,
    robots_present: &[String],
    tasks_per_robot: usize,
    policy: &mut dyn Policy,
    seed: u64,
) -> Result<SequenceResult, CoreError> {
    let tasks = draw_sequence(world, robots_present, tasks_per_robot, seed)?;
    run_sequence(world, robots_present, &tasks, policy, seed)
}

/// Runs the given tasks in order.
pub fn run_sequence(
    world: &World,
    robots_present: &[String],
    tasks: &[Task],
    policy: &mut dyn Policy,
    seed: u64,
) -> Result<SequenceResult, CoreError> {
    run_sequence_with(world, robots_present, tasks, policy, seed, None)
}

/// Runs the given tasks in order, letting `interlude` act between them.
pub fn run_sequence_with(
    world: &World,
    robots_present: &[String],
    tasks: &[Task],
    policy: &mut dyn Policy,
    seed: u64,
    mut interlude: Option<&mut dyn Interlude>,
) -> Result<SequenceResult, CoreError> {
    let grounded = world.grounded()?;
    let mut state = world.initial_state(robots_present)?;
    let tasked: Vec<String> =
        robots_present.iter().filter(|r| tasks.iter().any(|t| &t.robot == *r)).cloned().collect();
    let mut steps = Vec::with_capacity(tasks.len());
    let mut interludes = Vec::new();
    let frame = Frame { world, grounded: &grounded, present: robots_present, tasked: &tasked };
    for (i, task) in tasks.iter().enumerate() {
        let (step, decision) = frame.step(&state, task, policy, i + 1, i + 1 == tasks.len())?;
        if let Some(d) = decision {
            state = d.end;
        }
        steps.push(step);
        if let Some(helper) = interlude.as_deref_mut() {
            if i + 1 < tasks.len() {
                let start = world.with_acting(&state, helper.robot())?;
                let clock = Instant::now();
                if let Some(d) = helper.after_task(i + 1, &start)? {
                    let ms = clock.elapsed().as_secs_f64() * 1e3;
                    interludes.push(record(&grounded, i + 1, helper.robot(), "prepare".into(), &d, ms));
                    state = d.end;
                }
            }
        }
    }
    Ok(SequenceResult {
        world: world.kind.name().to_string(),
        seed,
        robots: robots_present.to_vec(),
        policy: policy.kind().name().to_string(),
        total_cost: steps.iter().fold(0.0, |t, s| t + s.cost),
        help_calls: steps.iter().map(|s| s.help_calls).sum(),
        steps,
        interludes,
    })
}

/// What stays fixed while the tasks of a sequence are planned one after another.
pub struct Frame<'a> {
    /// The world.
    pub world: &'a World,
    /// Its grounded task.
    pub grounded: &'a courtesy_planner::Grounded,
    /// The robots present.
    pub present: &'a [String],
    /// The robots that receive tasks.
    pub tasked: &'a [String],
}

impl Frame<'_> {
    /// Plans `task` (the `number`-th, 1-based) from `state` under `policy`: its record, and the
    /// decision (none if no plan was found: the task then costs [`FAILED_TASK_COST`]).
    pub fn step(
        &self,
        state: &State,
        task: &Task,
        policy: &mut dyn Policy,
        number: usize,
        is_last: bool,
    ) -> Result<(StepRecord, Option<Decision>), CoreError> {
        let start = self.world.with_acting(state, &task.robot)?;
        let goal = self.world.goal(task)?;
        let ctx = StepContext {
            world: self.world,
            grounded: self.grounded,
            state: &start,
            task,
            goal: &goal,
            present: self.present,
            tasked: self.tasked,
            is_last,
        };
        let clock = Instant::now();
        let decision = policy.decide(&ctx)?;
        let planner_ms = clock.elapsed().as_secs_f64() * 1e3;
        let label = task.to_string();
        let step = match &decision {
            Some(d) => record(self.grounded, number, &task.robot, label, d, planner_ms),
            None => StepRecord {
                step: number,
                robot: task.robot.clone(),
                task: label,
                cost: plan_seconds(FAILED_TASK_COST),
                help_calls: 0,
                failed: true,
                plan: Vec::new(),
                planner_ms,
                candidates: Vec::new(),
            },
        };
        Ok((step, decision))
    }
}

fn record(
    grounded: &courtesy_planner::Grounded,
    step: usize,
    robot: &str,
    task: String,
    d: &Decision,
    planner_ms: f64,
) -> StepRecord {
    let plan: Vec<String> = d.plan.names(grounded.task()).into_iter().map(str::to_string).collect();
    let help_calls = help_calls(grounded, &d.plan);
    StepRecord {
        step,
        robot: robot.to_string(),
        task,
        cost: plan_seconds(d.plan.cost),
        help_calls,
        failed: false,
        plan,
        planner_ms,
        candidates: d.candidates.clone(),
    }
}
