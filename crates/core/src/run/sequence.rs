//! Persistent task sequences: tasks arrive one at a time, each from a robot's responsibilities;
//! the terminal state of one task is the start of the next.

use crate::cost::plan_seconds;
use crate::error::CoreError;
use crate::planning::help_calls;
use crate::planning::{relaxed_unsolvable, Failure, FAILED_TASK_COST};
use crate::policy::{Decision, Interlude, Policy, ScoredCandidate, StepContext, StepPhases};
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
    /// Where that time went (a step that chose among candidates).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phases: Option<StepPhases>,
    /// The candidate plans the policy weighed and how it scored them (anticipatory policies).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub candidates: Vec<ScoredCandidate>,
    /// Why no plan was found (`failed` tasks only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
    /// The task drawn, when it was replaced because its goal already held
    /// ([`Assignment::Needed`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drawn: Option<String>,
    /// What the world did as the task began ([`World::start_of`]): in the restaurant, food
    /// thrown out as a `make-*` task starts.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub beforehand: Vec<String>,
    /// What the world did by itself after the task, before the next one
    /// ([`World::between_tasks`]): in the restaurant, what the diners ate.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub afterwards: Vec<String>,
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

/// Runs a sequence of `tasks_per_robot` tasks per robot present under `policy`, drawn as
/// [`draw_sequence`] draws them and assigned as [`Assignment::Needed`] assigns them.
pub fn simulate(
    world: &World,
    robots_present: &[String],
    tasks_per_robot: usize,
    policy: &mut dyn Policy,
    seed: u64,
) -> Result<SequenceResult, CoreError> {
    let tasks = draw_sequence(world, robots_present, tasks_per_robot, seed)?;
    run_sequence_with(world, robots_present, &tasks, policy, seed, Assignment::Needed, None)
}

/// Runs the given tasks in order, as given.
pub fn run_sequence(
    world: &World,
    robots_present: &[String],
    tasks: &[Task],
    policy: &mut dyn Policy,
    seed: u64,
) -> Result<SequenceResult, CoreError> {
    run_sequence_with(world, robots_present, tasks, policy, seed, Assignment::AsGiven, None)
}

/// How the tasks of a sequence reach their robots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Assignment {
    /// Each task as it is given, even one whose goal already holds (it then costs nothing).
    AsGiven,
    /// A robot is only asked for what needs doing, as in the lab's restaurant, which offers
    /// the Cleaner only the items that are dirty: a drawn task whose goal already holds is
    /// replaced by one drawn from the robot's responsibilities among those whose goal does
    /// not hold and that relaxed reachability does not prove impossible
    /// ([`relaxed_unsolvable`]: an idle robot is not handed what nobody present can do).
    /// Probabilities are renormalised and the number drawn comes from the sequence's seed for
    /// that step, so every policy in the same state gets the same task. If no task qualifies
    /// the drawn task stands. A drawn task that needs doing is never replaced, even when it is
    /// impossible: it fails, as the paper's tasks do. The oracle's expectation is over the
    /// same distribution ([`crate::anticipatory_cost::oracle::expectation`]).
    Needed,
}

/// The task `drawn` becomes when it reaches its robot in `start` (the `number`-th of a
/// sequence of seed `seed`) under `assignment`.
pub fn assign(
    world: &World,
    start: &State,
    drawn: &Task,
    assignment: Assignment,
    seed: u64,
    number: usize,
) -> Result<Task, CoreError> {
    let holds = |task: &Task| -> Result<bool, CoreError> {
        Ok(world.goal(task)?.holds(&world.start_of(start, task)?.0))
    };
    if assignment == Assignment::AsGiven || !holds(drawn)? {
        return Ok(drawn.clone());
    }
    let responsibilities = world.responsibilities(&drawn.robot)?;
    let grounded = world.grounded()?;
    let mut needed = Vec::new();
    for (task, _) in &responsibilities.tasks {
        let goal = world.goal(task)?;
        let (from, _) = world.start_of(start, task)?;
        if !goal.holds(&from) && !relaxed_unsolvable(&grounded, &from, &goal) {
            needed.push(task.clone());
        }
    }
    let u = rng(seed, REASSIGN_STREAM + number as u64).random::<f64>();
    Ok(responsibilities.draw_among(u, |t| needed.contains(t)).unwrap_or(drawn).clone())
}

/// The random streams of [`assign`]'s draws, one per step from here on (the sequence's own
/// draws use stream 7).
const REASSIGN_STREAM: u64 = 1 << 20;

/// Runs the given tasks in order, assigned as `assignment` says, letting `interlude` act
/// between them.
pub fn run_sequence_with(
    world: &World,
    robots_present: &[String],
    tasks: &[Task],
    policy: &mut dyn Policy,
    seed: u64,
    assignment: Assignment,
    mut interlude: Option<&mut dyn Interlude>,
) -> Result<SequenceResult, CoreError> {
    let grounded = world.grounded()?;
    let mut state = world.initial_state(robots_present)?;
    let tasked: Vec<String> =
        robots_present.iter().filter(|r| tasks.iter().any(|t| &t.robot == *r)).cloned().collect();
    let mut steps = Vec::with_capacity(tasks.len());
    let mut interludes = Vec::new();
    let frame = Frame { world, grounded: &grounded, present: robots_present, tasked: &tasked };
    for (i, drawn) in tasks.iter().enumerate() {
        let start = world.with_acting(&state, &drawn.robot)?;
        let task = assign(world, &start, drawn, assignment, seed, i + 1)?;
        let mut stepped = frame.step(&state, &task, policy, i + 1, i + 1 == tasks.len())?;
        if task != *drawn {
            stepped.record.drawn = Some(drawn.to_string());
        }
        state = stepped.next;
        steps.push(stepped.record);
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
    /// Plans `task` (the `number`-th, 1-based) from `state` under `policy`: its record, the
    /// decision (none if no plan was found: the task then costs [`FAILED_TASK_COST`] and the
    /// world is left as it was), and where the next task starts once the world has done what it
    /// does between tasks.
    pub fn step(
        &self,
        state: &State,
        task: &Task,
        policy: &mut dyn Policy,
        number: usize,
        is_last: bool,
    ) -> Result<Stepped, CoreError> {
        let (start, beforehand) = self.world.start_of(&self.world.with_acting(state, &task.robot)?, task)?;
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
        let decided = policy.decide(&ctx)?;
        let planner_ms = clock.elapsed().as_secs_f64() * 1e3;
        let label = task.to_string();
        let (mut record, decision) = match decided {
            Ok(d) => (record(self.grounded, number, &task.robot, label, &d, planner_ms), Some(d)),
            Err(failure) => (
                StepRecord {
                    step: number,
                    robot: task.robot.clone(),
                    task: label,
                    cost: plan_seconds(FAILED_TASK_COST),
                    help_calls: 0,
                    failed: true,
                    plan: Vec::new(),
                    planner_ms,
                    phases: None,
                    candidates: Vec::new(),
                    failure: Some(failure),
                    drawn: None,
                    beforehand: Vec::new(),
                    afterwards: Vec::new(),
                },
                None,
            ),
        };
        let left = decision.as_ref().map_or(&start, |d| &d.end);
        let (next, afterwards) = self.world.between_tasks(left)?;
        record.beforehand = beforehand;
        record.afterwards = afterwards;
        Ok(Stepped { record, decision, next })
    }
}

/// One task planned: see [`Frame::step`].
#[derive(Debug, Clone)]
pub struct Stepped {
    /// What is reported of it.
    pub record: StepRecord,
    /// The chosen plan, its end and candidates; none if no plan was found.
    pub decision: Option<Decision>,
    /// The state the next task starts from.
    pub next: State,
}

/// What `robot` planning `task` as `d` comes to, as a step's record.
pub(crate) fn record(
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
        phases: d.phases,
        candidates: d.candidates.clone(),
        failure: None,
        drawn: None,
        beforehand: Vec::new(),
        afterwards: Vec::new(),
    }
}
