//! A scenario: everything that reproduces a session — the generated world (kind and seed), the
//! user's edits to it, the robots present and the tasks given so far. Its text form fits in a
//! URL fragment, so a link (or `courtesy simulate --scenario`) replays it exactly:
//!
//! `w=restaurant&s=3&r=cook.server.cleaner&e=mvo:pan1:sink;set:pan1:dirty:1&t=cook:make-pasta;server:serve-food:table1`
//!
//! and `&est=oracle` when the anticipatory policies use the exact estimator instead of the
//! learned one (the default); `&free=cleaner` when a robot present is given no tasks and instead
//! readies the courteous world between tasks (Sec. VI's proactive Cleaner, see
//! [`crate::run::session`]).

use crate::anticipatory_cost::EstimatorKind;
use crate::error::CoreError;
use crate::world::edit::{apply_all, Edit};
use crate::world::gen::rng;
use crate::world::task::Task;
use crate::world::{World, WorldKind};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// A reproducible session.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Restaurant or home.
    pub kind: WorldKind,
    /// The world's seed; random tasks are drawn from it too.
    pub seed: u64,
    /// Edits to the generated world, in order.
    pub edits: Vec<Edit>,
    /// The robots present.
    pub robots: Vec<String>,
    /// The tasks given, in order.
    pub tasks: Vec<Task>,
    /// The anticipatory policies' estimator.
    pub estimator: EstimatorKind,
    /// A robot present that is given no tasks and acts proactively instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub free: Option<String>,
}

/// The most edits a scenario may carry: a kitchen is built with tens; thousands of added
/// objects make every "some mug" goal a disjunction too large to ground.
pub const MAX_EDITS: usize = 1000;

/// The estimator a scenario uses unless it says otherwise.
pub const DEFAULT_ESTIMATOR: EstimatorKind = EstimatorKind::Learned;

impl Scenario {
    /// The generated world of `kind` for `seed`, unedited, with every robot present and no tasks.
    pub fn new(kind: WorldKind, seed: u64) -> Scenario {
        let robots = World::generate(kind, seed).robot_ids();
        Scenario {
            kind,
            seed,
            edits: Vec::new(),
            robots,
            tasks: Vec::new(),
            estimator: DEFAULT_ESTIMATOR,
            free: None,
        }
    }

    /// The robots present that receive tasks: all but the free one.
    pub fn tasked(&self) -> Vec<String> {
        without(&self.robots, self.free.as_deref())
    }

    /// The edited world. An edit that fails is named by its position.
    pub fn world(&self) -> Result<World, CoreError> {
        let world = World::generate(self.kind, self.seed);
        apply_all(&world, &self.edits).map_err(|(i, e)| match e {
            CoreError::Edit { edit, reason } => {
                CoreError::Edit { edit: format!("{edit} (edit {})", i + 1), reason }
            }
            other => other,
        })
    }

    /// Whether `other`'s world is this one's: the same kind, seed and edits, which are all
    /// [`world`](Self::world) reads (robots, tasks and estimator may differ).
    pub fn has_world_of(&self, other: &Scenario) -> bool {
        (self.kind, self.seed, &self.edits) == (other.kind, other.seed, &other.edits)
    }

    /// Checks the robots and tasks against `world` (the scenario's own).
    pub fn check(&self, world: &World) -> Result<(), CoreError> {
        if self.robots.is_empty() {
            return Err(CoreError::NoRobots);
        }
        for r in &self.robots {
            world.robot(r)?;
        }
        tasked_beside(&self.robots, self.free.as_deref())?;
        for t in &self.tasks {
            if self.free.as_ref() == Some(&t.robot) {
                return Err(given_to_free_robot(format!("{}:{}", t.robot, t), &t.robot));
            }
            if !self.robots.contains(&t.robot) {
                return Err(CoreError::Scenario {
                    part: format!("{}:{}", t.robot, t),
                    reason: format!("`{}` is not present (present: {})", t.robot, self.robots.join(", ")),
                });
            }
            world.task(&t.robot, &t.id, &t.args)?;
        }
        Ok(())
    }

    /// The task drawn at random for step `step` (0-based): a robot present and not free,
    /// uniformly, then a task by its responsibilities' probabilities. It depends only on the
    /// seed and the step.
    pub fn draw_task(&self, world: &World, step: usize) -> Result<Task, CoreError> {
        let tasked = self.tasked();
        if tasked.is_empty() {
            return Err(CoreError::NoRobots);
        }
        let r = &mut rng(self.seed, 1000 + step as u64);
        let robot = &tasked[r.random_range(0..tasked.len())];
        Ok(world.responsibilities(robot)?.draw(r.random::<f64>()).clone())
    }

    /// The text form (see the module documentation).
    pub fn encode(&self) -> String {
        let edits: Vec<String> = self.edits.iter().map(Edit::to_string).collect();
        let tasks: Vec<String> = self.tasks.iter().map(task_text).collect();
        let mut out = format!("w={}&s={}&r={}", self.kind.name(), self.seed, self.robots.join("."));
        if !edits.is_empty() {
            out.push_str(&format!("&e={}", edits.join(";")));
        }
        if !tasks.is_empty() {
            out.push_str(&format!("&t={}", tasks.join(";")));
        }
        if self.estimator != DEFAULT_ESTIMATOR {
            out.push_str(&format!("&est={}", self.estimator));
        }
        if let Some(free) = &self.free {
            out.push_str(&format!("&free={free}"));
        }
        out
    }

    /// Reads the text form; a leading `#` or `?` is ignored. Robots and tasks are checked by
    /// [`Scenario::check`], not here.
    pub fn decode(text: &str) -> Result<Scenario, CoreError> {
        let text = text.trim().trim_start_matches(['#', '?']);
        let bad = |part: &str, reason: &str| CoreError::Scenario {
            part: part.to_string(),
            reason: reason.to_string(),
        };
        let (mut kind, mut seed, mut robots, mut edits, mut tasks) =
            (None, None, None, Vec::new(), Vec::new());
        let mut estimator = DEFAULT_ESTIMATOR;
        let mut free = None;
        let mut keys: Vec<&str> = Vec::new();
        for pair in text.split('&').filter(|p| !p.is_empty()) {
            let (key, value) = pair.split_once('=').ok_or_else(|| bad(pair, "expected key=value"))?;
            if keys.contains(&key) {
                return Err(bad(pair, &format!("`{key}` is given twice")));
            }
            keys.push(key);
            match key {
                "w" => kind = Some(value.parse::<WorldKind>()?),
                "s" => {
                    seed = Some(value.parse::<u64>().map_err(|_| bad(pair, "the seed is a whole number"))?)
                }
                "r" => {
                    let names: Vec<String> =
                        value.split('.').filter(|r| !r.is_empty()).map(str::to_string).collect();
                    if let Some(odd) = names.iter().find(|r| !is_name(r)) {
                        return Err(bad(
                            pair,
                            &format!("`{odd}` is not a robot name (letters, digits and `-`)"),
                        ));
                    }
                    if let Some(twice) = names.iter().enumerate().find(|(i, r)| names[..*i].contains(r)) {
                        return Err(bad(pair, &format!("robot `{}` is named twice", twice.1)));
                    }
                    robots = Some(names)
                }
                "e" => {
                    edits = value
                        .split(';')
                        .filter(|e| !e.is_empty())
                        .map(str::parse)
                        .collect::<Result<Vec<Edit>, _>>()?;
                    if edits.len() > MAX_EDITS {
                        return Err(bad(
                            &format!("e=({} edits)", edits.len()),
                            &format!("a scenario has at most {MAX_EDITS} edits"),
                        ));
                    }
                }
                "t" => {
                    tasks = value
                        .split(';')
                        .filter(|t| !t.is_empty())
                        .map(parse_task)
                        .collect::<Result<_, _>>()?
                }
                "est" => {
                    estimator =
                        value.parse().map_err(|_| bad(pair, "the estimator is `learned` or `oracle`"))?
                }
                "free" => {
                    if !is_name(value) {
                        return Err(bad(pair, "the free robot is one robot's name"));
                    }
                    free = Some(value.to_string())
                }
                _ => {
                    return Err(bad(
                        pair,
                        "keys are w (world), s (seed), r (robots), e (edits), t (tasks), est (estimator), \
                         free (a robot given no tasks)",
                    ))
                }
            }
        }
        let kind = kind.ok_or_else(|| bad(text, "no world: add w=restaurant or w=home"))?;
        let seed = seed.ok_or_else(|| bad(text, "no seed: add s=<number>"))?;
        let robots = match robots {
            Some(r) => r,
            None => World::generate(kind, seed).robot_ids(),
        };
        Ok(Scenario { kind, seed, edits, robots, tasks, estimator, free })
    }
}

/// `robots` but `free`.
fn without(robots: &[String], free: Option<&str>) -> Vec<String> {
    robots.iter().filter(|r| Some(r.as_str()) != free).cloned().collect()
}

/// The robots of `robots` (those present) that receive tasks when `free`, if any, is given none;
/// an error naming `free=` if it is not present or would leave no robot to be given tasks.
pub(crate) fn tasked_beside(robots: &[String], free: Option<&str>) -> Result<Vec<String>, CoreError> {
    let tasked = without(robots, free);
    if let Some(free) = free {
        let bad = |reason: String| CoreError::Scenario { part: format!("free={free}"), reason };
        if !robots.iter().any(|r| r == free) {
            return Err(bad(format!("the free robot is one of those present ({})", robots.join(", "))));
        }
        if tasked.is_empty() {
            return Err(bad(
                "a free robot readies the world for others: add a robot that is given tasks".into()
            ));
        }
    }
    Ok(tasked)
}

/// The error for `part`, a task given to the free robot `robot`.
pub(crate) fn given_to_free_robot(part: String, robot: &str) -> CoreError {
    CoreError::Scenario { part, reason: format!("`{robot}` is the free robot: it is given no tasks") }
}

/// `robot:task[:arg...]`.
fn task_text(t: &Task) -> String {
    let mut s = format!("{}:{}", t.robot, t.id);
    for a in &t.args {
        s.push(':');
        s.push_str(a);
    }
    s
}

/// Whether `s` is a name as worlds spell them: letters, digits and `-`. Anything else could not
/// be a robot, task or object, and would not survive the trip through a link unchanged.
fn is_name(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
}

fn parse_task(text: &str) -> Result<Task, CoreError> {
    let p: Vec<&str> = text.split(':').collect();
    if p.len() < 2 || !p.iter().all(|s| is_name(s)) {
        return Err(CoreError::Scenario {
            part: text.to_string(),
            reason: "a task is robot:task[:argument], each a name of letters, digits and `-`".into(),
        });
    }
    Ok(Task {
        robot: p[0].to_string(),
        id: p[1].to_string(),
        args: p[2..].iter().map(|s| s.to_string()).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_has_the_world_of_another_with_its_kind_seed_and_edits() {
        let s = Scenario::decode("w=restaurant&s=3&r=cook.server&e=set:pan1:dirty:1").unwrap();
        let others =
            Scenario::decode("w=restaurant&s=3&r=cleaner&e=set:pan1:dirty:1&t=cleaner:clear-containers");
        assert!(s.has_world_of(&others.unwrap()));
        for differs in ["w=restaurant&s=4&r=cook.server&e=set:pan1:dirty:1", "w=restaurant&s=3&r=cook.server"]
        {
            assert!(!s.has_world_of(&Scenario::decode(differs).unwrap()), "{differs}");
        }
    }

    #[test]
    fn the_text_form_round_trips() {
        let text = "w=restaurant&s=3&r=cook.server&e=mvo:pan1:sink;set:pan1:dirty:1&t=cook:make-pasta;server:serve-food:table1";
        let s = Scenario::decode(text).unwrap();
        assert_eq!(s.edits.len(), 2);
        assert_eq!(
            s.tasks[1],
            Task { robot: "server".into(), id: "serve-food".into(), args: vec!["table1".into()] }
        );
        assert_eq!(s.encode(), text);
        assert_eq!(Scenario::decode(&format!("#{text}")).unwrap(), s);
        assert_eq!(s.estimator, EstimatorKind::Learned);
        let s = Scenario::decode("w=home&s=2&est=oracle").unwrap();
        assert_eq!(s.robots, ["kitchen", "living"]);
        assert_eq!(s.estimator, EstimatorKind::Oracle);
        assert_eq!(s.encode(), "w=home&s=2&r=kitchen.living&est=oracle");
        assert_eq!(Scenario::decode(&s.encode()).unwrap(), s);
    }

    #[test]
    fn bad_text_is_named() {
        for (text, says) in [
            ("w=kitchen&s=1", "unknown world `kitchen`"),
            ("w=home&s=x", "the seed is a whole number"),
            ("w=home", "no seed"),
            ("w=home&s=1&q=2", "keys are w"),
            ("w=home&s=1&t=kitchen", "a task is robot:task"),
            ("w=home&s=1&e=zap:x", "edits start with"),
            ("w=home&s=1&est=psychic", "the estimator is `learned` or `oracle`"),
            ("w=home&s=1&r=kitchen.living.kitchen", "robot `kitchen` is named twice"),
            ("w=restaurant&w=home&s=1", "`w` is given twice"),
            ("w=home&s=1&r=kitchen.liv ing", "`liv ing` is not a robot name"),
            ("w=home&s=1&t=kitchen:tidy up", "each a name of letters"),
            ("w=home&s=1&free=a.b", "the free robot is one robot's name"),
        ] {
            let err = Scenario::decode(text).unwrap_err().to_string();
            assert!(err.contains(says), "{text}: {err}");
        }
        let many = format!("w=home&s=1&e={}", vec!["rmo:x"; MAX_EDITS + 1].join(";"));
        let err = Scenario::decode(&many).unwrap_err().to_string();
        assert!(err.contains("at most 1000 edits"), "{err}");
        assert!(Scenario::decode(&format!("w=home&s=1&e={}", vec!["rmo:x"; MAX_EDITS].join(";"))).is_ok());
    }

    #[test]
    fn robots_tasks_and_edits_are_checked_against_the_world() {
        let s = Scenario::decode("w=restaurant&s=1&r=cook.waiter").unwrap();
        let w = s.world().unwrap();
        assert!(s.check(&w).unwrap_err().to_string().contains("unknown robot `waiter`"));
        let s = Scenario::decode("w=restaurant&s=1&r=cook&t=server:clear-table:table1").unwrap();
        assert!(s.check(&w).unwrap_err().to_string().contains("`server` is not present"));
        let s = Scenario::decode("w=restaurant&s=1&r=server&t=server:serve-food").unwrap();
        let err = s.check(&w).unwrap_err().to_string();
        assert!(err.contains("`serve-food` of `server` is given as one of: serve-food table1"), "{err}");
        let s = Scenario::decode("w=restaurant&s=1&r=cook&t=cook:make-oats:extra").unwrap();
        let err = s.check(&w).unwrap_err().to_string();
        assert!(err.contains("`make-oats` of `cook` is given as one of: make-oats"), "{err}");
        let s = Scenario::decode("w=restaurant&s=1&r=cook&t=cook:fly").unwrap();
        assert!(s.check(&w).unwrap_err().to_string().contains("not among the responsibilities"));
        let s = Scenario::decode("w=restaurant&s=1&e=mvo:bowl1:sink;rmf:stove").unwrap();
        assert!(s.world().unwrap_err().to_string().contains("(edit 2)"));
        for (text, says) in [
            ("w=restaurant&s=1&r=cook.server&free=cleaner", "the free robot is one of those present"),
            ("w=restaurant&s=1&r=cleaner&free=cleaner", "add a robot that is given tasks"),
            ("w=restaurant&s=1&free=cleaner&t=cleaner:clean-item:pan", "`cleaner` is the free robot"),
        ] {
            let s = Scenario::decode(text).unwrap();
            let err = s.check(&w).unwrap_err().to_string();
            assert!(err.contains(says), "{text}: {err}");
        }
    }

    #[test]
    fn a_free_robot_round_trips_and_is_never_drawn_a_task() {
        let text = "w=restaurant&s=5&r=cook.server.cleaner&free=cleaner";
        let s = Scenario::decode(text).unwrap();
        assert_eq!(s.free.as_deref(), Some("cleaner"));
        assert_eq!(s.tasked(), ["cook", "server"]);
        assert_eq!(s.encode(), text);
        let w = s.world().unwrap();
        s.check(&w).unwrap();
        let robots: Vec<String> = (0..40).map(|i| s.draw_task(&w, i).unwrap().robot).collect();
        assert!(!robots.contains(&"cleaner".to_string()), "{robots:?}");
        assert!(robots.contains(&"cook".to_string()) && robots.contains(&"server".to_string()));
    }

    #[test]
    fn random_tasks_depend_on_seed_and_step_only() {
        let s = Scenario::new(WorldKind::Restaurant, 5);
        let w = s.world().unwrap();
        let a: Vec<Task> = (0..8).map(|i| s.draw_task(&w, i).unwrap()).collect();
        let b: Vec<Task> = (0..8).map(|i| s.draw_task(&w, i).unwrap()).collect();
        assert_eq!(a, b);
        assert!(a.iter().any(|t| t != &a[0]), "eight draws were all {:?}", a[0]);
        let other = Scenario::new(WorldKind::Restaurant, 6);
        let c: Vec<Task> = (0..8).map(|i| other.draw_task(&w, i).unwrap()).collect();
        assert_ne!(a, c);
    }
}
