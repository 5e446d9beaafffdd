//! Editing a world: move, add and remove fixtures and objects, change an object's state, put a
//! robot somewhere else. Each [`Edit`] turns a valid world into another valid world or says,
//! in words, why it cannot; what follows from the layout (walking times, the robots' reach, the
//! static facts, the Server's tables) is derived again, never patched.
//!
//! Edits have a short text form (`mvo:pan1:sink`) so a scenario fits in a URL.

use crate::error::CoreError;
use crate::world::fact::Fact;
use crate::world::layout::{Layout, Point};
use crate::world::{home, restaurant};
use crate::world::{Object, World, WorldKind};
use courtesy_planner::{Grounded, State};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Fixtures must be this far apart, in metres.
pub const MIN_FIXTURE_SPACING: f64 = 0.6;
/// Fixtures must be this far inside a room's walls, in metres.
pub const WALL_MARGIN: f64 = 0.3;

/// One change to a world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Edit {
    /// Move a fixture to a point (metres).
    MoveFixture {
        /// The fixture.
        fixture: String,
        /// Metres east.
        x: f64,
        /// Metres south.
        y: f64,
    },
    /// Add a fixture of `class` at a point; it is named after its class.
    AddFixture {
        /// One of [`addable_fixtures`].
        class: String,
        /// Metres east.
        x: f64,
        /// Metres south.
        y: f64,
    },
    /// Remove an empty fixture the tasks do not need.
    RemoveFixture {
        /// The fixture.
        fixture: String,
    },
    /// Add an object of `class` on a fixture; it is named after its class.
    AddObject {
        /// One of [`addable_objects`].
        class: String,
        /// The fixture it stands on.
        at: String,
    },
    /// Remove an object.
    RemoveObject {
        /// The object.
        object: String,
    },
    /// Put an object on another fixture.
    MoveObject {
        /// The object.
        object: String,
        /// The fixture.
        to: String,
    },
    /// Make a state true or false: `dirty`, `empty`, `cooked`, `contains-<food>` of an object,
    /// `open` of a fixture.
    SetState {
        /// The object (or, for `open`, the fixture).
        object: String,
        /// The state.
        state: String,
        /// True or false.
        on: bool,
    },
    /// Start a robot at another fixture.
    MoveRobot {
        /// The robot.
        robot: String,
        /// The fixture.
        to: String,
    },
}

/// Fixture classes a user may add to a world of `kind`.
pub fn addable_fixtures(kind: WorldKind) -> &'static [&'static str] {
    match kind {
        WorldKind::Restaurant => &["counter", "high-shelf", "dining-table"],
        WorldKind::Home => &["side-table", "shelf", "bench"],
    }
}

/// Object classes a user may add to a world of `kind`.
pub fn addable_objects(kind: WorldKind) -> &'static [&'static str] {
    match kind {
        WorldKind::Restaurant => {
            &["pan", "bowl", "mug", "pasta-box", "oats-box", "sauce-box", "milk-box", "coffee-box"]
        }
        WorldKind::Home => &["food", "dishware", "trash", "pillow", "stationery", "gadget"],
    }
}

/// The states `object` of `class` can be in, for a world of `kind` (`contains-<food>` stands for
/// each food).
pub fn states_of(kind: WorldKind, class: &str) -> Vec<String> {
    match (kind, class) {
        (WorldKind::Restaurant, "pan") => {
            let mut v = vec!["dirty".to_string(), "cooked".to_string()];
            v.extend(restaurant::FOOD_NAMES.iter().map(|f| format!("contains-{f}")));
            v
        }
        (WorldKind::Restaurant, "bowl" | "mug") => {
            let mut v = vec!["dirty".to_string()];
            v.extend(restaurant::FOOD_NAMES.iter().map(|f| format!("contains-{f}")));
            v
        }
        (WorldKind::Restaurant, "box") => vec!["empty".to_string()],
        (WorldKind::Home, c) if home::openable(c) => vec!["open".to_string()],
        _ => Vec::new(),
    }
}

/// Fixtures the domain or the tasks name, which therefore cannot be removed.
fn required_fixtures(kind: WorldKind) -> &'static [&'static str] {
    match kind {
        WorldKind::Restaurant => &["stove", "sink", "pantry", "cart"],
        WorldKind::Home => {
            &["counter", "fridge", "shelf", "bin", "sofa", "coffee-table", "desk", "drawer", "dining-table"]
        }
    }
}

impl fmt::Display for Edit {
    /// The short text form: `mvf:stove:1.5:2`, `addf:counter:1:2`, `rmf:rack`,
    /// `addo:pan:sink`, `rmo:pan2`, `mvo:pan1:sink`, `set:pan1:dirty:1`, `mvr:cook:sink`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Edit::MoveFixture { fixture, x, y } => write!(f, "mvf:{fixture}:{}:{}", num(*x), num(*y)),
            Edit::AddFixture { class, x, y } => write!(f, "addf:{class}:{}:{}", num(*x), num(*y)),
            Edit::RemoveFixture { fixture } => write!(f, "rmf:{fixture}"),
            Edit::AddObject { class, at } => write!(f, "addo:{class}:{at}"),
            Edit::RemoveObject { object } => write!(f, "rmo:{object}"),
            Edit::MoveObject { object, to } => write!(f, "mvo:{object}:{to}"),
            Edit::SetState { object, state, on } => write!(f, "set:{object}:{state}:{}", u8::from(*on)),
            Edit::MoveRobot { robot, to } => write!(f, "mvr:{robot}:{to}"),
        }
    }
}

/// A coordinate rounded to centimetres, without trailing zeros.
fn num(v: f64) -> String {
    let s = format!("{:.2}", (v * 100.0).round() / 100.0);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl std::str::FromStr for Edit {
    type Err = CoreError;

    fn from_str(text: &str) -> Result<Edit, CoreError> {
        let bad = |reason: &str| CoreError::Scenario { part: text.to_string(), reason: reason.to_string() };
        let p: Vec<&str> = text.split(':').collect();
        let name = |i: usize| -> Result<String, CoreError> {
            let s = p.get(i).copied().unwrap_or("");
            if s.is_empty() || !s.chars().all(|c| c.is_ascii_alphanumeric() || c == '-') {
                return Err(bad("names are letters, digits and `-`"));
            }
            Ok(s.to_string())
        };
        let coord = |i: usize| -> Result<f64, CoreError> {
            p.get(i)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad("a coordinate is a number of metres"))
        };
        let arity = |n: usize| {
            if p.len() == n {
                Ok(())
            } else {
                Err(bad(&format!("expected {n} `:`-separated fields")))
            }
        };
        match p[0] {
            "mvf" => {
                arity(4)?;
                Ok(Edit::MoveFixture { fixture: name(1)?, x: coord(2)?, y: coord(3)? })
            }
            "addf" => {
                arity(4)?;
                Ok(Edit::AddFixture { class: name(1)?, x: coord(2)?, y: coord(3)? })
            }
            "rmf" => {
                arity(2)?;
                Ok(Edit::RemoveFixture { fixture: name(1)? })
            }
            "addo" => {
                arity(3)?;
                Ok(Edit::AddObject { class: name(1)?, at: name(2)? })
            }
            "rmo" => {
                arity(2)?;
                Ok(Edit::RemoveObject { object: name(1)? })
            }
            "mvo" => {
                arity(3)?;
                Ok(Edit::MoveObject { object: name(1)?, to: name(2)? })
            }
            "mvr" => {
                arity(3)?;
                Ok(Edit::MoveRobot { robot: name(1)?, to: name(2)? })
            }
            "set" => {
                arity(4)?;
                let on = match p[3] {
                    "1" => true,
                    "0" => false,
                    _ => return Err(bad("a state is set with 1 (true) or 0 (false)")),
                };
                Ok(Edit::SetState { object: name(1)?, state: name(2)?, on })
            }
            _ => Err(bad("edits start with mvf, addf, rmf, addo, rmo, mvo, set or mvr")),
        }
    }
}

/// The parts of a world an edit changes; the rest is derived from them.
struct Parts {
    layout: Layout,
    objects: Vec<Object>,
    init: Vec<Fact>,
    box_of: Vec<(String, String)>,
}

/// `world` after `edit`, or why the edit cannot be made.
pub fn apply(world: &World, edit: &Edit) -> Result<World, CoreError> {
    let mut parts = Parts {
        layout: world.layout.clone(),
        objects: world.objects.clone(),
        init: world.init.clone(),
        box_of: world
            .statics
            .iter()
            .filter(|f| f.predicate == "box-of")
            .map(|f| (f.args[0].clone(), f.args[1].clone()))
            .collect(),
    };
    change(world, &mut parts, edit)
        .and_then(|()| rebuild(world, parts))
        .map_err(|reason| CoreError::Edit { edit: edit.to_string(), reason })
}

/// `world` after every edit in order; the error names the first edit that failed (0-based).
pub fn apply_all(world: &World, edits: &[Edit]) -> Result<World, (usize, CoreError)> {
    let mut w = world.clone();
    for (i, e) in edits.iter().enumerate() {
        w = apply(&w, e).map_err(|err| (i, err))?;
    }
    Ok(w)
}

/// `state`, a state of `world`'s grounded task, after `edit`: for the edits that change only
/// what a state holds (an object moved, an object's state set, a robot moved). The rules are
/// [`apply`]'s (the stove holds one item, a state must be one the object has, food is cooked
/// only where there is food to cook, a robot stands only where it reaches), and an object in a
/// robot's hand stays there. Focused sampling imagines with it where a proposal would leave the
/// world, without planning.
pub fn apply_to_state(
    world: &World,
    grounded: &Grounded,
    state: &State,
    edit: &Edit,
) -> Result<State, CoreError> {
    change_state(world, grounded, state, edit)
        .map_err(|reason| CoreError::Edit { edit: edit.to_string(), reason })
}

fn change_state(world: &World, grounded: &Grounded, state: &State, edit: &Edit) -> Result<State, String> {
    let id =
        |text: String| grounded.fact(&text).ok_or_else(|| format!("`{text}` is not a fact of this world"));
    let holds = |text: String| grounded.fact(&text).is_some_and(|i| state.has(i));
    let mut next = state.clone();
    match edit {
        Edit::MoveObject { object, to } => {
            if !world.objects.iter().any(|o| o.name == *object) {
                return Err(format!("there is no object `{object}`"));
            }
            find_fixture(&world.layout, to)?;
            let target = id(format!("(at {object} {to})"))?;
            let here = world.layout.fixtures.iter().find(|f| holds(format!("(at {object} {})", f.name)));
            let here = here.ok_or_else(|| format!("`{object}` is in a robot's hand"))?;
            if here.name == *to {
                return Ok(next);
            }
            let stove = world.kind == WorldKind::Restaurant;
            if stove && to == "stove" {
                let on_it = world.objects.iter().find(|o| holds(format!("(at {} stove)", o.name)));
                if let Some(o) = on_it {
                    return Err(format!("the stove holds one item and `{}` is on it", o.name));
                }
            }
            next.remove(id(format!("(at {object} {})", here.name))?);
            next.insert(target);
            if stove && (here.name == "stove" || to == "stove") {
                let occupied = id("(occupied stove)".to_string())?;
                if to == "stove" {
                    next.insert(occupied);
                } else {
                    next.remove(occupied);
                }
            }
        }
        Edit::SetState { object, state: which, on } => {
            let class = match world.objects.iter().find(|o| o.name == *object) {
                Some(o) => o.class.clone(),
                None => match world.layout.fixtures.iter().find(|f| f.name == *object) {
                    Some(f) => f.class.clone(),
                    None => return Err(format!("there is no object `{object}`")),
                },
            };
            if !states_of(world.kind, &class).iter().any(|s| s == which) {
                return Err(format!("`{which}` does not apply to `{object}` (a {class})"));
            }
            let fact = match which.strip_prefix("contains-") {
                Some(food) => format!("(contains {object} {food})"),
                None => format!("({which} {object})"),
            };
            if *on && which == "cooked" {
                let food = restaurant::FOOD_NAMES.iter().find(|f| holds(format!("(contains {object} {f})")));
                if food.is_none_or(|f| restaurant::needs_cooking(f) != Some(true)) {
                    return Err(format!("`{object}` holds nothing to cook"));
                }
            }
            if *on {
                next.insert(id(fact)?);
            } else {
                next.remove(id(fact)?);
                if which.starts_with("contains-") {
                    if let Some(cooked) = grounded.fact(&format!("(cooked {object})")) {
                        next.remove(cooked);
                    }
                }
            }
        }
        Edit::MoveRobot { robot, to } => {
            let r = world.robot(robot).map_err(|e| e.to_string())?;
            find_fixture(&world.layout, to)?;
            if !r.reach.contains(to) {
                return Err(format!("the {robot} cannot reach `{to}`"));
            }
            for f in &world.layout.fixtures {
                if let Some(i) = grounded.fact(&format!("(robot-at {robot} {})", f.name)) {
                    next.remove(i);
                }
            }
            next.insert(id(format!("(robot-at {robot} {to})"))?);
        }
        other => {
            return Err(format!(
                "`{other}` changes the world, not a state: only moving an object or a robot and \
                 setting a state change a state"
            ))
        }
    }
    Ok(next)
}

fn fixture_names(layout: &Layout) -> String {
    layout.fixtures.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(", ")
}

fn find_fixture(layout: &Layout, name: &str) -> Result<usize, String> {
    layout
        .fixtures
        .iter()
        .position(|f| f.name == name)
        .ok_or_else(|| format!("there is no fixture `{name}`; fixtures are {}", fixture_names(layout)))
}

fn find_object(parts: &Parts, name: &str) -> Result<usize, String> {
    parts.objects.iter().position(|o| o.name == name).ok_or_else(|| {
        let known: Vec<&str> = parts.objects.iter().map(|o| o.name.as_str()).collect();
        format!("there is no object `{name}`; objects are {}", known.join(", "))
    })
}

/// The room a fixture at `p` stands in, if `p` is far enough inside one and from every other
/// fixture (all but `except`).
fn place_fixture(layout: &Layout, p: Point, except: Option<usize>) -> Result<usize, String> {
    let room = layout
        .rooms
        .iter()
        .position(|r| {
            p.x >= r.min.x + WALL_MARGIN
                && p.x <= r.max.x - WALL_MARGIN
                && p.y >= r.min.y + WALL_MARGIN
                && p.y <= r.max.y - WALL_MARGIN
        })
        .ok_or_else(|| {
            format!("({}, {}) m is not inside a room, {WALL_MARGIN} m clear of its walls", num(p.x), num(p.y))
        })?;
    for (i, f) in layout.fixtures.iter().enumerate() {
        let d = (f.pos.x - p.x).hypot(f.pos.y - p.y);
        if Some(i) != except && d < MIN_FIXTURE_SPACING {
            return Err(format!(
                "it would stand {} m from `{}`; fixtures stand at least {MIN_FIXTURE_SPACING} m apart",
                num(d),
                f.name
            ));
        }
    }
    Ok(room)
}

/// `prefix` followed by the least number `from` or above that names nothing in the world yet.
fn fresh_name(world: &World, parts: &Parts, prefix: &str, from: usize) -> String {
    let taken = |n: &str| {
        parts.layout.fixtures.iter().any(|f| f.name == n)
            || parts.objects.iter().any(|o| o.name == n)
            || world.symbols.iter().any(|(s, _)| s == n)
            || world.robots.iter().any(|r| r.id == n)
    };
    (from..).map(|i| format!("{prefix}{i}")).find(|n| !taken(n)).expect("names are unbounded")
}

fn is_at(f: &Fact, object: &str) -> bool {
    f.predicate == "at" && f.args[0] == object
}

fn change(world: &World, parts: &mut Parts, edit: &Edit) -> Result<(), String> {
    let kind = world.kind;
    match edit {
        Edit::MoveFixture { fixture, x, y } => {
            let i = find_fixture(&parts.layout, fixture)?;
            let p = Point { x: *x, y: *y };
            let room = place_fixture(&parts.layout, p, Some(i))?;
            let f = &mut parts.layout.fixtures[i];
            f.pos = p;
            f.room = room;
        }
        Edit::AddFixture { class, x, y } => {
            if !addable_fixtures(kind).contains(&class.as_str()) {
                return Err(format!(
                    "a `{class}` cannot be added to the {}; addable fixtures are {}",
                    kind.name(),
                    addable_fixtures(kind).join(", ")
                ));
            }
            let p = Point { x: *x, y: *y };
            let room = place_fixture(&parts.layout, p, None)?;
            let name = match class.as_str() {
                "dining-table" if kind == WorldKind::Restaurant => fresh_name(world, parts, "table", 1),
                _ => fresh_name(world, parts, class, 2),
            };
            parts.layout.fixtures.push(crate::world::layout::Fixture {
                name,
                class: class.clone(),
                room,
                pos: p,
                high: class == "high-shelf",
            });
        }
        Edit::RemoveFixture { fixture } => {
            let i = find_fixture(&parts.layout, fixture)?;
            if required_fixtures(kind).contains(&fixture.as_str()) {
                return Err(format!("the {}'s tasks need `{fixture}`", kind.name()));
            }
            let class = parts.layout.fixtures[i].class.clone();
            if kind == WorldKind::Restaurant
                && class == "dining-table"
                && parts.layout.fixtures.iter().filter(|f| f.class == class).count() == 1
            {
                return Err("the Server needs at least one dining table".into());
            }
            if let Some(f) = parts
                .init
                .iter()
                .find(|f| (f.predicate == "at" || f.predicate == "robot-at") && f.args[1] == *fixture)
            {
                return Err(format!("`{}` is at it: move it away first", f.args[0]));
            }
            parts.layout.fixtures.remove(i);
            parts.init.retain(|f| !f.args.contains(fixture));
        }
        Edit::AddObject { class, at } => {
            if !addable_objects(kind).contains(&class.as_str()) {
                return Err(format!(
                    "a `{class}` cannot be added to the {}; addable objects are {}",
                    kind.name(),
                    addable_objects(kind).join(", ")
                ));
            }
            find_fixture(&parts.layout, at)?;
            let (name, pddl_class) = match class.strip_suffix("-box") {
                Some(food) => {
                    let name = fresh_name(world, parts, class, 1);
                    parts.box_of.push((name.clone(), food.to_string()));
                    (name, "box".to_string())
                }
                None => (fresh_name(world, parts, class, 1), class.clone()),
            };
            parts.objects.push(Object { name: name.clone(), class: pddl_class });
            put(kind, parts, &name, at)?;
        }
        Edit::RemoveObject { object } => {
            let i = find_object(parts, object)?;
            parts.objects.remove(i);
            parts.init.retain(|f| !f.args.contains(object));
            parts.box_of.retain(|(b, _)| b != object);
            refresh_occupied(kind, parts);
        }
        Edit::MoveObject { object, to } => {
            find_object(parts, object)?;
            find_fixture(&parts.layout, to)?;
            put(kind, parts, object, to)?;
        }
        Edit::SetState { object, state, on } => set_state(kind, parts, object, state, *on)?,
        Edit::MoveRobot { robot, to } => {
            world.robot(robot).map_err(|e| e.to_string())?;
            find_fixture(&parts.layout, to)?;
            parts.init.retain(|f| !(f.predicate == "robot-at" && f.args[0] == *robot));
            parts.init.push(Fact::new("robot-at", &[robot, to]));
        }
    }
    Ok(())
}

/// Puts `object` on `to`, which must have room for it (the stove holds one item).
fn put(kind: WorldKind, parts: &mut Parts, object: &str, to: &str) -> Result<(), String> {
    if kind == WorldKind::Restaurant && to == "stove" {
        if let Some(f) =
            parts.init.iter().find(|f| f.predicate == "at" && f.args[1] == "stove" && f.args[0] != object)
        {
            return Err(format!("the stove holds one item and `{}` is on it", f.args[0]));
        }
    }
    parts.init.retain(|f| !is_at(f, object));
    parts.init.push(Fact::new("at", &[object, to]));
    refresh_occupied(kind, parts);
    Ok(())
}

/// `occupied` holds exactly for the restaurant's slots (the stove) with an item on them.
fn refresh_occupied(kind: WorldKind, parts: &mut Parts) {
    if kind != WorldKind::Restaurant {
        return;
    }
    parts.init.retain(|f| f.predicate != "occupied");
    if parts.init.iter().any(|f| f.predicate == "at" && f.args[1] == "stove") {
        parts.init.push(Fact::new("occupied", &["stove"]));
    }
}

fn set_state(kind: WorldKind, parts: &mut Parts, object: &str, state: &str, on: bool) -> Result<(), String> {
    let class = match parts.objects.iter().find(|o| o.name == object) {
        Some(o) => o.class.clone(),
        None => match parts.layout.fixtures.iter().find(|f| f.name == object) {
            Some(f) => f.class.clone(),
            None => {
                let known: Vec<&str> = parts.objects.iter().map(|o| o.name.as_str()).collect();
                return Err(format!("there is no object `{object}`; objects are {}", known.join(", ")));
            }
        },
    };
    let allowed = states_of(kind, &class);
    if !allowed.iter().any(|s| s == state) {
        let which = if allowed.is_empty() {
            "it has no states".to_string()
        } else {
            format!("its states are {}", allowed.join(", "))
        };
        return Err(format!("`{state}` does not apply to `{object}` (a {class}): {which}"));
    }
    let (predicate, args): (&str, Vec<&str>) = match state.strip_prefix("contains-") {
        Some(food) => ("contains", vec![object, food]),
        None => (state, vec![object]),
    };
    let fact = Fact::new(predicate, &args);
    if on {
        if state == "cooked" {
            let food = parts
                .init
                .iter()
                .find(|f| f.predicate == "contains" && f.args[0] == object)
                .map(|f| f.args[1].clone());
            match food {
                Some(food) if restaurant::needs_cooking(&food) == Some(true) => {}
                Some(food) => return Err(format!("`{food}` in `{object}` is not cooked")),
                None => return Err(format!("`{object}` is empty: put oats or pasta in it first")),
            }
        }
        if !parts.init.contains(&fact) {
            parts.init.push(fact);
        }
    } else {
        parts.init.retain(|f| *f != fact);
        if predicate == "contains" {
            parts.init.retain(|f| !(f.predicate == "cooked" && f.args[0] == object));
        }
    }
    Ok(())
}

/// The world of `parts`, with everything that follows from them derived anew.
fn rebuild(world: &World, parts: Parts) -> Result<World, String> {
    let Parts { layout, objects, init, box_of } = parts;
    let (robots, statics, responsibilities) = match world.kind {
        WorldKind::Restaurant => {
            let robots = restaurant::robots(&layout);
            let statics = restaurant::statics(&layout, &robots, &box_of);
            (robots, statics, restaurant::responsibilities(&layout))
        }
        WorldKind::Home => (home::robots(&layout), home::statics(&layout), home::responsibilities(&objects)),
    };
    for f in init.iter().filter(|f| f.predicate == "robot-at") {
        let robot = robots.iter().find(|r| r.id == f.args[0]).expect("robots keep their ids");
        if !robot.reach.contains(&f.args[1]) {
            return Err(format!("the {} cannot reach `{}`", robot.id, f.args[1]));
        }
    }
    let travel = crate::world::travel(&layout)?;
    Ok(world.rebuilt(layout, robots, objects, statics, init, travel, responsibilities))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn restaurant() -> World {
        World::generate(WorldKind::Restaurant, 1)
    }

    fn edit(text: &str) -> Edit {
        text.parse().unwrap()
    }

    #[test]
    fn a_short_edit_says_how_many_fields_it_needs() {
        let err = "mvf:counter:1.2".parse::<Edit>().unwrap_err().to_string();
        assert!(err.contains("expected 4 `:`-separated fields"), "{err}");
        let err = "mvo:pan1".parse::<Edit>().unwrap_err().to_string();
        assert!(err.contains("expected 3 `:`-separated fields"), "{err}");
    }

    #[test]
    fn the_text_form_reads_back() {
        for t in [
            "mvf:stove:1.5:2.25",
            "addf:counter:1:2",
            "rmf:rack",
            "addo:pan:sink",
            "rmo:pan2",
            "mvo:pan1:sink",
            "set:pan1:dirty:1",
            "mvr:cook:sink",
        ] {
            assert_eq!(edit(t).to_string(), t);
        }
        for bad in [
            "",
            "mv:x",
            "mvf:stove:1",
            "mvf:stove:a:b",
            "set:pan1:dirty:yes",
            "mvo:pan 1:sink",
            "mvf:stove:inf:1",
        ] {
            assert!(matches!(bad.parse::<Edit>(), Err(CoreError::Scenario { .. })), "{bad}");
        }
    }

    #[test]
    fn a_state_edited_is_the_edited_worlds_state_and_illegal_edits_are_refused() {
        let w = restaurant();
        let g = w.grounded().unwrap();
        let robots = w.robot_ids();
        let facts = |w: &World, s: &State| {
            let mut v = w.describe(s).unwrap();
            v.sort();
            v
        };
        let (mut world, mut state) = (w.clone(), w.initial_state(&robots).unwrap());
        for text in [
            "mvo:pan1:stove",
            "mvo:bowl1:sink",
            "set:bowl1:dirty:1",
            "set:pan1:contains-oats:1",
            "set:pan1:cooked:1",
            "set:pan1:contains-oats:0",
            "mvo:pan1:rack",
            "mvr:cook:stove",
        ] {
            let e = edit(text);
            world = apply(&world, &e).unwrap();
            state = apply_to_state(&w, &g, &state, &e).unwrap();
            let expected = facts(&world, &world.initial_state(&robots).unwrap());
            assert_eq!(facts(&w, &state), expected, "after {text}");
        }
        let on_stove = apply_to_state(&w, &g, &state, &edit("mvo:pan2:stove")).unwrap();
        let err = apply_to_state(&w, &g, &on_stove, &edit("mvo:pan1:stove")).unwrap_err().to_string();
        assert!(err.contains("the stove holds one item and `pan2` is on it"), "{err}");
        let refused = [
            ("set:pan1:cooked:1", "holds nothing to cook"),
            ("set:bowl1:cooked:0", "`cooked` does not apply to `bowl1`"),
            ("mvr:cleaner:stove", "the cleaner cannot reach `stove`"),
            ("mvo:pan9:sink", "there is no object `pan9`"),
            ("mvo:pan1:roof", "there is no fixture `roof`"),
            ("rmo:pan1", "changes the world, not a state"),
        ];
        for (text, why) in refused {
            let err = apply_to_state(&w, &g, &state, &edit(text)).unwrap_err().to_string();
            assert!(err.contains(why) && err.contains(text), "{text}: {err}");
        }
        // An object in a robot's hand is not moved by hand.
        let pan = g.fact("(at pan1 rack)").unwrap();
        let mut held = state.clone();
        held.remove(pan);
        held.insert(g.fact("(holding cook pan1)").unwrap());
        let err = apply_to_state(&w, &g, &held, &edit("mvo:pan1:sink")).unwrap_err().to_string();
        assert!(err.contains("`pan1` is in a robot's hand"), "{err}");
    }

    #[test]
    fn moving_an_object_moves_it_and_keeps_the_stove_to_one_item() {
        let mut w = restaurant();
        for p in ["pan1", "pan2", "pan3"] {
            w = apply(&w, &edit(&format!("mvo:{p}:rack"))).unwrap_or(w);
        }
        let moved = apply(&w, &edit("mvo:bowl1:sink")).unwrap();
        assert!(moved.init.contains(&Fact::new("at", &["bowl1", "sink"])));
        assert_eq!(moved.init.iter().filter(|f| is_at(f, "bowl1")).count(), 1);
        let on_stove = apply(&moved, &edit("mvo:pan1:stove")).unwrap();
        assert!(on_stove.init.contains(&Fact::new("occupied", &["stove"])));
        let err = apply(&on_stove, &edit("mvo:pan2:stove")).unwrap_err();
        assert!(err.to_string().contains("the stove holds one item and `pan1` is on it"), "{err}");
        let off = apply(&on_stove, &edit("mvo:pan1:rack")).unwrap();
        assert!(!off.init.iter().any(|f| f.predicate == "occupied"));
    }

    #[test]
    fn fixtures_move_only_inside_rooms_and_apart_and_walking_times_follow() {
        let w = restaurant();
        let sink = w.layout.fixtures.iter().position(|f| f.name == "sink").unwrap();
        let room = &w.layout.rooms[0];
        let centre = Point { x: (room.min.x + room.max.x) / 2.0, y: (room.min.y + room.max.y) / 2.0 };
        let moved =
            apply(&w, &Edit::MoveFixture { fixture: "sink".into(), x: centre.x, y: centre.y }).unwrap();
        assert_eq!(moved.layout.fixtures[sink].pos, centre);
        assert_ne!(moved.travel[sink], w.travel[sink]);
        let outside = apply(&w, &Edit::MoveFixture { fixture: "sink".into(), x: -3.0, y: 1.0 }).unwrap_err();
        assert!(outside.to_string().contains("is not inside a room"), "{outside}");
        let stove = &w.layout.fixtures.iter().find(|f| f.name == "stove").unwrap().pos;
        let close = Edit::MoveFixture { fixture: "sink".into(), x: stove.x + 0.1, y: stove.y };
        assert!(apply(&w, &close).unwrap_err().to_string().contains("from `stove`"));
    }

    #[test]
    fn a_new_table_gets_the_servers_tasks_and_a_needed_fixture_stays() {
        let w = restaurant();
        let dining = &w.layout.rooms[1];
        let spot = (dining.min.x + 0.4, dining.max.y - 0.4);
        let more =
            apply(&w, &Edit::AddFixture { class: "dining-table".into(), x: spot.0, y: spot.1 }).unwrap();
        let n = w.layout.fixtures.iter().filter(|f| f.class == "dining-table").count();
        let name = format!("table{}", n + 1);
        assert!(more.statics.contains(&Fact::new("dining", &[&name])));
        assert!(more.task("server", "serve-food", std::slice::from_ref(&name)).is_ok());
        assert!(more.robot("server").unwrap().reach.contains(&name));
        assert!(!more.robot("cook").unwrap().reach.contains(&name));
        let err = apply(&w, &edit("rmf:stove")).unwrap_err();
        assert!(err.to_string().contains("need `stove`"), "{err}");
        assert!(apply(&w, &edit("addf:oven:1:1")).unwrap_err().to_string().contains("addable fixtures are"));
    }

    #[test]
    fn a_fixture_with_something_on_it_is_not_removed() {
        let w = restaurant();
        let busy = w.init.iter().find(|f| f.predicate == "at" && f.args[1] == "counter");
        let w = if busy.is_some() { w } else { apply(&w, &edit("mvo:bowl1:counter")).unwrap() };
        let err = apply(&w, &edit("rmf:counter")).unwrap_err();
        assert!(err.to_string().contains("is at it: move it away first"), "{err}");
    }

    #[test]
    fn states_apply_where_the_domain_has_them() {
        let w = restaurant();
        let dirty = apply(&w, &edit("set:bowl1:dirty:1")).unwrap();
        assert!(dirty.init.contains(&Fact::new("dirty", &["bowl1"])));
        let clean = apply(&dirty, &edit("set:bowl1:dirty:0")).unwrap();
        assert!(!clean.init.contains(&Fact::new("dirty", &["bowl1"])));
        assert!(apply(&w, &edit("set:pan1:cooked:1")).unwrap_err().to_string().contains("is empty"));
        let oats = apply(&w, &edit("set:pan1:contains-oats:1")).unwrap();
        let cooked = apply(&oats, &edit("set:pan1:cooked:1")).unwrap();
        assert!(cooked.init.contains(&Fact::new("cooked", &["pan1"])));
        let emptied = apply(&cooked, &edit("set:pan1:contains-oats:0")).unwrap();
        assert!(!emptied.init.iter().any(|f| f.predicate == "cooked"));
        let err = apply(&w, &edit("set:bowl1:empty:1")).unwrap_err();
        assert!(err.to_string().contains("its states are dirty"), "{err}");
    }

    #[test]
    fn added_objects_are_named_placed_and_planned_with() {
        let w = restaurant();
        let more = apply(&w, &edit("addo:oats-box:counter")).unwrap();
        let added = more.objects.iter().find(|o| !w.objects.contains(o)).unwrap();
        assert_eq!(added.class, "box");
        assert!(more.statics.contains(&Fact::new("box-of", &[&added.name, "oats"])));
        assert!(more.grounded().is_ok());
        let fewer = apply(&more, &Edit::RemoveObject { object: added.name.clone() }).unwrap();
        assert!(!fewer.statics.iter().any(|f| f.args.contains(&added.name)));
        assert_eq!(fewer.objects, w.objects);
    }

    #[test]
    fn a_home_task_about_one_object_follows_the_objects_there_are() {
        let w = World::generate(WorldKind::Home, 0);
        let files = |w: &World| -> Vec<String> {
            let living = w.responsibilities("living").unwrap();
            living.tasks.iter().filter(|(t, _)| t.id == "file").map(|(t, _)| t.to_string()).collect()
        };
        let stationery: Vec<String> =
            w.objects.iter().filter(|o| o.class == "stationery").map(|o| o.name.clone()).collect();
        assert_eq!(files(&w).len(), stationery.len());
        let more = apply(&w, &edit("addo:stationery:desk")).unwrap();
        assert_eq!(files(&more).len(), stationery.len() + 1);
        // With none left, `file` is no longer a task, and the rest still sum to 1.
        let none = stationery
            .iter()
            .fold(w.clone(), |w, o| apply(&w, &Edit::RemoveObject { object: o.clone() }).unwrap());
        assert!(files(&none).is_empty());
        let living = none.responsibilities("living").unwrap();
        assert!((living.tasks.iter().map(|(_, p)| p).sum::<f64>() - 1.0).abs() < 1e-9);
        assert!(none.task("living", "file", &[stationery[0].clone()]).is_err());
    }

    #[test]
    fn robots_start_only_where_they_reach() {
        let w = restaurant();
        let err = apply(&w, &edit("mvr:cleaner:high-shelf")).unwrap_err();
        assert!(err.to_string().contains("the cleaner cannot reach `high-shelf`"), "{err}");
        assert!(apply(&w, &edit("mvr:cleaner:sink")).is_ok());
        assert!(apply(&w, &edit("mvr:robot9:sink")).unwrap_err().to_string().contains("unknown robot"));
    }
}
