//! What courtesy looks like in the restaurant (Sec. VI): the courteous Cook leaves things where
//! the robots present can use them (Fig. 1, 4 and 5); alone, it behaves exactly as the selfish
//! Cook; a Cleaner with no tasks readies the kitchen for the others (Fig. 6). Every scenario is
//! a generated world and a short sequence of given tasks, the behaviour's task first (the last
//! task is planned myopically), on 12 seeds, with the success rate measured when the test was
//! written stated beside its bound.

use courtesy_core::run::sequence::{run_sequence_with, Assignment};
use courtesy_core::world::edit::{apply_all, Edit};
use courtesy_core::{
    run_sequence, EstimatorKind, Interlude, PolicyKind, Proactive, ProactiveOptions, SamplingOptions,
    SequenceResult, Task, World, WorldKind,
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

/// The three robots of the restaurant.
const ALL_THREE: [&str; 3] = ["cook", "server", "cleaner"];

/// The whole sequence under `policy`, the tasks given as they are.
fn sequence(world: &World, robots: &[&str], tasks: &[Task], policy: PolicyKind) -> SequenceResult {
    first_step(world, robots, tasks, policy)
}

/// Fig. 1: told to make pasta, the myopic cook puts the dirty pan down wherever is nearest —
/// the high shelf or the pantry, where the short cleaner needs a tall robot's help to fetch it
/// for its next `clean-item pan` — while the courteous cook, knowing the cleaner is present,
/// leaves it where the cleaner reaches (the rack by the sink, a counter, the cart).
#[test]
fn fig1_the_courteous_cook_leaves_the_dirty_pan_where_the_cleaner_reaches_it() {
    let (mut reached, mut help) = ([0usize; 2], [0usize; 2]);
    for seed in SEEDS {
        let world = World::generate(WorldKind::Restaurant, seed);
        let cleaner_reach = &world.robot("cleaner").unwrap().reach;
        let tasks = [
            world.task("cook", "make-pasta", &[]).unwrap(),
            world.task("server", "serve-food", &["table1".into()]).unwrap(),
            world.task("cleaner", "clean-item", &["pan".into()]).unwrap(),
        ];
        for (k, policy) in [PolicyKind::Myopic, PolicyKind::Courteous].into_iter().enumerate() {
            let r = sequence(&world, &ALL_THREE, &tasks, policy);
            let plan = &r.steps[0].plan;
            let pan = cooked_pan(plan).expect("the cook cooks");
            let at = placed_at(plan, &pan).unwrap_or_else(|| "stove".to_string());
            reached[k] += usize::from(cleaner_reach.contains(&at));
            help[k] += r.steps[2].help_calls;
        }
    }
    // Measured when written, of 12: the cleaner reaches the pan after 9 myopic plans and 12
    // courteous ones, and calls for help 4 times after the myopic cook, once after the courteous
    // one (seed 2, for a pan that was dirty on the high shelf from the start).
    let [myopic, courteous] = reached;
    assert!(courteous >= 11, "the cleaner reaches the courteous cook's pan in only {courteous} of 12");
    assert!(myopic <= 10, "the myopic cook already leaves the pan in reach in {myopic} of 12");
    assert!(help[1] + 2 <= help[0], "the cleaner's help calls: {} myopic, {} courteous", help[0], help[1]);
}

/// Fig. 4 (left): a three-task sequence — the cook makes oats, the server serves them, the
/// cleaner washes the pans — in which the courteous cook's extra moves in task 1 (the pan off
/// the hot stove, where the server and then the cleaner reach it) pay off in tasks 2 and 3.
#[test]
fn fig4_a_courteous_first_task_pays_off_in_the_two_tasks_after_it() {
    let mut cheaper = 0;
    let (mut first, mut later, mut help_later) = ([0.0f64; 2], [0.0f64; 2], [0usize; 2]);
    for seed in SEEDS {
        let world = World::generate(WorldKind::Restaurant, seed);
        let tasks = [
            world.task("cook", "make-oats", &[]).unwrap(),
            world.task("server", "serve-food", &["table1".into()]).unwrap(),
            world.task("cleaner", "clean-item", &["pan".into()]).unwrap(),
        ];
        let runs =
            [PolicyKind::Myopic, PolicyKind::Courteous].map(|p| sequence(&world, &ALL_THREE, &tasks, p));
        cheaper += usize::from(runs[1].total_cost < runs[0].total_cost);
        for (k, r) in runs.iter().enumerate() {
            first[k] += r.steps[0].cost;
            later[k] += r.steps[1].cost + r.steps[2].cost;
            help_later[k] += r.steps[1].help_calls + r.steps[2].help_calls;
        }
    }
    // Measured when written, over 12 sequences: courteous cheaper on 11; task 1 cost the
    // courteous cook 324 s against 256 s, tasks 2 and 3 then cost 635 s against 1848 s, with
    // 2 help calls against 15.
    assert!(cheaper >= 10, "the courteous sequence is cheaper in only {cheaper} of 12");
    assert!(first[1] > first[0], "the courtesy costs the cook nothing: {first:?}");
    assert!(later[1] * 2.0 < later[0], "tasks 2 and 3 cost {later:?} (myopic, courteous)");
    assert!(help_later[1] * 3 <= help_later[0], "help calls in tasks 2 and 3: {help_later:?}");
}

/// Fig. 6: a Cleaner with no task of its own, given 100 s between the Cook's and Server's
/// tasks, washes the dirty pans waiting at the sink, so the Cook's next `make-oats` needs no
/// one's help. Every restaurant here starts with all its pans dirty at the sink; the server
/// clears a table, the cleaner may act, then the cook makes oats. Against the same sequence
/// with the cleaner present but idle (it can still be called to wash, at the help cost).
#[test]
fn fig6_the_proactive_cleaner_washes_what_waits_at_the_sink() {
    let (mut washed_at_sink, mut cook_cheaper) = (0, 0);
    let mut cook_cost = [0.0f64; 2];
    for seed in SEEDS {
        let world = pans_dirty_at_the_sink(&World::generate(WorldKind::Restaurant, seed));
        let present: Vec<String> = ALL_THREE.iter().map(|r| r.to_string()).collect();
        let tasks = [
            world.task("server", "clear-table", &["table1".into()]).unwrap(),
            world.task("cook", "make-oats", &[]).unwrap(),
        ];
        let serves = vec!["cook".to_string(), "server".to_string()];
        let options = ProactiveOptions { every: 1, ..ProactiveOptions::default() };
        let oracle = EstimatorKind::Oracle.build(&world).unwrap();
        let mut helper = Proactive::new(&world, "cleaner", &serves, oracle, options, seed).unwrap();
        let [idle, proactive] = [None, Some(&mut helper as &mut dyn Interlude)].map(|interlude| {
            let mut myopic = PolicyKind::Myopic
                .build(|| EstimatorKind::Oracle.build(&world), &SamplingOptions::default())
                .unwrap();
            let (seed, given) = (world.seed, Assignment::AsGiven);
            run_sequence_with(&world, &present, &tasks, myopic.as_mut(), seed, given, interlude).unwrap()
        });
        let pans: Vec<&str> =
            world.objects.iter().filter(|o| o.class == "pan").map(|o| o.name.as_str()).collect();
        let washes_a_pan = proactive.interludes.iter().flat_map(|i| &i.plan).any(|s| {
            let words: Vec<&str> = s.trim_matches(['(', ')']).split_whitespace().collect();
            words[..2] == ["wash", "cleaner"] && pans.contains(&words[2]) && words[3] == "sink"
        });
        washed_at_sink += usize::from(washes_a_pan);
        cook_cheaper += usize::from(proactive.steps[1].cost < idle.steps[1].cost);
        cook_cost[0] += idle.steps[1].cost;
        cook_cost[1] += proactive.steps[1].cost;
    }
    // Measured when written, of 12: the cleaner washes a pan at the sink in 11 (in the other it
    // moves one to the rack), and the cook's make-oats is cheaper after it in all 12 (371 s in
    // all against 1518 s with the cleaner idle).
    assert!(washed_at_sink >= 10, "the proactive cleaner washed a pan at the sink in {washed_at_sink} of 12");
    assert!(
        cook_cheaper >= 10,
        "the cook's next task was cheaper in only {cook_cheaper} of 12: {cook_cost:?}"
    );
}

/// `world` with every pan dirty and at the sink.
fn pans_dirty_at_the_sink(world: &World) -> World {
    let edits: Vec<Edit> = world
        .objects
        .iter()
        .filter(|o| o.class == "pan")
        .flat_map(|o| {
            [
                Edit::MoveObject { object: o.name.clone(), to: "sink".into() },
                Edit::SetState { object: o.name.clone(), state: "dirty".into(), on: true },
            ]
        })
        .collect();
    apply_all(world, &edits).unwrap_or_else(|(i, e)| panic!("seed {}: edit {i}: {e}", world.seed))
}
