//! What the oracle's task searches cost over the first steps of myopic three-robot restaurant
//! sequences: every task of every robot from every focused-sampling candidate's end, searched
//! with the oracle's task portfolio (not the larger budget `plan_task` retries a search at its
//! limits with, and without the oracle's cache), with the searches' expansions and heuristic
//! evaluations, and a digest of their outcomes, so that a faster planner can be checked to find
//! the same plans.
//!
//! `cargo run --release -p courtesy-core --example oracle_probe -- 40000 1 6` (first seed,
//! sequences, steps in all)

mod common;

use courtesy_core::planning::{plan_with_effort, task_search_portfolio};
use courtesy_core::{focused_sampling, SamplingOptions};
use std::time::Instant;

fn main() {
    let steps: usize = std::env::args().nth(3).map_or(6, |s| s.parse().expect("steps"));
    let (mut searches, mut evaluated, mut expanded, mut seconds, mut digest) = (0u64, 0u64, 0u64, 0.0, 0u64);
    let mut step = 0;
    common::for_each_myopic_step(common::seeds(), |world, g, s, goal, base| {
        step += 1;
        if step > steps {
            return;
        }
        let (candidates, _) = focused_sampling(world, g, s, goal, base, &SamplingOptions::default());
        for c in &candidates {
            for r in &world.responsibilities {
                let from = world.with_acting(&c.end, &r.robot).expect("robot");
                for (task, _) in &r.tasks {
                    let goal = world.goal(task).expect("goal");
                    let (from, _) = world.start_of(&from, task).expect("start");
                    let clock = Instant::now();
                    let (result, effort) = plan_with_effort(g, &from, &goal, &task_search_portfolio());
                    seconds += clock.elapsed().as_secs_f64();
                    let outcome = result.map_or(u64::MAX, |p| p.cost);
                    digest = digest.wrapping_mul(1_000_003).wrapping_add(outcome ^ (effort.evaluated << 20));
                    searches += 1;
                    evaluated += effort.evaluated;
                    expanded += effort.expanded;
                }
            }
        }
    });
    let per = |x: f64| x / searches.max(1) as f64;
    println!(
        "{searches} searches: {:.1} expanded, {:.1} evaluated, {:.2} ms each; digest {digest:016x}",
        per(expanded as f64),
        per(evaluated as f64),
        per(seconds * 1e3)
    );
}
