//! Times focused sampling alone over the steps of myopic three-robot sequences, on one thread,
//! and prints a digest of every candidate plan: the measurement behind changes that must make
//! sampling faster without changing a candidate (the digest must not move).
//!
//! `cargo run --release -p courtesy-core --example sampling_probe -- 20000 2`
//! (first seed, number of sequences; the robots are all three of the restaurant's)

use courtesy_core::planning::plan_task;
use courtesy_core::{draw_sequence, focused_sampling, SamplingOptions, World, WorldKind};
use std::hash::{Hash, Hasher};
use std::time::Instant;

fn main() {
    let arg =
        |i: usize, default: u64| std::env::args().nth(i).map_or(default, |s| s.parse().expect("number"));
    let (first, count) = (arg(1, 20000), arg(2, 2));
    let robots: Vec<String> = ["cook", "server", "cleaner"].map(String::from).to_vec();
    let mut digest = std::collections::hash_map::DefaultHasher::new();
    let (mut steps, mut evaluations, mut seconds) = (0u64, 0u64, 0f64);
    for seed in first..first + count {
        let world = World::generate(WorldKind::Restaurant, seed);
        let g = world.grounded().expect("grounds");
        let tasks = draw_sequence(&world, &robots, 10, seed).expect("sequence");
        let mut state = world.initial_state(&robots).expect("state");
        for t in &tasks {
            let s = world.with_acting(&state, &t.robot).expect("robot");
            let goal = world.goal(t).expect("goal");
            let Ok(base) = plan_task(&g, &s, &goal) else { continue };
            let clock = Instant::now();
            let (candidates, report) =
                focused_sampling(&world, &g, &s, &goal, &base, &SamplingOptions::default());
            seconds += clock.elapsed().as_secs_f64();
            steps += 1;
            evaluations += report.evaluated;
            for c in &candidates {
                c.plan.ops.hash(&mut digest);
            }
            state = base.end_state(g.task(), &s);
        }
    }
    println!(
        "{steps} steps: sampling {:.1} ms per step, {} evaluations per step, {:.2} us per evaluation; digest {:016x}",
        seconds * 1e3 / steps as f64,
        evaluations / steps,
        seconds * 1e6 / evaluations as f64,
        digest.finish()
    );
}
