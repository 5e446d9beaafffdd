//! Lists the task searches slower than 300 ms that the oracle meets along a sequence: every
//! task of every robot from every candidate's terminal state, stage by stage. The measurement
//! behind the expansion caps of `policy::task_search_portfolio`.
//!
//! `cargo run --release -p courtesy-core --example slow_probe -- 0 cook,server`

use courtesy_core::planning::{plan_task, task_search_portfolio};
use courtesy_core::{draw_sequence, focused_sampling, SamplingOptions, World, WorldKind};
use courtesy_planner::Outcome;
use std::time::Instant;

fn main() {
    let seed: u64 = std::env::args().nth(1).map_or(0, |s| s.parse().expect("seed"));
    let robots: Vec<String> = std::env::args()
        .nth(2)
        .unwrap_or("cook,server,cleaner".into())
        .split(',')
        .map(String::from)
        .collect();
    let world = World::generate(WorldKind::Restaurant, seed);
    let g = world.grounded().expect("grounds");
    let tasks = draw_sequence(&world, &robots, 10, seed).expect("sequence");
    let mut state = world.initial_state(&robots).expect("state");
    for (k, t) in tasks.iter().enumerate() {
        let s = world.with_acting(&state, &t.robot).expect("robot");
        let goal = world.goal(t).expect("goal");
        let Ok(base) = plan_task(&g, &s, &goal) else { continue };
        let (candidates, _) = focused_sampling(&world, &g, &s, &goal, &base, &SamplingOptions::default());
        for (ci, c) in candidates.iter().enumerate() {
            for r in world.responsibilities.iter().filter(|r| robots.contains(&r.robot)) {
                let from = world.with_acting(&c.end, &r.robot).expect("robot");
                for (task, _) in &r.tasks {
                    let goal = world.goal(task).expect("goal");
                    let clock = Instant::now();
                    let mut log = String::new();
                    for (i, options) in task_search_portfolio().iter().enumerate() {
                        let res = g.search(&from, &goal, options);
                        log +=
                            &format!(" stage {i}: {} exp {:.0} ms;", res.stats.expanded, res.stats.search_ms);
                        match res.outcome {
                            Outcome::Solved(p) => {
                                log += &format!(" cost {}", p.cost);
                                break;
                            }
                            Outcome::Unsolvable => {
                                log += " unsolvable";
                                break;
                            }
                            Outcome::LimitReached(_) => {}
                        }
                    }
                    let ms = clock.elapsed().as_secs_f64() * 1e3;
                    if ms > 300.0 {
                        println!("step {k} candidate {ci} {} {task}: {ms:.0} ms:{log}", r.robot);
                    }
                }
            }
        }
        state = base.end_state(g.task(), &s);
    }
}
