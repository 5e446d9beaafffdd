//! The planning engine behind the page: a [`Session`] driven by [`Request`] messages, answering
//! with [`Response`]s. It runs in a web worker (see [`crate::worker`]) so that planning never
//! freezes the page; it knows nothing of the DOM, so tests drive it directly.

use courtesy_core::anticipatory_cost::learned::{shipped_model, LearnedEstimator};
use courtesy_core::planning::unsolvable_tasks;
use courtesy_core::run::session::StepView;
use courtesy_core::{
    Estimator, EstimatorKind, PolicyKind, SamplingOptions, Scenario, Session, Task, World, WorldKind,
};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};

/// What the page asks of the engine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// Start a session for the scenario (its edited world, robots and estimator) and replay its
    /// tasks.
    Load {
        /// The scenario.
        scenario: Scenario,
    },
    /// Plan the next task with every policy.
    Step {
        /// The task.
        task: Task,
    },
    /// Take back the last step.
    Undo,
    /// List the tasks of the robots present that have no plan from the initial state.
    Check {
        /// The scenario.
        scenario: Scenario,
    },
    /// The PDDL of `task` from the current state of `policy`'s world.
    Export {
        /// The policy whose world it is.
        policy: PolicyKind,
        /// The task.
        task: Task,
    },
}

/// What the engine answers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Response {
    /// The scenario's world is loaded and its session ready; its `steps` tasks are replayed
    /// next (the page is usable from here on: planning goes on in the worker).
    Started {
        /// Tasks to replay.
        steps: usize,
    },
    /// A session is ready, with `steps` tasks replayed.
    Loaded {
        /// Tasks replayed.
        steps: usize,
    },
    /// Policy `done` of `of` finished step `step` (1-based).
    Progress {
        /// The step.
        step: usize,
        /// The policy just finished.
        policy: PolicyKind,
        /// Policies done so far.
        done: usize,
        /// Policies in all.
        of: usize,
    },
    /// A step, planned by every policy.
    Stepped {
        /// Its task.
        task: Task,
        /// One per policy, in the order of [`PolicyKind::ALL`].
        views: Vec<StepView>,
        /// Wall time of the whole step, milliseconds.
        ms: f64,
    },
    /// The last step was taken back; `steps` remain.
    Undone {
        /// Steps remaining.
        steps: usize,
    },
    /// The tasks without a plan from the initial state, as `robot: task`.
    Checked {
        /// The scenario checked (answers to stale checks are ignored).
        scenario: String,
        /// Unsolvable tasks.
        unsolvable: Vec<String>,
    },
    /// Exported PDDL.
    Exported {
        /// `domain.pddl`.
        domain: String,
        /// `problem.pddl`.
        problem: String,
    },
    /// Something went wrong; the message is for people.
    Failed {
        /// What.
        error: String,
    },
}

/// One world's learned models as fetched: robot → ONNX bytes, or why they could not be had.
pub type FetchedModels = Result<BTreeMap<String, Vec<u8>>, String>;

/// A session and what it takes to answer requests about it.
#[derive(Default)]
pub struct Engine {
    session: Option<Session>,
    /// Learned models given at run time (the web app fetches its world's), by world.
    models: HashMap<WorldKind, FetchedModels>,
    /// The world of the load last [`prepare`](Engine::prepare)d, grounded, with the scenario
    /// it was built from.
    prepared: Option<(Scenario, World)>,
}

impl Engine {
    /// The world (and its robots) whose learned models `request` needs but this engine has
    /// neither built in nor been given: whoever runs the engine fetches them first
    /// ([`Engine::provide_models`]).
    pub fn models_needed(&self, request: &Request) -> Option<(WorldKind, Vec<String>)> {
        let Request::Load { scenario } = request else { return None };
        let robots = World::generate(scenario.kind, scenario.seed).robot_ids();
        let built_in = robots.iter().all(|r| shipped_model(scenario.kind, r).is_some());
        (scenario.estimator == EstimatorKind::Learned
            && !built_in
            && !self.models.contains_key(&scenario.kind))
        .then_some((scenario.kind, robots))
    }

    /// Gives the engine `kind`'s learned models (or the reason there are none, which a
    /// session with the learned estimator then reports).
    pub fn provide_models(&mut self, kind: WorldKind, models: FetchedModels) {
        self.models.insert(kind, models);
    }

    /// The estimator `kind` for `world` with `tasked` robots: the learned one from the models
    /// given, if any, loading only those robots' (the anticipatory policies and a free robot
    /// estimate no others).
    fn estimator(
        &self,
        kind: EstimatorKind,
        world: &World,
        tasked: &[String],
    ) -> Result<Box<dyn Estimator>, courtesy_core::CoreError> {
        match (kind, self.models.get(&world.kind)) {
            (EstimatorKind::Learned, Some(Ok(models))) => {
                Ok(Box::new(LearnedEstimator::for_robots(world, tasked, &mut |r| models.get(r).cloned())?))
            }
            (EstimatorKind::Learned, Some(Err(why))) => Err(courtesy_core::CoreError::Model {
                robot: world.robot_ids().join(", "),
                reason: why.clone(),
            }),
            _ => kind.build(world),
        }
    }

    /// Builds and grounds the world that `request` loads, if it is a load, so that the load,
    /// answered once its models have been fetched, starts in it: a world needs no models, so
    /// the worker builds it while they download. A world that cannot be built is left for the
    /// load to report.
    pub fn prepare(&mut self, request: &Request) {
        let Request::Load { scenario } = request else { return };
        crate::constructors::run_once();
        let world = scenario.world().ok().filter(|w| w.grounded().is_ok());
        self.prepared = world.map(|w| (scenario.clone(), w));
    }

    /// The world `scenario` is played in: the one prepared for it, or built now.
    fn world_of(&mut self, scenario: &Scenario) -> Result<World, courtesy_core::CoreError> {
        match self.prepared.take() {
            Some((of, world)) if of.has_world_of(scenario) => Ok(world),
            _ => scenario.world(),
        }
    }

    /// Answers `request`, calling `out` for each response as it is ready (progress first).
    pub fn handle(&mut self, request: Request, out: &mut dyn FnMut(Response)) {
        crate::constructors::run_once();
        if let Err(error) = self.try_handle(request, out) {
            out(Response::Failed { error });
        }
    }

    fn try_handle(&mut self, request: Request, out: &mut dyn FnMut(Response)) -> Result<(), String> {
        let text = |e: courtesy_core::CoreError| e.to_string();
        match request {
            Request::Load { scenario } => {
                self.session = None;
                let world = self.world_of(&scenario).map_err(text)?;
                let session = Session::of_scenario_in(
                    world,
                    &scenario,
                    &PolicyKind::ALL,
                    &mut |w| self.estimator(scenario.estimator, w, &scenario.tasked()),
                    SamplingOptions::default(),
                )
                .map_err(text)?;
                self.session = Some(session);
                out(Response::Started { steps: scenario.tasks.len() });
                for task in &scenario.tasks {
                    self.step(task, out)?;
                }
                out(Response::Loaded { steps: scenario.tasks.len() });
            }
            Request::Step { task } => self.step(&task, out)?,
            Request::Undo => {
                let session = self.session.as_mut().ok_or("no session is loaded")?;
                session.undo();
                out(Response::Undone { steps: session.steps() });
            }
            Request::Check { scenario } => {
                let world = scenario.world().map_err(text)?;
                // The free robot is given no tasks, so none of its can fail.
                let unsolvable =
                    unsolvable_tasks(&world, &scenario.robots, &scenario.tasked()).map_err(text)?;
                let unsolvable = unsolvable.iter().map(|t| format!("{}: {t}", t.robot)).collect();
                out(Response::Checked { scenario: scenario.encode(), unsolvable });
            }
            Request::Export { policy, task } => {
                let session = self.session.as_ref().ok_or("no session is loaded")?;
                let domain = session.world().kind.domain_text().to_string();
                let problem =
                    session.problem_text(session.track(policy).map_err(text)?, &task).map_err(text)?;
                out(Response::Exported { domain, problem });
            }
        }
        Ok(())
    }

    fn step(&mut self, task: &Task, out: &mut dyn FnMut(Response)) -> Result<(), String> {
        let session = self.session.as_mut().ok_or("no session is loaded")?;
        let clock = web_time_now();
        let of = session.policies().len();
        let step = session.steps() + 1;
        let mut views = Vec::with_capacity(of);
        for i in 0..of {
            let v = match session.step_track(i, task) {
                Ok(v) => v,
                Err(e) => {
                    // All policies stay at the same step: those that planned it take it back.
                    for done in 0..i {
                        session.undo_track(done);
                    }
                    return Err(e.to_string());
                }
            };
            out(Response::Progress { step, policy: v.policy, done: i + 1, of });
            views.push(v);
        }
        out(Response::Stepped { task: task.clone(), views, ms: web_time_now() - clock });
        Ok(())
    }
}

/// Milliseconds from an arbitrary origin, natively and in a browser or worker.
fn web_time_now() -> f64 {
    thread_local! {
        static ORIGIN: web_time::Instant = web_time::Instant::now();
    }
    ORIGIN.with(|o| o.elapsed().as_secs_f64() * 1e3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use courtesy_core::world::edit::Edit;
    use courtesy_core::WorldKind;
    use std::sync::Arc;

    fn run(engine: &mut Engine, request: Request) -> Vec<Response> {
        let mut got = Vec::new();
        engine.handle(request, &mut |r| got.push(r));
        got
    }

    #[test]
    fn a_step_reports_progress_per_policy_then_the_plans() {
        let mut e = Engine::default();
        let scenario =
            Scenario { estimator: EstimatorKind::Oracle, ..Scenario::new(WorldKind::Restaurant, 4) };
        let got = run(&mut e, Request::Load { scenario: scenario.clone() });
        assert_eq!(got, vec![Response::Started { steps: 0 }, Response::Loaded { steps: 0 }]);
        let task = Task { robot: "cook".into(), id: "make-oats".into(), args: vec![] };
        let got = run(&mut e, Request::Step { task });
        assert_eq!(got.len(), 4);
        assert!(
            matches!(&got[0], Response::Progress { policy, done: 1, of: 3, .. } if *policy == PolicyKind::Myopic)
        );
        let Response::Stepped { views, .. } = &got[3] else { panic!("{:?}", got[3]) };
        assert_eq!(views.len(), 3);
        // What crosses to the page reads back as it was sent (the candidates' raw states stay
        // behind: the page gets them described as facts).
        for r in &got {
            let sent = serde_json::to_value(r).unwrap();
            let back: Response = serde_json::from_value(sent.clone()).unwrap();
            assert_eq!(serde_json::to_value(&back).unwrap(), sent);
        }
        assert_eq!(run(&mut e, Request::Undo), vec![Response::Undone { steps: 0 }]);
    }

    /// The worker builds and grounds a load's world while the models download: the load then
    /// plays in that world, and in no other scenario's.
    #[test]
    fn a_load_plays_in_the_world_prepared_for_it_and_in_no_other() {
        let scenario = |seed: u64, edits: Vec<Edit>| Scenario {
            estimator: EstimatorKind::Oracle,
            edits,
            ..Scenario::new(WorldKind::Restaurant, seed)
        };
        let task = Task { robot: "cook".into(), id: "make-oats".into(), args: vec![] };
        let views_of = |e: &mut Engine, scenario: Scenario| {
            let load = run(e, Request::Load { scenario });
            assert_eq!(load, vec![Response::Started { steps: 0 }, Response::Loaded { steps: 0 }]);
            match run(e, Request::Step { task: task.clone() }).pop() {
                // What each policy planned and where it left the world (not how long it took).
                Some(Response::Stepped { views, .. }) => views
                    .into_iter()
                    .map(|v| (v.policy, v.record.plan, v.record.cost, v.trajectory))
                    .collect::<Vec<_>>(),
                other => panic!("{other:?}"),
            }
        };
        let want = views_of(&mut Engine::default(), scenario(4, vec![]));

        let mut e = Engine::default();
        e.prepare(&Request::Load { scenario: scenario(4, vec![]) });
        let prepared = e.prepared.as_ref().expect("a world to prepare").1.grounded().unwrap();
        assert_eq!(views_of(&mut e, scenario(4, vec![])), want);
        let played = e.session.as_ref().unwrap().world().grounded().unwrap();
        assert!(Arc::ptr_eq(&prepared, &played), "the prepared world was built again");
        assert!(e.prepared.is_none(), "a prepared world serves one load");

        let dirty = Edit::SetState { object: "pan1".into(), state: "dirty".into(), on: true };
        for other in [scenario(5, vec![]), scenario(4, vec![dirty])] {
            let mut e = Engine::default();
            e.prepare(&Request::Load { scenario: other.clone() });
            assert!(e.prepared.is_some(), "{other:?}");
            assert_eq!(views_of(&mut e, scenario(4, vec![])), want, "played in the world of {other:?}");
        }

        // A world that cannot be built is not prepared; its load says why.
        let mut e = Engine::default();
        let bad = scenario(4, vec![Edit::RemoveObject { object: "teapot9".into() }]);
        e.prepare(&Request::Load { scenario: bad.clone() });
        assert!(e.prepared.is_none());
        let got = run(&mut e, Request::Load { scenario: bad });
        assert!(matches!(&got[..], [Response::Failed { error }] if error.contains("teapot9")), "{got:?}");
    }

    #[test]
    fn errors_come_back_as_words() {
        let mut e = Engine::default();
        assert_eq!(
            run(&mut e, Request::Undo),
            vec![Response::Failed { error: "no session is loaded".into() }]
        );
        let mut scenario = Scenario::new(WorldKind::Restaurant, 4);
        scenario.robots = vec!["chef".into()];
        let got = run(&mut e, Request::Load { scenario });
        assert!(matches!(&got[0], Response::Failed { error } if error.contains("unknown robot `chef`")));
    }

    #[test]
    fn learned_models_given_at_run_time_are_used_and_their_absence_explained() {
        let mut e = Engine::default();
        let scenario = Scenario::new(WorldKind::Home, 2);
        let load = Request::Load { scenario: scenario.clone() };
        // This build has the models built in, so none are needed; given ones take precedence.
        assert_eq!(e.models_needed(&load), None);
        e.provide_models(WorldKind::Home, Err("could not fetch models/home/kitchen.onnx: HTTP 404".into()));
        let got = run(&mut e, load.clone());
        assert!(
            matches!(&got[0], Response::Failed { error } if error.contains("HTTP 404") && error.contains("learned model")),
            "{got:?}"
        );
        let corrupt: BTreeMap<String, Vec<u8>> =
            [("kitchen".to_string(), b"not onnx".to_vec()), ("living".to_string(), Vec::new())].into();
        e.provide_models(WorldKind::Home, Ok(corrupt));
        let got = run(&mut e, load.clone());
        assert!(
            matches!(&got[0], Response::Failed { error } if error.contains("`kitchen`: not a readable ONNX model")),
            "{got:?}"
        );
        let fetched = ["kitchen", "living"]
            .map(|r| (r.to_string(), shipped_model(WorldKind::Home, r).unwrap().to_vec()))
            .into();
        e.provide_models(WorldKind::Home, Ok(fetched));
        assert_eq!(run(&mut e, load), vec![Response::Started { steps: 0 }, Response::Loaded { steps: 0 }]);
        let task = Task { robot: "kitchen".into(), id: "clear-counter".into(), args: vec![] };
        let got = run(&mut e, Request::Step { task });
        assert!(matches!(got.last(), Some(Response::Stepped { .. })), "{got:?}");
    }

    #[test]
    fn export_gives_the_domain_and_a_problem_from_the_current_state() {
        let mut e = Engine::default();
        let scenario = Scenario::new(WorldKind::Home, 1);
        run(&mut e, Request::Load { scenario });
        let task = Task { robot: "kitchen".into(), id: "clear-counter".into(), args: vec![] };
        let got = run(&mut e, Request::Export { policy: PolicyKind::Courteous, task });
        let Response::Exported { domain, problem } = &got[0] else { panic!("{got:?}") };
        assert!(domain.contains("(define (domain"));
        assert!(problem.contains("(:goal") && problem.contains("(acting kitchen)"));
    }
}
