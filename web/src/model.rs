//! The page's state and how it changes: a pure model, like Yew's todomvc `state.rs`. Messages
//! come in ([`Msg`]), the model changes, and [`Effect`]s go out — requests to the planning
//! engine, a new URL, a file to download. Nothing here touches the DOM, so it is tested natively.

use crate::engine::{Request, Response};
use crate::lessons::{lesson_of, Lesson, Outcome, LESSONS};
use courtesy_core::cost::tenths;
use courtesy_core::run::session::StepView;
use courtesy_core::world::edit::{self, Edit};
use courtesy_core::world::layout::Point;
use courtesy_core::{EstimatorKind, PolicyKind, Scenario, Task, World, WorldKind};
use std::rc::Rc;

/// What the user has picked on the map.
#[derive(Debug, Clone, PartialEq)]
pub enum Selection {
    /// A fixture, by name.
    Fixture(String),
    /// An object, by name.
    Object(String),
    /// A robot, by id.
    Robot(String),
}

/// A message for the user, shown where the action was.
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Something could not be done, and why.
    Error(String),
    /// Something worth knowing.
    Info(String),
}

/// One step, planned by every policy.
#[derive(Debug, Clone, PartialEq)]
pub struct StepEntry {
    /// The task.
    pub task: Task,
    /// One view per policy, in the order of [`PolicyKind::ALL`].
    pub views: Vec<StepView>,
    /// Wall time of the step in the engine, milliseconds.
    pub ms: f64,
}

impl StepEntry {
    /// `policy`'s view of the step (the engine plans every step with every policy).
    pub fn view(&self, policy: PolicyKind) -> &StepView {
        self.views.iter().find(|v| v.policy == policy).expect("every policy plans every step")
    }
}

/// Planning under way.
#[derive(Debug, Clone, PartialEq)]
pub struct Busy {
    /// What is being done, for people.
    pub label: String,
    /// Policies finished of the current step.
    pub done: usize,
    /// Policies in a step.
    pub of: usize,
}

/// Everything the page shows.
#[derive(Debug, Clone)]
pub struct Model {
    /// World, edits, robots, tasks: what the URL holds.
    pub scenario: Scenario,
    /// The edited world.
    pub world: Rc<World>,
    /// Steps planned so far.
    pub steps: Vec<StepEntry>,
    /// What is selected on the map.
    pub selection: Option<Selection>,
    /// Which policy's world the map shows.
    pub view_policy: PolicyKind,
    /// The courteous candidate of the last step whose terminal state the map shows instead.
    pub hover: Option<usize>,
    /// The animation frame (action index) of the last step on the map.
    pub frame: Option<usize>,
    /// The latest notice.
    pub notice: Option<Notice>,
    /// Tasks with no plan from the initial state.
    pub unsolvable: Vec<String>,
    /// Planning under way.
    pub busy: Option<Busy>,
    /// Loads the engine has yet to finish (each edit starts one; replayed tasks come with it).
    pub loading: usize,
    /// Random steps still to run of "Run N steps".
    pub queued: usize,
    /// N of "Run N steps".
    pub run_count: usize,
    /// The task chosen for the next step: robot and index into its responsibilities.
    pub next: (String, usize),
    /// A fixture being dragged, and where it is now.
    pub drag: Option<(String, Point)>,
    /// Class for "add fixture".
    pub add_fixture: String,
    /// Class for "add object".
    pub add_object: String,
}

/// A change to the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// Another world kind (a new generated world).
    SetKind(WorldKind),
    /// Another seed, as typed.
    SetSeed(String),
    /// The next seed's layout.
    NewLayout,
    /// Another estimator.
    SetEstimator(String),
    /// Select something on the map (or nothing).
    Select(Option<Selection>),
    /// Change the world.
    Edit(Edit),
    /// A key pressed on the map.
    Key {
        /// `KeyboardEvent.key`.
        key: String,
        /// Shift held.
        shift: bool,
    },
    /// Start dragging a fixture.
    DragStart(String),
    /// The pointer moved to (x, y) metres.
    DragMove(f64, f64),
    /// Dropped.
    DragEnd,
    /// Class for "add fixture".
    SetAddFixture(String),
    /// Class for "add object".
    SetAddObject(String),
    /// Add the chosen fixture class at (x, y) metres.
    AddFixtureAt(f64, f64),
    /// Add the chosen object class on the selected fixture.
    AddObjectHere,
    /// Toggle a robot's presence.
    ToggleRobot(String),
    /// Make a robot present the free one (given no tasks, readying the courteous world), or
    /// give it tasks again.
    ToggleFree(String),
    /// The robot of the next task.
    ChooseRobot(String),
    /// The task of the next step (index into the robot's responsibilities).
    ChooseTask(usize),
    /// Plan the chosen task.
    Step,
    /// Plan a task drawn at random (seeded).
    StepRandom,
    /// N of "Run N steps", as typed.
    SetRunCount(String),
    /// Run N random steps.
    RunN,
    /// Take back the last step.
    Undo,
    /// Forget every step.
    Reset,
    /// Show this policy's world.
    ViewPolicy(PolicyKind),
    /// Show a candidate's terminal state (or stop).
    Hover(Option<usize>),
    /// Animate the last step's plan.
    Play,
    /// One animation frame later.
    Tick,
    /// Download the next task's PDDL.
    ExportPddl,
    /// Download the last step's plans in IPC format.
    ExportPlans,
    /// An answer from the engine.
    Engine(Response),
    /// Close the notice.
    Dismiss,
    /// Open a lesson (an index into [`LESSONS`]).
    OpenLesson(usize),
}

/// Something the page must do outside the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Ask the engine.
    Send(Request),
    /// Put the scenario's text in the URL fragment.
    SetUrl(String),
    /// Offer a file.
    Download {
        /// File name.
        name: String,
        /// Contents.
        text: String,
    },
    /// Start the animation timer.
    StartTimer,
    /// Stop it.
    StopTimer,
}

/// Largest N of "Run N steps".
pub const MAX_RUN: usize = 100;
/// Keyboard moves of a fixture, metres (with Shift: five times as far).
pub const KEY_STEP: f64 = 0.1;

impl Model {
    /// The model for a URL fragment (empty: the first lesson). A fragment that does not read is
    /// explained and the default used.
    pub fn from_fragment(fragment: &str) -> (Model, Vec<Effect>) {
        let fragment = fragment.trim_start_matches('#');
        let default = LESSONS[0].scenario();
        let (scenario, notice) = if fragment.is_empty() {
            (default, None)
        } else {
            match Scenario::decode(fragment).and_then(|s| s.world().and_then(|w| s.check(&w)).map(|()| s)) {
                Ok(s) => (s, None),
                Err(e) => (default, Some(Notice::Error(format!("The link's scenario was not loaded: {e}")))),
            }
        };
        let mut model = Model::new(scenario);
        model.notice = notice;
        let effects = model.reload();
        (model, effects)
    }

    fn new(scenario: Scenario) -> Model {
        let world = Rc::new(scenario.world().expect("checked scenario"));
        let first = scenario.tasked().first().cloned().unwrap_or_default();
        let add_fixture = edit::addable_fixtures(scenario.kind)[0].to_string();
        let add_object = edit::addable_objects(scenario.kind)[0].to_string();
        Model {
            scenario,
            world,
            steps: Vec::new(),
            selection: None,
            view_policy: PolicyKind::Courteous,
            hover: None,
            frame: None,
            notice: None,
            unsolvable: Vec::new(),
            busy: None,
            loading: 0,
            queued: 0,
            run_count: 5,
            next: (first, 0),
            drag: None,
            add_fixture,
            add_object,
        }
    }

    /// Starts the engine's session anew for the scenario (replaying its tasks) and checks it.
    fn reload(&mut self) -> Vec<Effect> {
        self.steps.clear();
        self.hover = None;
        self.frame = None;
        self.queued = 0;
        self.loading += 1;
        self.busy = Some(Busy { label: "loading the world".into(), done: 0, of: PolicyKind::ALL.len() });
        let mut base = self.scenario.clone();
        base.tasks.clear();
        vec![
            Effect::SetUrl(self.scenario.encode()),
            Effect::Send(Request::Load { scenario: self.scenario.clone() }),
            Effect::Send(Request::Check { scenario: base }),
        ]
    }

    /// The facts the map shows: a hovered candidate's terminal state, an animation frame, or
    /// the current state of the policy on view (the initial state before any step).
    pub fn shown_facts(&self) -> Vec<String> {
        if let Some(last) = self.steps.last() {
            // The courteous policy's candidates fill "why this plan".
            let courteous = last.view(PolicyKind::Courteous);
            if let Some(end) = self.hover.and_then(|h| courteous.candidate_ends.get(h)) {
                return end.clone();
            }
            let frames = last.view(self.view_policy).frames();
            let i = self.frame.unwrap_or(usize::MAX).min(frames.len() - 1);
            return frames[i].1.to_vec();
        }
        let mut facts: Vec<String> = self.world.init.iter().map(|f| f.to_string()).collect();
        facts.extend(self.scenario.robots.iter().map(|r| format!("(present {r})")));
        facts
    }

    /// The lesson the scenario shows, and what its claim came to once its steps are planned.
    pub fn lesson(&self) -> Option<(usize, &'static Lesson, Option<Outcome>)> {
        let i = lesson_of(&self.scenario)?;
        let lesson = &LESSONS[i];
        // Replayed steps arrive one by one; judge them only once the page is idle.
        let outcome = if self.busy.is_some() { None } else { lesson.outcome(&self.world, &self.steps) };
        Some((i, lesson, outcome))
    }

    /// The tasks the next step can be: the chosen robot's responsibilities.
    pub fn next_tasks(&self) -> Vec<(Task, f64)> {
        self.world.responsibilities(&self.next.0).map(|r| r.tasks.clone()).unwrap_or_default()
    }

    /// Each policy's cost over the steps so far.
    pub fn totals(&self) -> Vec<f64> {
        PolicyKind::ALL.iter().map(|&p| self.steps.iter().map(|s| s.view(p).record.cost).sum()).collect()
    }

    /// Each policy's help calls so far.
    pub fn help_calls(&self) -> Vec<usize> {
        PolicyKind::ALL
            .iter()
            .map(|&p| self.steps.iter().map(|s| s.view(p).record.help_calls).sum())
            .collect()
    }

    /// Whether a step is being planned (loading a world is quick, and edits may queue behind it).
    pub fn planning(&self) -> bool {
        self.busy.is_some() && self.loading == 0
    }

    /// Whether the world may be edited now: before any step, with no step being planned.
    pub fn can_edit(&self) -> Result<(), String> {
        if self.planning() {
            return Err("wait: planning is under way".into());
        }
        if !self.steps.is_empty() || !self.scenario.tasks.is_empty() {
            return Err("Reset first: edits change the world every task starts from".into());
        }
        Ok(())
    }

    /// Applies `msg`; returns what the page must do.
    pub fn update(&mut self, msg: Msg) -> Vec<Effect> {
        match msg {
            Msg::SetKind(kind) => self.replace(self.fresh(kind, self.scenario.seed)),
            Msg::SetSeed(text) => match text.trim().parse::<u64>() {
                Ok(seed) => self.replace(self.fresh(self.scenario.kind, seed)),
                Err(_) => self
                    .error(format!("The seed must be a whole number from 0 to {}, not `{text}`", u64::MAX)),
            },
            Msg::NewLayout => {
                let seed = self.scenario.seed.wrapping_add(1);
                self.replace(self.fresh(self.scenario.kind, seed))
            }
            Msg::SetEstimator(name) => {
                let Ok(e) = name.parse::<EstimatorKind>() else {
                    return self.error(format!("There is no `{name}` estimator: choose oracle or learned"));
                };
                if self.planning() {
                    return self.error("Wait: planning is under way".into());
                }
                // The same tasks, replanned: the two estimators side by side on one scenario.
                self.scenario.estimator = e;
                self.reload()
            }
            Msg::Select(s) => {
                self.selection = s;
                Vec::new()
            }
            Msg::Edit(e) => self.edit(e),
            Msg::Key { key, shift } => self.key(&key, shift),
            Msg::DragStart(name) => {
                if let Err(why) = self.can_edit() {
                    return self.error(why);
                }
                self.selection = Some(Selection::Fixture(name.clone()));
                let pos = self.world.layout.fixtures.iter().find(|f| f.name == name).map(|f| f.pos);
                self.drag = pos.map(|p| (name, p));
                Vec::new()
            }
            Msg::DragMove(x, y) => {
                if let Some((_, p)) = &mut self.drag {
                    *p = Point { x, y };
                }
                Vec::new()
            }
            Msg::DragEnd => match self.drag.take() {
                Some((fixture, p)) => {
                    let (x, y) = (round_dm(p.x), round_dm(p.y));
                    let unchanged = self
                        .world
                        .layout
                        .fixtures
                        .iter()
                        .any(|f| f.name == fixture && f.pos == Point { x, y });
                    if unchanged {
                        return Vec::new();
                    }
                    self.edit(Edit::MoveFixture { fixture, x, y })
                }
                None => Vec::new(),
            },
            Msg::SetAddFixture(c) => {
                self.add_fixture = c;
                Vec::new()
            }
            Msg::SetAddObject(c) => {
                self.add_object = c;
                Vec::new()
            }
            Msg::AddFixtureAt(x, y) => self.edit(Edit::AddFixture {
                class: self.add_fixture.clone(),
                x: round_dm(x),
                y: round_dm(y),
            }),
            Msg::AddObjectHere => match &self.selection {
                Some(Selection::Fixture(at)) => {
                    let e = Edit::AddObject { class: self.add_object.clone(), at: at.clone() };
                    self.edit(e)
                }
                _ => self.error("Select the fixture to put the new object on first".into()),
            },
            Msg::ToggleRobot(r) => self.toggle_robot(r),
            Msg::ToggleFree(r) => self.toggle_free(r),
            Msg::ChooseRobot(r) => {
                self.next = (r, 0);
                Vec::new()
            }
            Msg::ChooseTask(i) => {
                self.next.1 = i;
                Vec::new()
            }
            Msg::Step => match self.next_tasks().get(self.next.1) {
                Some((task, _)) => {
                    let task = task.clone();
                    self.step(task)
                }
                None => self.error(format!("Choose a task of `{}` first", self.next.0)),
            },
            Msg::StepRandom => self.step_random(),
            Msg::SetRunCount(text) => match text.trim().parse::<usize>() {
                Ok(n) if (1..=MAX_RUN).contains(&n) => {
                    self.run_count = n;
                    Vec::new()
                }
                _ => self.error(format!("Run between 1 and {MAX_RUN} steps, not `{text}`")),
            },
            Msg::RunN => {
                if self.busy.is_some() {
                    return self.error("Wait: planning is under way".into());
                }
                self.queued = self.run_count - 1;
                self.step_random()
            }
            Msg::Undo => {
                if self.busy.is_some() || self.steps.is_empty() {
                    return Vec::new();
                }
                self.steps.pop();
                self.scenario.tasks.pop();
                self.hover = None;
                self.frame = None;
                vec![Effect::SetUrl(self.scenario.encode()), Effect::Send(Request::Undo)]
            }
            Msg::Reset => {
                self.scenario.tasks.clear();
                self.reload()
            }
            Msg::ViewPolicy(p) => {
                self.view_policy = p;
                self.hover = None;
                Vec::new()
            }
            Msg::Hover(h) => {
                self.hover = h;
                Vec::new()
            }
            Msg::Play => {
                if self.steps.is_empty() {
                    return Vec::new();
                }
                self.hover = None;
                self.frame = Some(0);
                vec![Effect::StartTimer]
            }
            Msg::Tick => {
                let len = self.steps.last().map_or(0, |s| s.view(self.view_policy).frames().len());
                match self.frame {
                    Some(f) if f + 1 < len => {
                        self.frame = Some(f + 1);
                        Vec::new()
                    }
                    _ => {
                        self.frame = None;
                        vec![Effect::StopTimer]
                    }
                }
            }
            Msg::ExportPddl => match self.next_tasks().get(self.next.1) {
                Some((task, _)) if self.busy.is_none() => {
                    vec![Effect::Send(Request::Export { policy: self.view_policy, task: task.clone() })]
                }
                Some(_) => self.error("Wait: planning is under way".into()),
                None => self.error("Choose the task to export first".into()),
            },
            Msg::ExportPlans => match self.steps.last() {
                Some(last) => last
                    .views
                    .iter()
                    .map(|v| Effect::Download {
                        name: format!("step{}-{}.plan", v.record.step, v.policy),
                        text: ipc_plan(v),
                    })
                    .collect(),
                None => self.error("Step a task first: there is no plan to export yet".into()),
            },
            Msg::Engine(r) => self.engine(r),
            Msg::Dismiss => {
                self.notice = None;
                Vec::new()
            }
            Msg::OpenLesson(i) => match LESSONS.get(i) {
                Some(lesson) => self.replace(lesson.scenario()),
                None => self.error(format!(
                    "There is no lesson {}: there are {}",
                    i.saturating_add(1),
                    LESSONS.len()
                )),
            },
        }
    }

    fn error(&mut self, text: String) -> Vec<Effect> {
        self.notice = Some(Notice::Error(text));
        Vec::new()
    }

    /// The generated world of `kind` and `seed`, unedited, keeping the estimator chosen.
    fn fresh(&self, kind: WorldKind, seed: u64) -> Scenario {
        Scenario { estimator: self.scenario.estimator, ..Scenario::new(kind, seed) }
    }

    fn replace(&mut self, scenario: Scenario) -> Vec<Effect> {
        if self.planning() {
            return self.error("Wait: planning is under way".into());
        }
        let notice = self.notice.take();
        // Loads still under way will answer; they are counted so "busy" ends with the last.
        *self = Model { run_count: self.run_count, loading: self.loading, ..Model::new(scenario) };
        self.notice = notice.filter(|n| matches!(n, Notice::Info(_)));
        self.reload()
    }

    fn edit(&mut self, e: Edit) -> Vec<Effect> {
        if let Err(why) = self.can_edit() {
            return self.error(why);
        }
        match edit::apply(&self.world, &e) {
            Ok(w) => {
                self.world = Rc::new(w);
                self.scenario.edits.push(e);
                self.notice = None;
                let w = &self.world;
                let still = match &self.selection {
                    Some(Selection::Fixture(f)) => w.layout.fixtures.iter().any(|x| &x.name == f),
                    Some(Selection::Object(o)) => w.objects.iter().any(|x| &x.name == o),
                    _ => true,
                };
                if !still {
                    self.selection = None;
                }
                self.reload()
            }
            Err(err) => self.error(format!("Cannot edit: {err}")),
        }
    }

    fn key(&mut self, key: &str, shift: bool) -> Vec<Effect> {
        let d = if shift { 5.0 * KEY_STEP } else { KEY_STEP };
        let sel = self.selection.clone();
        match (key, sel) {
            ("Escape", _) => {
                self.selection = None;
                Vec::new()
            }
            ("n" | "N", _) => {
                self.selection = self.cycle(if key == "N" { -1 } else { 1 });
                Vec::new()
            }
            ("ArrowLeft" | "ArrowRight" | "ArrowUp" | "ArrowDown", Some(Selection::Fixture(name))) => {
                let Some(f) = self.world.layout.fixtures.iter().find(|f| f.name == name) else {
                    return Vec::new();
                };
                let (dx, dy) = match key {
                    "ArrowLeft" => (-d, 0.0),
                    "ArrowRight" => (d, 0.0),
                    "ArrowUp" => (0.0, -d),
                    _ => (0.0, d),
                };
                let (x, y) = (round_cm(f.pos.x + dx), round_cm(f.pos.y + dy));
                self.edit(Edit::MoveFixture { fixture: name, x, y })
            }
            ("Delete" | "Backspace", Some(Selection::Fixture(fixture))) => {
                self.edit(Edit::RemoveFixture { fixture })
            }
            ("Delete" | "Backspace", Some(Selection::Object(object))) => {
                self.edit(Edit::RemoveObject { object })
            }
            ("d" | "e" | "c", Some(Selection::Object(object))) => {
                let state = match key {
                    "d" => "dirty",
                    "e" => "empty",
                    _ => "cooked",
                };
                let on = !self.world.init.iter().any(|f| f.predicate == state && f.args == [object.clone()]);
                self.edit(Edit::SetState { object, state: state.into(), on })
            }
            _ => Vec::new(),
        }
    }

    /// The next (or previous) fixture, object or robot after the selection, in map order.
    fn cycle(&self, by: isize) -> Option<Selection> {
        let all: Vec<Selection> = self
            .world
            .layout
            .fixtures
            .iter()
            .map(|f| Selection::Fixture(f.name.clone()))
            .chain(self.world.objects.iter().map(|o| Selection::Object(o.name.clone())))
            .chain(self.scenario.robots.iter().map(|r| Selection::Robot(r.clone())))
            .collect();
        let at = self.selection.as_ref().and_then(|s| all.iter().position(|x| x == s));
        let n = all.len() as isize;
        let i = match at {
            Some(i) => (i as isize + by).rem_euclid(n),
            None if by > 0 => 0,
            None => n - 1,
        };
        all.get(i as usize).cloned()
    }

    fn toggle_robot(&mut self, robot: String) -> Vec<Effect> {
        if let Err(why) = self.can_edit() {
            return self.error(why);
        }
        let mut robots = self.scenario.robots.clone();
        if robots.contains(&robot) {
            if robots.len() == 1 {
                return self.error("At least one robot must be present".into());
            }
            robots.retain(|r| r != &robot);
        } else {
            robots.push(robot);
            let order = self.world.robot_ids();
            robots.sort_by_key(|r| order.iter().position(|o| o == r));
        }
        if self.scenario.free.as_ref().is_some_and(|f| !robots.contains(f) || robots.len() == 1) {
            self.scenario.free = None;
        }
        self.scenario.robots = robots;
        self.robots_changed()
    }

    fn toggle_free(&mut self, robot: String) -> Vec<Effect> {
        if let Err(why) = self.can_edit() {
            return self.error(why);
        }
        if self.scenario.free.as_ref() == Some(&robot) {
            self.scenario.free = None;
        } else if !self.scenario.robots.contains(&robot) {
            return self.error(format!("`{robot}` is not present: tick it under Robots first"));
        } else if self.scenario.robots.len() == 1 {
            return self.error("A free robot readies the world for others: add another robot first".into());
        } else {
            self.scenario.free = Some(robot);
        }
        self.robots_changed()
    }

    fn robots_changed(&mut self) -> Vec<Effect> {
        let tasked = self.scenario.tasked();
        if !tasked.contains(&self.next.0) {
            self.next = (tasked[0].clone(), 0);
        }
        self.notice = None;
        self.reload()
    }

    fn step(&mut self, task: Task) -> Vec<Effect> {
        if self.busy.is_some() {
            return self.error("Wait: planning is under way".into());
        }
        if !self.scenario.robots.contains(&task.robot) {
            return self.error(format!("`{}` is not present: tick it under Robots first", task.robot));
        }
        if self.scenario.free.as_ref() == Some(&task.robot) {
            return self.error(format!("`{}` is the free robot: it is given no tasks", task.robot));
        }
        self.scenario.tasks.push(task.clone());
        self.busy = Some(Busy {
            label: format!("step {}: {}: {task}", self.steps.len() + 1, task.robot),
            done: 0,
            of: PolicyKind::ALL.len(),
        });
        vec![Effect::Send(Request::Step { task })]
    }

    fn step_random(&mut self) -> Vec<Effect> {
        match self.scenario.draw_task(&self.world, self.scenario.tasks.len()) {
            Ok(task) => self.step(task),
            Err(e) => self.error(e.to_string()),
        }
    }

    fn engine(&mut self, r: Response) -> Vec<Effect> {
        match r {
            Response::Loaded { .. } => {
                self.loading = self.loading.saturating_sub(1);
                if self.loading == 0 {
                    self.busy = None;
                }
                Vec::new()
            }
            Response::Progress { step, policy, done, of } => {
                let task = self
                    .scenario
                    .tasks
                    .get(step - 1)
                    .map(|t| format!("{}: {t}", t.robot))
                    .unwrap_or_default();
                self.busy = Some(Busy { label: format!("step {step} ({task}): {policy} planned"), done, of });
                Vec::new()
            }
            // The engine answers in order, so while an earlier load is still being answered
            // (two or more outstanding) its replayed steps belong to a scenario since replaced.
            Response::Stepped { .. } if self.loading > 1 => Vec::new(),
            Response::Stepped { task, views, ms } => {
                self.steps.push(StepEntry { task, views, ms });
                self.hover = None;
                self.frame = None;
                // A replayed step: Loaded follows the last one.
                if self.loading > 0 {
                    return Vec::new();
                }
                self.busy = None;
                let mut effects = vec![Effect::SetUrl(self.scenario.encode())];
                if self.queued > 0 {
                    self.queued -= 1;
                    effects.extend(self.step_random());
                }
                effects
            }
            Response::Undone { .. } | Response::Started { .. } => Vec::new(),
            Response::Checked { scenario, unsolvable } => {
                let mut base = self.scenario.clone();
                base.tasks.clear();
                if scenario == base.encode() {
                    self.unsolvable = unsolvable;
                }
                Vec::new()
            }
            Response::Exported { domain, problem } => vec![
                Effect::Download { name: "domain.pddl".into(), text: domain },
                Effect::Download { name: "problem.pddl".into(), text: problem },
            ],
            Response::Failed { error } => {
                self.busy = None;
                self.loading = 0;
                self.queued = 0;
                self.scenario.tasks.truncate(self.steps.len());
                self.error(error)
            }
        }
    }
}

/// A plan in the IPC format: one `(action args)` per line, then its cost in the domain's units
/// (tenths of a second, the `total-cost` a validator computes).
pub fn ipc_plan(v: &StepView) -> String {
    let r = &v.record;
    let mut out = format!("; {} plan of step {}: {}: {}\n", v.policy, r.step, r.robot, r.task);
    if r.failed {
        match r.failure {
            Some(why) => out.push_str(&format!("; no plan was found: {why}\n")),
            None => out.push_str("; no plan was found\n"),
        }
        return out;
    }
    for a in &r.plan {
        out.push_str(a);
        out.push('\n');
    }
    out.push_str(&format!("; cost = {} (general cost)\n", tenths(r.cost).round() as u64));
    out
}

fn round_dm(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

fn round_cm(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::engine::Engine;

    /// Runs effects against a real engine until it is quiet, as the page does.
    pub(crate) fn settle(model: &mut Model, engine: &mut Engine, effects: Vec<Effect>) -> Vec<Effect> {
        let mut pending = effects;
        let mut rest = Vec::new();
        while !pending.is_empty() {
            let mut next = Vec::new();
            for e in pending {
                match e {
                    Effect::Send(req) => {
                        let mut got = Vec::new();
                        engine.handle(req, &mut |r| got.push(r));
                        for r in got {
                            next.extend(model.update(Msg::Engine(r)));
                        }
                    }
                    other => rest.push(other),
                }
            }
            pending = next;
        }
        rest
    }

    pub(crate) fn start(fragment: &str) -> (Model, Engine) {
        let (mut m, effects) = Model::from_fragment(fragment);
        let mut e = Engine::default();
        settle(&mut m, &mut e, effects);
        (m, e)
    }

    #[test]
    fn stepping_plans_every_policy_and_the_url_replays_it() {
        let (mut m, mut e) = start("w=restaurant&s=3");
        assert!(m.busy.is_none());
        m.update(Msg::ChooseRobot("cook".into()));
        let effects = m.update(Msg::Step);
        let out = settle(&mut m, &mut e, effects);
        assert_eq!(m.steps.len(), 1);
        assert!(m.busy.is_none());
        let url = out
            .iter()
            .rev()
            .find_map(|x| if let Effect::SetUrl(u) = x { Some(u.clone()) } else { None })
            .unwrap();
        assert!(url.ends_with("&t=cook:make-pasta"), "{url}");
        let effects = m.update(Msg::RunN);
        settle(&mut m, &mut e, effects);
        assert_eq!(m.steps.len(), 1 + m.run_count);
        let (again, _) = start(&m.scenario.encode());
        assert_eq!(again.totals(), m.totals());
        assert_eq!(
            again.steps.iter().map(|s| &s.task).collect::<Vec<_>>(),
            m.steps.iter().map(|s| &s.task).collect::<Vec<_>>()
        );
        // The other estimator replans the same tasks, and the link says which it is.
        let tasks: Vec<_> = m.steps.iter().map(|s| s.task.clone()).collect();
        let effects = m.update(Msg::SetEstimator("oracle".into()));
        assert!(matches!(&effects[0], Effect::SetUrl(u) if u.ends_with("&est=oracle")), "{effects:?}");
        settle(&mut m, &mut e, effects);
        assert_eq!(m.steps.iter().map(|s| s.task.clone()).collect::<Vec<_>>(), tasks);
        let (oracle, _) = start(&m.scenario.encode());
        assert_eq!(oracle.scenario.estimator, EstimatorKind::Oracle);
        assert_eq!(oracle.totals(), m.totals());
    }

    #[test]
    fn undo_and_reset_take_steps_back() {
        let (mut m, mut e) = start("w=home&s=2");
        let effects = m.update(Msg::StepRandom);
        settle(&mut m, &mut e, effects);
        let effects = m.update(Msg::StepRandom);
        settle(&mut m, &mut e, effects);
        let after_one = m.steps[0].clone();
        let effects = m.update(Msg::Undo);
        settle(&mut m, &mut e, effects);
        assert_eq!(m.steps, vec![after_one]);
        assert_eq!(m.scenario.tasks.len(), 1);
        let effects = m.update(Msg::Reset);
        settle(&mut m, &mut e, effects);
        assert!(m.steps.is_empty() && m.scenario.tasks.is_empty());
    }

    #[test]
    fn edits_go_into_the_url_and_bad_ones_are_explained() {
        let (mut m, mut e) = start("w=restaurant&s=3");
        let effects = m.update(Msg::Edit(Edit::MoveObject { object: "bowl1".into(), to: "sink".into() }));
        settle(&mut m, &mut e, effects);
        assert!(m.scenario.encode().contains("e=mvo:bowl1:sink"));
        assert!(m.shown_facts().contains(&"(at bowl1 sink)".to_string()));
        m.update(Msg::Edit(Edit::RemoveFixture { fixture: "stove".into() }));
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("need `stove`")), "{:?}", m.notice);
        assert_eq!(m.scenario.edits.len(), 1);
        let effects = m.update(Msg::StepRandom);
        settle(&mut m, &mut e, effects);
        m.update(Msg::Edit(Edit::MoveObject { object: "bowl1".into(), to: "rack".into() }));
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("Reset first")));
    }

    #[test]
    fn the_keyboard_moves_removes_and_toggles() {
        let (mut m, mut e) = start("w=restaurant&s=3");
        m.update(Msg::Select(Some(Selection::Fixture("rack".into()))));
        let before = m.world.layout.fixtures.iter().find(|f| f.name == "rack").unwrap().pos;
        let effects = m.update(Msg::Key { key: "ArrowDown".into(), shift: false });
        settle(&mut m, &mut e, effects);
        let after = m.world.layout.fixtures.iter().find(|f| f.name == "rack").unwrap().pos;
        if m.notice.is_none() {
            assert!((after.y - before.y - KEY_STEP).abs() < 1e-9);
        } else {
            assert_eq!(after, before, "a refused move leaves the fixture");
        }
        m.update(Msg::Select(Some(Selection::Object("bowl1".into()))));
        let dirty = m.world.init.iter().any(|f| f.predicate == "dirty" && f.args == ["bowl1"]);
        let effects = m.update(Msg::Key { key: "d".into(), shift: false });
        settle(&mut m, &mut e, effects);
        assert_eq!(m.world.init.iter().any(|f| f.predicate == "dirty" && f.args == ["bowl1"]), !dirty);
        let effects = m.update(Msg::Key { key: "Delete".into(), shift: false });
        settle(&mut m, &mut e, effects);
        assert!(!m.world.objects.iter().any(|o| o.name == "bowl1"));
        assert_eq!(m.selection, None);
        m.update(Msg::Key { key: "n".into(), shift: false });
        assert_eq!(m.selection, Some(Selection::Fixture(m.world.layout.fixtures[0].name.clone())));
    }

    #[test]
    fn a_free_robot_is_given_no_tasks_and_leaves_with_its_presence() {
        let (mut m, mut e) = start("w=restaurant&s=3");
        let effects = m.update(Msg::ToggleFree("cook".into()));
        settle(&mut m, &mut e, effects);
        assert_eq!(m.scenario.free.as_deref(), Some("cook"));
        assert_eq!(m.next.0, "server", "the next task's robot is not the free one");
        let mut task = m.next_tasks()[0].0.clone();
        task.robot = "cook".into();
        let effects = m.step(task);
        assert!(effects.is_empty());
        assert!(
            matches!(&m.notice, Some(Notice::Error(t)) if t.contains("`cook` is the free robot")),
            "{:?}",
            m.notice
        );
        let effects = m.update(Msg::ToggleRobot("cook".into()));
        settle(&mut m, &mut e, effects);
        assert_eq!(m.scenario.free, None, "a robot no longer present is not free");
        let effects = m.update(Msg::ToggleRobot("server".into()));
        settle(&mut m, &mut e, effects);
        assert_eq!(m.scenario.robots, ["cleaner"]);
        m.update(Msg::ToggleFree("cleaner".into()));
        assert!(
            matches!(&m.notice, Some(Notice::Error(t)) if t.contains("add another robot first")),
            "{:?}",
            m.notice
        );
        assert_eq!(m.scenario.free, None);
    }

    #[test]
    fn robots_toggle_but_one_stays_and_form_values_are_checked() {
        let (mut m, mut e) = start("w=restaurant&s=3");
        let effects = m.update(Msg::ToggleRobot("server".into()));
        settle(&mut m, &mut e, effects);
        assert_eq!(m.scenario.robots, ["cook", "cleaner"]);
        let effects = m.update(Msg::ToggleRobot("server".into()));
        settle(&mut m, &mut e, effects);
        assert_eq!(m.scenario.robots, ["cook", "server", "cleaner"]);
        for r in ["cook", "server"] {
            let effects = m.update(Msg::ToggleRobot(r.into()));
            settle(&mut m, &mut e, effects);
        }
        m.update(Msg::ToggleRobot("cleaner".into()));
        assert_eq!(m.scenario.robots, ["cleaner"]);
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("At least one robot")));
        m.update(Msg::SetSeed("-4".into()));
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("whole number")));
        m.update(Msg::SetRunCount("1000".into()));
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("between 1 and")));
        m.update(Msg::SetEstimator("psychic".into()));
        assert_eq!(m.scenario.estimator, EstimatorKind::Learned);
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("no `psychic` estimator")));
    }

    #[test]
    fn a_bad_link_is_explained_and_the_default_loaded() {
        let (m, _) = start("w=restaurant&s=3&e=rmf:stove");
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("need `stove`")), "{:?}", m.notice);
        assert_eq!(m.scenario, LESSONS[0].scenario());
    }

    #[test]
    fn the_page_opens_on_the_first_lesson_and_the_menu_opens_the_others() {
        let (mut m, mut e) = start("");
        assert_eq!(m.scenario, LESSONS[0].scenario());
        assert_eq!(m.steps.len(), LESSONS[0].steps());
        let (i, _, outcome) = m.lesson().expect("a lesson");
        assert_eq!(i, 0);
        assert!(outcome.is_some_and(|o| o.holds));
        let effects = m.update(Msg::OpenLesson(3));
        assert!(matches!(&effects[0], Effect::SetUrl(u) if u == LESSONS[3].fragment), "{effects:?}");
        assert!(m.lesson().is_some_and(|(_, _, o)| o.is_none()), "judged before its steps are planned");
        settle(&mut m, &mut e, effects);
        assert_eq!(m.lesson().map(|(i, _, _)| i), Some(3));
        assert_eq!(m.scenario.kind, WorldKind::Home);
        m.update(Msg::OpenLesson(LESSONS.len()));
        assert!(matches!(&m.notice, Some(Notice::Error(t)) if t.contains("no lesson")), "{:?}", m.notice);
        let effects = m.update(Msg::SetSeed("9".into()));
        settle(&mut m, &mut e, effects);
        assert!(m.lesson().is_none(), "another world is no lesson");
    }

    #[test]
    fn a_lesson_opened_while_another_replays_shows_only_its_own_steps() {
        // The page's first load (lesson 1, one step) is still unanswered when lesson 4 opens.
        let (mut m, first) = Model::from_fragment("");
        let mut e = Engine::default();
        let second = m.update(Msg::OpenLesson(3));
        let mut effects = first;
        effects.extend(second);
        settle(&mut m, &mut e, effects);
        assert_eq!(m.scenario, LESSONS[3].scenario());
        assert_eq!(m.steps.len(), 1, "{:?}", m.steps.iter().map(|s| &s.task).collect::<Vec<_>>());
        assert_eq!(m.steps[0].task, LESSONS[3].scenario().tasks[0]);
        assert!(m.busy.is_none());
        assert!(m.lesson().is_some_and(|(i, _, o)| i == 3 && o.is_some_and(|o| o.holds)));
    }

    #[test]
    fn plans_export_in_ipc_format() {
        let (mut m, mut e) = start("w=restaurant&s=3&t=cook:make-coffee");
        assert_eq!(m.steps.len(), 1);
        let files = m.update(Msg::ExportPlans);
        assert_eq!(files.len(), 3);
        let Effect::Download { name, text } = &files[2] else { panic!() };
        assert_eq!(name, "step1-courteous.plan");
        let cost = tenths(m.steps[0].view(PolicyKind::Courteous).record.cost).round() as u64;
        assert!(text.lines().nth(1).unwrap().starts_with('('), "{text}");
        assert!(text.ends_with(&format!("; cost = {cost} (general cost)\n")), "{text}");
        m.update(Msg::ChooseRobot("server".into()));
        let effects = m.update(Msg::ExportPddl);
        let files = settle(&mut m, &mut e, effects);
        assert!(
            matches!(&files[1], Effect::Download { name, text } if name == "problem.pddl" && text.contains("(acting server)"))
        );
    }
}
