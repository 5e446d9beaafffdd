//! What courtesy looks like in the restaurant (Sec. VI): the courteous Cook leaves things where
//! the robots present can use them; alone, it behaves exactly as the selfish Cook. Every
//! scenario is a generated world and a one-task sequence followed by a task of another robot
//! (so that the first task is not the last one, which is planned myopically).

use courtesy_core::{
    run_sequence, EstimatorKind, PolicyKind, SamplingOptions, SequenceResult, Task, World, WorldKind,
};

fn first_step(world: &World, robots: &[&str], tasks: &[Task], policy: PolicyKind) -> SequenceResult {
    let robots: Vec<String> = robots.iter().map(|r| r.to_string()).collect();
    let mut policy =
        policy.build(|| EstimatorKind::Oracle.build(world), &SamplingOptions::default()).unwrap();
    run_sequence(world, &robots, tasks, policy.as_mut(), world.seed).unwrap()
}

/// Where `item` is at the end of `plan`, if the plan places it.
fn placed_at(plan: &[String], item: &str) -> Option<String> {
    plan.iter()
        .rev()
        .find(|s| s.starts_with("(place ") && s.split_whitespace().nth(2) == Some(item))
        .map(|s| s.trim_end_matches(')').split_whitespace().nth(3).unwrap().to_string())
}

/// The pan the plan cooked in.
fn cooked_pan(plan: &[String]) -> Option<String> {
    plan.iter()
        .find(|s| s.starts_with("(cook cook "))
        .map(|s| s.split_whitespace().nth(2).unwrap().to_string())
}

const SEEDS: std::ops::Range<u64> = 0..12;

/// Where the cook leaves the pan it cooked in, under each of myopic and courteous planning.
fn pan_places(world: &World, robots: &[&str], tasks: &[Task]) -> [Option<String>; 2] {
    [PolicyKind::Myopic, PolicyKind::Courteous].map(|o| {
        let r = first_step(world, robots, tasks, o);
        let plan = &r.steps[0].plan;
        let pan = cooked_pan(plan).expect("the cook cooks");
        // A plan that never places the pan leaves it where it cooked it: on the stove.
        Some(placed_at(plan, &pan).unwrap_or_else(|| "stove".to_string()))
    })
}

#[test]
fn with_the_server_present_the_courteous_cook_moves_cooked_food_off_the_stove() {
    let mut myopic_on_stove = 0;
    for seed in SEEDS {
        let world = World::generate(WorldKind::Restaurant, seed);
        let tasks = [
            world.task("cook", "make-oats", &[]).unwrap(),
            world.task("server", "clear-table", &["table1".into()]).unwrap(),
        ];
        let [myopic, courteous] = pan_places(&world, &["cook", "server"], &tasks);
        myopic_on_stove += usize::from(myopic.as_deref() == Some("stove"));
        let server_reach = &world.robot("server").unwrap().reach;
        let at = courteous.unwrap();
        assert!(server_reach.contains(&at), "seed {seed}: the courteous cook left the oats at {at}");
    }
    assert!(
        myopic_on_stove >= 10,
        "the myopic cook left the oats on the stove in only {myopic_on_stove} of 12"
    );
}

#[test]
fn with_the_cleaner_present_the_courteous_cook_leaves_the_dirty_pan_where_the_cleaner_reaches() {
    let (mut myopic_reached, mut courteous_reached) = (0, 0);
    for seed in SEEDS {
        let world = World::generate(WorldKind::Restaurant, seed);
        let cleaner_reach = &world.robot("cleaner").unwrap().reach;
        for id in ["make-oats", "make-pasta"] {
            let tasks = [
                world.task("cook", id, &[]).unwrap(),
                world.task("cleaner", "clear-containers", &[]).unwrap(),
            ];
            let [myopic, courteous] = pan_places(&world, &["cook", "cleaner"], &tasks);
            myopic_reached += usize::from(cleaner_reach.contains(&myopic.unwrap()));
            courteous_reached += usize::from(cleaner_reach.contains(&courteous.unwrap()));
        }
    }
    // Measured when written: myopic 10 of 24 (make-oats leaves the pan on the stove), courteous 22.
    assert!(
        courteous_reached >= myopic_reached + 8,
        "the cleaner reaches the dirty pan after {courteous_reached} courteous and {myopic_reached} myopic plans of 24"
    );
}

#[test]
fn a_cook_alone_plans_the_same_courteously_as_selfishly() {
    for seed in 0..3 {
        let world = World::generate(WorldKind::Restaurant, seed);
        let tasks = courtesy_core::draw_sequence(&world, &["cook".to_string()], 6, seed).unwrap();
        let selfish = first_step(&world, &["cook"], &tasks, PolicyKind::Selfish);
        let courteous = first_step(&world, &["cook"], &tasks, PolicyKind::Courteous);
        assert_eq!(
            selfish.steps.iter().map(|s| &s.plan).collect::<Vec<_>>(),
            courteous.steps.iter().map(|s| &s.plan).collect::<Vec<_>>(),
            "seed {seed}"
        );
        assert_eq!(selfish.total_cost, courteous.total_cost);
    }
}

#[test]
fn the_last_task_of_a_sequence_is_planned_myopically() {
    let world = World::generate(WorldKind::Restaurant, 0);
    let tasks = [world.task("cook", "make-oats", &[]).unwrap()];
    let myopic = first_step(&world, &["cook", "server"], &tasks, PolicyKind::Myopic);
    let courteous = first_step(&world, &["cook", "server"], &tasks, PolicyKind::Courteous);
    assert_eq!(myopic.steps[0].plan, courteous.steps[0].plan);
}
