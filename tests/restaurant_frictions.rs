//! The side effects courteous planning must later remove exist in the restaurant: objects left
//! where another robot cannot reach them cost a `help` call, and the myopic baseline leaves
//! them there. If these tests fail, the domain lost the frictions the paper is about.

use courtesy_core::planning::{plan_task, plan_with_effort, task_search_portfolio, Failure};
use courtesy_core::{simulate, Myopic, World, WorldKind};
use courtesy_pddl::{parse_domain, parse_problem};
use courtesy_planner::Grounded;
use courtesy_scenarios::{read, root};

/// The restaurant problem `fixtures/restaurant/<problem>` grounded, without `drop_present`'s
/// `(present ...)` fact if one is named.
fn fixture(problem: &str, drop_present: Option<&str>) -> Grounded {
    let domain = parse_domain(&read(&root().join("../domains/restaurant/domain.pddl"))).unwrap();
    let mut problem =
        parse_problem(&read(&root().join("fixtures/restaurant").join(problem)), &domain).unwrap();
    if let Some(robot) = drop_present {
        problem.init.retain(|a| !(a.predicate == "present" && a.to_string() == format!("(present {robot})")));
    }
    Grounded::new(domain, problem).unwrap()
}

fn fixture_plan(problem: &str, drop_present: Option<&str>) -> Option<Vec<String>> {
    let g = fixture(problem, drop_present);
    let plan = plan_task(&g, g.init(), g.goal()).ok()?;
    Some(plan.names(g.task()).into_iter().map(str::to_string).collect())
}

#[test]
fn serving_food_left_on_the_stove_needs_the_cooks_help() {
    let plan = fixture_plan("food-on-stove.pddl", None).expect("solvable with the cook present");
    assert!(plan.contains(&"(help-pick cook server pan1 stove)".to_string()), "{plan:#?}");
}

#[test]
fn robots_not_present_cannot_help() {
    // Without the cook nobody can reach the stove or cook: the server cannot serve at all.
    assert_eq!(fixture_plan("food-on-stove.pddl", Some("cook")), None);
}

/// A dead end that the delete relaxation misses (the only clean pan is on a dining table, and
/// nobody present can wash it once it is taken off): the task is proven unsolvable after the
/// first stage, by h² pair reachability, instead of every stage and the larger retry budget
/// running to their caps (about 30 s) and reporting a limit.
#[test]
fn a_dead_end_the_relaxation_misses_is_proven_unsolvable_without_the_long_searches() {
    let g = fixture("clean-pan-on-a-table-without-the-cleaner.pddl", None);
    assert_eq!(plan_task(&g, g.init(), g.goal()).unwrap_err(), Failure::Unsolvable);
    let (result, effort) = plan_with_effort(&g, g.init(), g.goal(), &task_search_portfolio());
    assert_eq!(result.unwrap_err(), Failure::Unsolvable);
    assert!(effort.expanded <= 300, "searched past the first stage: {effort:?}");
}

#[test]
fn washing_a_pan_on_the_high_shelf_needs_a_tall_robots_help() {
    let plan = fixture_plan("pan-on-high-shelf.pddl", None).expect("solvable");
    assert!(plan.iter().any(|s| s.starts_with("(help-pick") && s.ends_with("pan2 high-shelf)")), "{plan:#?}");
}

#[test]
fn the_myopic_cook_leaves_cooked_oats_in_a_dirty_pan_on_the_stove() {
    let mut checked = 0;
    for seed in 0..10 {
        let world = World::generate(WorldKind::Restaurant, seed);
        let robots = world.robot_ids();
        let task = world.task("cook", "make-oats", &[]).unwrap();
        let result = courtesy_core::run_sequence(&world, &robots, &[task], &mut Myopic, seed).unwrap();
        let step = &result.steps[0];
        assert!(!step.failed, "seed {seed}: make-oats must be solvable from the initial state");
        let Some(cook) = step.plan.iter().find(|s| s.starts_with("(cook cook ")) else { continue };
        let pan = cook.split_whitespace().nth(2).unwrap();
        assert!(
            !step.plan.iter().any(|s| s.starts_with(&format!("(pick cook {pan} stove"))),
            "seed {seed}: {:#?}",
            step.plan
        );
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} of 10 seeds cooked oats");
}

#[test]
fn the_myopic_baseline_pays_for_help_over_sequences() {
    let mut help = 0;
    for seed in 0..4 {
        let world = World::generate(WorldKind::Restaurant, seed);
        let r = simulate(&world, &world.robot_ids(), 10, &mut Myopic, seed).unwrap();
        help += r.help_calls;
    }
    assert!(help > 0, "no help call in 4 sequences of 30 tasks: the capabilities never conflict");
}
