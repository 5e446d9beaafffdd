//! The worlds: many distinct layouts from seeds, every task solvable where a sequence starts,
//! PDDL export equivalent to the direct grounding, reproducible sequences.

use courtesy_core::planning::plan_task;
use courtesy_core::{draw_sequence, simulate, Myopic, Task, World, WorldKind};
use courtesy_pddl::{parse_domain, parse_problem, Source};
use courtesy_planner::{Grounded, State};
use std::collections::HashSet;

const KINDS: [WorldKind; 2] = [WorldKind::Restaurant, WorldKind::Home];

#[test]
fn a_thousand_seeds_give_a_thousand_different_worlds() {
    for kind in KINDS {
        let mut seen = HashSet::new();
        for seed in 0..1000 {
            let w = World::generate(kind, seed);
            let signature = format!("{:?}{:?}{:?}", w.layout, w.init, w.objects);
            assert!(seen.insert(signature), "{} seed {seed} repeats an earlier world", kind.name());
        }
    }
}

/// The shortest walk from `a` to `b` through some door (sampled every 5 cm), in metres.
fn via_a_door(
    w: &World,
    a: courtesy_core::world::layout::Point,
    b: courtesy_core::world::layout::Point,
) -> f64 {
    let mut best = f64::INFINITY;
    for d in &w.layout.doors {
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let (x, y) = (d.a.x + t * (d.b.x - d.a.x), d.a.y + t * (d.b.y - d.a.y));
            best = best.min((a.x - x).hypot(a.y - y) + (x - b.x).hypot(y - b.y));
        }
    }
    best
}

#[test]
fn walking_times_are_symmetric_and_go_around_walls() {
    // Paths run between 25 cm grid cells, so they may be up to half a cell diagonal shorter at
    // each end than between the fixtures' exact points.
    let slack = 0.36;
    for kind in KINDS {
        for seed in 0..50 {
            let w = World::generate(kind, seed);
            let f = &w.layout.fixtures;
            for i in 0..f.len() {
                for j in 0..f.len() {
                    let metres = w.travel[i][j] as f64 / 10.0;
                    assert!(w.travel[i][j].abs_diff(w.travel[j][i]) <= 1, "asymmetric");
                    let straight = (f[i].pos.x - f[j].pos.x).hypot(f[i].pos.y - f[j].pos.y);
                    let bound =
                        if f[i].room == f[j].room { straight } else { via_a_door(&w, f[i].pos, f[j].pos) };
                    assert!(
                        metres >= bound - slack,
                        "{} seed {seed}: {} -> {} is {metres} m, but at least {bound:.2} m around walls",
                        kind.name(),
                        f[i].name,
                        f[j].name
                    );
                }
            }
        }
    }
}

/// Every task of every robot with the world's initial state (all robots present, the task's
/// robot acting).
fn initial_tasks(world: &World) -> Vec<(Task, State)> {
    let init = world.initial_state(&world.robot_ids()).unwrap();
    let mut out = Vec::new();
    for resp in &world.responsibilities {
        let start = world.with_acting(&init, &resp.robot).unwrap();
        out.extend(resp.tasks.iter().map(|(task, _)| (task.clone(), start.clone())));
    }
    out
}

/// Plans every task of every robot from the initial states of 200 worlds.
fn every_task_solvable(kind: WorldKind) {
    for seed in 0..200 {
        let world = World::generate(kind, seed);
        let g = world.grounded().unwrap();
        for (task, start) in initial_tasks(&world) {
            let goal = world.goal(&task).unwrap();
            let found = plan_task(&g, &start, &goal).is_ok();
            assert!(found, "{} seed {seed}: `{task}` by {} has no plan", kind.name(), task.robot);
        }
    }
}

#[test]
fn every_restaurant_task_is_solvable_from_every_initial_state() {
    every_task_solvable(WorldKind::Restaurant);
}

#[test]
fn every_home_task_is_solvable_from_every_initial_state() {
    every_task_solvable(WorldKind::Home);
}

#[test]
fn the_exported_pddl_is_the_same_task_as_the_direct_grounding() {
    for kind in KINDS {
        for seed in [1, 2] {
            let world = World::generate(kind, seed);
            let g = world.grounded().unwrap();
            for (task, start) in initial_tasks(&world).into_iter().step_by(3) {
                let direct = plan_task(&g, &start, &world.goal(&task).unwrap()).unwrap();
                let d = parse_domain(&Source::new("domain.pddl", kind.domain_text())).unwrap();
                let text = world.problem_text(&start, &task).unwrap();
                let p = parse_problem(&Source::new("problem.pddl", text), &d).unwrap();
                let exported = Grounded::new(d, p).unwrap();
                let plan = plan_task(&exported, exported.init(), exported.goal()).unwrap();
                assert_eq!(plan.cost, direct.cost, "{} seed {seed} `{task}`", kind.name());
            }
        }
    }
}

/// Surfaces to clear are written as one `forall` per small group of items (a class; in the
/// restaurant each food's boxes), so that Fast Downward reads them (domains/README.md); grounded,
/// each must still ask exactly every item off every place named — the sofa's pillows excepted —
/// and the robot's hand free.
#[test]
fn a_surface_to_clear_asks_every_item_off_it_but_those_that_belong_there() {
    for seed in 0..20 {
        let (home, restaurant) =
            (World::generate(WorldKind::Home, seed), World::generate(WorldKind::Restaurant, seed));
        // (world, robot, task, its argument, the places it clears)
        let mut cases = vec![
            (&home, "kitchen", "clear-counter", None, vec!["counter".to_string()]),
            (&home, "living", "clear-coffee-table", None, vec!["coffee-table".into()]),
            (&home, "living", "clear-sofa", None, vec!["sofa".into()]),
            (&restaurant, "cleaner", "clear-containers", None, vec!["sink".into(), "cart".into()]),
        ];
        for t in restaurant.layout.fixtures.iter().filter(|f| f.class == "dining-table") {
            cases.push((&restaurant, "server", "clear-table", Some(t.name.clone()), vec![t.name.clone()]));
        }
        for (world, robot, id, arg, places) in cases {
            let g = world.grounded().unwrap();
            let args: Vec<String> = arg.into_iter().collect();
            let task = world.task(robot, id, &args).unwrap();
            let text = world.goal_text(&task);
            // Negations only inside the universals, never of one named object's place.
            let per_object =
                text.match_indices("(not (at ").any(|(i, m)| !text[i + m.len()..].starts_with('?'));
            assert!(text.contains("(forall (?") && !per_object, "seed {seed}: {text}");
            let goal = world.goal(&task).unwrap();
            assert_eq!(goal.alternatives.len(), 1, "seed {seed} `{task}`");
            let fact = |text: String| g.fact(&text).unwrap_or_else(|| panic!("no fact {text}"));
            let off: HashSet<_> = world
                .objects
                .iter()
                .filter(|o| !(id == "clear-sofa" && o.class == "pillow"))
                .flat_map(|o| places.iter().map(move |p| format!("(at {} {p})", o.name)))
                .map(fact)
                .collect();
            let c = &goal.alternatives[0];
            assert_eq!(c.neg.iter().copied().collect::<HashSet<_>>(), off, "seed {seed} `{task}`");
            assert_eq!(c.neg.len(), off.len(), "seed {seed} `{task}`");
            assert_eq!(c.pos, vec![fact(format!("(hand-free {robot})"))], "seed {seed} `{task}`");
        }
    }
}

#[test]
fn sequences_are_reproducible_and_the_same_for_every_policy() {
    let world = World::generate(WorldKind::Restaurant, 3);
    let robots: Vec<String> = vec!["cook".into(), "cleaner".into()];
    let a = draw_sequence(&world, &robots, 10, 11).unwrap();
    assert_eq!(a, draw_sequence(&world, &robots, 10, 11).unwrap());
    assert_ne!(a, draw_sequence(&world, &robots, 10, 12).unwrap());
    assert_eq!(a.len(), 20);
    assert_eq!(a.iter().filter(|t| t.robot == "cook").count(), 10);
    let r1 = simulate(&world, &robots, 5, &mut Myopic, 4).unwrap();
    let r2 = simulate(&world, &robots, 5, &mut Myopic, 4).unwrap();
    assert_eq!(r1.total_cost, r2.total_cost);
    assert_eq!(
        r1.steps.iter().map(|s| &s.plan).collect::<Vec<_>>(),
        r2.steps.iter().map(|s| &s.plan).collect::<Vec<_>>()
    );
}

#[test]
fn unknown_robots_and_tasks_are_named_errors() {
    let world = World::generate(WorldKind::Home, 0);
    let e = simulate(&world, &["kitchen".into(), "butler".into()], 2, &mut Myopic, 0).unwrap_err();
    assert!(
        e.to_string().contains("unknown robot `butler`") && e.to_string().contains("kitchen, living"),
        "{e}"
    );
    let e = world.task("living", "make-pasta", &[]).unwrap_err();
    assert!(e.to_string().contains("clear-sofa"), "{e}");
}
