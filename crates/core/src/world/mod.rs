//! A world: a generated layout with its robots, objects and initial state, the PDDL domain it
//! lives in, and the one grounded task every search in it shares.
//!
//! Its parts: the floor plan and walking times ([`layout`]), the two generators
//! ([`restaurant`], [`home`]), facts ([`fact`]), tasks and [`task::Responsibilities`], hand
//! [`edit`]s, and a picture of it ([`svg`]).

pub mod edit;
pub mod fact;
pub(crate) mod gen;
pub mod home;
pub mod layout;
pub mod restaurant;
pub mod svg;
pub mod task;

use crate::error::CoreError;
use crate::world::fact::Fact;
use crate::world::layout::Layout;
use crate::world::task::{Responsibilities, Task};
use courtesy_pddl::{self as pddl, Source};
use courtesy_planner::{Goal, Grounded, State};
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::sync::{Arc, OnceLock};

/// The two environments of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WorldKind {
    /// Cook, Server and Cleaner with distinct capabilities, and a costly `help`.
    Restaurant,
    /// Two organisers with the same capabilities and different responsibilities.
    Home,
}

impl WorldKind {
    /// `restaurant` or `home`.
    pub fn name(self) -> &'static str {
        match self {
            WorldKind::Restaurant => "restaurant",
            WorldKind::Home => "home",
        }
    }

    /// The domain's PDDL text (the file under `domains/`).
    pub fn domain_text(self) -> &'static str {
        match self {
            WorldKind::Restaurant => include_str!("../../../../domains/restaurant/domain.pddl"),
            WorldKind::Home => include_str!("../../../../domains/home/domain.pddl"),
        }
    }

    /// The parsed domain, parsed once per process.
    pub fn domain(self) -> &'static pddl::Domain {
        static RESTAURANT: OnceLock<pddl::Domain> = OnceLock::new();
        static HOME: OnceLock<pddl::Domain> = OnceLock::new();
        let cell = match self {
            WorldKind::Restaurant => &RESTAURANT,
            WorldKind::Home => &HOME,
        };
        cell.get_or_init(|| {
            let src = Source::new(format!("domains/{}/domain.pddl", self.name()), self.domain_text());
            pddl::parse_domain(&src).unwrap_or_else(|e| panic!("shipped domain is invalid:\n{}", e.render()))
        })
    }
}

impl std::str::FromStr for WorldKind {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, CoreError> {
        match s {
            "restaurant" => Ok(WorldKind::Restaurant),
            "home" => Ok(WorldKind::Home),
            _ => Err(CoreError::UnknownWorld(s.to_string())),
        }
    }
}

/// A robot of a world.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Robot {
    /// Its id: `cook`, `server`, `cleaner`, `kitchen`, `living`.
    pub id: String,
    /// What it is, for people.
    pub description: String,
    /// The fixtures it can reach.
    pub reach: Vec<String>,
    /// Capability predicates that hold for it, e.g. `can-cook`.
    pub capabilities: Vec<String>,
}

/// A movable object.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Object {
    /// Its PDDL name.
    pub name: String,
    /// Its PDDL type, e.g. `pan`.
    pub class: String,
}

/// A generated world. Build it with [`World::generate`].
#[derive(Clone, Serialize)]
pub struct World {
    /// Which environment.
    pub kind: WorldKind,
    /// The seed it was drawn from.
    pub seed: u64,
    /// Rooms, doors, fixtures.
    pub layout: Layout,
    /// The robots (all of them; a sequence uses a subset).
    pub robots: Vec<Robot>,
    /// Movable objects.
    pub objects: Vec<Object>,
    /// Other PDDL objects with their types (e.g. foods).
    pub symbols: Vec<(String, String)>,
    /// Static facts: the layout's roles and the robots' capabilities.
    pub statics: Vec<Fact>,
    /// Fluent facts of the initial state (robots' positions, placements, object states).
    pub init: Vec<Fact>,
    /// Travel time between fixtures in tenths of a second, indexed like `layout.fixtures`.
    pub travel: Vec<Vec<u64>>,
    /// Each robot's responsibilities.
    pub responsibilities: Vec<Responsibilities>,
    #[serde(skip)]
    grounded: OnceLock<Arc<Grounded>>,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "World({} seed {})", self.kind.name(), self.seed)
    }
}

/// Walking times between every pair of fixtures, or the first fixture no path reaches.
pub(crate) fn travel(layout: &Layout) -> Result<Vec<Vec<u64>>, String> {
    let rows = layout.travel_tenths();
    let mut out = Vec::with_capacity(rows.len());
    for (i, row) in rows.into_iter().enumerate() {
        match row.iter().position(Option::is_none) {
            Some(j) => {
                let (a, b) = (&layout.fixtures[i].name, &layout.fixtures[j].name);
                return Err(format!("no path leads from `{a}` to `{b}`"));
            }
            None => out.push(row.into_iter().flatten().collect()),
        }
    }
    Ok(out)
}

/// Predicates a world keeps fluent although no action changes them: who acts and who is here.
const CALLER_FLUENTS: [&str; 2] = ["acting", "present"];

impl World {
    /// Draws the world of `kind` for `seed`.
    pub fn generate(kind: WorldKind, seed: u64) -> World {
        match kind {
            WorldKind::Restaurant => crate::world::restaurant::generate(seed),
            WorldKind::Home => crate::world::home::generate(seed),
        }
    }

    /// Assembles a world from its parts (used by the generators).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        kind: WorldKind,
        seed: u64,
        layout: Layout,
        robots: Vec<Robot>,
        objects: Vec<Object>,
        symbols: Vec<(String, String)>,
        statics: Vec<Fact>,
        init: Vec<Fact>,
        responsibilities: Vec<Responsibilities>,
    ) -> World {
        let travel = travel(&layout).expect("generated layouts are connected");
        World {
            kind,
            seed,
            layout,
            robots,
            objects,
            symbols,
            statics,
            init,
            travel,
            responsibilities,
            grounded: OnceLock::new(),
        }
    }

    /// This world with new parts (an edit's result); kind, seed and symbols stay.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rebuilt(
        &self,
        layout: Layout,
        robots: Vec<Robot>,
        objects: Vec<Object>,
        statics: Vec<Fact>,
        init: Vec<Fact>,
        travel: Vec<Vec<u64>>,
        responsibilities: Vec<Responsibilities>,
    ) -> World {
        World {
            kind: self.kind,
            seed: self.seed,
            layout,
            robots,
            objects,
            symbols: self.symbols.clone(),
            statics,
            init,
            travel,
            responsibilities,
            grounded: OnceLock::new(),
        }
    }

    /// The robot with id `id`.
    pub fn robot(&self, id: &str) -> Result<&Robot, CoreError> {
        self.robots.iter().find(|r| r.id == id).ok_or_else(|| CoreError::UnknownRobot {
            id: id.to_string(),
            world: self.kind.name().to_string(),
            known: self.robot_ids().join(", "),
        })
    }

    /// The position of robot `id` in [`World::robots`].
    pub fn robot_index(&self, id: &str) -> Result<usize, CoreError> {
        self.robot(id)?;
        Ok(self.robots.iter().position(|r| r.id == id).expect("found above"))
    }

    /// All robot ids.
    pub fn robot_ids(&self) -> Vec<String> {
        self.robots.iter().map(|r| r.id.clone()).collect()
    }

    /// `id`'s responsibilities.
    pub fn responsibilities(&self, id: &str) -> Result<&Responsibilities, CoreError> {
        self.robot(id)?;
        Ok(self.responsibilities.iter().find(|r| r.robot == id).expect("every robot has responsibilities"))
    }

    /// The task `id` with `args` for `robot`, checked against its responsibilities.
    pub fn task(&self, robot: &str, id: &str, args: &[String]) -> Result<Task, CoreError> {
        let resp = self.responsibilities(robot)?;
        let found = resp.tasks.iter().find(|(t, _)| t.id == id && t.args == args);
        // A task named with the wrong arguments (`serve-food` without its table, `make-oats
        // extra`): the forms it does take.
        let takes: Vec<String> =
            resp.tasks.iter().filter(|(t, _)| t.id == id).map(|(t, _)| t.to_string()).collect();
        if found.is_none() && !takes.is_empty() {
            return Err(CoreError::TaskArgument {
                task: id.to_string(),
                robot: robot.to_string(),
                known: takes.join(", "),
            });
        }
        match found {
            Some((t, _)) => Ok(t.clone()),
            None => Err(CoreError::UnknownTask {
                task: if args.is_empty() { id.to_string() } else { format!("{id} {}", args.join(" ")) },
                robot: robot.to_string(),
                known: resp.tasks.iter().map(|(t, _)| t.to_string()).collect::<Vec<_>>().join(", "),
            }),
        }
    }

    fn pddl_objects(&self) -> Vec<(String, String)> {
        let mut v: Vec<(String, String)> =
            self.robots.iter().map(|r| (r.id.clone(), "robot".to_string())).collect();
        v.extend(self.layout.fixtures.iter().map(|f| (f.name.clone(), "location".to_string())));
        v.extend(self.objects.iter().map(|o| (o.name.clone(), o.class.clone())));
        v.extend(self.symbols.iter().cloned());
        v
    }

    fn distance_values(&self) -> Vec<(String, String, u64)> {
        let f = &self.layout.fixtures;
        let mut v = Vec::new();
        for (i, a) in f.iter().enumerate() {
            for (j, b) in f.iter().enumerate() {
                if i != j {
                    v.push((a.name.clone(), b.name.clone(), self.travel[i][j]));
                }
            }
        }
        v
    }

    /// The problem the world is grounded from: its initial state with every robot both acting
    /// and present, so that reachability covers every robot's actions.
    fn grounding_problem(&self) -> pddl::Problem {
        let atom = |f: &Fact| pddl::Atom {
            predicate: f.predicate.clone(),
            args: f.args.iter().map(|a| pddl::Term::Object(a.clone())).collect(),
            span: pddl::Span::default(),
        };
        let mut init: Vec<pddl::Atom> = self.statics.iter().chain(&self.init).map(atom).collect();
        for r in &self.robots {
            init.push(atom(&Fact::new("acting", &[&r.id])));
            init.push(atom(&Fact::new("present", &[&r.id])));
        }
        let function_values = self
            .distance_values()
            .into_iter()
            .map(|(a, b, d)| pddl::FunctionValue { function: "distance".into(), args: vec![a, b], value: d })
            .collect();
        pddl::Problem {
            name: format!("{}-{}", self.kind.name(), self.seed),
            domain_name: self.kind.domain().name.clone(),
            objects: self
                .pddl_objects()
                .into_iter()
                .map(|(name, t)| pddl::TypedObject { name, types: vec![t], span: pddl::Span::default() })
                .collect(),
            init,
            function_values,
            goal: pddl::Condition::Bool(true),
            metric: pddl::Metric::MinimizeTotalCost,
        }
    }

    /// The grounded task of this world, built on first use and shared by every search in it.
    pub fn grounded(&self) -> Result<Arc<Grounded>, CoreError> {
        if let Some(g) = self.grounded.get() {
            return Ok(g.clone());
        }
        let g =
            Grounded::with_fluents(self.kind.domain().clone(), self.grounding_problem(), &CALLER_FLUENTS)?;
        Ok(self.grounded.get_or_init(|| Arc::new(g)).clone())
    }

    fn fact_id(&self, g: &Grounded, f: &Fact) -> u32 {
        g.fact(&f.to_string())
            .unwrap_or_else(|| panic!("{f} is not a fact of the {} world", self.kind.name()))
    }

    /// The initial state with `present` robots present and none acting.
    pub fn initial_state(&self, present: &[String]) -> Result<State, CoreError> {
        let g = self.grounded()?;
        let mut s = State::empty(g.task().num_facts());
        for f in &self.init {
            s.insert(self.fact_id(&g, f));
        }
        for r in present {
            self.robot(r)?;
            s.insert(self.fact_id(&g, &Fact::new("present", &[r])));
        }
        Ok(s)
    }

    /// `state` with `robot` the one acting.
    pub fn with_acting(&self, state: &State, robot: &str) -> Result<State, CoreError> {
        self.robot(robot)?;
        let g = self.grounded()?;
        let mut s = state.clone();
        for r in &self.robots {
            s.remove(self.fact_id(&g, &Fact::new("acting", &[&r.id])));
        }
        s.insert(self.fact_id(&g, &Fact::new("acting", &[robot])));
        Ok(s)
    }

    /// What the world does by itself after a task, from the state the task left: the state
    /// the next task starts from, and one line per change for people. In the restaurant the
    /// diners eat what was served ([`restaurant::diners_eat`]); the home keeps still. A pure
    /// function of the state, so every policy, the estimators and the exported problems see the
    /// same next start.
    pub fn between_tasks(&self, state: &State) -> Result<(State, Vec<String>), CoreError> {
        match self.kind {
            WorldKind::Restaurant => Ok(restaurant::diners_eat(self, &*self.grounded()?, state)),
            WorldKind::Home => Ok((state.clone(), Vec::new())),
        }
    }

    /// What `task` starts from in `state`, and one line per change: in the restaurant a
    /// `make-*` task throws out food made earlier and not served
    /// ([`restaurant::fresh_order`]); otherwise the state as it is.
    pub fn start_of(&self, state: &State, task: &Task) -> Result<(State, Vec<String>), CoreError> {
        match self.kind {
            WorldKind::Restaurant => Ok(restaurant::fresh_order(self, &*self.grounded()?, state, task)),
            WorldKind::Home => Ok((state.clone(), Vec::new())),
        }
    }

    /// The goal of `task` as PDDL.
    pub fn goal_text(&self, task: &Task) -> String {
        match self.kind {
            WorldKind::Restaurant => crate::world::restaurant::goal(self, task),
            WorldKind::Home => crate::world::home::goal(self, task),
        }
    }

    /// The goal of `task`, grounded.
    pub fn goal(&self, task: &Task) -> Result<Goal, CoreError> {
        let g = self.grounded()?;
        Ok(g.parse_goal(&format!("goal of {task}"), &self.goal_text(task))?)
    }

    /// The true facts of `state`, by name.
    pub fn describe(&self, state: &State) -> Result<Vec<String>, CoreError> {
        let g = self.grounded()?;
        Ok(g.task().describe(state).into_iter().map(str::to_string).collect())
    }

    /// A PDDL problem for `task` from `state`, which Fast Downward and VAL accept with the
    /// domain of [`WorldKind::domain_text`].
    pub fn problem_text(&self, state: &State, task: &Task) -> Result<String, CoreError> {
        // The task starts where the world puts it ([`World::start_of`]), so any planner given
        // this problem meets the task Courtesy plans.
        let (state, _) = self.start_of(state, task)?;
        let state = &state;
        let mut out = String::new();
        let name = format!("{}-{}-{}", self.kind.name(), self.seed, task.to_string().replace(' ', "-"));
        let _ = writeln!(out, "(define (problem {name})");
        let _ = writeln!(out, "  (:domain {})", self.kind.domain().name);
        let _ = writeln!(out, "  (:objects");
        let mut by_type: Vec<(String, Vec<String>)> = Vec::new();
        for (o, t) in self.pddl_objects() {
            match by_type.iter_mut().find(|(ty, _)| *ty == t) {
                Some((_, v)) => v.push(o),
                None => by_type.push((t, vec![o])),
            }
        }
        for (t, objs) in by_type {
            let _ = writeln!(out, "    {} - {t}", objs.join(" "));
        }
        let _ = writeln!(out, "  )\n  (:init");
        for f in &self.statics {
            let _ = writeln!(out, "    {f}");
        }
        for f in self.describe(state)? {
            let _ = writeln!(out, "    {f}");
        }
        for (a, b, d) in self.distance_values() {
            let _ = writeln!(out, "    (= (distance {a} {b}) {d})");
        }
        let _ = writeln!(out, "    (= (total-cost) 0)\n  )");
        let _ = writeln!(out, "  (:goal {})", self.goal_text(task));
        let _ = writeln!(out, "  (:metric minimize (total-cost)))");
        Ok(out)
    }
}
