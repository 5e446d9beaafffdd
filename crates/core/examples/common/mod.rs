//! What the sampling probes share: the steps of myopic three-robot restaurant sequences.

use courtesy_core::planning::plan_task;
use courtesy_core::{draw_sequence, World, WorldKind};
use courtesy_planner::{Goal, Grounded, Plan, State};

/// The first seed and the number of sequences, from the command line (defaults 20000 and 2).
pub fn seeds() -> std::ops::Range<u64> {
    let arg =
        |i: usize, default: u64| std::env::args().nth(i).map_or(default, |s| s.parse().expect("number"));
    let (first, count) = (arg(1, 20000), arg(2, 2));
    first..first + count
}

/// Calls `step` with every step of the myopic sequences of `seeds` (all three robots, 10 tasks
/// each) that has a plan: the world, its grounded task, the state the actor starts from, the
/// task's goal and its base plan. The sequence goes on from the base plan's end.
pub fn for_each_myopic_step(
    seeds: std::ops::Range<u64>,
    mut step: impl FnMut(&World, &Grounded, &State, &Goal, &Plan),
) {
    let robots: Vec<String> = ["cook", "server", "cleaner"].map(String::from).to_vec();
    for seed in seeds {
        let world = World::generate(WorldKind::Restaurant, seed);
        let g = world.grounded().expect("grounds");
        let tasks = draw_sequence(&world, &robots, 10, seed).expect("sequence");
        let mut state = world.initial_state(&robots).expect("state");
        for t in &tasks {
            let s = world.with_acting(&state, &t.robot).expect("robot");
            let goal = world.goal(t).expect("goal");
            let Ok(base) = plan_task(&g, &s, &goal) else { continue };
            step(&world, &g, &s, &goal, &base);
            state = base.end_state(g.task(), &s);
        }
    }
}
