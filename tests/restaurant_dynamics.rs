//! The restaurant between tasks: what a task makes is eaten before the next one, so making and
//! serving are real work each time they are drawn; a robot is only asked for what needs doing;
//! and a task nobody present can do fails as unsolvable, not as a search that gave up.

use courtesy_core::planning::{plan_task, Failure};
use courtesy_core::{simulate, Myopic, SequenceResult, World, WorldKind};
use courtesy_planner::State;

const SEEDS: std::ops::Range<u64> = 0..12;

fn myopic(seed: u64, robots: &[&str], per_robot: usize) -> SequenceResult {
    let world = World::generate(WorldKind::Restaurant, seed);
    let robots: Vec<String> = robots.iter().map(|r| r.to_string()).collect();
    simulate(&world, &robots, per_robot, &mut Myopic, seed).unwrap()
}

#[test]
fn making_and_serving_cost_something_every_time_and_nothing_fails_with_everyone_present() {
    let (mut made, mut eaten) = (0, 0);
    for seed in SEEDS {
        let r = myopic(seed, &["cook", "server", "cleaner"], 10);
        for s in &r.steps {
            assert!(!s.failed, "seed {seed}, step {} ({}) failed: {:?}", s.step, s.task, s.failure);
            let produces = s.task.starts_with("make-") || s.task.starts_with("serve-");
            if produces {
                made += 1;
                assert!(s.cost > 0.0, "seed {seed}, step {}: {} cost nothing", s.step, s.task);
            }
            if s.task.starts_with("serve-") {
                assert!(
                    !s.afterwards.is_empty(),
                    "seed {seed}, step {}: nothing of {} was eaten",
                    s.step,
                    s.task
                );
            }
            eaten += s.afterwards.len();
        }
    }
    assert!(made >= 100 && eaten > 0, "{made} tasks made or served food, {eaten} dishes eaten from");
}

#[test]
fn a_task_whose_goal_holds_is_replaced_by_one_that_needs_doing() {
    let mut replaced = 0;
    for seed in SEEDS {
        let r = myopic(seed, &["cleaner"], 10);
        for s in &r.steps {
            if let Some(drawn) = &s.drawn {
                replaced += 1;
                assert_ne!(drawn, &s.task);
                assert!(
                    s.cost > 0.0 || s.failed,
                    "seed {seed}, step {}: {} replaced {drawn} but cost nothing",
                    s.step,
                    s.task
                );
            }
        }
    }
    // A Cleaner alone soon runs out of mess, so its drawn tasks often already hold.
    assert!(replaced > 0, "no task of 12 sequences of the Cleaner alone was replaced");
}

#[test]
fn failures_say_whether_the_task_is_impossible_or_the_search_gave_up() {
    // The Server alone cannot cook: every serve-food fails, and relaxed reachability proves it.
    let mut serve_food = 0;
    for seed in SEEDS {
        let r = myopic(seed, &["server"], 10);
        for s in r.steps.iter().filter(|s| s.task.starts_with("serve-food")) {
            serve_food += 1;
            assert_eq!(s.failure, Some(Failure::Unsolvable), "seed {seed}, step {}", s.step);
            assert!(s.failed && s.plan.is_empty());
        }
        for s in &r.steps {
            assert_eq!(s.failed, s.failure.is_some(), "seed {seed}, step {}", s.step);
        }
    }
    assert!(serve_food > 0);
}

#[test]
fn what_is_served_is_eaten_and_what_is_made_keeps_until_the_next_order() {
    let world = World::generate(WorldKind::Restaurant, 4);
    let g = world.grounded().unwrap();
    let robots = world.robot_ids();
    let init = world.initial_state(&robots).unwrap();
    let plan_from = |state: &State, robot: &str, id: &str, args: &[String]| {
        let task = world.task(robot, id, args).unwrap();
        let goal = world.goal(&task).unwrap();
        let start = world.start_of(&world.with_acting(state, robot).unwrap(), &task).unwrap().0;
        let plan = plan_task(&g, &start, &goal).unwrap();
        let end = plan.end_state(g.task(), &start);
        assert!(goal.holds(&end), "{task}");
        (task, goal, end)
    };
    let food = |s: &State| -> Vec<String> {
        world
            .describe(s)
            .unwrap()
            .into_iter()
            .filter(|f| f.starts_with("(contains") || f.starts_with("(cooked"))
            .collect()
    };
    let rest = |s: &State| -> Vec<String> {
        world
            .describe(s)
            .unwrap()
            .into_iter()
            .filter(|f| !f.starts_with("(contains") && !f.starts_with("(cooked") && !f.starts_with("(dirty"))
            .collect()
    };

    // Coffee served on table1 is drunk there: the mug stays, empty and dirty.
    let (serve, goal, end) = plan_from(&init, "server", "serve-coffee", &["table1".into()]);
    let (next, eaten) = world.between_tasks(&end).unwrap();
    assert!(!goal.holds(&next), "{serve}: its goal still holds after the diners drank");
    assert_eq!(eaten.len(), 1, "{eaten:?}");
    let mug = eaten[0].split(':').next().unwrap();
    let facts = world.describe(&next).unwrap();
    assert!(
        facts.contains(&format!("(dirty {mug})")) && facts.contains(&format!("(at {mug} table1)")),
        "{facts:?}"
    );
    assert_eq!(rest(&end), rest(&next));
    assert_eq!(
        world.between_tasks(&next).unwrap(),
        (next.clone(), Vec::new()),
        "eating twice is eating once"
    );

    // Oats made in the kitchen are not eaten: they keep for the Server...
    let (make, goal, made) = plan_from(&init, "cook", "make-oats", &[]);
    let (kept, eaten) = world.between_tasks(&made).unwrap();
    assert!(eaten.is_empty() && goal.holds(&kept), "{eaten:?}");
    assert!(!food(&kept).is_empty());
    let serve_food = world.task("server", "serve-food", &["table1".into()]).unwrap();
    assert_eq!(world.start_of(&kept, &serve_food).unwrap().0, kept);
    // ...until the next make-* task, which starts by throwing them out.
    let (fresh, thrown) = world.start_of(&kept, &make).unwrap();
    assert!(!goal.holds(&fresh), "{make}: its goal holds at the start of the next one");
    assert!(food(&fresh).is_empty() && !thrown.is_empty(), "{thrown:?}");
    assert!(thrown.iter().all(|t| t.ends_with("thrown out, now empty and dirty")), "{thrown:?}");
    assert_eq!(rest(&kept), rest(&fresh));
}
