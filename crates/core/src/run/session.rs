//! An interactive session: tasks arrive one at a time, chosen by a person or drawn at random,
//! and each policy plans them in its own copy of the world, so the copies diverge. What the web
//! app steps, and what `courtesy simulate --scenario` replays.
//!
//! Unlike a benchmark sequence, a session has no known end: every robot present but a free one
//! (below) counts as one that will receive tasks, and no task is the last (none is planned
//! myopically for that reason).
//!
//! A *free* robot (Sec. VI's proactive Cleaner): present, given no tasks, and
//! after every [`ProactiveOptions::every`] tasks spending its budget readying the courteous
//! world for the others. In the myopic and selfish worlds it stays idle, as the paper says such
//! robots would; either way it can still be called for help.

use crate::anticipatory_cost::{Estimator, EstimatorKind, Shared};
use crate::error::CoreError;
use crate::focused_sampling::SamplingOptions;
use crate::policy::proactive::{Proactive, ProactiveOptions};
use crate::policy::{Interlude, Policy, PolicyKind};
use crate::run::scenario::{given_to_free_robot, tasked_beside, Scenario};
use crate::run::sequence::{self, StepRecord};
use crate::world::task::Task;
use crate::world::World;
use courtesy_planner::{Grounded, State};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// One policy's step, with what it takes to show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepView {
    /// The policy.
    pub policy: PolicyKind,
    /// Task, plan, cost, help calls, planning time.
    pub record: StepRecord,
    /// The true facts after each action of the plan (the first entry: before it).
    pub trajectory: Vec<Vec<String>>,
    /// The courteous/selfish candidates' terminal states, in the order of `record.candidates`.
    pub candidate_ends: Vec<Vec<String>>,
    /// What the free robot did after the task, if it acted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interlude: Option<InterludeView>,
}

/// What a free robot did between two tasks, with what it takes to show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InterludeView {
    /// Its plan (task `prepare`; its cost is the free robot's, not the task's).
    pub record: StepRecord,
    /// The true facts after each action (the first entry: before it, once the world has done
    /// what it does after a task, e.g. the diners ate).
    pub trajectory: Vec<Vec<String>>,
}

/// One state the map can show of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepFrame<'a> {
    /// Before the plan.
    Start,
    /// After this action of the plan.
    Plan(&'a str),
    /// After the task, before the free robot acts.
    Between,
    /// After this action of the free robot.
    Interlude(&'a str),
}

impl StepView {
    /// The states a step goes through, each with what led to it: the plan's, then the
    /// interlude's. The last is the world after the step.
    pub fn frames(&self) -> Vec<(StepFrame<'_>, &[String])> {
        let plan = self.record.plan.iter().map(|a| StepFrame::Plan(a.as_str()));
        let mut out: Vec<(StepFrame<'_>, &[String])> = std::iter::once(StepFrame::Start)
            .chain(plan)
            .zip(self.trajectory.iter().map(Vec::as_slice))
            .collect();
        if let Some(i) = &self.interlude {
            let acts = i.record.plan.iter().map(|a| StepFrame::Interlude(a.as_str()));
            out.extend(
                std::iter::once(StepFrame::Between).chain(acts).zip(i.trajectory.iter().map(Vec::as_slice)),
            );
        }
        out
    }
}

struct Track {
    policy: Box<dyn Policy>,
    /// The state before each step so far, and the current one last.
    states: Vec<State>,
}

/// Builds a session's estimator for its world (see [`Session::with_estimator`]).
pub type MakeEstimator<'a> = dyn FnMut(&World) -> Result<Box<dyn Estimator>, CoreError> + 'a;

/// The policies' worlds of one session.
pub struct Session {
    world: World,
    grounded: Arc<Grounded>,
    present: Vec<String>,
    /// The robots present that receive tasks (all but the free one).
    tasked: Vec<String>,
    /// The free robot readying the courteous world, if there is one.
    helper: Option<Proactive>,
    tracks: Vec<Track>,
}

impl Session {
    /// A session in `world` with `present` robots, comparing `policies`; the anticipatory ones
    /// estimate with `estimator`.
    pub fn new(
        world: World,
        present: Vec<String>,
        policies: &[PolicyKind],
        estimator: EstimatorKind,
        sampling: SamplingOptions,
    ) -> Result<Session, CoreError> {
        Self::with_estimator(world, present, policies, &mut |w| estimator.build(w), sampling)
    }

    /// As [`Session::new`], the anticipatory policies estimating with what `make_estimator`
    /// builds for the world (called once, and only if such a policy is asked for): the web app
    /// builds the learned estimator from models it fetched.
    pub fn with_estimator(
        world: World,
        present: Vec<String>,
        policies: &[PolicyKind],
        make_estimator: &mut MakeEstimator<'_>,
        sampling: SamplingOptions,
    ) -> Result<Session, CoreError> {
        Self::with_free_robot(world, present, None, policies, make_estimator, sampling)
    }

    /// As [`Session::with_estimator`], with `free` (one of `present`) given no tasks and
    /// readying the courteous world between them, judging states with the same estimator.
    pub fn with_free_robot(
        world: World,
        present: Vec<String>,
        free: Option<&str>,
        policies: &[PolicyKind],
        make_estimator: &mut MakeEstimator<'_>,
        sampling: SamplingOptions,
    ) -> Result<Session, CoreError> {
        if present.is_empty() {
            return Err(CoreError::NoRobots);
        }
        for r in &present {
            world.robot(r)?;
        }
        let tasked = tasked_beside(&present, free)?;
        let grounded = world.grounded()?;
        let start = world.initial_state(&present)?;
        // One estimator for both anticipatory policies: the oracle's cache then serves both.
        let mut shared: Option<Shared<Box<dyn Estimator>>> = None;
        let mut tracks = Vec::new();
        for &kind in policies {
            let estimator = || -> Result<Box<dyn Estimator>, CoreError> {
                let shared = match &shared {
                    Some(e) => e.clone(),
                    None => shared.insert(Shared::new(make_estimator(&world)?)).clone(),
                };
                Ok(Box::new(shared))
            };
            let policy = kind.build(estimator, &sampling)?;
            tracks.push(Track { policy, states: vec![start.clone()] });
        }
        let helper = match (free, &shared) {
            (Some(robot), Some(shared)) if policies.contains(&PolicyKind::Courteous) => {
                let estimator = Box::new(shared.clone());
                // Its seed is replaced before every interlude (see `interlude_seed`).
                Some(Proactive::new(&world, robot, &tasked, estimator, ProactiveOptions::default(), 0)?)
            }
            _ => None,
        };
        Ok(Session { world, grounded, present, tasked, helper, tracks })
    }

    /// The session of `scenario`'s world, robots and free robot, no task stepped yet; the
    /// anticipatory policies estimate with what `make_estimator` builds.
    pub fn of_scenario(
        scenario: &Scenario,
        policies: &[PolicyKind],
        make_estimator: &mut MakeEstimator<'_>,
        sampling: SamplingOptions,
    ) -> Result<Session, CoreError> {
        Self::of_scenario_in(scenario.world()?, scenario, policies, make_estimator, sampling)
    }

    /// [`Session::of_scenario`] in `world`, which is `scenario.world()` built beforehand: the web
    /// app builds and grounds it while the learned models download.
    pub fn of_scenario_in(
        world: World,
        scenario: &Scenario,
        policies: &[PolicyKind],
        make_estimator: &mut MakeEstimator<'_>,
        sampling: SamplingOptions,
    ) -> Result<Session, CoreError> {
        scenario.check(&world)?;
        let free = scenario.free.as_deref();
        Self::with_free_robot(world, scenario.robots.clone(), free, policies, make_estimator, sampling)
    }

    /// The session of `scenario` with its tasks already stepped (all policies).
    pub fn replay(
        scenario: &Scenario,
        policies: &[PolicyKind],
        sampling: SamplingOptions,
    ) -> Result<(Session, Vec<Vec<StepView>>), CoreError> {
        let mut session =
            Session::of_scenario(scenario, policies, &mut |w| scenario.estimator.build(w), sampling)?;
        let steps = scenario.tasks.iter().map(|t| session.step(t)).collect::<Result<Vec<_>, _>>()?;
        Ok((session, steps))
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// How many tasks have been stepped.
    pub fn steps(&self) -> usize {
        self.tracks.first().map_or(0, |t| t.states.len() - 1)
    }

    /// The policies, in order.
    pub fn policies(&self) -> Vec<PolicyKind> {
        self.tracks.iter().map(|t| t.policy.kind()).collect()
    }

    /// The position of `policy`'s world among the session's tracks.
    pub fn track(&self, policy: PolicyKind) -> Result<usize, CoreError> {
        self.tracks
            .iter()
            .position(|t| t.policy.kind() == policy)
            .ok_or_else(|| CoreError::PolicyNotInSession(policy.to_string()))
    }

    /// The current state of policy `track`'s world.
    pub fn state(&self, track: usize) -> &State {
        self.tracks[track].states.last().expect("a track has a state")
    }

    /// The current true facts in the world of policy `track`.
    pub fn facts(&self, track: usize) -> Result<Vec<String>, CoreError> {
        self.world.describe(self.tracks[track].states.last().expect("a track has a state"))
    }

    /// The PDDL problem of `task` from the current state of policy `track` (with the domain of
    /// [`crate::world::WorldKind::domain_text`], what Fast Downward or VAL would be given).
    pub fn problem_text(&self, track: usize, task: &Task) -> Result<String, CoreError> {
        let state = self.tracks[track].states.last().expect("a track has a state");
        self.world.problem_text(&self.world.with_acting(state, &task.robot)?, task)
    }

    /// Plans `task` with every policy, each from its own current state.
    pub fn step(&mut self, task: &Task) -> Result<Vec<StepView>, CoreError> {
        (0..self.tracks.len()).map(|i| self.step_track(i, task)).collect()
    }

    /// Plans `task` with policy `track` alone (call for every track, in turn, between undos:
    /// the web app reports progress between them).
    pub fn step_track(&mut self, track: usize, task: &Task) -> Result<StepView, CoreError> {
        if !self.present.contains(&task.robot) {
            return Err(CoreError::Scenario {
                part: task.to_string(),
                reason: format!("`{}` is not present (present: {})", task.robot, self.present.join(", ")),
            });
        }
        if !self.tasked.contains(&task.robot) {
            return Err(given_to_free_robot(task.to_string(), &task.robot));
        }
        self.world.task(&task.robot, &task.id, &task.args)?;
        let frame = sequence::Frame {
            world: &self.world,
            grounded: &self.grounded,
            present: &self.present,
            tasked: &self.tasked,
        };
        let t = &mut self.tracks[track];
        let state = t.states.last().expect("a track has a state").clone();
        let number = t.states.len();
        let stepped = frame.step(&state, task, t.policy.as_mut(), number, false)?;
        let (first, _) = self.world.start_of(&self.world.with_acting(&state, &task.robot)?, task)?;
        let ops = stepped.decision.as_ref().map_or(&[][..], |d| &d.plan.ops[..]);
        let trajectory = described_states(&self.world, &self.grounded, first, ops)?;
        let record = stepped.record;
        let candidate_ends =
            record.candidates.iter().map(|c| self.world.describe(&c.end)).collect::<Result<Vec<_>, _>>()?;
        let mut next = stepped.next;
        let mut interlude = None;
        if let Some(helper) = self.helper.as_mut().filter(|_| t.policy.kind() == PolicyKind::Courteous) {
            helper.reseed(interlude_seed(self.world.seed, number));
            let start = self.world.with_acting(&next, helper.robot())?;
            let clock = web_time::Instant::now();
            if let Some(d) = helper.after_task(number, &start)? {
                let ms = clock.elapsed().as_secs_f64() * 1e3;
                let frames = described_states(&self.world, &self.grounded, start, &d.plan.ops)?;
                let robot = helper.robot();
                let record = sequence::record(&self.grounded, number, robot, "prepare".into(), &d, ms);
                interlude = Some(InterludeView { record, trajectory: frames });
                next = d.end;
            }
        }
        t.states.push(next);
        Ok(StepView { policy: t.policy.kind(), record, trajectory, candidate_ends, interlude })
    }

    /// Takes back the last step of policy `track` alone (after a step that failed part way
    /// through the policies, so that all are at the same step again); false if it had none.
    pub fn undo_track(&mut self, track: usize) -> bool {
        let states = &mut self.tracks[track].states;
        states.len() > 1 && states.pop().is_some()
    }

    /// Takes back the last step of every policy; false if there was none.
    pub fn undo(&mut self) -> bool {
        if self.steps() == 0 {
            return false;
        }
        for t in &mut self.tracks {
            if t.states.len() > 1 {
                t.states.pop();
            }
        }
        true
    }
}

/// The true facts from `start` and after each of `ops` applied in turn.
fn described_states(
    world: &World,
    grounded: &Grounded,
    start: State,
    ops: &[courtesy_planner::OpId],
) -> Result<Vec<Vec<String>>, CoreError> {
    let operators = &grounded.task().operators;
    let mut s = start;
    let mut out = vec![world.describe(&s)?];
    for &op in ops {
        s = operators[op as usize].apply(&s);
        out.push(world.describe(&s)?);
    }
    Ok(out)
}

/// The free robot's random draws after task `step` of a world seeded `seed`: from the step, so
/// that undoing and stepping again, or replaying the scenario, gives the same interlude.
fn interlude_seed(seed: u64, step: usize) -> u64 {
    seed ^ ((step as u64) << 32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anticipatory_cost::OracleEstimator;
    use crate::world::WorldKind;

    const POLICIES: [PolicyKind; 3] = PolicyKind::ALL;
    const ORACLE: EstimatorKind = EstimatorKind::Oracle;

    fn session(present: &[&str]) -> Session {
        let world = World::generate(WorldKind::Restaurant, 2);
        let present = present.iter().map(|s| s.to_string()).collect();
        Session::new(world, present, &POLICIES, ORACLE, SamplingOptions::default()).unwrap()
    }

    #[test]
    fn each_policy_plans_in_its_own_world_and_undo_takes_a_step_back() {
        let mut s = session(&["cook", "server", "cleaner"]);
        let task = s.world().task("cook", "make-oats", &[]).unwrap();
        let before: Vec<Vec<String>> = (0..3).map(|i| s.facts(i).unwrap()).collect();
        let views = s.step(&task).unwrap();
        assert_eq!(views.iter().map(|v| v.policy).collect::<Vec<_>>(), POLICIES);
        for (i, v) in views.iter().enumerate() {
            assert!(!v.record.failed);
            assert_eq!(v.trajectory.len(), v.record.plan.len() + 1);
            // Nothing was served, so nothing is eaten: the world is where the plan left it, the
            // oats kept for the Server to serve.
            assert!(v.record.afterwards.is_empty(), "{:?}", v.record.afterwards);
            let end: Vec<String> =
                v.trajectory.last().unwrap().iter().filter(|f| !f.starts_with("(acting")).cloned().collect();
            assert!(end.iter().any(|f| f.starts_with("(cooked")), "{end:?}");
            assert_eq!(
                end,
                s.facts(i).unwrap().into_iter().filter(|f| !f.starts_with("(acting")).collect::<Vec<_>>()
            );
        }
        assert!(views[0].record.candidates.is_empty());
        assert!(views[2].record.candidates.iter().filter(|c| c.chosen).count() == 1);
        assert_eq!(views[2].candidate_ends.len(), views[2].record.candidates.len());
        assert_eq!(s.steps(), 1);
        assert!(s.undo());
        assert_eq!(s.steps(), 0);
        assert_eq!((0..3).map(|i| s.facts(i).unwrap()).collect::<Vec<_>>(), before);
        assert!(!s.undo());
    }

    #[test]
    fn a_session_replays_the_same_from_its_scenario() {
        let text =
            "w=restaurant&s=2&r=cook.server&t=cook:make-oats;server:serve-food:table1;cook:make-coffee&est=oracle";
        let scenario = Scenario::decode(text).unwrap();
        let (_, a) = Session::replay(&scenario, &POLICIES, SamplingOptions::default()).unwrap();
        let (_, b) = Session::replay(&scenario, &POLICIES, SamplingOptions::default()).unwrap();
        let key = |steps: &[Vec<StepView>]| -> Vec<(PolicyKind, f64, Vec<String>)> {
            steps.iter().flatten().map(|v| (v.policy, v.record.cost, v.record.plan.clone())).collect()
        };
        assert_eq!(key(&a), key(&b));
        assert_eq!(a.len(), 3);
    }

    #[test]
    fn a_session_plans_as_a_sequence_does_except_the_open_ended_last_step() {
        // A sequence plans its last task myopically (nothing follows it); a session never knows
        // which step is last, so it is compared on the others.
        let world = World::generate(WorldKind::Restaurant, 5);
        let present: Vec<String> = world.robot_ids();
        let tasks = crate::run::sequence::draw_sequence(&world, &present, 2, 5).unwrap();
        let mut s =
            Session::new(world.clone(), present.clone(), &POLICIES, ORACLE, SamplingOptions::default())
                .unwrap();
        let stepped: Vec<Vec<StepView>> = tasks.iter().map(|t| s.step(t).unwrap()).collect();
        for (p, kind) in POLICIES.into_iter().enumerate() {
            let oracle =
                || -> Result<Box<dyn Estimator>, CoreError> { Ok(Box::new(OracleEstimator::new(&world)?)) };
            let mut policy = kind.build(oracle, &SamplingOptions::default()).unwrap();
            let run =
                crate::run::sequence::run_sequence(&world, &present, &tasks, policy.as_mut(), 5).unwrap();
            for (i, step) in run.steps.iter().enumerate().take(tasks.len() - 1) {
                let v = &stepped[i][p].record;
                assert_eq!((v.cost, &v.plan), (step.cost, &step.plan), "{kind}, step {}", i + 1);
            }
        }
    }

    /// The free robot acts in the courteous world only, after every second task, seeded by
    /// the step: stepping back and again gives the same interlude.
    #[test]
    fn a_free_robot_readies_the_courteous_world_every_second_task() {
        // Every pan dirty at the sink (the scenario of Fig. 6's lesson in the page).
        let text = "w=restaurant&s=1&r=cook.server.cleaner&free=cleaner\
            &e=mvo:pan1:sink;set:pan1:dirty:1;mvo:pan2:sink;set:pan2:dirty:1;mvo:pan3:sink;set:pan3:dirty:1\
            &t=cook:make-coffee;server:serve-coffee:table1";
        let scenario = Scenario::decode(text).unwrap();
        let (mut s, steps) = Session::replay(&scenario, &POLICIES, SamplingOptions::default()).unwrap();
        assert!(steps[0].iter().all(|v| v.interlude.is_none()), "after one task");
        let [myopic, selfish, courteous] = [&steps[1][0], &steps[1][1], &steps[1][2]];
        assert!(myopic.interlude.is_none() && selfish.interlude.is_none());
        let view = courteous.interlude.clone().expect("the free cleaner acts after the second task");
        let interlude = &view.record;
        assert_eq!((interlude.robot.as_str(), interlude.step), ("cleaner", 2));
        assert!(interlude.cost > 0.0 && interlude.cost <= 100.0, "{}", interlude.cost);
        assert!(
            interlude.plan.iter().all(|a| a.split_whitespace().nth(1) == Some("cleaner")),
            "{interlude:?}"
        );
        assert_eq!(courteous.trajectory.len(), courteous.record.plan.len() + 1);
        assert_eq!(view.trajectory.len(), interlude.plan.len() + 1);
        let frames = courteous.frames();
        assert_eq!(frames.len(), courteous.trajectory.len() + view.trajectory.len());
        assert_eq!(frames[courteous.trajectory.len()].0, StepFrame::Between);
        assert_eq!(frames.last().unwrap().0, StepFrame::Interlude(interlude.plan.last().unwrap()));
        let track = s.track(PolicyKind::Courteous).unwrap();
        assert_eq!(s.facts(track).unwrap(), frames.last().unwrap().1);
        assert_ne!(courteous.trajectory.last(), view.trajectory.last(), "the cleaner changed something");
        let task = scenario.tasks[1].clone();
        assert!(s.undo());
        let again = s.step(&task).unwrap();
        assert_eq!(again[2].interlude.as_ref().map(|i| &i.record.plan), Some(&interlude.plan));
        assert!(s.undo_track(0) && s.undo_track(1) && s.undo_track(2));
        assert_eq!(s.steps(), 1);
        assert!(s.undo_track(0) && !s.undo_track(0), "a track's first state stays");
        let err = s.step(&s.world().task("cleaner", "clear-containers", &[]).unwrap()).unwrap_err();
        assert!(err.to_string().contains("`cleaner` is the free robot"), "{err}");
    }

    #[test]
    fn absent_robots_are_refused() {
        let mut s = session(&["cook"]);
        let task = s.world().task("server", "clear-table", &["table1".into()]).unwrap();
        assert!(s.step(&task).unwrap_err().to_string().contains("`server` is not present"));
    }
}
