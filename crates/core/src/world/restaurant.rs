//! The restaurant: a kitchen and a dining room joined by one door, a Cook, a Server and a
//! Cleaner with distinct capabilities (see `domains/restaurant/domain.pddl`).

use crate::world::fact::Fact;
use crate::world::gen::{interior_points, metres, pick, rng, take, wall_slots};
use crate::world::layout::{Door, Fixture, Layout, Point, Room};
use crate::world::task::{no_item_at, Responsibilities, Task};
use crate::world::{Object, Robot, World, WorldKind};
use courtesy_planner::{FactId, Grounded, State};
use rand::Rng;

/// Kitchen fixtures placed along the kitchen walls: (name, high).
const KITCHEN: [(&str, bool); 7] = [
    ("stove", false),
    ("sink", false),
    ("rack", false),
    ("counter", false),
    ("high-shelf", true),
    ("pantry", true),
    ("fridge", false),
];

/// Foods, and whether they must be cooked.
const FOODS: [(&str, bool); 5] =
    [("pasta", true), ("oats", true), ("sauce", false), ("milk", false), ("coffee", false)];

/// The foods' names.
pub(crate) const FOOD_NAMES: [&str; 5] = ["pasta", "oats", "sauce", "milk", "coffee"];

fn layout(seed: u64) -> Layout {
    let r = &mut rng(seed, 1);
    let (kw, kd) = (metres(r, 5.5, 7.0), metres(r, 7.0, 9.0));
    let (dw, dd) = (metres(r, 4.0, 6.0), metres(r, 5.0, 7.0));
    let door_y = metres(r, 0.5, kd.min(dd) - 2.5);
    let kitchen = Room { name: "kitchen".into(), min: Point { x: 0.0, y: 0.0 }, max: Point { x: kw, y: kd } };
    let dining =
        Room { name: "dining-room".into(), min: Point { x: kw, y: 0.0 }, max: Point { x: kw + dw, y: dd } };
    let door = Door { a: Point { x: kw, y: door_y }, b: Point { x: kw, y: door_y + 2.0 } };
    let door_mid = Point { x: kw, y: door_y + 1.0 };
    let mut fixtures = Vec::new();
    let fixture = |name: &str, class: &str, room: usize, pos: Point, high: bool| Fixture {
        name: name.into(),
        class: class.into(),
        room,
        pos,
        high,
    };
    // The pass sits by the door on the kitchen side; the bussing cart just inside the dining room.
    let pass = Point { x: kw - 0.5, y: door_y + 1.0 };
    let cart_y = if door_y + 2.6 < dd - 0.5 { door_y + 2.6 } else { (door_y - 0.6).max(0.5) };
    let cart = Point { x: kw + 0.5, y: cart_y };
    let mut slots = wall_slots(&kitchen, 1.0, &[door_mid, pass]);
    for (name, high) in KITCHEN {
        let pos = take(r, &mut slots);
        fixtures.push(fixture(name, name, 0, pos, high));
    }
    fixtures.push(fixture("pass", "pass", 0, pass, false));
    fixtures.push(fixture("cart", "bussing-cart", 1, cart, false));
    let mut spots = interior_points(&dining, 1.5);
    spots.retain(|p| (p.x - cart.x).hypot(p.y - cart.y) > 1.0);
    let tables = r.random_range(2..=3.min(spots.len()).max(2));
    for i in 0..tables {
        let pos = take(r, &mut spots);
        fixtures.push(fixture(&format!("table{}", i + 1), "dining-table", 1, pos, false));
    }
    Layout { rooms: vec![kitchen, dining], doors: vec![door], fixtures }
}

/// The three robots, whose reach follows from the fixtures' classes and heights.
pub(crate) fn robots(layout: &Layout) -> Vec<Robot> {
    let names = |keep: &dyn Fn(&Fixture) -> bool| {
        layout.fixtures.iter().filter(|f| keep(f)).map(|f| f.name.clone()).collect()
    };
    vec![
        Robot {
            id: "cook".into(),
            description: "tall and heat-proof: the only one who reaches the stove and cooks".into(),
            reach: names(&|f| f.class != "dining-table"),
            capabilities: vec!["can-cook".into()],
        },
        Robot {
            id: "server".into(),
            description: "tall: the only one who reaches the dining tables and restocks food".into(),
            reach: names(&|f| f.class != "stove"),
            capabilities: vec!["can-restock".into()],
        },
        Robot {
            id: "cleaner".into(),
            description: "short, with a scrubber: the only one who washes; cannot reach high places".into(),
            reach: names(&|f| !f.high && f.class != "stove" && f.class != "dining-table"),
            capabilities: vec!["can-wash".into()],
        },
    ]
}

/// Draws the restaurant for `seed`.
pub fn generate(seed: u64) -> World {
    let layout = layout(seed);
    let robots = robots(&layout);
    let r = &mut rng(seed, 2);
    let tables: Vec<String> =
        layout.fixtures.iter().filter(|f| f.class == "dining-table").map(|f| f.name.clone()).collect();
    let mut objects = Vec::new();
    let mut add = |class: &str, n: usize, prefix: &str| -> Vec<String> {
        (1..=n)
            .map(|i| {
                let name = format!("{prefix}{i}");
                objects.push(Object { name: name.clone(), class: class.into() });
                name
            })
            .collect()
    };
    let pans = add("pan", r.random_range(2..=3), "pan");
    let bowls = add("bowl", r.random_range(3..=4), "bowl");
    let mugs = add("mug", r.random_range(2..=3), "mug");
    let mut boxes: Vec<(String, &str)> = Vec::new();
    // A box holds one serving and every make-* task pours at least one, so the foods the
    // tasks use come in two or three boxes (the Server restocks them all at once).
    for (food, _) in FOODS {
        let n = if food == "milk" { 1 } else { r.random_range(2..=3) };
        for name in add("box", n, &format!("{food}-box")) {
            boxes.push((name, food));
        }
    }

    let box_of: Vec<(String, String)> = boxes.iter().map(|(b, f)| (b.clone(), f.to_string())).collect();
    let statics = statics(&layout, &robots, &box_of);

    // Initial state: enough clean cookware within everyone's reach that every task can start;
    // the rest scattered, some of it dirty, some boxes empty, perhaps a pan left on the stove.
    let mut init = Vec::new();
    let mut stove_taken = false;
    let place = |init: &mut Vec<Fact>, item: &str, at: &str| {
        init.push(Fact::new("at", &[item, at]));
        if at == "stove" {
            init.push(Fact::new("occupied", &["stove"]));
        }
    };
    for (i, p) in pans.iter().enumerate() {
        let mut spots = vec!["rack", "counter", "high-shelf", "sink"];
        if !stove_taken {
            spots.push("stove");
        }
        let at = if i == 0 { "rack" } else { *pick(r, &spots) };
        stove_taken |= at == "stove";
        place(&mut init, p, at);
        if i > 0 && r.random_bool(0.4) {
            init.push(Fact::new("dirty", &[p]));
        }
    }
    for (i, d) in bowls.iter().chain(&mugs).enumerate() {
        let is_first = i < 2 || d == &mugs[0];
        let mut spots: Vec<&str> = vec!["rack", "counter", "high-shelf", "cart", "sink"];
        spots.extend(tables.iter().map(String::as_str));
        let at = if is_first { *pick(r, &["rack", "counter"]) } else { *pick(r, &spots) };
        place(&mut init, d, at);
        if !is_first && (tables.iter().any(|t| t == at) || r.random_bool(0.35)) {
            init.push(Fact::new("dirty", &[d]));
        }
    }
    let mut stocked: Vec<&str> = Vec::new();
    for (b, food) in &boxes {
        let first = !stocked.contains(food);
        stocked.push(food);
        let at = if first { "pantry" } else { *pick(r, &["pantry", "high-shelf", "counter"]) };
        place(&mut init, b, at);
        if !first && r.random_bool(0.3) {
            init.push(Fact::new("empty", &[b]));
        }
    }
    for robot in &robots {
        let at = pick(r, &robot.reach);
        init.push(Fact::new("robot-at", &[&robot.id, at]));
        init.push(Fact::new("hand-free", &[&robot.id]));
    }

    let symbols = FOODS.iter().map(|(f, _)| (f.to_string(), "food".to_string())).collect();
    let responsibilities = responsibilities(&layout);
    World::assemble(
        WorldKind::Restaurant,
        seed,
        layout,
        robots,
        objects,
        symbols,
        statics,
        init,
        responsibilities,
    )
}

/// The static facts: fixture roles, which foods need cooking, which box holds which food, and
/// the robots' capabilities and reach.
pub(crate) fn statics(layout: &Layout, robots: &[Robot], box_of: &[(String, String)]) -> Vec<Fact> {
    let mut statics = vec![
        Fact::new("stove", &["stove"]),
        Fact::new("slot", &["stove"]),
        Fact::new("sink", &["sink"]),
        Fact::new("pantry", &["pantry"]),
    ];
    statics.extend(
        layout.fixtures.iter().filter(|f| f.class == "dining-table").map(|f| Fact::new("dining", &[&f.name])),
    );
    for (food, cooked) in FOODS {
        if cooked {
            statics.push(Fact::new("needs-cooking", &[food]));
        }
    }
    statics.extend(box_of.iter().map(|(b, f)| Fact::new("box-of", &[b, f])));
    for robot in robots {
        statics.extend(robot.capabilities.iter().map(|c| Fact::new(c, &[&robot.id])));
        statics.extend(robot.reach.iter().map(|l| Fact::new("can-reach", &[&robot.id, l])));
    }
    statics
}

/// Each robot's responsibilities; the Server's name the dining tables.
pub(crate) fn responsibilities(layout: &Layout) -> Vec<Responsibilities> {
    let tables: Vec<String> =
        layout.fixtures.iter().filter(|f| f.class == "dining-table").map(|f| f.name.clone()).collect();
    let one = |v: &[String]| v.iter().map(|x| vec![x.clone()]).collect::<Vec<_>>();
    let foods: Vec<String> = FOODS.iter().map(|(f, _)| f.to_string()).collect();
    let kinds: Vec<String> = ["pan", "bowl", "mug"].iter().map(|s| s.to_string()).collect();
    vec![
        Responsibilities::new(
            "cook",
            &[("make-pasta", 0.4, vec![]), ("make-oats", 0.35, vec![]), ("make-coffee", 0.25, vec![])],
        ),
        Responsibilities::new(
            "server",
            &[
                ("serve-food", 0.3, one(&tables)),
                ("serve-coffee", 0.2, one(&tables)),
                ("restock-food", 0.25, one(&foods)),
                ("clear-table", 0.25, one(&tables)),
            ],
        ),
        Responsibilities::new(
            "cleaner",
            &[("clean-item", 0.5, one(&kinds)), ("clear-containers", 0.5, vec![])],
        ),
    ]
}

/// Whether `food` must be cooked before it is served.
pub(crate) fn needs_cooking(food: &str) -> Option<bool> {
    FOODS.iter().find(|(f, _)| *f == food).map(|(_, c)| *c)
}

/// The goal of a restaurant task; every goal also asks the acting robot's hand to be free.
pub fn goal(world: &World, task: &Task) -> String {
    let arg = |i: usize| task.args.get(i).map(String::as_str).unwrap_or("");
    let body = match task.id.as_str() {
        "make-pasta" => "(exists (?d - bowl) (and (contains ?d pasta) (contains ?d sauce)))".to_string(),
        "make-oats" => "(exists (?p - pan) (and (contains ?p oats) (cooked ?p)))".to_string(),
        "make-coffee" => "(exists (?m - mug) (contains ?m coffee))".to_string(),
        "serve-food" => {
            format!(
                "(exists (?d - dish) (and (at ?d {}) (or (contains ?d pasta) (contains ?d oats))))",
                arg(0)
            )
        }
        "serve-coffee" => format!("(exists (?m - mug) (and (at ?m {}) (contains ?m coffee)))", arg(0)),
        "restock-food" => {
            let parts: Vec<String> = world
                .statics
                .iter()
                .filter(|f| f.predicate == "box-of" && f.args[1] == arg(0))
                .map(|f| format!("(not (empty {b})) (at {b} pantry)", b = f.args[0]))
                .collect();
            format!("(and {})", parts.join(" "))
        }
        "clear-table" => nothing_at(&[arg(0)]),
        "clean-item" => format!("(forall (?x - {}) (not (dirty ?x)))", arg(0)),
        "clear-containers" => nothing_at(&["sink", "cart"]),
        other => unreachable!("restaurant task `{other}` has no goal"),
    };
    format!("(and {body} (hand-free {}))", task.robot)
}

/// No item at any of `places`: one universal each for the pans, the bowls, the mugs and each
/// food's boxes (see [`no_item_at`]).
fn nothing_at(places: &[&str]) -> String {
    let classes = ["pan", "bowl", "mug"].map(|c| (c, None));
    let boxes = FOODS.map(|(f, _)| ("box", Some(format!("(box-of ?i {f})"))));
    format!("(and {})", no_item_at(classes.into_iter().chain(boxes), places).join(" "))
}

/// What the restaurant does after each task, with no robot acting: the diners eat what was
/// served. Every dish on a dining table that holds food is emptied and left dirty there, until
/// someone clears the table. So a `serve-*` task is real work each time it is drawn. (The lab's
/// own restaurant carries only places and dirty/empty flags from one task to the next.)
///
/// Returns the state the next task starts from and, for people, one line per dish eaten from.
pub(crate) fn diners_eat(world: &World, g: &Grounded, state: &State) -> (State, Vec<String>) {
    let on_a_table = |item: &str| {
        world
            .layout
            .fixtures
            .iter()
            .filter(|f| f.class == "dining-table")
            .any(|f| g.fact(&format!("(at {item} {})", f.name)).is_some_and(|id| state.has(id)))
    };
    empty_out(world, g, state, &on_a_table, "eaten")
}

/// What a `make-*` task starts with: food made earlier and not served has not kept, and is
/// thrown out (its pan, bowl or mug emptied and dirty where it stands). Food made keeps until
/// then, so the Server can serve what the Cook made (and the Cook's courtesy is to leave it
/// where the Server reaches it, the paper's Fig. 5), while every `make-*` is real work.
pub(crate) fn fresh_order(world: &World, g: &Grounded, state: &State, task: &Task) -> (State, Vec<String>) {
    if !task.id.starts_with("make-") {
        return (state.clone(), Vec::new());
    }
    empty_out(world, g, state, &|_| true, "thrown out")
}

/// `state` with every item that `which` picks and that holds food emptied and dirty; a line
/// for each, saying the food was `what`.
fn empty_out(
    world: &World,
    g: &Grounded,
    state: &State,
    which: &dyn Fn(&str) -> bool,
    what: &str,
) -> (State, Vec<String>) {
    let mut next = state.clone();
    let mut lines = Vec::new();
    for item in world.objects.iter().filter(|o| o.class != "box") {
        let held: Vec<(&str, FactId)> = FOOD_NAMES
            .iter()
            .filter_map(|f| g.fact(&format!("(contains {} {f})", item.name)).map(|id| (*f, id)))
            .filter(|(_, id)| state.has(*id))
            .collect();
        if held.is_empty() || !which(&item.name) {
            continue;
        }
        for (_, id) in &held {
            next.remove(*id);
        }
        if let Some(id) = g.fact(&format!("(cooked {})", item.name)) {
            next.remove(id);
        }
        // Every item that can hold food can also be dirty: cooking dirties a pan, and a dish
        // taken from a dining table is dirty (the domain's `pick`), so the fact is grounded.
        if let Some(id) = g.fact(&format!("(dirty {})", item.name)) {
            next.insert(id);
        }
        let foods: Vec<&str> = held.iter().map(|(f, _)| *f).collect();
        lines.push(format!("{}: {} {what}, now empty and dirty", item.name, foods.join(" and ")));
    }
    (next, lines)
}
