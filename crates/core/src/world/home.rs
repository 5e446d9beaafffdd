//! The home: a kitchen, a living room and two or three other rooms, large enough that walking
//! costs more than handling things, and two organisers with the same capabilities and different
//! responsibilities (see `domains/home/domain.pddl` and `domains/README.md`).
//!
//! The tasks are of three kinds, as in ALFRED-style rearrangement: put one named object where it
//! belongs (`put-away apple`), clear a surface with the destination left free (`clear-sofa`), and
//! set something up from whatever objects are at hand (`prepare-breakfast`). A free destination
//! is where courtesy shows: the living-room robot clearing the sofa may leave the wrapper on the
//! armchair beside it, or carry it to the kitchen's bin, where the kitchen robot's
//! `dispose-trash` wants it.

use crate::world::fact::Fact;
use crate::world::gen::{metres, pick, rng, take, wall_slots};
use crate::world::layout::{Door, Fixture, Layout, Point, Room};
use crate::world::task::{no_item_at, Responsibilities, Task};
use crate::world::{Object, Robot, World, WorldKind};
use rand::seq::SliceRandom;
use rand::Rng;

/// Fixtures of each room: (name, openable).
fn fixtures_of(room: &str, has_office: bool) -> Vec<(&'static str, bool)> {
    match room {
        "kitchen" => vec![
            ("counter", false),
            ("fridge", true),
            ("shelf", false),
            ("sink", false),
            ("bin", false),
            ("dining-table", false),
        ],
        "living-room" => {
            let mut v =
                vec![("sofa", false), ("armchair", false), ("coffee-table", false), ("bookshelf", false)];
            if !has_office {
                v.extend([("desk", false), ("drawer", true)]);
            }
            v
        }
        "office" => vec![("desk", false), ("drawer", true), ("filing-shelf", false)],
        "bedroom" => vec![("bed", false), ("nightstand", false), ("wardrobe-shelf", false)],
        "bathroom" => vec![("bath-shelf", false), ("hamper", false)],
        other => unreachable!("no fixtures for {other}"),
    }
}

/// Object classes: (type, names).
const OBJECTS: [(&str, &[&str]); 6] = [
    ("food", &["apple", "bread", "cheese", "milk"]),
    ("dishware", &["mug1", "mug2", "plate1", "plate2"]),
    ("trash", &["wrapper", "can", "tissue"]),
    ("pillow", &["pillow1", "pillow2", "pillow3"]),
    ("stationery", &["pen", "notebook", "book"]),
    ("gadget", &["remote", "phone"]),
];

fn layout(seed: u64) -> (Layout, Vec<Vec<(&'static str, bool)>>) {
    let r = &mut rng(seed, 1);
    // Rooms on a 3 x 2 grid of columns and rows; kitchen and living room side by side on top.
    // Rooms of ProcTHOR's sizes (4.5-6.5 m), so that crossing one takes longer than a pick.
    let widths: Vec<f64> = (0..3).map(|_| metres(r, 4.5, 6.5)).collect();
    let heights: Vec<f64> = (0..2).map(|_| metres(r, 4.0, 5.5)).collect();
    let mut extra = vec!["office", "bedroom", "bathroom"];
    extra.shuffle(r);
    extra.truncate(r.random_range(2..=3));
    let mut cells: Vec<(&str, usize, usize)> = vec![("kitchen", 0, 0), ("living-room", 1, 0)];
    let mut free: Vec<(usize, usize)> = vec![(2, 0), (0, 1), (1, 1), (2, 1)];
    for name in &extra {
        // Each extra room next to one already placed, so the home is connected.
        let adjacent: Vec<(usize, usize)> = free
            .iter()
            .copied()
            .filter(|&(c, w)| cells.iter().any(|&(_, c2, w2)| c.abs_diff(c2) + w.abs_diff(w2) == 1))
            .collect();
        let cell = *pick(r, &adjacent);
        free.retain(|&f| f != cell);
        cells.push((name, cell.0, cell.1));
    }
    let x = |c: usize| widths[..c].iter().sum::<f64>();
    let y = |w: usize| heights[..w].iter().sum::<f64>();
    let rooms: Vec<Room> = cells
        .iter()
        .map(|&(name, c, w)| Room {
            name: name.into(),
            min: Point { x: x(c), y: y(w) },
            max: Point { x: x(c) + widths[c], y: y(w) + heights[w] },
        })
        .collect();
    // A door between every pair of side-by-side rooms that the spanning order connected, and
    // always between kitchen and living room.
    let mut doors = Vec::new();
    for i in 0..cells.len() {
        for j in 0..i {
            let ((_, ci, wi), (_, cj, wj)) = (cells[i], cells[j]);
            if ci.abs_diff(cj) + wi.abs_diff(wj) != 1 {
                continue;
            }
            let (a, b) = (&rooms[i], &rooms[j]);
            if wi == wj {
                let wall = if ci > cj { a.min.x } else { a.max.x };
                let (lo, hi) = (a.min.y.max(b.min.y), a.max.y.min(b.max.y));
                let d = metres(r, lo + 0.5, hi - 1.5);
                doors.push(Door { a: Point { x: wall, y: d }, b: Point { x: wall, y: d + 1.0 } });
            } else {
                let wall = if wi > wj { a.min.y } else { a.max.y };
                let (lo, hi) = (a.min.x.max(b.min.x), a.max.x.min(b.max.x));
                let d = metres(r, lo + 0.5, hi - 1.5);
                doors.push(Door { a: Point { x: d, y: wall }, b: Point { x: d + 1.0, y: wall } });
            }
        }
    }
    let has_office = extra.contains(&"office");
    let mut fixtures = Vec::new();
    let mut specs = Vec::new();
    for (ri, room) in rooms.iter().enumerate() {
        let door_points: Vec<Point> =
            doors.iter().map(|d| Point { x: (d.a.x + d.b.x) / 2.0, y: (d.a.y + d.b.y) / 2.0 }).collect();
        let list = fixtures_of(&room.name, has_office);
        // As far apart as the room allows.
        let mut slots = [1.4, 1.2, 1.0, 0.8, 0.6]
            .iter()
            .map(|&spacing| wall_slots(room, spacing, &door_points))
            .find(|s| s.len() >= list.len())
            .expect("every room has room for its fixtures at 0.6 m spacing");
        for &(name, _) in &list {
            let pos = take(r, &mut slots);
            fixtures.push(Fixture { name: name.into(), class: name.into(), room: ri, pos, high: false });
        }
        specs.push(list);
    }
    (Layout { rooms, doors, fixtures }, specs)
}

/// The two organisers; both reach every fixture.
pub(crate) fn robots(layout: &Layout) -> Vec<Robot> {
    let all: Vec<String> = layout.fixtures.iter().map(|f| f.name.clone()).collect();
    vec![
        Robot {
            id: "kitchen".into(),
            description: "kitchen organiser: counters, food, dishes and trash".into(),
            reach: all.clone(),
            capabilities: vec![],
        },
        Robot {
            id: "living".into(),
            description: "living-room organiser: sofa, coffee table, desk and stationery".into(),
            reach: all,
            capabilities: vec![],
        },
    ]
}

/// Fixtures with a door to open: the fridge and the drawer.
pub(crate) fn openable(class: &str) -> bool {
    matches!(class, "fridge" | "drawer")
}

/// The static facts: which fixtures open.
pub(crate) fn statics(layout: &Layout) -> Vec<Fact> {
    layout.fixtures.iter().filter(|f| openable(&f.class)).map(|f| Fact::new("openable", &[&f.name])).collect()
}

/// Draws the home for `seed`.
pub fn generate(seed: u64) -> World {
    let (layout, specs) = layout(seed);
    let r = &mut rng(seed, 2);
    let robots = robots(&layout);
    let statics = statics(&layout);
    // Objects: a random subset of each class, strewn on open surfaces (food maybe in the fridge).
    let surfaces: Vec<&str> = layout
        .fixtures
        .iter()
        .zip(specs.iter().flatten())
        .filter(|(f, (_, openable))| !openable && f.name != "bin")
        .map(|(f, _)| f.name.as_str())
        .collect();
    let mut objects = Vec::new();
    let mut init = Vec::new();
    for (class, names) in OBJECTS {
        let n = r.random_range(2..=names.len());
        for name in &names[..n] {
            objects.push(Object { name: name.to_string(), class: class.into() });
            let at = if class == "food" && r.random_bool(0.3) { "fridge" } else { *pick(r, &surfaces) };
            init.push(Fact::new("at", &[name, at]));
        }
    }
    for robot in &robots {
        let start = if robot.id == "kitchen" { "counter" } else { "sofa" };
        init.push(Fact::new("robot-at", &[&robot.id, start]));
        init.push(Fact::new("hand-free", &[&robot.id]));
    }
    let responsibilities = responsibilities(&objects);
    World::assemble(WorldKind::Home, seed, layout, robots, objects, vec![], statics, init, responsibilities)
}

/// The two robots' responsibilities over this home's `objects`: a task about one object
/// (`put-away`, `shelve`, `file`) has one form per object of its class, sharing its weight.
/// Five kinds each, as few as cover a robot's part of the home: the anticipatory cost is the
/// expected cost of one next task, so a courtesy pays when the task it helps is likely — spread
/// over more kinds (we measured six each, with `clear-dining-table` and `arrange-pillows`), each
/// weighs less, and courteous planning gained 5.2% on myopic instead of 6.2% (seeds 5000-5019).
pub(crate) fn responsibilities(objects: &[Object]) -> Vec<Responsibilities> {
    // (id, weight, one form per object for a task about one object).
    type Kind = (&'static str, f64, Option<Vec<Vec<String>>>);
    let of = |class: &str| -> Vec<Vec<String>> {
        objects.iter().filter(|o| o.class == class).map(|o| vec![o.name.clone()]).collect()
    };
    // A task about one object of a class the home has none of (all removed on the page) is
    // not among the robot's tasks; the rest share its weight.
    let kinds = |list: Vec<Kind>| -> Vec<(&'static str, f64, Vec<Vec<String>>)> {
        list.into_iter()
            .filter(|(_, _, forms)| forms.as_ref().is_none_or(|f| !f.is_empty()))
            .map(|(id, w, forms)| (id, w, forms.unwrap_or_default()))
            .collect()
    };
    let kitchen = kinds(vec![
        ("clear-counter", 0.2, None),
        ("put-away", 0.2, Some(of("food"))),
        ("shelve", 0.15, Some(of("dishware"))),
        ("dispose-trash", 0.25, None),
        ("prepare-breakfast", 0.2, None),
    ]);
    let living = kinds(vec![
        ("clear-sofa", 0.25, None),
        ("clear-coffee-table", 0.15, None),
        ("file", 0.2, Some(of("stationery"))),
        ("set-up-desk", 0.2, None),
        ("have-snack", 0.2, None),
    ]);
    vec![Responsibilities::new("kitchen", &kitchen), Responsibilities::new("living", &living)]
}

/// The goal of a home task, written out over this world's objects; every goal also asks the
/// acting robot's hand to be free (and containers it uses to be closed again).
pub fn goal(world: &World, task: &Task) -> String {
    let of =
        |class: &'static str| world.objects.iter().filter(move |o| o.class == class).map(|o| o.name.as_str());
    // A surface to clear, one universal per class of item (a generated home has at most four
    // of each): see `no_item_at`.
    let off = |surface: &str, except: Option<&str>| {
        let classes = OBJECTS.iter().map(|(c, _)| *c).filter(|&c| Some(c) != except);
        no_item_at(classes.map(|c| (c, None)), &[surface])
    };
    // Tasks about one object always carry it (`Responsibilities::new` gives one form each).
    let arg = || task.args.first().map(String::as_str).unwrap_or("?");
    let some_on = |classes: [&str; 2], surface: &str| {
        classes.map(|c| format!("(exists (?x - {c}) (at ?x {surface}))")).to_vec()
    };
    let lits: Vec<String> = match task.id.as_str() {
        // Free destinations: only where things must not be.
        "clear-counter" => off("counter", None),
        "clear-coffee-table" => off("coffee-table", None),
        // Pillows belong on the sofa.
        "clear-sofa" => off("sofa", Some("pillow")),
        // One named object where it belongs.
        "put-away" => vec![format!("(at {} fridge)", arg()), "(not (open fridge))".into()],
        "shelve" => vec![format!("(at {} shelf)", arg())],
        "file" => vec![format!("(at {} drawer)", arg()), "(not (open drawer))".into()],
        // A class where it belongs.
        "dispose-trash" => of("trash").map(|o| format!("(at {o} bin)")).collect(),
        // Setting up from whatever is at hand: these undo others' tidying, so the home never
        // settles for good.
        "prepare-breakfast" => some_on(["food", "dishware"], "dining-table"),
        "set-up-desk" => some_on(["stationery", "dishware"], "desk"),
        "have-snack" => some_on(["food", "dishware"], "coffee-table"),
        other => unreachable!("home task `{other}` has no goal"),
    };
    format!("(and {} (hand-free {}))", lits.join(" "), task.robot)
}
